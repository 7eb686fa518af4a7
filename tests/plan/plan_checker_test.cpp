// The planner's checker (src/plan/plan_checker.cpp): a segment it answers from memory gets the
// verdict and certificate a fresh SegmentCertifier gives, either way round; a refused segment
// stays refused (negative control); configure() forgets. The measured clearances of a path are
// the brute-force ones at each segment's ends and midpoint.
#include <gtest/gtest.h>

#include <random>

#include "plan/plan_checker.hpp"
#include "plan/plan_fixtures.hpp"

namespace sphereguard::plan_detail {
namespace {

using sphereguard::testing::bridge;
using sphereguard::testing::dense_check;
using sphereguard::testing::from_deg;

// Random configurations within the joint limits that the checker finds valid.
std::vector<Eigen::VectorXd> valid_configurations(PlanChecker& checker, std::size_t count,
                                                  std::uint64_t seed) {
  const PoseProblem& problem = checker.problem();
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> q;
  while (q.size() < count) {
    Eigen::VectorXd c(problem.model.num_joints());
    for (int j = 0; j < c.size(); ++j) {
      const Joint& joint = problem.model.joints[static_cast<std::size_t>(j)];
      c[j] = std::uniform_real_distribution<double>(joint.min, joint.max)(rng);
    }
    if (checker.state_valid(c)) q.push_back(c);
  }
  return q;
}

TEST(PlanChecker, RememberedSegmentsAnswerAsAFreshCertifier) {
  const PoseProblem& problem = bridge().problem;
  const PlanOptions options;
  PlanChecker checker(problem, options);
  SegmentCertifier fresh(problem, options.segment, options.clearance);
  // Random valid configurations on the bridge; segments between them, some certified, some not.
  std::vector<Eigen::VectorXd> q = valid_configurations(checker, 12, 14);
  // The web and the flange underside: their straight motion runs through the beam.
  q.push_back(from_deg({91.555092, -13.523382, 70.502701, 93.888438, -3.148224, 205.751708}));
  q.push_back(from_deg({90.000321, 7.498657, 137.441670, 0.001155, -102.249713, 96.074458}));
  int certified_seen = 0, refused_seen = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const int checked_before = checker.segments_checked;
    for (std::size_t i = 0; i + 1 < q.size(); ++i) {
      // Forward on the first pass; reversed on the second, answered from memory.
      const Eigen::VectorXd& a = pass == 0 ? q[i] : q[i + 1];
      const Eigen::VectorXd& b = pass == 0 ? q[i + 1] : q[i];
      const SegmentCheck expected = fresh.certify(a, b);
      PlannedSegment got{-1.0, -1, -1, -1};
      ASSERT_EQ(checker.certify(a, b, got), expected.certified) << "pair " << i << " pass " << pass;
      if (expected.certified) {
        ++certified_seen;
        EXPECT_EQ(got.evaluations, expected.evaluations);
        EXPECT_EQ(got.sub_segments, expected.sub_segments);
        EXPECT_EQ(got.depth, expected.depth);
      } else {
        ++refused_seen;
        EXPECT_EQ(got.evaluations, -1) << "a refusal leaves the certificate alone";
      }
    }
    if (pass == 1) {
      EXPECT_EQ(checker.segments_checked, checked_before) << "the reversed pass was remembered";
      EXPECT_EQ(checker.segments_remembered, static_cast<int>(q.size()) - 1);
    }
  }
  EXPECT_GT(certified_seen, 0);
  EXPECT_GT(refused_seen, 0);  // the beam crossing at least
  // A new request forgets: the same segment is checked again.
  checker.configure(options);
  PlannedSegment s;
  EXPECT_FALSE(checker.certify(q[q.size() - 2], q.back(), s));
  EXPECT_EQ(checker.segments_checked, 1);
  EXPECT_EQ(checker.segments_remembered, 0);
}

// measure_clearances against brute force: the double forward kinematics and every environment
// sphere within 1 m, at both ends and the midpoint of each segment. The web -> flange underside
// motion runs through the beam: its
// midpoint is below both ends, so a measurement of the ends alone would be wrong there (the
// negative control).
TEST(PlanChecker, MeasuredClearancesAreTheEndsAndMidpointsBruteForce) {
  const PoseProblem& problem = bridge().problem;
  PlanChecker checker(problem, PlanOptions{});
  std::vector<Eigen::VectorXd> path = valid_configurations(checker, 6, 15);
  path.push_back(from_deg({91.555092, -13.523382, 70.502701, 93.888438, -3.148224, 205.751708}));
  path.push_back(from_deg({90.000321, 7.498657, 137.441670, 0.001155, -102.249713, 96.074458}));
  std::vector<PlannedSegment> segments(path.size() - 1);
  checker.measure_clearances(path, segments);
  const auto brute = [&](const Eigen::VectorXd& q) {
    const double c =
        dense_check(problem.model, problem.spheres, problem.environment.spheres(), {q, q}, 1.0, 1.0)
            .min_clearance;
    return std::min(c, problem.distance_cutoff);  // reported as the cutoff beyond it
  };
  int midpoint_lowest = 0;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const double ends = std::min(brute(path[k]), brute(path[k + 1]));
    const double mid = brute(0.5 * (path[k] + path[k + 1]));
    EXPECT_NEAR(segments[k].min_clearance, std::min(ends, mid), 1e-6) << "segment " << k;
    midpoint_lowest += mid < ends - 1e-3;
  }
  EXPECT_LT(segments.back().min_clearance, 0.0) << "the beam crossing's midpoint collides";
  EXPECT_GT(midpoint_lowest, 0);
}

}  // namespace
}  // namespace sphereguard::plan_detail
