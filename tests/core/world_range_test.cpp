// The one coordinate rule: finite, |x| <= 1e7 m, items at most 10 km across; random values on
// both sides of each bound.
#include "sphereguard/core/world_range.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"

namespace sphereguard {
namespace {

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WorldRange, CoordinatesUpToTenThousandKilometres) {
  EXPECT_EQ(error_of([] { require_world_coordinate(0.0, "x"); }), "");
  EXPECT_EQ(error_of([] { require_world_coordinate(-1e7, "x"); }), "");
  EXPECT_EQ(error_of([] { require_world_point(Vec3(512345.6, 6012345.7, 12.0), "utm"); }), "");
  const std::string far = error_of([] { require_world_coordinate(std::nextafter(1e7, 2e7), "p"); });
  EXPECT_NE(far.find("p: 1e+07 m is outside the accepted range |x| <= 1e7 m"), std::string::npos)
      << far;
  const std::string inf =
      error_of([] { require_world_coordinate(std::numeric_limits<double>::infinity(), "p"); });
  EXPECT_NE(inf.find("expected a finite number"), std::string::npos) << inf;
  EXPECT_NE(error_of([] { require_world_coordinate(std::nan(""), "p"); }), "");
  const std::string y = error_of([] { require_world_point(Vec3(0, -3.4e38, 0), "vertex 7"); });
  EXPECT_NE(y.find("vertex 7 y: -3.4e+38 m"), std::string::npos) << y;

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> magnitude(-12.0, 12.0);
  for (int i = 0; i < 2000; ++i) {
    const double v = (i % 2 ? -1.0 : 1.0) * std::pow(10.0, magnitude(rng));
    const bool inside = std::fabs(v) <= kMaxWorldCoordinate;
    EXPECT_EQ(error_of([&] { require_world_coordinate(v, "v"); }).empty(), inside) << v;
  }
}

TEST(WorldRange, ExtentsUpToTenKilometresWithAMillimetreHint) {
  EXPECT_EQ(error_of([] { require_extent(1e4, "size"); }), "");
  EXPECT_EQ(error_of([] { require_extent(0.0, "size"); }), "");
  const std::string mm = error_of([] { require_extent(12000.0, "mesh extent"); });
  EXPECT_NE(mm.find("mesh extent: 12000 m is larger than the accepted 10 km"), std::string::npos)
      << mm;
  EXPECT_NE(mm.find("12000 mm = 12 m (use scale: 0.001)"), std::string::npos) << mm;
  EXPECT_NE(error_of([] { require_extent(-1.0, "size"); }), "");
  // Bounds: both corners in range and each side at most 10 km.
  EXPECT_EQ(
      error_of([] { require_world_bounds(Vec3(5e5, 6e6, 0), Vec3(5.1e5, 6e6 + 1, 30), "b"); }), "");
  EXPECT_NE(error_of([] {
              require_world_bounds(Vec3(0, 0, 0), Vec3(0, 2e4, 0), "b");
            }).find("b extent along y"),
            std::string::npos);
  EXPECT_NE(error_of([] { require_world_bounds(Vec3(0, 0, 0), Vec3(0, 0, 2e7), "b"); }), "");
}

TEST(WorldRange, AnglesWithinOneTurnEachWay) {
  EXPECT_EQ(error_of([] { require_angle_deg(-360.0, "yaw"); }), "");
  EXPECT_NE(error_of([] { require_angle_deg(361.0, "yaw"); }).find("[-360, 360]"),
            std::string::npos);
  EXPECT_NE(error_of([] { require_angle_deg(1e300, "yaw"); }), "");
}

}  // namespace
}  // namespace sphereguard
