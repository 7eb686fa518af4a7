// Google Benchmark micro-benchmarks of the kernels: queries on the default bridge, scaling with
// environment size, spherize throughput and memory. Run: make bench (or
// build/bench/sphereguard_micro_bench).
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_scenes.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sg = sphereguard;

namespace {

using sg::bench::bridge_configs;
using sg::bench::kBodyRadii;
using sg::bench::plate_stack;

const sg::SphereIndex& bridge_index() {
  static const sg::SphereIndex index(sg::spherize(sg::default_bridge_structure(), {}).spheres);
  return index;
}

// distance_into on `index` over 1024 random arm-like configurations (5 spheres and 2 points).
void bridge_distance_loop(benchmark::State& state, const sg::SphereIndex& index) {
  const auto bodies = bridge_configs(1024, 1);
  std::vector<sg::SphereClearance> out(7);
  std::size_t c = 0;
  for (auto _ : state) {
    const std::span<const sg::QuerySphere> config(bodies.data() + 7 * c, 7);
    benchmark::DoNotOptimize(sg::distance_into(index, config, {}, out));
    c = (c + 1) & 1023;
  }
  state.counters["env_spheres"] = static_cast<double>(index.spheres().size());
  state.counters["cell_m"] = index.grid().cell_size();
  state.counters["index_bytes"] = static_cast<double>(index.memory_bytes());
}

void BM_BridgeDistance(benchmark::State& state) {
  bridge_distance_loop(state, bridge_index());
}
BENCHMARK(BM_BridgeDistance);

// The same with the opt-in small-set floor of the index budget (GridOptions::small_set_bytes, in
// KiB): finer cells, shorter lists, the same answers, more memory than 8 bytes a sphere.
void BM_BridgeDistanceFloor(benchmark::State& state) {
  sg::GridOptions grid;
  grid.small_set_bytes = 1024.0 * static_cast<double>(state.range(0));
  bridge_distance_loop(
      state, sg::SphereIndex(sg::spherize(sg::default_bridge_structure(), {}).spheres, grid));
}
BENCHMARK(BM_BridgeDistanceFloor)->Arg(128)->Arg(256);

void BM_BridgeCollide(benchmark::State& state) {
  const sg::SphereIndex& index = bridge_index();
  const auto bodies = bridge_configs(1024, 2);
  std::size_t c = 0, hits = 0;
  for (auto _ : state) {
    const std::span<const sg::QuerySphere> config(bodies.data() + 7 * c, 5);  // spheres only
    hits += sg::collide(index, config);
    c = (c + 1) & 1023;
  }
  state.counters["collision_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BridgeCollide);

// Distance query time against environment size: bodies near one plate of a large stack.
void BM_DistanceScaling(benchmark::State& state) {
  const auto target = static_cast<std::size_t>(state.range(0));
  const sg::SphereIndex index(sg::spherize(plate_stack(target), {}).spheres);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.8, 0.8), h(0.05, 0.4);
  std::vector<sg::QuerySphere> bodies;
  for (int c = 0; c < 1024 * 7; ++c) {
    bodies.push_back({sg::Vec3(u(rng), u(rng), (c % 2 ? 1 : -1) * h(rng)), kBodyRadii[c % 7]});
  }
  std::vector<sg::SphereClearance> out(7);
  std::size_t c = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sg::distance_into(
        index, std::span<const sg::QuerySphere>(bodies.data() + 7 * c, 7), {}, out));
    c = (c + 1) & 1023;
  }
  const double n = static_cast<double>(index.spheres().size());
  state.counters["env_spheres"] = n;
  state.counters["set_bytes_per_sphere"] = index.spheres().memory_bytes() / n;
  state.counters["index_bytes_per_sphere"] = index.memory_bytes() / n;
}
BENCHMARK(BM_DistanceScaling)
    ->RangeMultiplier(10)
    ->Range(1000, 10000000)
    ->Unit(benchmark::kNanosecond);

void BM_Spherize(benchmark::State& state) {
  const sg::Structure structure = plate_stack(static_cast<std::size_t>(state.range(0)));
  std::size_t spheres = 0;
  for (auto _ : state) {
    const auto result = sg::spherize(structure, {});
    spheres = result.spheres.size();
    benchmark::DoNotOptimize(result.certificate.guaranteed_clearance);
  }
  state.counters["spheres"] = static_cast<double>(spheres);
  state.counters["spheres_per_second"] = benchmark::Counter(
      static_cast<double>(spheres) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Spherize)->Arg(100000)->Arg(2000000)->Unit(benchmark::kMillisecond);

// FNV-1a of a candidate grid's cells, entries and octant floors, folded to 48 bits (exact in a
// double counter): equal digests from two builds say they made the same grid.
double grid_digest(const sg::CandidateGrid& grid) {
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    const auto i = static_cast<std::int64_t>(c);
    mix(grid.cell(i).first);
    mix(grid.cell(i).base);
    for (unsigned o = 0; o < 8; ++o) mix(grid.floor_steps(i, o));
  }
  for (std::size_t e = 0; e < grid.entry_count(); ++e) mix(grid.entries()[e]);
  return static_cast<double>((h ^ (h >> 48)) & ((std::uint64_t{1} << 48) - 1));
}

void BM_IndexBuild(benchmark::State& state) {
  const sg::SphereSet set =
      sg::spherize(plate_stack(static_cast<std::size_t>(state.range(0))), {}).spheres;
  double builds = 0.0, cell = 0.0, bytes = 0.0, held = 0.0, digest = 0.0;
  for (auto _ : state) {
    sg::SphereIndex index(set);
    benchmark::DoNotOptimize(index.nodes().data());
    state.PauseTiming();
    digest = grid_digest(index.grid());
    state.ResumeTiming();
    builds = index.grid().builds();
    cell = index.grid().cell_size();
    bytes = static_cast<double>(index.memory_bytes());
    held = static_cast<double>(index.spheres().memory_bytes());
  }
  state.counters["grid_builds"] = builds;  // full grid builds of the last index
  state.counters["cell_m"] = cell;
  state.counters["grid_digest"] = digest;  // grid_digest of the last index's grid
  state.counters["index_bytes_per_sphere"] = bytes / static_cast<double>(set.size());
  // All in: the index's own copy of the centres (12 bytes a sphere) and its tree and grid.
  state.counters["all_in_bytes_per_sphere"] = (bytes + held) / static_cast<double>(set.size());
  state.counters["spheres_per_second"] = benchmark::Counter(
      static_cast<double>(set.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IndexBuild)
    ->Arg(1000000)
    ->Arg(2000000)
    ->Arg(10000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();  // one main for every file of this executable
