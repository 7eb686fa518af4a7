// Generated coverings of boxes, cylinders and spheres: every sampled point of the solid lies in a
// sphere (brute force over all spheres), a box's spheres reach at most the margin beyond it
// (checked against the exact box distance), and the coverage check finds gaps it is shown.
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"

namespace sphereguard {
namespace {

LinkGeometry shape(LinkGeometry::Shape s, std::mt19937& rng, int link = 2) {
  std::uniform_real_distribution<double> size(0.01, 0.4), u(-1, 1);
  LinkGeometry g;
  g.name = "g";
  g.link_name = "l";
  g.link = link;
  g.shape = s;
  g.X_LG = Eigen::Translation3d(u(rng), u(rng), u(rng)) *
           Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized());
  g.size = Vec3(size(rng), size(rng), size(rng));
  g.radius = size(rng) / 2;
  g.length = size(rng);
  return g;
}

// Spheres generated for g alone with the given margin.
RobotSpheres generate_for(const LinkGeometry& g, double margin) {
  GenerateOptions options;
  options.margin = margin;
  std::vector<std::string> warnings;
  return generate_geometry_spheres({g}, options, warnings);
}

// Brute force: is p in some sphere?
bool in_some_sphere(const RobotSpheres& spheres, const Vec3& p) {
  for (const RobotSphere& sphere : spheres.spheres) {
    if ((p - sphere.center_L).norm() <= sphere.radius) return true;
  }
  return false;
}

TEST(GenerateSpheres, CoverRandomSolidsAndBoxesBulgeAtMostTheMargin) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 60; ++trial) {
    const auto kind = static_cast<LinkGeometry::Shape>(trial % 3);  // sphere, box, cylinder
    const LinkGeometry g = shape(kind, rng);
    GenerateOptions options;
    options.margin = trial % 2 == 0 ? 0.02 : 0.05;
    const RobotSpheres spheres = generate_for(g, options.margin);
    ASSERT_FALSE(spheres.spheres.empty());
    for (const RobotSphere& sphere : spheres.spheres) EXPECT_EQ(sphere.link, 2);
    // Brute force: points inside and on the solid are in some sphere.
    for (int s = 0; s < 3000; ++s) {
      const Vec3 p = sample_geometry(g, s % 2 == 0, rng);
      ASSERT_TRUE(in_some_sphere(spheres, p))
          << shape_name(kind) << " trial " << trial << " point " << p.transpose();
    }
    if (kind == LinkGeometry::Shape::kBox) {
      // The proven bound: a cell's sphere reaches |h| - min(h) <= margin beyond the box.
      std::normal_distribution<double> normal;
      for (const RobotSphere& sphere : spheres.spheres) {
        for (int s = 0; s < 50; ++s) {
          const Vec3 p = sphere.center_L +
                         sphere.radius * Vec3(normal(rng), normal(rng), normal(rng)).normalized();
          ASSERT_LE(distance_to_geometry(g, p), options.margin + 1e-12);
        }
      }
    }
    const CoverageReport report = check_geometry_coverage(spheres, {g}, 1000, trial);
    EXPECT_EQ(report.fraction, 1.0);
    EXPECT_EQ(report.worst_uncovered, 0.0);
  }
}

TEST(CoverageCheck, FindsGapsAndMeasuresThem) {
  // A 0.4 m box covered by one 0.1 m sphere at its centre: most of it is uncovered, and the worst
  // point (a corner, 0.2 sqrt(3) from the centre) is 0.2 sqrt(3) - 0.1 outside the sphere.
  LinkGeometry box;
  box.name = "box";
  box.link_name = "l";
  box.link = 1;
  box.shape = LinkGeometry::Shape::kBox;
  box.size = Vec3(0.4, 0.4, 0.4);
  RobotSpheres one;
  one.spheres.push_back({"s", 1, Vec3::Zero(), 0.1});
  const CoverageReport report = check_geometry_coverage(one, {box}, 20000, 3);
  EXPECT_LT(report.fraction, 0.2);
  EXPECT_GT(report.worst_uncovered, 0.2);
  EXPECT_LE(report.worst_uncovered, 0.2 * std::sqrt(3.0) - 0.1 + 1e-12);
  // A sphere on another link covers nothing of it.
  one.spheres[0].link = 2;
  one.spheres[0].radius = 10.0;
  EXPECT_EQ(check_geometry_coverage(one, {box}, 1000, 3).covered, 0);
}

// A closed octahedron with outward triangles, vertices at +-a along each axis.
TriangleMesh octahedron(const Vec3& a) {
  TriangleMesh m;
  m.vertices = {Vec3(a.x(), 0, 0),  Vec3(-a.x(), 0, 0), Vec3(0, a.y(), 0),
                Vec3(0, -a.y(), 0), Vec3(0, 0, a.z()),  Vec3(0, 0, -a.z())};
  for (const std::uint32_t x : {0u, 1u}) {
    for (const std::uint32_t y : {2u, 3u}) {
      for (const std::uint32_t z : {4u, 5u}) {
        // Counter-clockwise from outside: flip when an odd number of axes point negative.
        const bool flip = ((x == 1) != (y == 3)) != (z == 5);
        if (flip) {
          m.triangles.push_back({x, z, y});
        } else {
          m.triangles.push_back({x, y, z});
        }
      }
    }
  }
  return m;
}

TEST(GenerateSpheres, LoadedMeshesAreCoveredInsideAndOnTheSurface) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 8; ++trial) {
    LinkGeometry g = shape(LinkGeometry::Shape::kMesh, rng);
    g.mesh_filename = "link.stl";
    std::uniform_real_distribution<double> size(0.03, 0.25), shift(-0.1, 0.1);
    TriangleMesh m = octahedron(Vec3(size(rng), size(rng), size(rng)));
    const Vec3 offset(shift(rng), shift(rng), shift(rng));  // the mesh off G's origin
    for (Vec3& v : m.vertices) v += offset;
    g.mesh = std::make_shared<const MeshDistance>(m);
    ASSERT_GT(mesh_volume(g.mesh->mesh()), 0.0);
    const RobotSpheres spheres = generate_for(g, trial % 2 == 0 ? 0.01 : 0.03);
    ASSERT_FALSE(spheres.spheres.empty());
    for (int s = 0; s < 2000; ++s) {
      const Vec3 p = sample_geometry(g, s % 2 == 0, rng);
      ASSERT_LE(distance_to_geometry(g, p), 1e-12);  // the sample is in the solid
      ASSERT_TRUE(in_some_sphere(spheres, p)) << "trial " << trial << " point " << p.transpose();
    }
    const CoverageReport report = check_geometry_coverage(spheres, {g}, 1000, 5);
    EXPECT_EQ(report.covered, report.samples);
    EXPECT_GT(report.max_reach, 0.0);
    // The documented bound: at most twice a cell's circumscribed radius beyond the surface.
    EXPECT_LE(report.max_reach, 2.0 * spheres.spheres[0].radius + 1e-9);
  }
}

TEST(GenerateSpheres, MeshesNotLoadedAreRefusedAndUnattachedGeometryWarns) {
  std::mt19937 rng(1);
  LinkGeometry mesh = shape(LinkGeometry::Shape::kMesh, rng);
  mesh.mesh_filename = "package://arm/meshes/link2.stl";
  std::vector<std::string> warnings;
  try {
    generate_geometry_spheres({mesh}, {}, warnings);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("link2.stl"), std::string::npos) << e.what();
  }
  EXPECT_THROW(distance_to_geometry(mesh, Vec3::Zero()), InputError);
  const LinkGeometry loose = shape(LinkGeometry::Shape::kBox, rng, -1);
  EXPECT_TRUE(generate_geometry_spheres({loose}, {}, warnings).spheres.empty());
  ASSERT_EQ(warnings.size(), 1u);
  GenerateOptions tiny;
  tiny.margin = 1e-5;
  EXPECT_THROW(generate_geometry_spheres({shape(LinkGeometry::Shape::kBox, rng)}, tiny, warnings),
               InputError);
}

}  // namespace
}  // namespace sphereguard
