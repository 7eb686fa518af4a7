// Benchmarks of one boolean collide of the robot's spheres (forward kinematics done beforehand) on
// the default bridge job: random configurations over the whole joint range, and the 88 solved
// cleaning poses of the job's path. Then forward kinematics + collide of random configurations:
// per configuration (double forward_kinematics, sphere_centres, collide) and in batches
// (collide_configurations: float block kinematics) on 1 and 2 threads, for the paper's 5 spheres
// and the 33-sphere covering model. The collision fraction is a counter.
#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "kinematics/block_kinematics.hpp"
#include "query/unchecked_queries.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/configuration_queries.hpp"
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

// `count` random configurations of the whole joint range (seeded).
std::vector<Eigen::VectorXd> random_configurations(int count) {
  const sg::RobotModel& robot = bridge_run().scene.robot.model;
  std::mt19937 rng(11);
  std::vector<Eigen::VectorXd> qs;
  for (int c = 0; c < count; ++c) {
    Eigen::VectorXd q(robot.num_joints());
    for (int j = 0; j < robot.num_joints(); ++j) {
      q[j] = std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

// 1024 random configurations; Arg 0: without the entry checks.
void BM_CollideRandomConfigurations(benchmark::State& state) {
  const std::vector<Eigen::VectorXd> qs = random_configurations(1024);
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

// The robot's spheres: Arg 0 the scene's (the paper's 5), 1 the 33-sphere covering model.
const sg::RobotSpheres& spheres_of(std::int64_t model) {
  static const sg::RobotSpheres covering =
      sg::covering_spheres(bridge_run().scene.robot.model, sg::denso_link_capsules());
  return model == 0 ? bridge_run().spheres : covering;
}

// Per configuration: double forward_kinematics, sphere_centres, collide (without the entry checks,
// as the library's loops call it), over 1024 random configurations in turn.
void BM_FkCollidePerConfiguration(benchmark::State& state) {
  const sg::RobotModel& robot = bridge_run().scene.robot.model;
  const sg::RobotSpheres& spheres = spheres_of(state.range(0));
  const sg::SphereIndex& index = bridge_run().environment;
  const std::vector<Eigen::VectorXd> qs = random_configurations(1024);
  sg::KinematicsData data = sg::make_kinematics_data(robot);
  std::vector<sg::Vec3> centres;
  std::vector<sg::QuerySphere> bodies(spheres.spheres.size());
  std::size_t c = 0, hits = 0;
  for (auto _ : state) {
    sg::forward_kinematics(robot, qs[c], data);
    sg::sphere_centres(spheres, data, centres);
    for (std::size_t i = 0; i < centres.size(); ++i)
      bodies[i] = {centres[i], spheres.spheres[i].radius};
    hits += sg::internal::collide_unchecked(index, bodies, sg::CollideRequest{});
    if (++c == qs.size()) c = 0;
  }
  state.counters["spheres"] = static_cast<double>(spheres.spheres.size());
  state.counters["collision_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FkCollidePerConfiguration)->Arg(0)->Arg(1);

// In batches: collide_configurations of 8192 random configurations per iteration (float block
// kinematics + collide), Args {sphere model, threads}; items/s = configurations/s (wall clock).
void BM_FkCollideBatch(benchmark::State& state) {
  const sg::RobotModel& robot = bridge_run().scene.robot.model;
  const sg::BatchRobot batch(robot, spheres_of(state.range(0)));
  const sg::SphereIndex& index = bridge_run().environment;
  const std::vector<Eigen::VectorXd> qs = random_configurations(8192);
  std::vector<double> rows;
  for (const Eigen::VectorXd& q : qs) rows.insert(rows.end(), q.data(), q.data() + q.size());
  const sg::BatchOptions options{static_cast<int>(state.range(1))};
  std::size_t hits = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t> out =
        sg::collide_configurations(index, batch, rows, sg::CollideRequest{}, options);
    hits += static_cast<std::size_t>(std::count(out.begin(), out.end(), 1));
  }
  const auto configs = static_cast<double>(qs.size()) * static_cast<double>(state.iterations());
  state.counters["spheres"] = static_cast<double>(batch.num_spheres());
  state.counters["s_per_config"] =
      benchmark::Counter(configs, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["collision_fraction"] = static_cast<double>(hits) / configs;
  state.SetItemsProcessed(static_cast<std::int64_t>(configs));
}
BENCHMARK(BM_FkCollideBatch)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// The float block kinematics alone (block_angles + block_points, the engine of
// collide_configurations) over 8192 random configurations, 8 a step; Arg: sphere model.
void BM_BlockKinematics(benchmark::State& state) {
  const sg::RobotModel& robot = bridge_run().scene.robot.model;
  const sg::BatchRobot batch(robot, spheres_of(state.range(0)));
  const sg::internal::BlockChain& chain = batch.chain();
  const sg::internal::PlacedChain placed =
      sg::internal::place_chain(chain, bridge_run().environment.spheres().origin());
  const std::vector<Eigen::VectorXd> qs = random_configurations(8192);
  std::vector<double> rows;
  for (const Eigen::VectorXd& q : qs) rows.insert(rows.end(), q.data(), q.data() + q.size());
  const std::size_t n = static_cast<std::size_t>(chain.joints);
  std::vector<float> r(n * 8), a(r.size()), b(r.size()), out(chain.slots * 24);
  for (auto _ : state) {
    for (std::size_t first = 0; first < qs.size(); first += 8) {
      sg::internal::kernels().block_angles(chain, rows.data() + first * n, 8, r.data(), a.data(),
                                           b.data());
      sg::internal::kernels().block_points(chain, placed, r.data(), a.data(), b.data(), out.data());
      benchmark::DoNotOptimize(out.data());
    }
  }
  const auto configs = static_cast<double>(qs.size()) * static_cast<double>(state.iterations());
  state.counters["s_per_config"] =
      benchmark::Counter(configs, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(configs));
}
BENCHMARK(BM_BlockKinematics)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
