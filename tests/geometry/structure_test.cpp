// Boxes, I-beams, plates, bounds and the default bridge.
#include "sphereguard/geometry/structure.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"

namespace sphereguard {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_vec_near(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << a.transpose() << " vs " << b.transpose();
}

TEST(AddIBeam, DefaultLayout) {
  Structure s;
  IBeamSpec spec;
  spec.name = "beam";
  spec.bottom_center = Vec3(0.0, 0.70, 0.50);
  add_ibeam(s, spec);
  ASSERT_EQ(s.boxes.size(), 3u);
  const Box &bottom = s.boxes[0], &web = s.boxes[1], &top = s.boxes[2];
  EXPECT_EQ(bottom.name, "beam/bottom_flange");
  EXPECT_EQ(web.name, "beam/web");
  EXPECT_EQ(top.name, "beam/top_flange");
  // Bottom flange z in [0.50, 0.52], web [0.52, 1.08], top flange [1.08, 1.10].
  expect_vec_near(bottom.center, Vec3(0.0, 0.70, 0.51));
  expect_vec_near(bottom.half_extents, Vec3(1.0, 0.15, 0.01));
  expect_vec_near(web.center, Vec3(0.0, 0.70, 0.80));
  expect_vec_near(web.half_extents, Vec3(1.0, 0.006, 0.28));
  expect_vec_near(top.center, Vec3(0.0, 0.70, 1.09));
  expect_vec_near(top.half_extents, Vec3(1.0, 0.15, 0.01));
  for (const Box& b : s.boxes) EXPECT_TRUE(b.rotation.isIdentity(1e-15));
  // The parts touch exactly: no gap, no overlap.
  EXPECT_NEAR(bottom.center.z() + bottom.half_extents.z(), web.center.z() - web.half_extents.z(),
              1e-15);
  EXPECT_NEAR(web.center.z() + web.half_extents.z(), top.center.z() - top.half_extents.z(), 1e-15);
}

TEST(AddIBeam, CustomDimensionsAndRotation) {
  Structure s;
  IBeamSpec spec;
  spec.name = "b";
  spec.bottom_center = Vec3(1.0, 2.0, 3.0);
  spec.length = 4.0;
  spec.depth = 1.0;
  spec.flange_width = 0.4;
  spec.flange_thickness = 0.05;
  spec.web_thickness = 0.02;
  // Beam lying on its side: local z (depth) along world -y, local x (length) along world x.
  spec.rotation = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  add_ibeam(s, spec);
  ASSERT_EQ(s.boxes.size(), 3u);
  const Vec3 depth_dir = spec.rotation * Vec3::UnitZ();
  expect_vec_near(depth_dir, Vec3(0, -1, 0));
  expect_vec_near(s.boxes[0].center, spec.bottom_center + 0.025 * depth_dir);
  expect_vec_near(s.boxes[1].center, spec.bottom_center + 0.5 * depth_dir);
  expect_vec_near(s.boxes[2].center, spec.bottom_center + 0.975 * depth_dir);
  expect_vec_near(s.boxes[1].half_extents, Vec3(2.0, 0.01, 0.45));
  for (const Box& b : s.boxes) EXPECT_TRUE(b.rotation.isApprox(spec.rotation, 1e-15));
  // Bounds: y from 2.0 - 1.0 to 2.0, x from -1 to 3, z within the flange width.
  const auto [lo, hi] = structure_bounds(s);
  expect_vec_near(lo, Vec3(-1.0, 1.0, 2.8));
  expect_vec_near(hi, Vec3(3.0, 2.0, 3.2));
}

TEST(AddIBeam, RejectsBadSpecs) {
  auto attempt = [](auto edit) {
    Structure s;
    IBeamSpec spec;
    spec.name = "bad";
    edit(spec);
    add_ibeam(s, spec);
    return s.boxes.size();
  };
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.length = -2.0; }), InputError);
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.length = 0.0; }), InputError);
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.depth = kNan; }), InputError);
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.flange_width = kInf; }), InputError);
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.flange_thickness = -0.02; }), InputError);
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.web_thickness = 0.0; }), InputError);
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.depth = 0.04; }), InputError);          // <= 2 tf
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.web_thickness = 0.30; }), InputError);  // >= width
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.bottom_center.x() = kNan; }), InputError);
  EXPECT_THROW(attempt([](IBeamSpec& b) { b.rotation(0, 0) = 2.0; }), InputError);
  EXPECT_EQ(attempt([](IBeamSpec&) {}), 3u);
  // The message names the beam and the field.
  try {
    attempt([](IBeamSpec& b) { b.length = -2.0; });
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'bad'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("length"), std::string::npos) << e.what();
  }
}

TEST(AddPlate, OneBox) {
  Structure s;
  PlateSpec plate;
  plate.name = "deck";
  plate.center = Vec3(0, 0, 1.2);
  plate.size_x = 2.0;
  plate.size_y = 2.4;
  plate.thickness = 0.2;
  add_plate(s, plate);
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_EQ(s.boxes[0].name, "deck");
  expect_vec_near(s.boxes[0].half_extents, Vec3(1.0, 1.2, 0.1));
  plate.thickness = 0.0;
  EXPECT_THROW(add_plate(s, plate), InputError);
  plate.thickness = 0.1;
  plate.size_x = kNan;
  EXPECT_THROW(add_plate(s, plate), InputError);
  EXPECT_EQ(s.boxes.size(), 1u);  // nothing appended on failure
}

TEST(ValidateBox, AcceptsProperBoxes) {
  Box box;
  box.name = "ok";
  box.half_extents = Vec3(0.1, 0.2, 0.3);
  EXPECT_NO_THROW(validate_box(box));
  box.rotation = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NO_THROW(validate_box(box));
}

TEST(ValidateBox, RejectsBadBoxes) {
  auto bad = [](auto edit) {
    Box box;
    box.name = "b";
    box.half_extents = Vec3(0.1, 0.2, 0.3);
    edit(box);
    return box;
  };
  EXPECT_THROW(validate_box(bad([](Box& b) { b.half_extents.x() = -0.1; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.half_extents.y() = 0.0; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.half_extents.z() = kNan; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.half_extents.z() = kInf; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.center.y() = kNan; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.center.z() = -kInf; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.rotation(1, 2) = kNan; })), InputError);
  // Not rotations: scaled, sheared, reflected.
  EXPECT_THROW(validate_box(bad([](Box& b) { b.rotation *= 1.01; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.rotation(0, 1) = 0.1; })), InputError);
  EXPECT_THROW(validate_box(bad([](Box& b) { b.rotation(2, 2) = -1.0; })), InputError);
  try {
    validate_box(bad([](Box& b) { b.half_extents.x() = -0.1; }));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("half_extents"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.1"), std::string::npos) << e.what();
  }
}

TEST(StructureBounds, EmptyAndRotated) {
  const auto [lo0, hi0] = structure_bounds(Structure{});
  expect_vec_near(lo0, Vec3::Zero());
  expect_vec_near(hi0, Vec3::Zero());
  Structure s;
  Box cube;
  cube.name = "cube";
  cube.center = Vec3(1, 2, 3);
  cube.half_extents = Vec3(1, 1, 1);
  cube.rotation = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  s.boxes.push_back(cube);
  const auto [lo, hi] = structure_bounds(s);
  const double r = std::sqrt(2.0);
  expect_vec_near(lo, Vec3(1 - r, 2 - r, 2));
  expect_vec_near(hi, Vec3(1 + r, 2 + r, 4));
}

TEST(DefaultBridge, SevenBoxesAndBounds) {
  const Structure bridge = default_bridge_structure();
  ASSERT_EQ(bridge.boxes.size(), 7u);
  EXPECT_EQ(bridge.boxes[0].name, "beam_left/bottom_flange");
  EXPECT_EQ(bridge.boxes[4].name, "beam_right/web");
  EXPECT_EQ(bridge.boxes[6].name, "deck");
  expect_vec_near(bridge.boxes[1].center, Vec3(0, -0.70, 0.80));
  expect_vec_near(bridge.boxes[4].center, Vec3(0, 0.70, 0.80));
  expect_vec_near(bridge.boxes[6].center, Vec3(0, 0, 1.20));
  expect_vec_near(bridge.boxes[6].half_extents, Vec3(1.0, 1.2, 0.1));
  for (const Box& b : bridge.boxes) EXPECT_NO_THROW(validate_box(b));
  const auto [lo, hi] = structure_bounds(bridge);
  expect_vec_near(lo, Vec3(-1.0, -1.2, 0.50));
  expect_vec_near(hi, Vec3(1.0, 1.2, 1.30));
  // The top flanges touch the deck's bottom face (z = 1.10).
  EXPECT_NEAR(bridge.boxes[5].center.z() + bridge.boxes[5].half_extents.z(),
              bridge.boxes[6].center.z() - bridge.boxes[6].half_extents.z(), 1e-12);
}

}  // namespace
}  // namespace sphereguard
