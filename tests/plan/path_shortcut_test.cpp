// The planner's shortcutting (src/plan/path_shortcut.cpp): leaving the pieces of a shortcut
// deferred and certifying them once the path is final gives the path and certificates that
// certifying them at once gives; a deferred segment through the beam is refused (negative control);
// the pruning tries only the skips that gain its minimum.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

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

// The pruning's minimum gain: a waypoint just off the straight (certified) J1 swing gains under
// 2 % when skipped, so with a minimum gain of 2 % it stays and no segment is checked; with 0 it is
// skipped (the negative control), and a waypoint far enough off is skipped with 2 % too. The
// skipping segment's certificate is the SegmentCertifier's own.
TEST(PathShortcut, PruningTriesOnlySkipsThatGainEnough) {
  const PoseProblem& problem = bridge().problem;
  const PlanOptions options;
  SegmentCertifier certifier(problem, options.segment, options.clearance);
  const Eigen::VectorXd s = web_pose();
  Eigen::VectorXd g = s;
  g[0] -= M_PI;  // certifies directly (plan_test's BridgeDirectMotionIsOneSegment)
  const auto path_through = [&](PlanChecker& checker, double offset) {
    Eigen::VectorXd m = 0.5 * (s + g);
    m[5] += offset;  // J6: the nozzle turns about its own axis
    PlanPath path{{s, m, g}, {PlannedSegment{}, PlannedSegment{}}};
    EXPECT_TRUE(checker.certify(s, m, path.segments[0]));
    EXPECT_TRUE(checker.certify(m, g, path.segments[1]));
    return path;
  };
  const auto gain = [](const PlanPath& p) {
    const std::vector<Eigen::VectorXd>& w = p.waypoints;
    return (joint_path_length(w) - (w[2] - w[0]).norm()) / joint_path_length(w);
  };
  {
    PlanChecker checker(problem, options);
    PlanPath near = path_through(checker, 0.1);
    ASSERT_LT(gain(near), 0.02);
    const int checked = checker.segments_checked;
    prune_waypoints(checker, 0.02, near);
    EXPECT_EQ(near.waypoints.size(), 3u);
    EXPECT_EQ(checker.segments_checked, checked) << "a skip below the gain is not even tried";
    prune_waypoints(checker, 0.0, near);
    ASSERT_EQ(near.waypoints.size(), 2u);
    EXPECT_EQ(checker.segments_checked, checked + 1);
  }
  PlanChecker checker(problem, options);
  PlanPath far = path_through(checker, 1.0);
  ASSERT_GT(gain(far), 0.02);
  prune_waypoints(checker, 0.02, far);
  ASSERT_EQ(far.waypoints.size(), 2u);
  EXPECT_EQ(far.waypoints[1], g);
  const SegmentCheck c = certifier.certify(s, g);
  ASSERT_TRUE(c.certified);
  EXPECT_EQ(far.segments[0].evaluations, c.evaluations);
  EXPECT_EQ(far.segments[0].sub_segments, c.sub_segments);
  EXPECT_EQ(far.segments[0].depth, c.depth);
}

}  // namespace
}  // namespace sphereguard::plan_detail
