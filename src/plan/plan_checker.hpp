#pragma once
// Internal to the plan module: the two checks every planning stage shares (a configuration with
// collide, a segment with the SegmentCertifier) with their counters, the planner's random numbers
// and its clock.
#include <chrono>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/path/segment_certifier.hpp"
#include "sphereguard/plan/motion_plan.hpp"
#include "sphereguard/pose/pose_problem.hpp"
#include "sphereguard/query/query_types.hpp"

namespace sphereguard::plan_detail {

using Clock = std::chrono::steady_clock;

/// Milliseconds since `since`.
inline double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

/// `since` plus `ms` milliseconds (ms finite, >= 0).
inline Clock::time_point after_ms(Clock::time_point since, double ms) {
  return since +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms));
}

/// Uniform numbers from a 64-bit Mersenne Twister, mapped by hand (the 53 high bits) so that a
/// seed gives the same numbers with every standard library.
class PlanRandom {
 public:
  explicit PlanRandom(std::uint64_t seed) : engine_(seed) {}
  /// In [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }
  /// In 0..n-1 (n >= 1).
  int index(int n) { return static_cast<int>(uniform() * n); }

 private:
  std::mt19937_64 engine_;
};

/// A path as the planner keeps it: waypoints and the certificate of each segment between them.
struct PlanPath {
  std::vector<Eigen::VectorXd> waypoints;
  std::vector<PlannedSegment> segments;  ///< segments[k]: waypoints[k] -> waypoints[k + 1]
};

/// Copies `from` into `to`, reusing to's vectors (no allocation once they have grown).
inline void copy_path(const PlanPath& from, PlanPath& to) {
  to.waypoints.resize(from.waypoints.size());
  for (std::size_t k = 0; k < from.waypoints.size(); ++k) to.waypoints[k] = from.waypoints[k];
  to.segments.assign(from.segments.begin(), from.segments.end());
}

/// Whether a PlanPath segment holds a certificate: a deferred one (a piece of a certified segment
/// that shortcut_path has not certified yet) is a default PlannedSegment, with no evaluations.
inline bool certified(const PlannedSegment& segment) {
  return segment.evaluations > 0;
}

/// Configuration and segment checks on one problem, both through one SegmentCertifier (the float
/// block kinematics and collide, 8 configurations at a time); counts what it checks.
class PlanChecker {
 public:
  /// Prepares the certifier for `options` (valid). InputError for a robot with other than
  /// 1..kMaxPoseJoints joints or bad spheres.
  PlanChecker(const PoseProblem& problem, const PlanOptions& options = {});

  /// The settings of `options` (valid) for the next checks; the counters start again from 0.
  void configure(const PlanOptions& options);

  /// True when no robot sphere at q (rad) is within options.clearance of the environment (collide
  /// padded by it, as collide_configurations decides).
  bool state_valid(const Eigen::VectorXd& q);

  /// state_valid of a and of b in one block of the float kinematics: -1 when both are valid, else
  /// 0 (a is not) or 1 (a is, b is not). Counts two states checked.
  int first_invalid_state(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

  /// The check of a new tree edge a -> b: state_valid at b (skipped when check_b is false: b is
  /// already known valid), then collide *probes*, the points of a -> b spaced at most
  /// options.probe_step per joint (dyadic points k / 2^level, coarse to fine, 8 per block: an
  /// obstacle in the middle is found first; a is not checked; none for probe_step 0). The probes
  /// are a quick filter for the search's new edges, not a certificate.
  bool step_clear(const Eigen::VectorXd& a, const Eigen::VectorXd& b, bool check_b = true);

  /// SegmentCertifier::certify of a -> b with the planner's segment options and clearance; on
  /// success its certificate goes to `out` (min_clearance not measured: NaN, see
  /// measure_clearances). Its coarse-to-fine pieces test a colliding point no later than the probes
  /// would, so no probes run first. Both ends must be valid states. The outcome of every segment
  /// checked since configure() is remembered (up to kRememberedSegments): the same segment, either
  /// way round, is answered from memory (the check is deterministic and symmetric), and only
  /// segments checked anew count in segments_checked and evaluations.
  bool certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, PlannedSegment& out);

  /// Sets each segment's min_clearance to the smallest robot-sphere clearance (m, double forward
  /// kinematics, up to the problem's cutoff) at its two ends and its midpoint: the spheres of
  /// every such configuration in one distance query.
  void measure_clearances(const std::vector<Eigen::VectorXd>& waypoints,
                          std::vector<PlannedSegment>& segments);

  const PoseProblem& problem() const { return problem_; }
  PoseWorkspace& workspace() { return ws_; }

  /// shortcut_path's shortcut ends (rad): kept between calls, so that they are allocated once.
  Eigen::VectorXd scratch_a, scratch_b;

  int states_checked = 0;
  int segments_checked = 0;     ///< segments checked by the certifier (not those remembered)
  int segments_remembered = 0;  ///< certify calls answered from memory
  std::int64_t evaluations = 0;

  /// Segment outcomes certify() remembers per request at most.
  static constexpr std::size_t kRememberedSegments = 256;

 private:
  // The remembered outcome of a -> b or b -> a, or null.
  const std::pair<bool, PlannedSegment>* remembered(const Eigen::VectorXd& a,
                                                    const Eigen::VectorXd& b) const;

  const PoseProblem& problem_;
  PoseWorkspace ws_;
  SegmentCertifier certifier_;
  double probe_step_;
  std::vector<double> probes_;  // probe configurations, row after row (rad)
  Eigen::VectorXd mid_;
  std::vector<QuerySphere> measured_bodies_;          // measure_clearances' robot spheres
  std::vector<SphereClearance> measured_clearances_;  // and their clearances
  // The segments checked since configure(): their ends (2 n values each) and outcomes.
  std::vector<double> memory_ends_;
  std::vector<std::pair<bool, PlannedSegment>> memory_;
};

/// Drops interior waypoints in one pass from the start: from each kept waypoint the next kept one
/// is the farthest that certifies directly from it among those whose skip shortens the path by at
/// least `min_gain` of its length (a fraction), else the following waypoint (its segment kept as
/// it is, deferred or not).
void prune_waypoints(PlanChecker& checker, double min_gain, PlanPath& path);

/// Random shortcuts: up to `iterations` times (until `deadline`), two random points on the path
/// are joined straight when that shortens the path by at least `min_gain` of its length (a
/// fraction) and the straight segment is certified. The pieces from and to the path's
/// neighbouring waypoints lie on certified segments: with `defer_pieces` they are left deferred
/// (see certified()), for certify_deferred once the path is final, else certified at once.
void shortcut_path(PlanChecker& checker, PlanRandom& random, int iterations, double min_gain,
                   Clock::time_point deadline, bool defer_pieces, PlanPath& path);

/// Certifies every deferred segment of the path; false when one is not certified (the path then
/// holds uncertified segments and must not be returned).
bool certify_deferred(PlanChecker& checker, PlanPath& path);

}  // namespace sphereguard::plan_detail
