// The planner's shortcutting (src/plan/path_shortcut.cpp): leaving the pieces of a shortcut
// deferred and certifying them once the path is final gives the path and certificates that
// certifying them at once gives; a deferred segment through the beam is refused (negative control).
#include <gtest/gtest.h>

#include <chrono>

#include "plan/plan_checker.hpp"
#include "plan/plan_fixtures.hpp"

namespace sphereguard::plan_detail {
namespace {

using sphereguard::testing::bridge;
using sphereguard::testing::from_deg;

// The default job's first waypoint (web) and last (under the bottom flange): their straight
// motion runs the arm through the beam.
Eigen::VectorXd web_pose() {
  return from_deg({91.555092, -13.523382, 70.502701, 93.888438, -3.148224, 205.751708});
}
Eigen::VectorXd under_flange_pose() {
  return from_deg({90.000321, 7.498657, 137.441670, 0.001155, -102.249713, 96.074458});
}

// A certified path web -> under the flange as the search leaves it (no shortcuts).
PlanPath searched_path(std::uint64_t seed) {
  PlanOptions options;
  options.seed = seed;
  options.time_limit_ms = 60000.0;
  options.shortcut_iterations = 0;
  const MotionPlan plan = plan_motion(bridge().problem, web_pose(), under_flange_pose(), options);
  EXPECT_TRUE(plan.solved()) << plan.message;
  return {plan.waypoints, plan.segments};
}

TEST(PathShortcut, DeferredPiecesGiveThePathAndCertificatesOfCertifyingAtOnce) {
  const PoseProblem& problem = bridge().problem;
  const PlanOptions options;
  const double min_gain = 0.01;  // below the default: more shortcuts taken, more pieces deferred
  const Clock::time_point no_deadline = Clock::now() + std::chrono::hours(1);
  SegmentCertifier certifier(problem, options.segment, options.clearance);
  int deferred_seen = 0, compared = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const PlanPath searched = searched_path(seed);
    if (searched.segments.size() < 2) continue;  // nothing to shortcut
    PlanChecker lazy_checker(problem, options), eager_checker(problem, options);
    PlanRandom lazy_random(seed), eager_random(seed);
    PlanPath lazy = searched, eager = searched;
    shortcut_path(lazy_checker, lazy_random, 20, min_gain, no_deadline, true, lazy);
    for (const PlannedSegment& s : lazy.segments) deferred_seen += !certified(s);
    ASSERT_TRUE(certify_deferred(lazy_checker, lazy));
    shortcut_path(eager_checker, eager_random, 20, min_gain, no_deadline, false, eager);
    ASSERT_EQ(lazy.waypoints, eager.waypoints);
    ASSERT_EQ(lazy.segments.size(), eager.segments.size());
    for (std::size_t k = 0; k < lazy.segments.size(); ++k) {
      // Each certificate is the SegmentCertifier's own of that segment.
      const SegmentCheck c = certifier.certify(lazy.waypoints[k], lazy.waypoints[k + 1]);
      ASSERT_TRUE(c.certified) << "segment " << k;
      EXPECT_EQ(lazy.segments[k].evaluations, c.evaluations) << "segment " << k;
      EXPECT_EQ(eager.segments[k].evaluations, c.evaluations) << "segment " << k;
      EXPECT_EQ(lazy.segments[k].sub_segments, c.sub_segments) << "segment " << k;
      EXPECT_EQ(lazy.segments[k].depth, c.depth) << "segment " << k;
    }
    ++compared;
  }
  EXPECT_GE(compared, 2);
  EXPECT_GT(deferred_seen, 0);  // the lazy mode did defer pieces
}

TEST(PathShortcut, DeferredSegmentThroughTheBeamIsRefused) {
  const PoseProblem& problem = bridge().problem;
  PlanChecker checker(problem, PlanOptions{});
  PlanPath through{{web_pose(), under_flange_pose()}, {PlannedSegment{}}};
  EXPECT_FALSE(certify_deferred(checker, through));
  // A clear deferred segment (a piece of a certified one) gets its certificate.
  PlanPath searched = searched_path(1);
  ASSERT_GE(searched.segments.size(), 1u);
  const PlannedSegment expected = searched.segments[0];
  searched.segments[0] = PlannedSegment{};
  EXPECT_FALSE(certified(searched.segments[0]));
  ASSERT_TRUE(certify_deferred(checker, searched));
  EXPECT_EQ(searched.segments[0].evaluations, expected.evaluations);
  EXPECT_EQ(searched.segments[0].sub_segments, expected.sub_segments);
  EXPECT_EQ(searched.segments[0].depth, expected.depth);
}

}  // namespace
}  // namespace sphereguard::plan_detail
