// MoveIt .scene files as structure: both format versions, every shape kind, poses composed as
// MoveIt composes them (file frame, object pose, shape pose), and errors naming the line; then the
// clearance promise probed against the exact cylinder of a spherized pipe.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/enclosing_meshes.hpp"
#include "sphereguard/io/moveit_scene.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {
namespace {

// A pose X (x y z, then qx qy qz qw) from a translation and an angle about a unit axis.
Pose3 pose(const Vec3& t, double angle, const Vec3& axis) {
  Pose3 X = Pose3::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = t;
  return X;
}
std::string text(const Pose3& X) {
  const Eigen::Quaterniond q(X.linear());
  char out[200];
  std::snprintf(out, sizeof out, "%.17g %.17g %.17g\n%.17g %.17g %.17g %.17g\n",
                X.translation().x(), X.translation().y(), X.translation().z(), q.x(), q.y(), q.z(),
                q.w());
  return out;
}

const Pose3 kObject = pose({0.5, -0.2, 1.0}, 0.7, {1, 2, 3});
const Pose3 kBoxInObject = pose({0.1, 0.0, 0.05}, -0.4, {0, 0, 1});
const Pose3 kFile = pose({512345.6, 6012345.7, 45.2}, 0.3, {0, 0, 1});  // georeferenced

// An object with a box and a cylinder, then a one-shape tetrahedron mesh and a sphere.
std::string new_format() {
  return "services\n* bracket\n" + text(kObject) + "2\nbox\n0.2 0.3 0.4\n" + text(kBoxInObject) +
         "1 0 0 1\ncylinder\n0.05 0.6\n" + text(Pose3::Identity()) + "0 0 0 0\n1\nhole\n" +
         text(Pose3::Identity()) + "* tetra\n" + text(Pose3::Identity()) +
         "1\nmesh\n4 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 2 1\n0 1 3\n0 3 2\n1 2 3\n" +
         text(Pose3::Identity()) + "0 0 0 0\n0\n* ball\n" + text(pose({0, 0, 3}, 0, {0, 0, 1})) +
         "1\nsphere\n0.1\n" + text(Pose3::Identity()) + "0 0 0 0\n0\n.\n";
}

TEST(MoveitScene, NewFormatComposesFileObjectAndShapePoses) {
  const Structure s = parse_moveit_scene(new_format(), "services.scene", kFile);
  ASSERT_EQ(s.boxes.size(), 1u);
  ASSERT_EQ(s.meshes.size(), 3u);
  const Box& box = s.boxes[0];
  EXPECT_EQ(box.name, "bracket/1");
  const Pose3 X_WB = kFile * kObject * kBoxInObject;
  EXPECT_LT((box.center - X_WB.translation()).norm(), 1e-6);
  EXPECT_LT((box.rotation - X_WB.linear()).norm(), 1e-12);
  EXPECT_LT((box.half_extents - Vec3(0.1, 0.15, 0.2)).norm(), 1e-15);
  // The cylinder: its enclosing prism placed at the object pose (shape pose identity).
  EXPECT_EQ(s.meshes[0].name, "bracket/2");
  const TriangleMesh local = enclosing_cylinder(0.05, 0.6, kMoveitCurveTolerance);
  ASSERT_EQ(s.meshes[0].mesh.vertices.size(), local.vertices.size());
  const Pose3 X_WC = kFile * kObject;
  for (std::size_t i = 0; i < local.vertices.size(); ++i) {
    EXPECT_LT((s.meshes[0].mesh.vertices[i] - X_WC * local.vertices[i]).norm(), 1e-6);
  }
  EXPECT_EQ(s.meshes[1].name, "tetra");
  EXPECT_EQ(s.meshes[1].mesh.triangles.size(), 4u);
  EXPECT_LT((s.meshes[1].mesh.vertices[3] - kFile * Vec3(0, 0, 1)).norm(), 1e-6);
  EXPECT_EQ(s.meshes[2].name, "ball");
  EXPECT_NEAR((mesh_bounds(s.meshes[2].mesh).first - kFile * Vec3(0, 0, 3)).norm(),
              0.1 * std::sqrt(3.0), 0.1);
}

TEST(MoveitScene, OldFormatPlacesShapesInTheFileFrame) {
  // No object pose, no subframes (MoveIt before 1.1): the shape pose is the whole placement.
  const std::string old = "old\n* box1\n1\nbox\n1 2 3\n" + text(kBoxInObject) + "0 0 0 0\n.\n";
  const Structure s = parse_moveit_scene(old, "old.scene");
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_EQ(s.boxes[0].name, "box1");
  EXPECT_LT((s.boxes[0].center - kBoxInObject.translation()).norm(), 1e-15);
  EXPECT_LT((s.boxes[0].half_extents - Vec3(0.5, 1, 1.5)).norm(), 1e-15);
}

// The message of the InputError that parsing `text` throws ("" when it parses).
std::string scene_error_of(const std::string& text) {
  try {
    parse_moveit_scene(text, "bad.scene");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MoveitScene, MalformedFilesNameTheLineAndWhatWasExpected) {
  const std::string head = "s\n* a\n0 0 0\n0 0 0 1\n1\n";
  const std::string tail = "0 0 0\n0 0 0 1\n0 0 0 0\n0\n.\n";
  EXPECT_EQ(scene_error_of(head + "box\n1 1 1\n" + tail), "");  // the well-formed twin parses
  EXPECT_NE(scene_error_of(head + "torus\n1 1\n" + tail).find("bad.scene:6: unknown shape 'torus'"),
            std::string::npos);
  EXPECT_NE(scene_error_of(head + "box\n1 x 1\n" + tail).find("bad.scene:7: expected box size y"),
            std::string::npos);
  EXPECT_NE(scene_error_of(head + "box\n1 -1 1\n" + tail).find("must be positive"),
            std::string::npos);
  EXPECT_NE(scene_error_of(head + "plane\n0 0 1 0\n" + tail).find("unbounded"), std::string::npos);
  EXPECT_NE(scene_error_of(head + "box\n1 1 1\n0 0 0\n0 0 0 0\n0 0 0 0\n0\n.\n").find("zero"),
            std::string::npos);
  EXPECT_NE(scene_error_of(head + "box\n1 1 1\n0 0 0\n0 0 0 1\n0 0 0 0\n0\n").find("closing '.'"),
            std::string::npos);
  EXPECT_NE(scene_error_of(head + "mesh\n3 1\n0 0 0\n1 0 0\n0 1 0\n0 1 3\n" + tail)
                .find("expected mesh vertex index (a whole number up to 2), found '3'"),
            std::string::npos);
  EXPECT_NE(scene_error_of(head + "mesh\n1000000000 1\n" + tail).find("mesh vertex count"),
            std::string::npos);
  EXPECT_NE(scene_error_of("s\n* a\n0 0 0\n0 0 0 1\n0\n0\n.\n").find("no shapes"),
            std::string::npos);
  EXPECT_NE(scene_error_of("s\n# a\n.\n").find("expected '*'"), std::string::npos);
  EXPECT_THROW(read_moveit_scene("/nonexistent/x.scene"), InputError);
}

// Exact distance from p to the solid cylinder |(x, y)| <= r, |z| <= l / 2 (0 inside).
double cylinder_distance(const Vec3& p, double r, double l) {
  const double radial = std::max(std::hypot(p.x(), p.y()) - r, 0.0);
  const double axial = std::max(std::abs(p.z()) - l / 2, 0.0);
  return std::hypot(radial, axial);
}

// The clearance promise for the real (curved) surface, not the polyhedron: a robot sphere of
// radius r that touches no environment sphere is at least Ds from the exact cylinder. Random
// centres in a shell around the pipe; the negative control asks for more than was promised.
TEST(MoveitScene, SpherizedPipeKeepsDsFromTheExactCylinder) {
  const double r_pipe = 0.05, length = 0.6;
  const Structure s = parse_moveit_scene(
      "p\n* pipe\n1\ncylinder\n0.05 0.6\n" + text(Pose3::Identity()) + "0 0 0 0\n.\n",
      "pipe.scene");
  const SpherizeOptions options;
  const SpherizeResult result = spherize(s, options);
  ASSERT_TRUE(result.certificate.safe);
  std::vector<Vec3> centres;
  for (std::size_t i = 0; i < result.spheres.size(); ++i)
    centres.push_back(result.spheres.center(i));
  const double contact = options.env_radius + options.robot_radius;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = std::numeric_limits<double>::infinity();
  int free_probes = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p(0.2 * u(rng), 0.2 * u(rng), 0.45 * u(rng));
    const double d = cylinder_distance(p, r_pipe, length);
    if (d == 0.0 || d > options.robot_radius + 0.05) continue;
    bool touches = false;
    for (const Vec3& c : centres) touches = touches || (c - p).norm() < contact;
    if (touches) continue;
    ++free_probes;
    worst = std::min(worst, d - options.robot_radius);
  }
  std::cout << "[moveit] pipe probes: " << free_probes << " free, worst clearance " << 1e3 * worst
            << " mm (Ds " << 1e3 * options.safety << " mm)\n";
  ASSERT_GT(free_probes, 100);
  EXPECT_GE(worst, options.safety) << "a free robot sphere came " << worst << " m from the pipe";
  // Negative control: the probes do reach the boundary of the promise (Ds + 15 mm is not held).
  EXPECT_LT(worst, options.safety + 0.015);
}

}  // namespace
}  // namespace sphereguard
