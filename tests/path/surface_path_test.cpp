#include "sphereguard/path/surface_path.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"

namespace sphereguard {
namespace {

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

TEST(SurfacePath, BridgePathHas88EvenlySpacedWaypointsFromAToF) {
  const SurfacePathSpec spec = bridge_cleaning_path();
  const auto path = make_surface_path(spec);
  ASSERT_EQ(path.size(), 88u);
  EXPECT_LT((path.front().position - Vec3(0.0, 0.694, 1.06)).norm(), 1e-12);
  EXPECT_LT((path.back().position - Vec3(0.0, 0.80, 0.50)).norm(), 1e-12);
  const double total = 0.54 + 0.144 + 0.02 + 0.25;
  EXPECT_NEAR(path.back().arc_length, total, 1e-12);
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_NEAR(path[i].arc_length - path[i - 1].arc_length, total / 87.0, 1e-12);
    EXPECT_NEAR(path[i].position.x(), 0.0, 1e-12);  // in the plane x = 0
  }
}

TEST(SurfacePath, NormalsAreUnitOutwardAndTurnSmoothly) {
  const auto path = make_surface_path(bridge_cleaning_path());
  double largest_turn = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_NEAR(path[i].normal.norm(), 1.0, 1e-12);
    // Outward: never pointing into the beam (+y) nor into the flange from above/below.
    EXPECT_LT(path[i].normal.y(), 1e-12) << i;
    if (i > 0) largest_turn = std::max(largest_turn, angle_deg(path[i - 1].normal, path[i].normal));
  }
  EXPECT_LT(largest_turn, 35.0);
  // Far from corners the normal is the face normal: the web's middle faces -y, the end faces -z.
  EXPECT_LT(angle_deg(path[20].normal, -Vec3::UnitY()), 1e-9);
  EXPECT_LT(angle_deg(path.back().normal, -Vec3::UnitZ()), 1e-9);
  // The nozzle turns 180 deg from the flange's top face to its bottom face.
  double most_up = 0.0, most_down = 0.0;
  for (const auto& w : path) {
    most_up = std::max(most_up, w.normal.z());
    most_down = std::min(most_down, w.normal.z());
  }
  EXPECT_GT(most_up, 0.999);
  EXPECT_LT(most_down, -0.999);
}

TEST(SurfacePath, NoBlendKeepsSegmentNormals) {
  SurfacePathSpec spec;
  spec.corners = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)};
  spec.segment_normals = {Vec3::UnitY() * -1.0, Vec3::UnitX()};
  spec.waypoints = 5;
  spec.blend_length = 0.0;
  const auto path = make_surface_path(spec);
  EXPECT_EQ(path[1].normal, -Vec3::UnitY());
  EXPECT_EQ(path[4].normal, Vec3::UnitX());
  EXPECT_LT((path[2].position - Vec3(1, 0, 0)).norm(), 1e-12);
}

TEST(SurfacePath, RejectsBadSpecs) {
  SurfacePathSpec spec = bridge_cleaning_path();
  spec.waypoints = 1;
  EXPECT_THROW(make_surface_path(spec), InputError);
  spec = bridge_cleaning_path();
  spec.segment_normals.pop_back();
  EXPECT_THROW(make_surface_path(spec), InputError);
  spec = bridge_cleaning_path();
  spec.segment_normals[0] = Vec3(0, 0, 2);
  EXPECT_THROW(make_surface_path(spec), InputError);
  spec = bridge_cleaning_path();
  spec.corners[1] = spec.corners[0];
  EXPECT_THROW(make_surface_path(spec), InputError);
  spec = bridge_cleaning_path();
  spec.blend_length = std::nan("");
  EXPECT_THROW(make_surface_path(spec), InputError);
  // Consecutive opposite normals have no defined turn.
  SurfacePathSpec fold;
  fold.corners = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  fold.segment_normals = {Vec3::UnitZ(), -Vec3::UnitZ()};
  fold.waypoints = 3;
  fold.blend_length = 0.5;
  EXPECT_THROW(make_surface_path(fold), InputError);
}

}  // namespace
}  // namespace sphereguard
