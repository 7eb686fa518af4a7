// Benchmarks of one boolean collide of the robot's spheres (forward kinematics done beforehand) on
// the default bridge job: random configurations over the whole joint range, and the 88 solved
// cleaning poses of the job's path. The collision fraction is a counter.
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "query/unchecked_queries.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sg = sphereguard;

namespace {

// The default job (no planning), run once.
const sg::BridgeRun& bridge_run() {
  static const auto run = [] {
    sg::BridgeJobOptions options;
    options.plan_motions = false;
    return std::make_unique<sg::BridgeRun>(sg::run_bridge_job(sg::default_scene(), options));
  }();
  return *run;
}

// The robot's bodies (centres W, m, and radii) for each configuration, one after another.
std::vector<sg::QuerySphere> bodies_of(const std::vector<Eigen::VectorXd>& qs) {
  const sg::BridgeRun& run = bridge_run();
  const sg::RobotModel& robot = run.scene.robot.model;
  sg::KinematicsData data = sg::make_kinematics_data(robot);
  std::vector<sg::Vec3> centres;
  std::vector<sg::QuerySphere> out;
  for (const Eigen::VectorXd& q : qs) {
    sg::forward_kinematics(robot, q, data);
    sg::sphere_centres(run.spheres, data, centres);
    for (std::size_t i = 0; i < centres.size(); ++i)
      out.push_back({centres[i], run.spheres.spheres[i].radius});
  }
  return out;
}

// Times collide over the configurations in turn; `checked` false: the library loops' form without
// the entry checks (internal::collide_unchecked), so the difference is what the checks cost.
void time_collide(benchmark::State& state, const std::vector<sg::QuerySphere>& bodies,
                  std::size_t configs, bool checked = true) {
  const sg::SphereIndex& index = bridge_run().environment;
  const std::size_t per = bodies.size() / configs;
  std::size_t c = 0, hits = 0;
  for (auto _ : state) {
    const std::span<const sg::QuerySphere> config(bodies.data() + per * c, per);
    hits += checked ? sg::collide(index, config)
                    : sg::internal::collide_unchecked(index, config, sg::CollideRequest{});
    if (++c == configs) c = 0;
  }
  state.counters["bodies"] = static_cast<double>(per);
  state.counters["collision_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}

// 1024 random configurations of the whole joint range (seeded); Arg 0: without the entry checks.
void BM_CollideRandomConfigurations(benchmark::State& state) {
  const sg::RobotModel& robot = bridge_run().scene.robot.model;
  std::mt19937 rng(11);
  std::vector<Eigen::VectorXd> qs;
  for (int c = 0; c < 1024; ++c) {
    Eigen::VectorXd q(robot.num_joints());
    for (int j = 0; j < robot.num_joints(); ++j) {
      q[j] = std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
    }
    qs.push_back(q);
  }
  time_collide(state, bodies_of(qs), qs.size(), state.range(0) != 0);
}
BENCHMARK(BM_CollideRandomConfigurations)->Arg(1)->Arg(0);

// The job's solved waypoint configurations (88 on the default scene).
void BM_CollideCleaningPoses(benchmark::State& state) {
  std::vector<Eigen::VectorXd> qs;
  for (const sg::WaypointResult& w : bridge_run().track.waypoints) {
    if (w.solved) qs.push_back(w.q);
  }
  time_collide(state, bodies_of(qs), qs.size());
  state.counters["poses"] = static_cast<double>(qs.size());
}
BENCHMARK(BM_CollideCleaningPoses);

}  // namespace
