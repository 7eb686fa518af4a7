// Point-to-mesh distances against brute force (every triangle, and dense barycentric samples of
// one), the early stop at an upper bound, winding numbers inside and outside a closed mesh, and
// surface samples lying on the mesh.
#include <random>

#include <gtest/gtest.h>

#include "geometry/mesh_shapes.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/mesh_distance.hpp"

namespace sphereguard {
namespace {

// Random triangles in the cube [-1, 1]^3 (a soup: not closed).
TriangleMesh soup(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  TriangleMesh m;
  for (int t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) m.vertices.emplace_back(u(rng), u(rng), u(rng));
    const auto b = static_cast<std::uint32_t>(3 * t);
    m.triangles.push_back({b, b + 1, b + 2});
  }
  return m;
}

TEST(ClosestPointOnTriangle, NoBarycentricSampleIsNearer) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p = 2.0 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 q = closest_point_on_triangle(p, a, b, c);
    // q lies in the triangle: its barycentric coordinates are in [0, 1] and sum to 1.
    Eigen::Matrix<double, 3, 2> E;
    E << b - a, c - a;
    const Eigen::Vector2d st = E.colPivHouseholderQr().solve(q - a);
    EXPECT_NEAR((a + E * st - q).norm(), 0.0, 1e-9);
    EXPECT_GE(st[0], -1e-9);
    EXPECT_GE(st[1], -1e-9);
    EXPECT_LE(st[0] + st[1], 1 + 1e-9);
    const double d = (p - q).norm();
    double best = INFINITY;
    const int n = 120;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        best = std::min(best, (p - (a + (b - a) * i / n + (c - a) * j / n)).norm());
      }
    }
    EXPECT_LE(d, best + 1e-12) << "trial " << trial;
    EXPECT_GE(d, best - 0.02) << "trial " << trial;  // the samples are 1/120 of an edge apart
  }
}

TEST(MeshDistance, MatchesBruteForceAndStopsAtTheBound) {
  std::mt19937 rng(9);
  const TriangleMesh m = soup(500, rng);
  const MeshDistance tree(m);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double brute = INFINITY;
    for (const auto& t : m.triangles) {
      brute = std::min(brute, (p - closest_point_on_triangle(p, m.vertices[t[0]], m.vertices[t[1]],
                                                             m.vertices[t[2]]))
                                  .norm());
    }
    EXPECT_DOUBLE_EQ(tree.distance(p), brute);
    EXPECT_EQ(tree.distance(p, 0.5 * brute), 0.5 * brute);
    EXPECT_DOUBLE_EQ(tree.distance(p, 2.0 * brute + 1e-9), brute);
  }
}

TEST(MeshDistance, WindingNumberSeparatesInsideFromOutside) {
  const Vec3 h(0.3, 0.1, 0.2);
  const MeshDistance box(testing::box_mesh(Vec3::Zero(), h));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 p(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    const Vec3 excess = p.cwiseAbs() - h;
    if (std::abs(excess.maxCoeff()) < 1e-6) continue;  // on the surface: undefined
    const bool in = excess.maxCoeff() < 0;
    inside += in;
    EXPECT_NEAR(box.winding_number(p), in ? 1.0 : 0.0, 1e-9) << p.transpose();
    EXPECT_EQ(box.contains(p), in);
    // Outside, the distance is the box's exact one.
    if (!in) {
      EXPECT_NEAR(box.distance(p), excess.cwiseMax(0.0).norm(), 1e-12);
    }
  }
  EXPECT_GT(inside, 50);
}

TEST(MeshDistance, SurfacePointsLieOnTheMeshAndSpreadByArea) {
  const MeshDistance box(testing::box_mesh(Vec3::Zero(), Vec3(0.5, 0.05, 0.05)));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  int on_big_faces = 0;
  const int n = 4000;
  for (int s = 0; s < n; ++s) {
    const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
    const Vec3 p = box.surface_point(u1, u2, u3);
    EXPECT_LE(box.distance(p), 1e-12);
    on_big_faces += std::abs(std::abs(p.x()) - 0.5) > 1e-12;
  }
  // The four long faces (1 x 0.1 m) hold 0.4 of the 0.42 m^2.
  EXPECT_NEAR(static_cast<double>(on_big_faces) / n, 0.4 / 0.42, 0.01);
}

TEST(MeshDistance, RejectsInvalidMeshes) {
  TriangleMesh m = testing::box_mesh(Vec3::Zero(), Vec3(1, 1, 1));
  m.triangles.push_back({0, 0, 1});
  EXPECT_THROW(MeshDistance bad(m), InputError);
  EXPECT_THROW(MeshDistance empty(TriangleMesh{}), InputError);
}

}  // namespace
}  // namespace sphereguard
