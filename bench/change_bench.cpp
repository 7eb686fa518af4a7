// What a change breaks (issue 16 point 2): the swept index of the default bridge run's executed
// motion, built once; then the lookup of the candidates that an added patch of environment spheres
// may touch, for patches of 10 to 10,000 spheres: its time grows with the patch, not the run.
#include <random>

#include <benchmark/benchmark.h>

#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/swept_index.hpp"

namespace sg = sphereguard;

namespace {

struct Run {
  sg::BridgeRun run = sg::run_bridge_job(sg::default_scene(), {});
  std::vector<Eigen::VectorXd> q;
  Run() {
    for (const sg::MotionRow& row : run.motion) q.push_back(*row.q);
  }
};
const Run& bridge() {
  static const Run r;
  return r;
}

void BM_SweptIndexBuild(benchmark::State& state) {
  const Run& r = bridge();
  for (auto _ : state) {
    const sg::SweptIndex swept(r.run.scene.robot.model, r.run.spheres, r.q);
    benchmark::DoNotOptimize(swept.balls());
  }
  state.counters["configurations"] = static_cast<double>(r.q.size());
}
BENCHMARK(BM_SweptIndexBuild)->Unit(benchmark::kMillisecond);

// A patch of state.range(0) spheres spread over a 0.4 m cube around the arm's working region.
void BM_SweptCandidates(benchmark::State& state) {
  const Run& r = bridge();
  const sg::SweptIndex swept(r.run.scene.robot.model, r.run.spheres, r.q);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<sg::Vec3> patch;
  for (int i = 0; i < state.range(0); ++i)
    patch.push_back(sg::Vec3(u(rng), 0.45 + u(rng), 0.75 + u(rng)));
  std::size_t found = 0;
  for (auto _ : state) {
    const sg::SweptCandidates c = swept.candidates(patch, r.run.certificate.env_radius);
    found = c.configurations.size() + c.segments.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["candidates"] = static_cast<double>(found);
  state.counters["per_sphere_ns"] = benchmark::Counter(
      static_cast<double>(state.range(0)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SweptCandidates)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
