// Benchmarks of the bridge job's solver: the whole 88-waypoint path, and cold single-pose solves.
#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/queries.hpp"

namespace sg = sphereguard;

namespace {

// The whole path: solve, verification and segment certification (both passes when needed).
void BM_BridgePath(benchmark::State& state) {
  const sg::Scene scene = sg::default_scene();
  const sg::BridgeRun prepared = sg::run_bridge_job(scene, {});
  const sg::PoseProblem problem{scene.robot.model,  prepared.spheres,      prepared.environment,
                                scene.task.weights, scene.task.tolerances, 1.0};
  sg::TrackOptions options;
  options.task = scene.task.options;
  bool safe = false;
  for (auto _ : state) {
    const sg::TrackResult result =
        sg::track_path(problem, prepared.path, scene.robot.start, options);
    safe = result.collision_free;
    benchmark::DoNotOptimize(result.max_joint_step);
  }
  state.counters["collision_free"] = safe ? 1 : 0;
}
BENCHMARK(BM_BridgePath)->Unit(benchmark::kMillisecond);

// Cold solves of 10,000 targets made from random collision-free configurations: the time per
// target (restarts included) is measured one by one; counters give the solved share and median.
void BM_ColdPoseSolves(benchmark::State& state) {
  const sg::Scene scene = sg::default_scene();
  const sg::RobotModel& robot = scene.robot.model;
  const sg::RobotSpheres spheres = sg::paper_spheres(robot);
  const sg::SphereIndex env(sg::spherize(scene.structure, {}).spheres);
  const sg::PoseProblem problem{robot, spheres, env, scene.task.weights, scene.task.tolerances,
                                1.0};
  sg::PoseWorkspace ws = sg::make_pose_workspace(problem);
  std::mt19937 rng(2024);
  std::vector<sg::PoseTarget> targets;
  std::vector<sg::QuerySphere> bodies(spheres.spheres.size());
  const int count = static_cast<int>(state.range(0));
  while (static_cast<int>(targets.size()) < count) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
    }
    sg::forward_kinematics(robot, q, ws.kinematics);
    sg::sphere_centres(spheres, ws.kinematics, ws.centres);
    for (std::size_t i = 0; i < bodies.size(); ++i)
      bodies[i] = {ws.centres[i], spheres.spheres[i].radius};
    if (sg::collide(env, bodies)) continue;
    sg::PoseTarget target;
    const sg::Vec3 axis = ws.kinematics.X_WT.linear().col(2);
    target.target = ws.kinematics.X_WT.translation() + target.task.standoff * axis;
    target.normal = -axis;
    targets.push_back(target);
  }
  std::vector<double> micros;
  int solved = 0;
  for (auto _ : state) {
    micros.clear();
    solved = 0;
    std::mt19937 restarts(7);
    for (const sg::PoseTarget& target : targets) {
      const auto start = std::chrono::steady_clock::now();
      const sg::PoseResult result = sg::solve_pose_cold(problem, target, {}, 50, restarts, ws);
      micros.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count());
      solved += result.success ? 1 : 0;
    }
  }
  std::sort(micros.begin(), micros.end());
  state.counters["targets"] = static_cast<double>(targets.size());
  state.counters["solved_pct"] = 100.0 * solved / static_cast<double>(targets.size());
  state.counters["median_us"] = micros[micros.size() / 2];
  state.counters["p90_us"] = micros[micros.size() * 9 / 10];
}
BENCHMARK(BM_ColdPoseSolves)->Arg(10000)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
