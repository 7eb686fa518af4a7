// The reactive controller's step (issue 16 target: <= 50 us per step, query included): forward
// kinematics, the pose terms and their Jacobian, the clearance queries, the damper rows and the
// QP, at the 88 cleaning poses of the default bridge (close to the beam: environment dampers
// active), with a sphere closing in on the nozzle (a moving damper that binds).
#include <benchmark/benchmark.h>

#include "sphereguard/control/velocity_controller.hpp"
#include "sphereguard/job/bridge_job.hpp"

namespace sg = sphereguard;

namespace {

void BM_ControlStep(benchmark::State& state) {
  const sg::Scene scene = sg::default_scene();
  const sg::BridgeRun run = sg::run_bridge_job(scene, {});
  const sg::PoseProblem problem{scene.robot.model,  run.spheres,           run.environment,
                                scene.task.weights, scene.task.tolerances, 1.0};
  sg::PoseWorkspace ws = sg::make_pose_workspace(problem);
  const sg::JointDynamicsLimits limits = run.limits;
  const bool intruder = state.range(0) != 0;
  std::vector<sg::PoseTarget> targets;
  std::vector<std::vector<sg::MovingSphere>> movers;
  for (std::size_t w = 0; w < run.path.size(); ++w) {
    sg::PoseTarget t;
    t.target = run.path[w].position;
    t.normal = run.path[w].normal;
    t.task = scene.task.options;
    targets.push_back(t);
    sg::forward_kinematics(scene.robot.model, run.track.waypoints[w].q, ws.kinematics);
    const sg::Vec3 tip = ws.kinematics.X_WT.translation();
    std::vector<sg::MovingSphere> m;
    if (intruder) m.push_back({tip + sg::Vec3(0.1, 0, 0), 0.03, sg::Vec3(-0.2, 0, 0)});
    movers.push_back(m);
  }
  std::size_t k = 0;
  double dampers = 0, iterations = 0, steps = 0;
  for (auto _ : state) {
    const sg::ControlStep s =
        sg::control_step(problem, targets[k], run.track.waypoints[k].q, movers[k], limits, {}, ws);
    benchmark::DoNotOptimize(s.qdot.data());
    dampers += s.dampers;
    iterations += s.qp_iterations;
    ++steps;
    k = (k + 1) % targets.size();
  }
  state.counters["dampers"] = dampers / steps;
  state.counters["qp_iterations"] = iterations / steps;
}
BENCHMARK(BM_ControlStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
