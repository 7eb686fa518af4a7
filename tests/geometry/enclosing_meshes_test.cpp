// The enclosing polyhedra of curved shapes against the exact shapes: every point of the real
// surface lies inside (on the inner side of every face plane), every vertex within the tolerance
// of it, and the faces point outward; an inscribed polygon (vertices on the circle) must fail the
// same containment check (negative control).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/enclosing_meshes.hpp"

namespace sphereguard {
namespace {

// The face planes (unit outward normal n, offset n . a) of a mesh, coplanar faces once.
std::vector<Eigen::Vector4d> planes_of(const TriangleMesh& m) {
  std::vector<Eigen::Vector4d> planes;
  for (const auto& [a, b, c] : m.triangles) {
    const Vec3 n =
        (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]).normalized();
    planes.emplace_back(n.x(), n.y(), n.z(), n.dot(m.vertices[a]));
  }
  // Sorted, coplanar faces (equal to rounding) are neighbours: keep one of each.
  const auto less = [](const Eigen::Vector4d& p, const Eigen::Vector4d& q) {
    return std::lexicographical_compare(p.data(), p.data() + 4, q.data(), q.data() + 4);
  };
  std::sort(planes.begin(), planes.end(), less);
  const auto same = [](const Eigen::Vector4d& p, const Eigen::Vector4d& q) {
    return (p - q).cwiseAbs().maxCoeff() < 1e-12;
  };
  planes.erase(std::unique(planes.begin(), planes.end(), same), planes.end());
  return planes;
}

// Largest signed distance of p above any face plane (<= 0: p is inside the convex mesh).
double outside_by(const std::vector<Eigen::Vector4d>& planes, const Vec3& p) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector4d& q : planes) worst = std::max(worst, q.head<3>().dot(p) - q[3]);
  return worst;
}

// A point of the surface of a cylinder (radius r, |z| <= l/2), cone (base r at -l/2, tip at +l/2)
// or sphere (radius r) from uniform u, v, w in [0, 1).
Vec3 cylinder_point(double r, double l, double u, double v, double w) {
  const double phi = 2 * std::numbers::pi * u;
  if (w < 0.6) return {r * std::cos(phi), r * std::sin(phi), (v - 0.5) * l};  // side
  const double s = r * std::sqrt(v);                                          // a cap
  return {s * std::cos(phi), s * std::sin(phi), w < 0.8 ? -l / 2 : l / 2};
}
Vec3 cone_point(double r, double l, double u, double v, double w) {
  const double phi = 2 * std::numbers::pi * u;
  if (w < 0.6) return {(1 - v) * r * std::cos(phi), (1 - v) * r * std::sin(phi), (v - 0.5) * l};
  const double s = r * std::sqrt(v);
  return {s * std::cos(phi), s * std::sin(phi), -l / 2};
}
Vec3 sphere_point(double r, double u, double v) {
  const double z = 2 * v - 1, phi = 2 * std::numbers::pi * u, s = std::sqrt(1 - z * z);
  return r * Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

struct Sizes {
  double r, l, tol;
};

Sizes random_sizes(std::mt19937& rng) {
  std::uniform_real_distribution<double> log10(-2.0, 0.5);
  return {std::pow(10.0, log10(rng)), std::pow(10.0, log10(rng)), std::pow(10.0, log10(rng) - 2)};
}

TEST(EnclosingMeshes, CylinderContainsTheCylinderWithinTolerance) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Sizes s = random_sizes(rng);
    const TriangleMesh m = enclosing_cylinder(s.r, s.l, s.tol);
    const std::vector<Eigen::Vector4d> planes = planes_of(m);
    EXPECT_GE(mesh_volume(m), std::numbers::pi * s.r * s.r * s.l);  // outward faces, encloses
    for (int k = 0; k < 300; ++k) {
      EXPECT_LE(outside_by(planes, cylinder_point(s.r, s.l, u(rng), u(rng), u(rng))), 1e-12 * s.r);
    }
    for (const Vec3& v : m.vertices) {
      const double radial = std::hypot(v.x(), v.y());
      if (radial > 0) {
        EXPECT_LE(radial - s.r, s.tol + 1e-12) << "r " << s.r << " tol " << s.tol;
      }
      EXPECT_LE(std::abs(v.z()), s.l / 2 * (1 + 1e-12));
    }
  }
}

TEST(EnclosingMeshes, ConeContainsTheConeWithinTolerance) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Sizes s = random_sizes(rng);
    const TriangleMesh m = enclosing_cone(s.r, s.l, s.tol);
    const std::vector<Eigen::Vector4d> planes = planes_of(m);
    EXPECT_GE(mesh_volume(m), std::numbers::pi * s.r * s.r * s.l / 3);
    for (int k = 0; k < 300; ++k) {
      EXPECT_LE(outside_by(planes, cone_point(s.r, s.l, u(rng), u(rng), u(rng))), 1e-12 * s.r);
    }
    for (const Vec3& v : m.vertices) EXPECT_LE(std::hypot(v.x(), v.y()) - s.r, s.tol + 1e-12);
  }
}

TEST(EnclosingMeshes, SphereContainsTheSphereWithinTolerance) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    const Sizes s = random_sizes(rng);
    const TriangleMesh m = enclosing_sphere(s.r, s.tol);
    const std::vector<Eigen::Vector4d> planes = planes_of(m);
    EXPECT_GE(mesh_volume(m), 4.0 / 3.0 * std::numbers::pi * std::pow(s.r, 3));
    for (int k = 0; k < 300; ++k) {
      EXPECT_LE(outside_by(planes, sphere_point(s.r, u(rng), u(rng))), 1e-12 * s.r);
    }
    // Within the tolerance, or the finest subdivision (20480 faces) for a large ratio.
    double farthest = 0;
    for (const Vec3& v : m.vertices) farthest = std::max(farthest, v.norm() - s.r);
    if (m.triangles.size() < 20480) {
      EXPECT_LE(farthest, s.tol + 1e-12);
    }
  }
}

TEST(EnclosingMeshes, InscribedPolygonFailsTheContainmentCheck) {
  // Negative control: the same prism with its vertices on the circle cuts the cylinder.
  TriangleMesh m = enclosing_cylinder(0.1, 0.5, 0.001);
  const int n = enclosing_polygon_sides(0.1, 0.001);
  for (Vec3& v : m.vertices) v.head<2>() *= std::cos(std::numbers::pi / n);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = -1;
  const std::vector<Eigen::Vector4d> planes = planes_of(m);
  for (int k = 0; k < 2000; ++k) {
    worst = std::max(worst, outside_by(planes, cylinder_point(0.1, 0.5, u(rng), u(rng), 0.0)));
  }
  EXPECT_GT(worst, 1e-5);
}

TEST(EnclosingMeshes, SidesGrowWithTheRadiusAndRefuseBadSizes) {
  EXPECT_EQ(enclosing_polygon_sides(0.001, 0.001), 8);
  EXPECT_GT(enclosing_polygon_sides(1.0, 0.001), enclosing_polygon_sides(0.05, 0.001));
  EXPECT_LE(enclosing_polygon_sides(1e4, 1e-9), 1024);
  EXPECT_THROW(enclosing_cylinder(0.0, 1.0, 0.001), InputError);
  EXPECT_THROW(enclosing_cone(0.1, -1.0, 0.001), InputError);
  EXPECT_THROW(enclosing_sphere(0.1, std::nan("")), InputError);
}

}  // namespace
}  // namespace sphereguard
