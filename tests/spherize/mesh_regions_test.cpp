// Direct tests of the mesh structure used by the mesh spherizer: adjacency, coplanar regions,
// their loops and rectangle tilings, point-in-region and the normal cones, on randomly placed
// boxes and subdivided squares.
#include "spherize/mesh_regions.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../geometry/mesh_shapes.hpp"
#include "mesh_test_shapes.hpp"

namespace sphereguard::internal {
namespace {

// A random rotation and translation (up to 100 m) applied to a mesh.
TriangleMesh randomly_placed(TriangleMesh mesh, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> t(-100.0, 100.0), angle(-M_PI, M_PI);
  const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
  transform_mesh(mesh, Eigen::AngleAxisd(angle(rng), axis).toRotationMatrix(),
                 Vec3(t(rng), t(rng), t(rng)), 1.0);
  return mesh;
}

double rect_area(const MeshRegion& region) {
  double area = 0.0;
  for (const RegionRect& r : region.rects) area += (r.a1 - r.a0) * (r.b1 - r.b0);
  return area;
}

TEST(MeshRegions, ABoxHasSixFacesWithOneLoopAndAnExactTilingAtAnyPlacement) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 h(0.1 + 0.01 * trial, 0.3, 0.05 + 0.02 * trial);
    const TriangleMesh mesh = randomly_placed(testing::box_mesh(Vec3::Zero(), h), rng);
    const MeshTopology topo = build_topology(mesh);
    ASSERT_EQ(topo.normals.size(), 12u);
    EXPECT_EQ(topo.edges.size(), 18u);  // 12 box edges and 6 face diagonals
    for (std::size_t e = 0; e < topo.edges.size(); ++e) EXPECT_EQ(topo.edge_degree(e), 2u);
    std::vector<std::uint32_t> region_of;
    const std::vector<MeshRegion> regions = coplanar_regions(mesh, topo, {}, region_of);
    ASSERT_EQ(regions.size(), 6u);
    ASSERT_EQ(region_of.size(), 12u);
    double total = 0.0;
    for (std::size_t k = 0; k < regions.size(); ++k) {
      const MeshRegion& region = regions[k];
      EXPECT_EQ(region.triangles.size(), 2u);
      for (const std::uint32_t t : region.triangles) {
        EXPECT_EQ(region_of[t], k);
        EXPECT_GT(region.normal.dot(topo.normals[t]), 1.0 - 1e-12);
      }
      ASSERT_EQ(region.loops.size(), 1u);
      EXPECT_EQ(region.loops[0].size(), 4u);  // the diagonal is inside the face
      EXPECT_NEAR(rect_area(region), region.area, 1e-9);
      // The face centre is inside, a point beyond its bounds is not.
      const Eigen::Vector2d mid = 0.5 * (region.lo + region.hi);
      EXPECT_TRUE(region_contains(mesh, region, mid));
      EXPECT_FALSE(region_contains(mesh, region, region.hi + Eigen::Vector2d(0.01, 0.01)));
      // Every vertex of the face lies on its plane frame.
      for (const std::uint32_t v : region.loops[0]) {
        const Vec3& p = mesh.vertices[v];
        EXPECT_NEAR((region.point(region.coords(p).x(), region.coords(p).y()) - p).norm(), 0.0,
                    1e-9);
      }
      total += region.area;
    }
    EXPECT_NEAR(total, 8 * (h.x() * h.y() + h.y() * h.z() + h.x() * h.z()), 1e-9);
  }
}

TEST(MeshRegions, EdgeCapsHoldTheWedgeOfNormalsAndNothingOutsideIt) {
  std::mt19937 rng(5);
  // A box, and boxes whose faces are long slivers (a 200 m by 2 cm face's diagonal: there
  // u_0 + u_1 is rounding noise, and a cap around its direction lay across the face).
  for (const Vec3& h : {Vec3(0.2, 0.3, 0.4), Vec3(100.0, 0.15, 0.01), Vec3(0.01, 500.0, 0.02)}) {
    SCOPED_TRACE(h.transpose());
    const TriangleMesh mesh = randomly_placed(testing::box_mesh(Vec3::Zero(), h), rng);
    const MeshTopology topo = build_topology(mesh);
    int box_edges = 0, flat_edges = 0;
    for (std::size_t e = 0; e < topo.edges.size(); ++e) {
      const NormalCap cap = edge_cap(mesh, topo, e);
      ASSERT_TRUE(cap.valid);
      const std::uint32_t t0 = topo.edge_tris[topo.edge_start[e]];
      const std::uint32_t t1 = topo.edge_tris[topo.edge_start[e] + 1];
      const Vec3 n0 = topo.normals[t0], n1 = topo.normals[t1];
      auto inside = [&](const Vec3& n) {  // the sine of the angle to +-axis, from |n x axis|
        return n.normalized().cross(cap.axis).norm() <= cap.sin_theta + 1e-9;
      };
      if (n0.dot(n1) > 1.0 - 1e-9) {  // a face diagonal: no bend
        ++flat_edges;
        EXPECT_LT(cap.sin_theta, 1e-6);
        EXPECT_TRUE(inside(n0));
        continue;
      }
      ++box_edges;
      EXPECT_NEAR(cap.sin_theta, std::sin(M_PI / 4), 1e-6);  // a 90 deg wedge: 45 deg half-angle
      const Vec3 t =
          (mesh.vertices[topo.edges[e][1]] - mesh.vertices[topo.edges[e][0]]).normalized();
      EXPECT_TRUE(inside(n0));
      EXPECT_TRUE(inside(n1));
      EXPECT_TRUE(inside(n0 + n1));
      // Negative control: the normal turned 90 deg about the edge from the wedge's middle is not
      // in.
      EXPECT_FALSE(inside(t.cross((n0 + n1).normalized())));
    }
    EXPECT_EQ(box_edges, 12);
    EXPECT_EQ(flat_edges, 6);
  }
}

TEST(MeshRegions, ASubdividedSquareIsOneRegionUnlessItIsBent) {
  std::mt19937 rng(2);
  TriangleMesh square = testing::subdivided_square(1.0, 6);
  const MeshTopology topo = build_topology(square);
  std::vector<std::uint32_t> region_of;
  const std::vector<MeshRegion> flat = coplanar_regions(square, topo, {}, region_of);
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_EQ(flat[0].triangles.size(), 72u);
  ASSERT_EQ(flat[0].loops.size(), 1u);
  EXPECT_EQ(flat[0].loops[0].size(), 24u);  // every boundary vertex of the 6 x 6 grid
  EXPECT_NEAR(flat[0].area, 1.0, 1e-12);
  EXPECT_NEAR(rect_area(flat[0]), 1.0, 1e-9);
  // A vertex moved within the offset tolerance keeps one region; moved by 1 mm it splits it.
  const std::uint32_t inner = 3 * 7 + 3;
  TriangleMesh slight = square;
  slight.vertices[inner].z() = 1e-8;
  EXPECT_EQ(coplanar_regions(slight, build_topology(slight), {}, region_of).size(), 1u);
  TriangleMesh bent = square;
  bent.vertices[inner].z() = 1e-3;
  EXPECT_GT(coplanar_regions(bent, build_topology(bent), {}, region_of).size(), 1u);
  // The same at a random placement.
  const TriangleMesh placed = randomly_placed(square, rng);
  EXPECT_EQ(coplanar_regions(placed, build_topology(placed), {}, region_of).size(), 1u);
}

}  // namespace
}  // namespace sphereguard::internal
