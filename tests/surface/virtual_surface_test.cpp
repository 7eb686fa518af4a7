// Virtual surface meshes against brute-force f(x) = min_j |x - e_j| - R and closed-form spheres.
#include "sphereguard/surface/virtual_surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"

namespace sphereguard {
namespace {

constexpr double kPi = std::numbers::pi;

double brute_f(const SphereSet& set, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < set.size(); ++j) best = std::min(best, (p - set.center(j)).norm());
  return best - set.radius();
}

std::size_t nearest_centre(const SphereSet& set, const Vec3& p) {
  std::size_t best = 0;
  for (std::size_t j = 1; j < set.size(); ++j) {
    if ((p - set.center(j)).squaredNorm() < (p - set.center(best)).squaredNorm()) best = j;
  }
  return best;
}

// Topology of a mesh: every undirected edge in exactly two triangles, used once in each
// direction (consistent orientation), components and Euler characteristic.
struct Topology {
  bool closed_manifold = true;
  bool consistent = true;
  bool valid_indices = true;
  std::size_t components = 0;
  long euler = 0;
};

Topology topology(const TriangleMesh& mesh) {
  Topology t;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& tri : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      if (a >= mesh.vertices.size() || a == b) t.valid_indices = false;
      ++directed[{a, b}];
    }
  }
  std::size_t undirected = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    const int back = reverse == directed.end() ? 0 : reverse->second;
    if (count != 1) t.consistent = false;
    if (count + back != 2) t.closed_manifold = false;
    if (edge.first < edge.second || back == 0) ++undirected;  // each unordered pair once
  }
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const auto& tri : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      used[tri[e]] = true;
      parent[find(tri[e])] = find(tri[(e + 1) % 3]);
    }
  }
  for (std::uint32_t v = 0; v < parent.size(); ++v) {
    if (used[v] && find(v) == v) ++t.components;
  }
  const long v_used = static_cast<long>(std::count(used.begin(), used.end(), true));
  t.euler = v_used - static_cast<long>(undirected) + static_cast<long>(mesh.triangles.size());
  return t;
}

void expect_closed_genus0_surfaces(const TriangleMesh& mesh, std::size_t components) {
  const Topology t = topology(mesh);
  EXPECT_TRUE(t.valid_indices);
  EXPECT_TRUE(t.closed_manifold);
  EXPECT_TRUE(t.consistent);
  EXPECT_EQ(t.components, components);
  EXPECT_EQ(t.euler, 2 * static_cast<long>(components));  // each component a topological sphere
}

// Largest |f| over the vertices (brute force).
double max_vertex_error(const SphereSet& set, const TriangleMesh& mesh) {
  double worst = 0.0;
  for (const Vec3& p : mesh.vertices) worst = std::max(worst, std::abs(brute_f(set, p)));
  return worst;
}

// Share of the area whose normal points away from the centre nearest the triangle's centroid
// (sliver triangles may tilt either way, so this is weighted by area).
double outward_area_fraction(const SphereSet& set, const TriangleMesh& mesh) {
  double outward = 0.0, total = 0.0;
  for (const auto& tri : mesh.triangles) {
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3& b = mesh.vertices[tri[1]];
    const Vec3& c = mesh.vertices[tri[2]];
    const Vec3 centroid = (a + b + c) / 3.0;
    const Vec3 normal = (b - a).cross(c - a);  // |normal| = 2 * area
    total += normal.norm();
    if (normal.dot(centroid - set.center(nearest_centre(set, centroid))) > 0.0) {
      outward += normal.norm();
    }
  }
  return total > 0.0 ? outward / total : 0.0;
}

VirtualSurfaceOptions with_resolution(double h) {
  VirtualSurfaceOptions options;
  options.resolution = h;
  return options;
}

TEST(VirtualSurface, SingleSphereIsAClosedSphereOfTheRightSize) {
  const double R = 0.1, h = 0.0075;
  SphereSet set(R);
  set.add(Vec3(0.3, -0.2, 1.1));
  const TriangleMesh mesh = virtual_surface_mesh(set, with_resolution(h));
  ASSERT_FALSE(mesh.empty());
  expect_closed_genus0_surfaces(mesh, 1);
  const double volume = 4.0 / 3.0 * kPi * R * R * R, area = 4.0 * kPi * R * R;
  EXPECT_NEAR(mesh_volume(mesh), volume, 0.02 * volume);
  EXPECT_NEAR(mesh_area(mesh), area, 0.02 * area);
  EXPECT_LT(max_vertex_error(set, mesh), 0.1 * h);
  EXPECT_GT(outward_area_fraction(set, mesh), 0.9999);
}

TEST(VirtualSurface, CoarseSphereStaysClosedAndOutward) {
  // R only 2.5 cells: still a closed sphere, vertices within about one resolution.
  const double R = 0.02, h = 0.008;
  SphereSet set(R);
  set.add(Vec3(0.0, 0.0, 0.0));
  const TriangleMesh mesh = virtual_surface_mesh(set, with_resolution(h));
  expect_closed_genus0_surfaces(mesh, 1);
  EXPECT_LT(max_vertex_error(set, mesh), h);
  EXPECT_GT(mesh_volume(mesh), 0.0);
  EXPECT_GT(outward_area_fraction(set, mesh), 0.9999);
}

TEST(VirtualSurface, OverlappingSpheresGiveOneSurfaceOfTheUnion) {
  const double R = 0.1, d = 0.12, h = 0.0075;
  SphereSet set(R);
  set.add(Vec3(0.0, 0.0, 0.0));
  set.add(Vec3(d, 0.0, 0.0));
  const TriangleMesh mesh = virtual_surface_mesh(set, with_resolution(h));
  expect_closed_genus0_surfaces(mesh, 1);
  // Union volume: two balls less the lens they share.
  const double ball = 4.0 / 3.0 * kPi * R * R * R;
  const double lens = kPi * (4.0 * R + d) * (2.0 * R - d) * (2.0 * R - d) / 12.0;
  const double volume = 2.0 * ball - lens;
  EXPECT_NEAR(mesh_volume(mesh), volume, 0.02 * volume);
  // Union area: two spheres less two caps of height R - d/2.
  const double area = 2.0 * (4.0 * kPi * R * R - 2.0 * kPi * R * (R - d / 2.0));
  EXPECT_NEAR(mesh_area(mesh), area, 0.02 * area);
  // No vertex inside either sphere (beyond the h^2 / R sag of a chord), none off the boundary.
  for (const Vec3& p : mesh.vertices) {
    for (std::size_t j = 0; j < set.size(); ++j) {
      ASSERT_GT((p - set.center(j)).norm(), R - 0.1 * h) << p.transpose();
    }
  }
  // Off the crease the vertices sit within 0.4 h^2 / R; on it, outside the spheres by up to ~h.
  EXPECT_LT(max_vertex_error(set, mesh), 0.5 * h);
  EXPECT_GT(outward_area_fraction(set, mesh), 0.999);
}

TEST(VirtualSurface, SeparateSpheresGiveSeparateSurfaces) {
  const double R = 0.05, h = 0.01;
  SphereSet set(R);
  set.add(Vec3(0.0, 0.0, 0.0));
  set.add(Vec3(0.0, 0.3, 0.0));
  set.add(Vec3(0.2, 0.0, -0.25));
  const TriangleMesh mesh = virtual_surface_mesh(set, with_resolution(h));
  expect_closed_genus0_surfaces(mesh, 3);
  EXPECT_GT(outward_area_fraction(set, mesh), 0.9999);
}

TEST(VirtualSurface, RandomClusterIsClosedAndOnTheUnionBoundary) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const double R = 0.04, h = 0.01;
  SphereSet set(R);
  for (int s = 0; s < 25; ++s) set.add(Vec3(u(rng), u(rng), 0.5 * u(rng)));
  const TriangleMesh mesh = virtual_surface_mesh(set, with_resolution(h));
  const Topology t = topology(mesh);
  EXPECT_TRUE(t.valid_indices);
  EXPECT_TRUE(t.closed_manifold);
  EXPECT_TRUE(t.consistent);
  EXPECT_GE(t.components, 1u);
  // Where spheres cross, f has a crease and linear interpolation errs by up to about h.
  EXPECT_LT(max_vertex_error(set, mesh), h);
  EXPECT_GT(outward_area_fraction(set, mesh), 0.99);
  EXPECT_GT(mesh_volume(mesh), 0.0);
}

TEST(VirtualSurface, SpheresFarFromTheOriginKeepTheirShape) {
  // Float centres far from the origin (a structure in site coordinates).
  const double R = 0.02, h = 0.002;
  SphereSet set(R);
  set.add(Vec3(512.25, -1024.5, 30.0));
  const TriangleMesh mesh = virtual_surface_mesh(set, with_resolution(h));
  expect_closed_genus0_surfaces(mesh, 1);
  const double volume = 4.0 / 3.0 * kPi * R * R * R;
  EXPECT_NEAR(mesh_volume(mesh), volume, 0.03 * volume);
  EXPECT_LT(max_vertex_error(set, mesh), 0.1 * h);
}

TEST(VirtualSurface, EmptySetGivesEmptyMesh) {
  const TriangleMesh mesh = virtual_surface_mesh(SphereSet(0.02), VirtualSurfaceOptions{});
  EXPECT_TRUE(mesh.vertices.empty());
  EXPECT_TRUE(mesh.triangles.empty());
  EXPECT_TRUE(virtual_surface_mesh(SphereSet{}, VirtualSurfaceOptions{}).empty());
  EXPECT_EQ(virtual_surface_grid(SphereSet(0.02), VirtualSurfaceOptions{}).sample_count(), 0u);
}

TEST(VirtualSurface, GridCoversTheSpheresWithAMargin) {
  const double R = 0.02, h = 0.005;
  SphereSet set(R);
  set.add(Vec3(-0.1, 0.0, 0.3));
  set.add(Vec3(0.25, 0.05, 0.31));
  const VirtualSurfaceGrid grid = virtual_surface_grid(set, with_resolution(h));
  EXPECT_EQ(grid.resolution, h);
  const Vec3 lo(-0.1, 0.0, 0.3), hi(0.25, 0.05, 0.31);
  for (int a = 0; a < 3; ++a) {
    const double end = grid.origin[a] + h * static_cast<double>(grid.samples[a] - 1);
    EXPECT_LE(grid.origin[a], lo[a] - R - 2 * h + 1e-6);
    EXPECT_GE(end, hi[a] + R + 2 * h - 1e-6);
    EXPECT_LT(end - grid.origin[a], hi[a] - lo[a] + 2 * R + 4 * h + h + 1e-6);
  }
}

TEST(VirtualSurface, ProgressReportsEveryLayer) {
  SphereSet set(0.05);
  set.add(Vec3::Zero());
  VirtualSurfaceOptions options = with_resolution(0.01);
  std::size_t calls = 0, last_done = 0, last_total = 0;
  options.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
    last_total = total;
  };
  virtual_surface_mesh(set, options);
  const VirtualSurfaceGrid grid = virtual_surface_grid(set, options);
  EXPECT_EQ(calls, static_cast<std::size_t>(grid.samples[2] - 1));
  EXPECT_EQ(last_done, last_total);
}

TEST(VirtualSurface, BadResolutionIsAnInputError) {
  SphereSet set(0.02);
  set.add(Vec3::Zero());
  for (const double h : {0.0, -0.005, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(virtual_surface_mesh(set, with_resolution(h)), InputError) << h;
    EXPECT_THROW(virtual_surface_mesh(SphereSet{}, with_resolution(h)), InputError) << h;
  }
}

TEST(VirtualSurface, TooLargeGridAsksForACoarserResolution) {
  SphereSet set(0.02);
  set.add(Vec3::Zero());
  set.add(Vec3(10.0, 10.0, 10.0));
  VirtualSurfaceOptions options = with_resolution(0.001);  // ~1e12 samples
  try {
    virtual_surface_mesh(set, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--resolution"), std::string::npos) << e.what();
  }
  options.resolution = 0.01;
  options.max_samples = 1000;
  EXPECT_THROW(virtual_surface_grid(set, options), InputError);
}

}  // namespace
}  // namespace sphereguard
