// The safety spacing rule (docs/safety.md section 1): the paper's numbers, monotonicity, bad input.
#include "sphereguard/spherize/spacing.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"

namespace sphereguard {
namespace {

constexpr double kR = 0.02, kr = 0.044, kDs = 0.006;  // the paper's values (m)

TEST(SpacingRule, PaperNumbers) {
  const SpacingRule rule = spacing_rule(kR, kr, kDs);
  EXPECT_NEAR(rule.s, 0.03995, 1e-4);
  EXPECT_NEAR(rule.line, 0.0799, 1e-4);
  EXPECT_NEAR(rule.square, 0.0565, 1e-4);
  EXPECT_NEAR(rule.hex, 0.0692, 1e-4);
  // The exact definitions, not just the rounded numbers.
  EXPECT_DOUBLE_EQ(rule.s, std::sqrt(0.064 * 0.064 - 0.050 * 0.050));
  EXPECT_DOUBLE_EQ(rule.line, 2.0 * rule.s);
  EXPECT_DOUBLE_EQ(rule.square, std::sqrt(2.0) * rule.s);
  EXPECT_DOUBLE_EQ(rule.hex, std::sqrt(3.0) * rule.s);
  EXPECT_DOUBLE_EQ(rule.env_radius, kR);
  EXPECT_DOUBLE_EQ(rule.robot_radius, kr);
  EXPECT_DOUBLE_EQ(rule.safety, kDs);
  EXPECT_DOUBLE_EQ(layout_spacing(rule, Layout::kHex), rule.hex);
  EXPECT_DOUBLE_EQ(layout_spacing(rule, Layout::kSquare), rule.square);
  // The paper lays its line spacing d = 0.08 m on a square grid: that is not safe.
  EXPECT_GT(0.08, rule.square);
}

TEST(SpacingRule, CoveringRadiusOfEachLayoutAtItsSpacingIsS) {
  const SpacingRule rule = spacing_rule(kR, kr, kDs);
  EXPECT_NEAR(rule.line / 2.0, rule.s, 1e-15);               // points on a line
  EXPECT_NEAR(rule.square / std::sqrt(2.0), rule.s, 1e-15);  // square cell centre
  EXPECT_NEAR(rule.hex / std::sqrt(3.0), rule.s, 1e-15);     // equilateral circumradius
}

TEST(SpacingRule, SGrowsWithRobotRadius) {
  double previous = 0.0;
  for (double r = 0.005; r <= 0.5; r += 0.005) {
    const double s = spacing_rule(kR, r, kDs).s;
    EXPECT_GT(s, previous) << "r = " << r;
    previous = s;
  }
  // So the smallest robot sphere is the binding one.
  EXPECT_LT(spacing_rule(kR, 0.044, kDs).s, spacing_rule(kR, 0.20, kDs).s);
}

TEST(SpacingRule, SShrinksWithSafetyAndGrowsWithEnvRadius) {
  EXPECT_GT(spacing_rule(kR, kr, 0.004).s, spacing_rule(kR, kr, 0.008).s);
  EXPECT_LT(spacing_rule(0.02, kr, kDs).s, spacing_rule(0.03, kr, kDs).s);
}

TEST(SpacingRule, GuaranteedClearanceAtSIsDs) {
  for (const double r : {0.01, 0.044, 0.1, 0.2}) {
    for (const double Ds : {0.001, 0.006, 0.015}) {
      const SpacingRule rule = spacing_rule(kR, r, Ds);
      EXPECT_NEAR(guaranteed_clearance(kR, r, rule.s), Ds, 1e-12) << "r " << r << " Ds " << Ds;
      // A smaller covering radius proves more, a larger one less.
      EXPECT_GT(guaranteed_clearance(kR, r, 0.9 * rule.s), Ds);
      EXPECT_LT(guaranteed_clearance(kR, r, 1.1 * rule.s), Ds);
    }
  }
}

TEST(SpacingRule, GuaranteedClearanceValues) {
  // Covering radius 0: the sphere rests on a centre, clearance R.
  EXPECT_NEAR(guaranteed_clearance(kR, kr, 0.0), kR, 1e-15);
  // The paper's square grid at d = 0.08 m: a cell centre is 0.08 / sqrt(2) from the centres, the
  // robot sphere centre can come down to 0.0299 m: 14 mm into the surface.
  const double c = guaranteed_clearance(kR, kr, 0.08 / std::sqrt(2.0));
  EXPECT_NEAR(c + kr, 0.0299, 1e-4);
  EXPECT_NEAR(c, -0.01407, 1e-5);
  // A covering radius >= R + r leaves nothing to stop the sphere: clearance -r.
  EXPECT_NEAR(guaranteed_clearance(kR, kr, kR + kr), -kr, 1e-6);  // continuous at rho = R + r
  EXPECT_DOUBLE_EQ(guaranteed_clearance(kR, kr, 1.0), -kr);
}

TEST(SpacingRule, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // R <= Ds: no spacing can prove the clearance.
  EXPECT_THROW(spacing_rule(0.005, kr, kDs), InputError);
  EXPECT_THROW(spacing_rule(kDs, kr, kDs), InputError);
  for (const double bad : {0.0, -0.01, nan, inf, -inf}) {
    EXPECT_THROW(spacing_rule(bad, kr, kDs), InputError) << "R = " << bad;
    EXPECT_THROW(spacing_rule(kR, bad, kDs), InputError) << "r = " << bad;
    EXPECT_THROW(spacing_rule(kR, kr, bad), InputError) << "Ds = " << bad;
  }
  // Past 10 km the rule's squares leave double's range (1e300 gave spacings of NaN, exit 0).
  for (const double big : {1e300, 1e4 * (1.0 + 1e-12)}) {
    EXPECT_THROW(spacing_rule(big, kr, kDs), InputError) << "R = " << big;
    EXPECT_THROW(spacing_rule(big, big, kDs), InputError) << "r = " << big;
    EXPECT_THROW(spacing_rule(big, kr, big / 2), InputError) << "Ds = " << big;
  }
  EXPECT_NO_THROW(spacing_rule(1e4, 1e4, 1.0));
}

TEST(SpacingRule, ErrorMessageNamesTheValues) {
  try {
    spacing_rule(0.005, kr, kDs);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("0.005"), std::string::npos) << what;
    EXPECT_NE(what.find("0.006"), std::string::npos) << what;
  }
}

TEST(Layout, ParseAndName) {
  EXPECT_EQ(parse_layout("hex"), Layout::kHex);
  EXPECT_EQ(parse_layout("square"), Layout::kSquare);
  EXPECT_STREQ(layout_name(Layout::kHex), "hex");
  EXPECT_STREQ(layout_name(Layout::kSquare), "square");
  EXPECT_THROW(parse_layout("Hex"), InputError);
  EXPECT_THROW(parse_layout(""), InputError);
  EXPECT_THROW(parse_layout("triangle"), InputError);
}

}  // namespace
}  // namespace sphereguard
