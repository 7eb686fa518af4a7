// Normals from neighbours against analytic normals: a tilted plane and a sphere, oriented toward
// the viewpoint or by the file's normals; degenerate neighbourhoods give no normal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sphereguard/spherize/cloud_normals.hpp"

namespace {

using namespace sphereguard;

double angle(const Eigen::Vector3f& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.cast<double>().normalized().dot(b.normalized()), -1.0, 1.0));
}

TEST(CloudNormals, TiltedPlaneFacesTheViewpoint) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> w(-0.5, 0.5);
  PointCloudSolid cloud;
  for (int i = 0; i < 20000; ++i) {
    cloud.points.push_back((Eigen::Vector3d(1, 2, 3) + w(rng) * u + w(rng) * v).cast<float>());
  }
  for (const double side : {1.0, -1.0}) {
    cloud.viewpoint_W = Eigen::Vector3d(1, 2, 3) + side * 2.0 * n + 0.7 * u;
    std::vector<Eigen::Vector3d> at;
    for (int i = 0; i < 500; ++i) at.push_back(cloud.points[i].cast<double>());
    const std::vector<NormalEstimate> normals = estimate_normals(cloud, at);
    ASSERT_EQ(normals.size(), at.size());
    for (const NormalEstimate& e : normals) {
      EXPECT_LT(angle(e.normal, side * n), 1e-3);
      EXPECT_GT(e.flatness, 0.999f);
      EXPECT_GT(e.radius, 0.0f);
    }
  }
}

TEST(CloudNormals, SphereNormalsAreRadial) {
  // A Fibonacci sphere of radius 1 m; neighbourhoods of 16 points span ~1.5 deg of arc.
  PointCloudSolid cloud;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, rho = std::sqrt(1.0 - z * z);
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d p(rho * std::cos(phi), rho * std::sin(phi), z);
    cloud.points.push_back(p.cast<float>());
    cloud.normals.push_back(p.cast<float>());  // the file says outward
  }
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < n; i += 97) at.push_back(cloud.points[i].cast<double>());
  std::vector<NormalEstimate> normals = estimate_normals(cloud, at);
  for (std::size_t q = 0; q < at.size(); ++q) {
    EXPECT_LT(angle(normals[q].normal, at[q]), 0.01) << q;  // < 0.6 deg
  }
  // Without file normals they face the viewpoint, here the centre: inward.
  cloud.normals.clear();
  cloud.viewpoint_W = Eigen::Vector3d::Zero();
  normals = estimate_normals(cloud, at);
  for (std::size_t q = 0; q < at.size(); ++q) {
    EXPECT_LT(angle(normals[q].normal, -at[q]), 0.01) << q;
  }
}

TEST(CloudNormals, CollinearOrTooFewPointsGiveNone) {
  PointCloudSolid line;
  for (int i = 0; i < 50; ++i) line.points.emplace_back(0.01f * i, 0.0f, 0.0f);
  const std::vector<Eigen::Vector3d> at = {Eigen::Vector3d(0.2, 0.0, 0.0)};
  const NormalEstimate on_line = estimate_normals(line, at)[0];
  EXPECT_EQ(on_line.normal, Eigen::Vector3f::Zero());
  EXPECT_NEAR(on_line.radius, 0.08f, 1e-6f);  // 16 neighbours found: degenerate, not missing
  PointCloudSolid two;
  two.points = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(estimate_normals(two, at)[0].normal, Eigen::Vector3f::Zero());
  EXPECT_EQ(estimate_normals(two, at)[0].radius, 0.0f);
}

TEST(CloudNormals, QueriesFarFromTheCloudStillGetTheirExactNeighbours) {
  // A 1 cm patch of the plane z = 0 and a query 5 m above it: beyond every grid ring searched.
  PointCloudSolid patch;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) patch.points.emplace_back(0.0005f * i, 0.0005f * j, 0.0f);
  patch.viewpoint_W = Eigen::Vector3d(0, 0, 10);
  const std::vector<Eigen::Vector3d> at = {Eigen::Vector3d(0.005, 0.005, 5.0)};
  const NormalEstimate far = estimate_normals(patch, at)[0];
  EXPECT_LT(angle(far.normal, Eigen::Vector3d::UnitZ()), 1e-6);
  EXPECT_NEAR(far.radius, 5.0f, 1e-3f);
}

}  // namespace
