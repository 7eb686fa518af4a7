#include "peer/plan_peer_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "peer/bench_stats.hpp"
#include "peer/ompl_peer.hpp"
#include "peer/text_format.hpp"
#include "sphereguard/plan/motion_planner.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard::peer {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDeg = M_PI / 180.0;
constexpr double kDenseStep = 0.05 * kDeg;  // rad, the largest joint move between dense samples
constexpr double kSolvedWithinMs = 100.0;
constexpr int kQuickStride = 6;  // --quick runs problems 1, 7, 13, ...

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The independent re-check of a returned path: certify_segment on every segment (the default
// SegmentCheckOptions) and collide at configurations no more than kDenseStep apart per joint.
class PathRecheck {
 public:
  explicit PathRecheck(const PoseProblem& problem)
      : problem_(problem),
        ws_(make_pose_workspace(problem)),
        lever_(sphere_lever_arms(problem.model, problem.spheres)) {}

  struct Outcome {
    int segments = 0;
    int segments_certified = 0;
    bool colliding = false;
    std::int64_t samples = 0;
  };

  Outcome check(const std::vector<Eigen::VectorXd>& waypoints) {
    Outcome out;
    for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
      const Eigen::VectorXd& a = waypoints[k];
      const Eigen::VectorXd d = waypoints[k + 1] - a;
      ++out.segments;
      out.segments_certified +=
          certify_segment(problem_, lever_, a, waypoints[k + 1], {}, ws_).certified;
      const long count =
          std::max(1L, static_cast<long>(std::ceil(d.cwiseAbs().maxCoeff() / kDenseStep)));
      for (long s = k == 0 ? 0 : 1; s <= count && !out.colliding; ++s) {
        q_ = a + (static_cast<double>(s) / static_cast<double>(count)) * d;
        forward_kinematics(problem_.model, q_, ws_.kinematics);
        set_robot_bodies(problem_, ws_);
        out.colliding = collide(problem_.environment, ws_.bodies);
        ++out.samples;
      }
    }
    return out;
  }

 private:
  const PoseProblem& problem_;
  PoseWorkspace ws_;
  Eigen::MatrixXd lever_;
  Eigen::VectorXd q_;
};

// What one request gave, before the statistics.
struct Request {
  const PlanningProblem* problem = nullptr;
  int run = 0;
  bool solved = false;
  double ms = 0.0;
  double search_ms = 0.0;
  std::vector<Eigen::VectorXd> waypoints;
  double smoothing_ms = 0.0;  // plan_motion's counters (0 for OMPL)
  int states_checked = 0;
  int segments_checked = 0;
  long long evaluations = 0;
};

// The statistics of one method's requests; their rows (with the re-checks) go to `rows`.
PlanMethodResult summarise(std::string name, const char* method,
                           const std::vector<Request>& requests, PathRecheck& recheck,
                           std::vector<PlanRequestRow>& rows) {
  PlanMethodResult r;
  r.name = std::move(name);
  r.requests = static_cast<int>(requests.size());
  std::vector<double> ms, search_ms, narrow_ms, lengths, waypoints;
  for (const Request& q : requests) {
    PlanRequestRow row;
    row.problem = q.problem->id;
    row.kind = to_string(q.problem->kind);
    row.narrow = q.problem->narrow;
    row.method = method;
    row.run = q.run;
    row.solved = q.solved;
    row.ms = q.ms;
    row.search_ms = q.search_ms;
    row.smoothing_ms = q.smoothing_ms;
    row.states_checked = q.states_checked;
    row.segments_checked = q.segments_checked;
    row.evaluations = q.evaluations;
    ms.push_back(q.ms);
    search_ms.push_back(q.search_ms);
    if (q.problem->narrow) narrow_ms.push_back(q.ms);
    if (q.solved) {
      ++r.solved;
      r.solved_100ms += q.ms <= kSolvedWithinMs;
      const PathRecheck::Outcome c = recheck.check(q.waypoints);
      r.segments += c.segments;
      r.segments_certified += c.segments_certified;
      r.paths_certified += c.segments_certified == c.segments;
      r.paths_colliding += c.colliding;
      r.dense_samples += c.samples;
      row.waypoints = static_cast<int>(q.waypoints.size());
      row.length_rad = joint_path_length(q.waypoints);
      row.segments_certified = c.segments_certified;
      row.colliding = c.colliding;
      lengths.push_back(row.length_rad);
      waypoints.push_back(static_cast<double>(q.waypoints.size()));
    }
    rows.push_back(std::move(row));
  }
  r.median_search_ms = median(search_ms);
  r.solved_pct_100ms = r.requests ? 100.0 * r.solved_100ms / r.requests : 0.0;
  r.median_ms = median(ms);
  r.p95_ms = percentile(ms, 95.0);
  r.max_ms = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  r.narrow_median_ms = median(narrow_ms);
  r.certified_pct = r.solved ? 100.0 * r.paths_certified / r.solved : 100.0;
  r.median_length_rad = median(lengths);
  r.median_waypoints = median(waypoints);
  return r;
}

nlohmann::ordered_json method_json(const PlanMethodResult& r) {
  return {{"name", r.name},
          {"requests", r.requests},
          {"solved", r.solved},
          {"solved_100ms", r.solved_100ms},
          {"solved_pct_100ms", r.solved_pct_100ms},
          {"median_ms", r.median_ms},
          {"p95_ms", r.p95_ms},
          {"max_ms", r.max_ms},
          {"narrow_median_ms", r.narrow_median_ms},
          {"median_search_ms", r.median_search_ms},
          {"paths_certified", r.paths_certified},
          {"certified_pct", r.certified_pct},
          {"paths_colliding", r.paths_colliding},
          {"segments", r.segments},
          {"segments_certified", r.segments_certified},
          {"dense_samples", r.dense_samples},
          {"median_length_rad", r.median_length_rad},
          {"median_waypoints", r.median_waypoints}};
}

double ratio(double theirs, double ours) {
  return ours > 0.0 ? theirs / ours : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

bool PlanBenchReport::plans_certified() const {
  return planner.paths_certified == planner.solved && planner.paths_colliding == 0;
}

PlanBenchReport run_plan_benchmark(const PlanBenchOptions& options) {
  const auto start = Clock::now();
  auto say = [&options](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  PlanBenchReport report;
  report.quick = options.quick;
  report.problem_seed = options.problem_seed;
  report.seed = options.seed;
  report.runs = options.runs > 0 ? options.runs : (options.quick ? 1 : 3);
  report.time_limit_ms =
      options.time_limit_ms > 0.0 ? options.time_limit_ms : (options.quick ? 200.0 : 1000.0);
  report.dense_step_deg = kDenseStep / kDeg;
  report.machine = machine_info();
  report.ompl_version = ompl_version();
  seed_ompl(options.seed);

  say("spherizing the default bridge and reading the problem set");
  const BridgePlanning& bridge = bridge_planning();
  auto t0 = Clock::now();
  const std::vector<PlanningProblem> all =
      options.problem_seed == 0 ? stored_plan_problems()
                                : generate_plan_problems(bridge, options.problem_seed);
  report.problems_ms = ms_since(t0);
  report.problem_source =
      options.problem_seed == 0
          ? "bench/data/plan_problems.csv (seed " + std::to_string(kPlanProblemSeed) + ")"
          : "generated with seed " + std::to_string(options.problem_seed);
  report.problems_in_set = static_cast<int>(all.size());
  std::vector<PlanningProblem> problems;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (!options.quick || k % kQuickStride == 0) problems.push_back(all[k]);
  }
  report.problems = static_cast<int>(problems.size());
  for (const PlanningProblem& p : problems) report.narrow_problems += p.narrow;

  const PoseProblem& problem = bridge.problem;
  PlanOptions plan_options;
  plan_options.time_limit_ms = report.time_limit_ms;
  OmplOptions discrete_options, certified_options, unchecked_options;
  certified_options.motion = OmplMotionCheck::kCertified;
  unchecked_options.motion = OmplMotionCheck::kNone;
  OmplPlanner discrete(problem, discrete_options), certified(problem, certified_options),
      unchecked(problem, unchecked_options);
  // Prepared once per problem, as the OMPL planners are (their spaces, checkers and validators).
  MotionPlanner planner(problem);
  report.ompl_longest_valid_segment_rad = discrete.longest_valid_segment();
  report.ompl_range_rad = discrete.range();

  // One untimed request per method first (caches, OMPL's lazy set-up).
  if (!problems.empty()) {
    planner.plan(problems[0].q_start, problems[0].q_goal, plan_options);
    discrete.plan(problems[0].q_start, problems[0].q_goal, report.time_limit_ms);
    certified.plan(problems[0].q_start, problems[0].q_goal, report.time_limit_ms);
    unchecked.plan(problems[0].q_start, problems[0].q_goal, report.time_limit_ms);
  }
  say("planning " + std::to_string(problems.size()) + " problems (" +
      std::to_string(report.narrow_problems) + " narrow) x " + std::to_string(report.runs) +
      " runs with plan_motion and OMPL RRTConnect (two motion validators, and unchecked)");
  std::vector<Request> ours, theirs_discrete, theirs_certified, theirs_unchecked;
  for (const PlanningProblem& p : problems) {
    for (int run = 0; run < report.runs; ++run) {
      // The methods interleaved per request: load changes on a shared machine hit all alike.
      plan_options.seed = options.seed + static_cast<std::uint64_t>(run);
      t0 = Clock::now();
      MotionPlan plan = planner.plan(p.q_start, p.q_goal, plan_options);
      const double ms = ms_since(t0);
      ours.push_back({&p, run, plan.solved(), ms, plan.plan_ms, std::move(plan.waypoints),
                      plan.shortcut_ms, plan.states_checked, plan.segments_checked,
                      static_cast<long long>(plan.evaluations)});
      for (auto [planner, out] :
           {std::pair{&discrete, &theirs_discrete}, std::pair{&certified, &theirs_certified},
            std::pair{&unchecked, &theirs_unchecked}}) {
        t0 = Clock::now();
        OmplPlan o = planner->plan(p.q_start, p.q_goal, report.time_limit_ms);
        const double ompl_ms = ms_since(t0);
        out->push_back({&p, run, o.solved, ompl_ms, ompl_ms, std::move(o.waypoints)});
      }
    }
    if (p.id % 20 == 0) say("  " + std::to_string(p.id) + " of " + std::to_string(all.size()));
  }

  say("re-checking every returned path (certify_segment per segment, collide every 0.05 deg)");
  PathRecheck recheck(problem);
  report.planner =
      summarise("sphereguard plan_motion", "sphereguard", ours, recheck, report.requests);
  report.ompl_discrete = summarise("OMPL RRTConnect, collide + DiscreteMotionValidator",
                                   "ompl_discrete", theirs_discrete, recheck, report.requests);
  report.ompl_certified = summarise("OMPL RRTConnect, collide + SegmentCertifier", "ompl_certified",
                                    theirs_certified, recheck, report.requests);
  report.ompl_unchecked = summarise("OMPL RRTConnect, nothing checked (its own time)",
                                    "ompl_unchecked", theirs_unchecked, recheck, report.requests);
  report.machine.loadavg_end = load_average();
  report.machine.clock_ghz_end = clock_probe_ghz();
  report.total_seconds = ms_since(start) / 1e3;
  return report;
}

std::string plan_requests_csv(const PlanBenchReport& r) {
  std::string out =
      "problem,kind,narrow,method,run,solved,ms,search_ms,waypoints,length_rad,segments_certified,"
      "colliding,smoothing_ms,states_checked,segments_checked,evaluations\n";
  char line[256];
  for (const PlanRequestRow& q : r.requests) {
    std::snprintf(line, sizeof line, "%d,%s,%d,%s,%d,%d,%.4f,%.4f,%d,%.4f,%d,%d,%.4f,%d,%d,%lld\n",
                  q.problem, q.kind.c_str(), q.narrow ? 1 : 0, q.method.c_str(), q.run,
                  q.solved ? 1 : 0, q.ms, q.search_ms, q.waypoints, q.length_rad,
                  q.segments_certified, q.colliding ? 1 : 0, q.smoothing_ms, q.states_checked,
                  q.segments_checked, q.evaluations);
    out += line;
  }
  return out;
}

std::string plan_report_text(const PlanBenchReport& r) {
  std::string out;
  append_format(
      out,
      "sphereguard bench --plan%s: %d of %d planning problems on the default bridge (%d narrow), "
      "%d run%s each, budget %.0f ms per request\n",
      r.quick ? " --quick" : "", r.problems, r.problems_in_set, r.narrow_problems, r.runs,
      r.runs == 1 ? "" : "s", r.time_limit_ms);
  append_format(out, "  problems: %s\n", r.problem_source.c_str());
  append_format(out, "  machine: %s, %u cores, %s, kernels %s, OMPL %s\n", r.machine.cpu.c_str(),
                r.machine.cores, r.machine.compiler.c_str(), r.machine.isa.c_str(),
                r.ompl_version.c_str());
  append_format(out, "  load average at start: %s\n",
                machine_state(r.machine.loadavg_start, r.machine.clock_ghz_start).c_str());
  append_format(out,
                "  OMPL: RRTConnect range %.3f rad, DiscreteMotionValidator resolution %.4f rad "
                "(longest valid segment)\n",
                r.ompl_range_rad, r.ompl_longest_valid_segment_rad);
  append_format(
      out,
      "  re-check of every returned path: certify_segment per segment; collide every %.2f deg "
      "(largest joint move)\n\n",
      r.dense_step_deg);
  append_format(out, "%-52s %7s %8s %9s %9s %9s %9s %10s %9s %9s\n", "method", "solved", "<=100ms",
                "median ms", "p95 ms", "max ms", "narrow ms", "certified", "colliding", "length");
  for (const PlanMethodResult* m :
       {&r.planner, &r.ompl_discrete, &r.ompl_certified, &r.ompl_unchecked}) {
    append_format(out, "%-52s %3d/%-3d %7.1f%% %9.3f %9.3f %9.2f %9.3f %9.1f%% %9d %9.2f\n",
                  m->name.c_str(), m->solved, m->requests, m->solved_pct_100ms, m->median_ms,
                  m->p95_ms, m->max_ms, m->narrow_median_ms, m->certified_pct, m->paths_colliding,
                  m->median_length_rad);
  }
  append_format(
      out,
      "  (certified: solved paths whose every segment certify_segment certifies; colliding: solved "
      "paths where the dense re-check finds a collision; length: median joint-space length, "
      "rad; the unchecked row times OMPL's own work with every state and motion valid, a floor "
      "under the other two: its paths are not collision-checked)\n");
  append_format(out, "  plan_motion's search alone (before shortcutting): median %.3f ms\n",
                r.planner.median_search_ms);
  append_format(
      out, "  segments certified: plan_motion %lld/%lld, OMPL (a) %lld/%lld, OMPL (b) %lld/%lld\n",
      static_cast<long long>(r.planner.segments_certified),
      static_cast<long long>(r.planner.segments),
      static_cast<long long>(r.ompl_discrete.segments_certified),
      static_cast<long long>(r.ompl_discrete.segments),
      static_cast<long long>(r.ompl_certified.segments_certified),
      static_cast<long long>(r.ompl_certified.segments));
  append_format(
      out,
      "  median time, OMPL / plan_motion (above 1: plan_motion is faster): %.2f with OMPL's "
      "validator, %.2f with plan_motion's SegmentCertifier as OMPL's validator\n",
      ratio(r.ompl_discrete.median_ms, r.planner.median_ms),
      ratio(r.ompl_certified.median_ms, r.planner.median_ms));
  const double speedup = ratio(r.ompl_discrete.median_ms, r.planner.median_ms);
  append_format(
      out,
      "  targets (reported, not asserted): median <= 1 ms: %s; >= 99%% solved within 100 ms: %s; "
      "100%% certified: %s; >= 10x faster than OMPL RRTConnect: %s\n",
      r.planner.median_ms <= 1.0 ? "met" : "NOT met",
      r.planner.solved_pct_100ms >= 99.0 ? "met" : "NOT met",
      r.plans_certified() ? "met" : "NOT met", speedup >= 10.0 ? "met" : "NOT met");
  append_format(
      out, "  problem set read in %.0f ms; load average at end: %s; total %.1f s\n", r.problems_ms,
      machine_state(r.machine.loadavg_end, r.machine.clock_ghz_end).c_str(), r.total_seconds);
  return out;
}

nlohmann::ordered_json plan_report_json(const PlanBenchReport& r) {
  const double speedup = ratio(r.ompl_discrete.median_ms, r.planner.median_ms);
  const double speedup_certified = ratio(r.ompl_certified.median_ms, r.planner.median_ms);
  return {{"problems", r.problems},
          {"problems_in_set", r.problems_in_set},
          {"narrow_problems", r.narrow_problems},
          {"runs_per_problem", r.runs},
          {"solved_pct_100ms", r.planner.solved_pct_100ms},
          {"median_ms", r.planner.median_ms},
          {"p95_ms", r.planner.p95_ms},
          {"max_ms", r.planner.max_ms},
          {"narrow_median_ms", r.planner.narrow_median_ms},
          {"certified_pct", r.planner.certified_pct},
          {"paths_colliding", r.planner.paths_colliding},
          {"median_length_rad", r.planner.median_length_rad},
          {"segments", r.planner.segments},
          {"segments_certified", r.planner.segments_certified},
          {"ompl_median_ms", r.ompl_discrete.median_ms},
          {"ompl_p95_ms", r.ompl_discrete.p95_ms},
          {"ompl_solved_pct_100ms", r.ompl_discrete.solved_pct_100ms},
          {"ompl_paths_colliding", r.ompl_discrete.paths_colliding},
          {"ompl_certified_pct", r.ompl_discrete.certified_pct},
          {"ompl_certified_validator_median_ms", r.ompl_certified.median_ms},
          {"ompl_certified_validator_p95_ms", r.ompl_certified.p95_ms},
          {"ompl_certified_validator_solved_pct_100ms", r.ompl_certified.solved_pct_100ms},
          {"ompl_certified_validator_paths_colliding", r.ompl_certified.paths_colliding},
          {"speedup_vs_ompl", speedup},
          {"speedup_vs_ompl_certified_validator", speedup_certified},
          {"ompl_unchecked_median_ms", r.ompl_unchecked.median_ms},
          {"methods",
           {{"sphereguard", method_json(r.planner)},
            {"ompl_discrete_validator", method_json(r.ompl_discrete)},
            {"ompl_certified_validator", method_json(r.ompl_certified)},
            {"ompl_unchecked", method_json(r.ompl_unchecked)}}},
          {"targets",
           {{"median_ms", 1.0},
            {"solved_pct_100ms", 99.0},
            {"certified_pct", 100.0},
            {"speedup_vs_ompl", 10.0},
            {"met",
             {{"median_ms", r.planner.median_ms <= 1.0},
              {"solved_pct_100ms", r.planner.solved_pct_100ms >= 99.0},
              {"certified_pct", r.plans_certified()},
              {"speedup_vs_ompl", speedup >= 10.0}}}}},
          {"ompl",
           {{"version", r.ompl_version},
            {"planner", "geometric::RRTConnect"},
            {"range_rad", r.ompl_range_rad},
            {"longest_valid_segment_rad", r.ompl_longest_valid_segment_rad}}},
          {"machine", machine_json(r.machine, "ompl_version", r.ompl_version)},
          {"settings",
           {{"quick", r.quick},
            {"problem_seed", r.problem_seed},
            {"problem_source", r.problem_source},
            {"seed", r.seed},
            {"time_limit_ms", r.time_limit_ms},
            {"dense_step_deg", r.dense_step_deg},
            {"problems_ms", r.problems_ms},
            {"total_seconds", r.total_seconds}}}};
}

}  // namespace sphereguard::peer
