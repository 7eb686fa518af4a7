// Point-to-box signed distance against a dense sampling of the box surface, and the distance to a
// union of boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sphereguard/geometry/structure.hpp"

namespace {

using namespace sphereguard;

TEST(BoxDistance, MatchesDenseSurfaceSampling) {
  Box box;
  box.center = Vec3(0.3, -0.2, 0.5);
  box.half_extents = Vec3(0.2, 0.1, 0.05);
  box.rotation = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  // Surface samples on a grid of step <= 2 mm on each face.
  std::vector<Vec3> surface;
  const int n = 200;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (const double side : {-1.0, 1.0}) {
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Vec3 q;
          q[axis] = side * box.half_extents[axis];
          q[a] = box.half_extents[a] * (2.0 * i / n - 1.0);
          q[b] = box.half_extents[b] * (2.0 * j / n - 1.0);
          surface.push_back(box.rotation * q + box.center);
        }
      }
    }
  }
  const double step = 2.0 * box.half_extents.maxCoeff() / n;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int k = 0; k < 300; ++k) {
    const Vec3 p = box.center + Vec3(u(rng), u(rng), u(rng)) * (k % 3 == 0 ? 0.3 : 1.0);
    double sampled = std::numeric_limits<double>::infinity();
    for (const Vec3& q : surface) sampled = std::min(sampled, (p - q).norm());
    const Vec3 local = box.rotation.transpose() * (p - box.center);
    const bool inside = (local.cwiseAbs() - box.half_extents).maxCoeff() < 0.0;
    const double d = signed_distance(box, p);
    EXPECT_EQ(d < 0.0, inside) << k;
    EXPECT_LE(std::abs(d), sampled + 1e-12) << k;  // the exact distance is below any sample's
    EXPECT_GE(std::abs(d), sampled - step) << k;   // and within a grid step of the nearest
  }
}

TEST(BoxDistance, UnionIsTheNearestBoxAndZeroInside) {
  Structure s;
  add_plate(s, {"a", Vec3(0, 0, 0), Mat3::Identity(), 1.0, 1.0, 0.1});
  add_plate(s, {"b", Vec3(2, 0, 0), Mat3::Identity(), 1.0, 1.0, 0.1});
  EXPECT_DOUBLE_EQ(distance_outside_boxes(s, Vec3(0, 0, 0.55)), 0.5);
  EXPECT_DOUBLE_EQ(distance_outside_boxes(s, Vec3(1.0, 0, 0)), 0.5);
  EXPECT_DOUBLE_EQ(distance_outside_boxes(s, Vec3(2.1, 0.2, 0.0)), 0.0);
  EXPECT_NEAR(distance_outside_boxes(s, Vec3(2.5 + 0.3, 0.5 + 0.4, 0.05)), 0.5, 1e-12);
  EXPECT_TRUE(std::isinf(distance_outside_boxes(Structure{}, Vec3::Zero())));
}

}  // namespace
