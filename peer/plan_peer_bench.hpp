#pragma once
// `sphereguard bench --plan` (issue 14, docs/planning.md "Benchmark"): plan_motion on the problem
// set of plan_problems.hpp, side by side with OMPL 1.5's RRTConnect using plan_motion's collide
// as its state validity checker and (a) OMPL's DiscreteMotionValidator or (b) plan_motion's
// SegmentCertifier as its motion validator. Every returned path is re-checked independently: each
// segment with certify_segment, and the whole path by dense sampling (forward kinematics and
// collide every 0.05 deg of the largest joint move).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "peer/peer_bench.hpp"
#include "peer/plan_problems.hpp"

namespace sphereguard::peer {

/// Planning benchmark settings; zeros take the defaults of a full or a --quick run.
struct PlanBenchOptions {
  bool quick = false;  ///< every 6th problem, one run each
  /// 0: the stored set (stored_plan_problems()); else the set generate_plan_problems makes with
  /// this seed.
  std::uint32_t problem_seed = 0;
  std::uint64_t seed = 1;      ///< plan_motion's seed of the first run (+1 per run); OMPL's RNG
  int runs = 0;                ///< requests per problem and method (seeds): full 3, quick 1
  double time_limit_ms = 0.0;  ///< budget of every request, all methods: full 1000, quick 200
  std::function<void(const std::string&)> progress;  ///< one line per step; may be empty
};

/// One method over every request.
struct PlanMethodResult {
  std::string name;
  int requests = 0;      ///< problems x runs
  int solved = 0;        ///< within the budget
  int solved_100ms = 0;  ///< solved and the call returned within 100 ms
  double solved_pct_100ms = 0.0;
  /// Wall time of the call per request (ms), unsolved ones included (they took the budget).
  double median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
  double narrow_median_ms = 0.0;  ///< median over the narrow problems' requests
  /// plan_motion: the median of MotionPlan::plan_ms (checks, direct segment and search, before
  /// the shortcutting); OMPL: median_ms (its paths are not smoothed).
  double median_search_ms = 0.0;
  int paths_certified = 0;     ///< solved paths whose every segment certify_segment certifies
  int paths_colliding = 0;     ///< solved paths where dense sampling finds a collision
  double certified_pct = 0.0;  ///< paths_certified / solved (100 when none solved)
  std::int64_t segments = 0;   ///< segments of the solved paths
  std::int64_t segments_certified = 0;
  std::int64_t dense_samples = 0;  ///< configurations the dense re-check collided
  double median_length_rad = 0.0;  ///< joint-space length of the solved paths (median)
  double median_waypoints = 0.0;   ///< of the solved paths
};

/// One request of one method (the per-request CSV).
struct PlanRequestRow {
  int problem = 0;  ///< PlanningProblem::id
  std::string kind;
  bool narrow = false;
  std::string method;  ///< "sphereguard", "ompl_discrete", "ompl_certified", "ompl_unchecked"
  int run = 0;         ///< 0-based
  bool solved = false;
  double ms = 0.0;         ///< wall time of the call
  double search_ms = 0.0;  ///< plan_motion's plan_ms; OMPL: ms
  int waypoints = 0;
  double length_rad = 0.0;
  int segments_certified = 0;  ///< of waypoints - 1
  bool colliding = false;      ///< the dense re-check found a collision
  /// plan_motion's work (MotionPlan's counters; 0 for OMPL): smoothing time (ms), configurations
  /// checked with collide, segment checks, configurations tested by the segment checks.
  double smoothing_ms = 0.0;
  int states_checked = 0;
  int segments_checked = 0;
  long long evaluations = 0;
};

/// Everything the planning benchmark measured.
struct PlanBenchReport {
  bool quick = false;
  std::uint32_t problem_seed = 0;
  std::uint64_t seed = 0;
  int runs = 0;
  double time_limit_ms = 0.0;
  int problems = 0;         ///< problems run (a subset with --quick)
  int problems_in_set = 0;  ///< the whole set
  int narrow_problems = 0;  ///< of those run
  double dense_step_deg = 0.05;
  PlanMethodResult planner;         ///< plan_motion (PlanOptions defaults but the budget)
  PlanMethodResult ompl_discrete;   ///< (a)
  PlanMethodResult ompl_certified;  ///< (b)
  PlanMethodResult ompl_unchecked;  ///< (c) nothing checked: OMPL's own time, a floor
  std::string ompl_version;
  double ompl_longest_valid_segment_rad = 0.0;  ///< (a)'s resolution (joint-space distance)
  double ompl_range_rad = 0.0;                  ///< RRTConnect's range
  MachineInfo machine;
  std::string problem_source;  ///< "bench/data/plan_problems.csv (seed 14)" or "generated, seed N"
  double problems_ms = 0.0;    ///< reading (or generating) the problem set
  double total_seconds = 0.0;
  std::vector<PlanRequestRow> requests;  ///< problem by problem, run by run, method by method

  /// Every path plan_motion returned passed both re-checks (the planner's guarantee).
  bool plans_certified() const;
};

/// Runs the planning benchmark (seconds with --quick, a few minutes in full).
PlanBenchReport run_plan_benchmark(const PlanBenchOptions& options);

/// The terminal report: one row per method, ratios against OMPL, the targets of issue 14.
std::string plan_report_text(const PlanBenchReport& report);

/// The requests as CSV: problem,kind,narrow,method,run,solved,ms,search_ms,waypoints,length_rad,
/// segments_certified,colliding.
std::string plan_requests_csv(const PlanBenchReport& report);

/// The `plan` object of the JSON report: problems, solved_pct_100ms, median_ms, p95_ms, max_ms,
/// certified_pct, median_length_rad, segments, segments_certified, ompl_median_ms,
/// ompl_certified_validator_median_ms, ompl_solved_pct_100ms, ompl_paths_colliding, ..., methods,
/// targets, machine, settings.
nlohmann::ordered_json plan_report_json(const PlanBenchReport& report);

}  // namespace sphereguard::peer
