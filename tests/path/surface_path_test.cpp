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

TEST(SurfacePath, TargetsAreTheWaypointsWithChordArcLength) {
  SurfacePathSpec spec = bridge_cleaning_path();  // its corners are ignored once targets are given
  const Vec3 p[] = {Vec3(0, 0, 0), Vec3(0.3, 0, 0), Vec3(0.3, 0.4, 0), Vec3(0.3, 0.4, 1.2)};
  double s = 0.0;
  for (int i = 0; i < 4; ++i) spec.targets.push_back({p[i], Vec3::UnitZ(), "", ""});
  const std::vector<Waypoint> path = make_surface_path(spec);
  ASSERT_EQ(path.size(), 4u);
  const double expected[] = {0.0, 0.3, 0.7, 1.9};  // by hand: 0.3, then 0.4, then 1.2
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(path[i].position, p[i]);
    EXPECT_NEAR(path[i].arc_length, expected[i], 1e-15);
    s = path[i].arc_length;
  }
  EXPECT_NEAR(s, 1.9, 1e-15);
  spec.targets[2].normal = Vec3(0, 0, 2);  // not normalised: make_path_target does that
  EXPECT_THROW(make_surface_path(spec), InputError);
  spec.targets.resize(1);
  EXPECT_THROW(make_surface_path(spec), InputError);
}

TEST(SurfacePath, MakePathTargetNormalisesAndRefusesZeroNormals) {
  const PathTarget t = make_path_target(Vec3(1, 2, 3), Vec3(0, 3, 4), "here");
  EXPECT_LT((t.normal - Vec3(0, 0.6, 0.8)).norm(), 1e-15);
  EXPECT_EQ(t.position, Vec3(1, 2, 3));
  for (const Vec3& n : {Vec3(0, 0, 0), Vec3(0, std::nan(""), 1), Vec3(1e-300, 0, 0)}) {
    try {
      make_path_target(Vec3::Zero(), n, "here");
      ADD_FAILURE() << "accepted normal " << n.transpose();
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("here: normal", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(make_path_target(Vec3(0, 0, 2e7), Vec3::UnitZ(), "here"), InputError);
  // Any length > 0: its square may overflow double (norm() gave infinity, the normal 0).
  const PathTarget big = make_path_target(Vec3::Zero(), Vec3(0, 1e300, 0), "here");
  EXPECT_EQ(big.normal, Vec3(0, 1, 0));
}

TEST(SurfacePath, MarksAreCornersOrTheStartOfEachNamedSegment) {
  // Corners: the default path's seven corners, the unnamed junction left out, at arc lengths.
  const SurfacePathSpec corners = bridge_cleaning_path();
  const std::vector<Waypoint> path = make_surface_path(corners);
  const std::vector<PathMark> marks = path_marks(corners, path);
  ASSERT_EQ(marks.size(), 6u);
  EXPECT_EQ(marks.front().label, "A");
  EXPECT_DOUBLE_EQ(marks.front().waypoint, 1.0);
  EXPECT_EQ(marks.back().label, "F");
  EXPECT_DOUBLE_EQ(marks.back().waypoint, 88.0);
  // B is 0.52 m along the path of 0.954 m, at waypoint 1 + 87 * 0.52 / 0.954.
  EXPECT_NEAR(marks[1].waypoint, 1.0 + 87.0 * 0.52 / 0.954, 1e-9);
  // Targets: a mark where a segment name starts; none for unnamed targets.
  SurfacePathSpec targets;
  const char* segments[] = {"web", "web", "tip", "tip", "", "under"};
  for (int i = 0; i < 6; ++i) {
    targets.targets.push_back({Vec3(0, 0, 0.1 * i), Vec3::UnitX(), "", segments[i]});
  }
  const std::vector<PathMark> named = path_marks(targets, make_surface_path(targets));
  ASSERT_EQ(named.size(), 3u);
  EXPECT_EQ(named[0].label, "web");
  EXPECT_DOUBLE_EQ(named[0].waypoint, 1.0);
  EXPECT_EQ(named[1].label, "tip");
  EXPECT_DOUBLE_EQ(named[1].waypoint, 3.0);
  EXPECT_EQ(named[2].label, "under");
  EXPECT_DOUBLE_EQ(named[2].waypoint, 6.0);
  for (PathTarget& t : targets.targets) t.segment.clear();
  EXPECT_TRUE(path_marks(targets, make_surface_path(targets)).empty());
}

}  // namespace
}  // namespace sphereguard
