// Benchmarks of plan_motion on the default bridge (the paper's five spheres, the certified
// environment): three fixed problems, and seeded random collision-free pairs timed one by one.
#include <algorithm>
#include <chrono>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "path/segment_certifier_bound.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/segment_certifier.hpp"
#include "sphereguard/plan/motion_planner.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sg = sphereguard;

namespace {

// A random configuration within the joint limits that collides with nothing.
Eigen::VectorXd random_free_configuration(const sg::PoseProblem& problem, std::mt19937& rng,
                                          sg::PoseWorkspace& ws) {
  const sg::RobotModel& robot = problem.model;
  Eigen::VectorXd q(robot.num_joints());
  for (;;) {
    for (int j = 0; j < q.size(); ++j) {
      const sg::Joint& joint = robot.joints[static_cast<std::size_t>(j)];
      q[j] = std::uniform_real_distribution<double>(joint.min, joint.max)(rng);
    }
    sg::forward_kinematics(robot, q, ws.kinematics);
    sg::set_robot_bodies(problem, ws);
    if (!sg::collide(problem.environment, ws.bodies)) return q;
  }
}

// The default scene's planning problem, built once.
struct Bridge {
  Bridge()
      : scene(sg::default_scene()),
        spheres(sg::robot_spheres_for(scene.robot)),
        spherized(sg::certified_environment(scene, spheres)),
        environment(spherized.spheres),
        problem{scene.robot.model, spheres, environment, {}, {}, 1.0} {
    problem.certified_robot_radius = spherized.certificate.robot_radius;
    problem.structure = &scene.structure;
  }
  sg::Scene scene;
  sg::RobotSpheres spheres;
  sg::SpherizeResult spherized;
  sg::SphereIndex environment;
  sg::PoseProblem problem;
};

const Bridge& bridge() {
  static const auto b = std::make_unique<Bridge>();
  return *b;
}

Eigen::VectorXd deg(std::initializer_list<double> values) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index j = 0;
  for (double v : values) q[j++] = v * M_PI / 180.0;
  return q;
}

// 0: a J1 swing from the right beam's web to the left one's (certified directly); 1: the default
// job's first waypoint (web) to its last (under the bottom flange): the straight motion collides;
// 2: a random pair whose straight motion collides.
std::pair<Eigen::VectorXd, Eigen::VectorXd> problem_of(int index) {
  const Eigen::VectorXd web =
      deg({91.555092, -13.523382, 70.502701, 93.888438, -3.148224, 205.751708});
  if (index == 0) {
    Eigen::VectorXd other = web;
    other[0] -= M_PI;
    return {web, other};
  }
  if (index == 1) {
    return {web, deg({90.000321, 7.498657, 137.441670, 0.001155, -102.249713, 96.074458})};
  }
  Eigen::VectorXd a(6), b(6);
  a << -1.4089, 1.3774, 0.6040, 2.2686, -1.3653, 3.6538;
  b << 2.5969, 0.1917, 1.0003, -0.9204, -1.2845, -5.0206;
  return {a, b};
}

// With a MotionPlanner prepared once (as a job or the plan benchmark holds one).
void BM_PlanBridge(benchmark::State& state) {
  const Bridge& b = bridge();
  const auto [start, goal] = problem_of(static_cast<int>(state.range(0)));
  sg::MotionPlanner planner(b.problem);
  sg::MotionPlan plan;
  for (auto _ : state) {
    plan = planner.plan(start, goal, {});
    benchmark::DoNotOptimize(plan.waypoints.data());
  }
  state.counters["solved"] = plan.solved() ? 1 : 0;
  state.counters["waypoints"] = static_cast<double>(plan.waypoints.size());
  state.counters["evaluations"] = static_cast<double>(plan.evaluations);
  state.counters["length_rad"] = plan.length;
}
BENCHMARK(BM_PlanBridge)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// plan_motion, which prepares its checks on every call: problem 0 (the direct segment).
void BM_PlanMotionUnprepared(benchmark::State& state) {
  const Bridge& b = bridge();
  const auto [start, goal] = problem_of(0);
  for (auto _ : state) {
    const sg::MotionPlan plan = sg::plan_motion(b.problem, start, goal, {});
    benchmark::DoNotOptimize(plan.waypoints.data());
  }
}
BENCHMARK(BM_PlanMotionUnprepared)->Unit(benchmark::kMicrosecond);

// Random collision-free pairs across the whole joint range (seeded): each plan timed alone;
// counters give the solved share within the default 100 ms, the median and the p95.
void BM_PlanBridgeRandomPairs(benchmark::State& state) {
  const Bridge& b = bridge();
  sg::PoseWorkspace ws = sg::make_pose_workspace(b.problem);
  std::mt19937 rng(7);
  auto random_free = [&] { return random_free_configuration(b.problem, rng, ws); };
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs;
  for (int i = 0; i < state.range(0); ++i) pairs.emplace_back(random_free(), random_free());
  std::vector<double> ms;
  int solved = 0;
  sg::MotionPlanner planner(b.problem);
  for (auto _ : state) {
    ms.clear();
    solved = 0;
    for (const auto& [start, goal] : pairs) {
      const auto t0 = std::chrono::steady_clock::now();
      const sg::MotionPlan plan = planner.plan(start, goal, {});
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      solved += plan.solved() ? 1 : 0;
    }
  }
  std::sort(ms.begin(), ms.end());
  state.counters["pairs"] = static_cast<double>(pairs.size());
  state.counters["solved_pct"] = 100.0 * solved / static_cast<double>(pairs.size());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p95_ms"] = ms[ms.size() * 95 / 100];
}
BENCHMARK(BM_PlanBridgeRandomPairs)->Arg(200)->Iterations(1)->Unit(benchmark::kMillisecond);

// The segment check alone on the segments plan_motion returns for 50 seeded random pairs (planned
// once, untimed): 0 with SegmentCertifier's axis-distance bound, 1 with the lever-arm bound of
// before (docs/design.md section 6). Time per segment; counters: segments, the share certified,
// evaluations per certified segment.
void BM_CertifyPlannedSegments(benchmark::State& state) {
  const Bridge& b = bridge();
  sg::PoseWorkspace ws = sg::make_pose_workspace(b.problem);
  std::mt19937 rng(7);
  sg::MotionPlanner planner(b.problem);
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> segments;
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd start = random_free_configuration(b.problem, rng, ws);
    const Eigen::VectorXd goal = random_free_configuration(b.problem, rng, ws);
    const sg::MotionPlan plan = planner.plan(start, goal, {});
    for (std::size_t k = 0; k + 1 < plan.waypoints.size(); ++k)
      segments.emplace_back(plan.waypoints[k], plan.waypoints[k + 1]);
  }
  sg::SegmentCertifier certifier(b.problem);
  certifier.set_explain_failures(false);
  if (state.range(0) == 1)
    sg::internal::set_motion_bound(certifier, sg::internal::MotionBound::kLeverArms);
  std::int64_t certified = 0, evaluations = 0;
  for (auto _ : state) {
    certified = evaluations = 0;
    for (const auto& [a, c] : segments) {
      const sg::SegmentCheck check = certifier.certify(a, c);
      if (check.certified) {
        ++certified;
        evaluations += check.evaluations;
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(segments.size()));
  state.counters["segments"] = static_cast<double>(segments.size());
  state.counters["certified_pct"] =
      100.0 * static_cast<double>(certified) / static_cast<double>(segments.size());
  state.counters["evaluations_per_certified"] =
      certified > 0 ? static_cast<double>(evaluations) / static_cast<double>(certified) : 0.0;
}
BENCHMARK(BM_CertifyPlannedSegments)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
