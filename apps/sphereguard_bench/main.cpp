// sphereguard-bench (also run as `sphereguard bench`): sphereguard against FCL 0.7 (the paper's
// Table 2), scaling, batch throughput and the path solve time, and the planning benchmark against
// OMPL 1.5 (--plan). The work is in peer/ (the FCL and OMPL peer libraries; the sphereguard tool
// and libraries never link them); docs/benchmarks.md and docs/planning.md explain every number.
// Exit codes (apps/common/run_main.hpp): 0 done, 1 answers disagree or a planned path fails its
// re-check, 2 bad options (or out of memory), 3 internal error, 4 cannot write.
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <CLI/CLI.hpp>

#include "common/run_main.hpp"
#include "peer/peer_bench.hpp"
#include "peer/plan_peer_bench.hpp"
#include "sphereguard/core/atomic_file.hpp"
#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

struct BenchArgs {
  peer::BenchOptions options;
  peer::PlanBenchOptions plan;
  bool plan_only = false;  // --plan
  bool no_plan = false;    // --no-plan
  std::string json;
  std::string svg;
  std::string plan_csv;
  std::string write_problems;  // --write-plan-problems
  bool quiet = false;
};

int run_bench(BenchArgs& args) {
  if (!args.write_problems.empty()) {
    const std::vector<peer::PlanningProblem> problems = peer::generate_plan_problems(
        peer::bridge_planning(),
        args.plan.problem_seed == 0 ? peer::kPlanProblemSeed : args.plan.problem_seed);
    write_file_atomic(args.write_problems, peer::plan_problems_csv(problems));
    std::printf("%zu planning problems: %s\n", problems.size(), args.write_problems.c_str());
    return 0;
  }
  if (args.plan_only && !args.svg.empty()) {
    throw InputError("--svg: the scaling plot comes from the FCL benchmark, which --plan skips");
  }
  if (args.no_plan && !args.plan_csv.empty()) {
    throw InputError("--plan-csv: the planning benchmark does not run with --no-plan");
  }
  if (!args.quiet) {
    args.options.progress = [](const std::string& line) {
      std::fprintf(stderr, "bench: %s\n", line.c_str());
    };
    args.plan.progress = args.options.progress;
  }
  args.plan.quick = args.options.quick;
  nlohmann::ordered_json json;
  bool agree = true, certified = true;
  std::string svg;
  if (!args.plan_only) {
    const peer::BenchReport report = peer::run_peer_benchmark(args.options);
    std::fputs(peer::report_text(report).c_str(), stdout);
    json = peer::report_json(report);
    svg = peer::scaling_svg(report);
    agree = report.answers_agree();
  }
  if (!args.no_plan) {
    const peer::PlanBenchReport plan = peer::run_plan_benchmark(args.plan);
    std::fputs(((args.plan_only ? "" : "\n") + peer::plan_report_text(plan)).c_str(), stdout);
    json["plan"] = peer::plan_report_json(plan);
    certified = plan.plans_certified();
    if (!args.plan_csv.empty()) {
      write_file_atomic(args.plan_csv, peer::plan_requests_csv(plan));
      std::printf("planning requests: %s\n", args.plan_csv.c_str());
    }
  }
  if (!args.json.empty()) {
    write_file_atomic(args.json, json.dump(2) + "\n");
    std::printf("JSON report: %s\n", args.json.c_str());
  }
  if (!args.svg.empty()) {
    write_file_atomic(args.svg, svg);
    std::printf("scaling plot: %s\n", args.svg.c_str());
  }
  if (!agree) std::printf("ANSWERS DISAGREE beyond the documented bound (see above)\n");
  if (!certified) std::printf("A PLANNED PATH FAILED ITS RE-CHECK (see the planning table)\n");
  return agree && certified ? 0 : 1;
}

// Adds the options to `app`.
void add_bench_options(CLI::App& app, BenchArgs& args) {
  app.footer(
      "Without --plan or --no-plan both parts run: the FCL comparison, then the planning "
      "benchmark, and the JSON holds the planning results as its `plan` object. Timings are "
      "reported, never asserted. Exit code 1 when the answers of sphereguard and FCL disagree "
      "beyond the documented bound (docs/benchmarks.md) or when a path plan_motion returned fails "
      "its independent re-check (docs/planning.md), 0 otherwise.\n\n" +
      std::string(sphereguard::app::kExitCodesHelp));
  app.add_flag("--quick", args.options.quick,
               "smoke-test size: 5 runs per timing, environments up to 10^5 spheres, 10^5 batch "
               "configurations; planning: every 6th problem, one run, 200 ms budget");
  auto* plan = app.add_flag(
      "--plan", args.plan_only,
      "only the planning benchmark: plan_motion against OMPL RRTConnect (collide as its state "
      "checker; OMPL's discrete motion validator, and plan_motion's SegmentCertifier) on the 104 "
      "problems of "
      "bench/data/plan_problems.csv, every returned path re-checked (certify_segment, collide "
      "every 0.05 deg)");
  app.add_flag("--no-plan", args.no_plan, "only the FCL comparison")->excludes(plan);
  app.add_option("--plan-runs", args.plan.runs,
                 "planning requests per problem and method (seeds); default 3, --quick 1")
      ->check(CLI::Range(1, 1000));
  app.add_option("--plan-time-limit-ms", args.plan.time_limit_ms,
                 "budget of every planning request (ms), all methods; default 1000, --quick 200")
      ->check(CLI::Range(1.0, 600000.0));
  app.add_option("--plan-csv", args.plan_csv,
                 "write every planning request (problem, method, run, time, path, re-check) as CSV "
                 "to FILE")
      ->type_name("FILE");
  app.add_option("--write-plan-problems", args.write_problems,
                 "generate the planning problem set (bench/data/plan_problems.csv's content) and "
                 "write it to FILE, then exit")
      ->type_name("FILE");
  app.add_option("--plan-problem-seed", args.plan.problem_seed,
                 "plan on the problem set generated with this seed instead of the stored one "
                 "(bench/data/plan_problems.csv, seed 14); with --write-plan-problems: its seed "
                 "(default 14)");
  app.add_option("--plan-seed", args.plan.seed,
                 "plan_motion's seed of the first run (+1 per run) and OMPL's random seed")
      ->capture_default_str();
  app.add_option("--json", args.json, "write the JSON report to FILE (atomically)")
      ->type_name("FILE");
  app.add_option("--svg", args.svg, "write the scaling plot (log-log SVG) to FILE")
      ->type_name("FILE");
  app.add_option("--seed", args.options.seed, "seed of the random paths and configurations")
      ->capture_default_str();
  app.add_option("--repetitions", args.options.repetitions,
                 "timed runs per path and method (median); default 31, --quick 5")
      ->check(CLI::Range(1, 100000));
  app.add_option("--max-env-spheres", args.options.max_env_spheres,
                 "largest scaling environment; default 10^7, --quick 10^5")
      ->check(CLI::Range(std::size_t{1000}, std::size_t{100000000}));
  app.add_option(
         "--fcl-max-env-spheres", args.options.fcl_max_env_spheres,
         "largest environment FCL (c) is built for (10^7 spheres take ~4.6 GB and 30-50 s to "
         "build); default 10^7, --quick 10^5")
      ->check(CLI::Range(std::size_t{1000}, std::size_t{100000000}));
  app.add_option("--batch", args.options.batch_configurations,
                 "collide_batch configurations; default 10^6, --quick 10^5")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}));
  app.add_flag("--quiet", args.quiet, "no progress lines");
}

}  // namespace

}  // namespace sphereguard

int main(int argc, char** argv) {
  using namespace sphereguard;
  CLI::App app{
      "sphereguard-bench (also `sphereguard bench`): benchmark against FCL 0.7: six random paths "
      "on the default bridge (the paper's Table 2), scaling with environment size, collide_batch "
      "throughput, the hot queries on one thread (the JSON's `speed` object: collide, forward "
      "kinematics + collide per configuration and in batches, distance, a brute-force reference) "
      "and the path solve time; and motion planning against OMPL 1.5 RRTConnect on "
      "the planning problem set (--plan).",
      "sphereguard-bench"};
  app.set_version_flag("--version", "sphereguard-bench 0.1.0");
  BenchArgs args;
  add_bench_options(app, args);
  return app::run_main(
      app, argc, argv, "sphereguard-bench", [&args] { return run_bench(args); },
      "check --max-env-spheres, --fcl-max-env-spheres and --batch");
}
