// Google Benchmark micro-benchmarks of the kernels: queries on the default bridge, scaling with
// environment size, spherize throughput and memory. Run: make bench (or
// build/bench/sphereguard_micro_bench).
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sg = sphereguard;

namespace {

// 5 robot spheres with the paper's radii plus 2 points (flange centre, nozzle tip).
constexpr double kBodyRadii[7] = {0.20, 0.18, 0.10, 0.044, 0.11, 0.0, 0.0};

// Random arm-like configurations in the bay between the beams (bodies along a bent chain).
std::vector<sg::QuerySphere> bridge_configs(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sg::QuerySphere> out;
  out.reserve(count * 7);
  for (std::size_t c = 0; c < count; ++c) {
    sg::Vec3 p(0.0, 0.0, -0.05);  // shoulder above the base at (0, 0, -0.30)
    for (int i = 0; i < 7; ++i) {
      out.push_back({p, kBodyRadii[i]});
      p += sg::Vec3(0.25 * u(rng), 0.3 * u(rng), 0.12 + 0.08 * u(rng));
    }
  }
  return out;
}

const sg::SphereIndex& bridge_index() {
  static const sg::SphereIndex index(sg::spherize(sg::default_bridge_structure(), {}).spheres);
  return index;
}

// Parallel plates 2 m x 2 m, 0.25 m apart, in a square arrangement: about `target` spheres.
sg::Structure plate_stack(std::size_t target) {
  const double per_plate = 2 * 2.0 * 2.0 * 255.0;  // both faces of a 2 x 2 m plate, ~255 per m^2
  const auto plates = static_cast<int>(std::max(1.0, std::round(target / per_plate)));
  const int side = static_cast<int>(std::ceil(std::sqrt(plates)));
  sg::Structure structure;
  for (int i = 0; i < plates; ++i) {
    sg::PlateSpec plate;
    plate.name = "plate" + std::to_string(i);
    plate.center = sg::Vec3(2.5 * (i % side), 2.5 * (i / side), 0.0);
    plate.size_x = plate.size_y = 2.0;
    plate.thickness = 0.01;
    if (target < per_plate) plate.size_x = plate.size_y = std::sqrt(target / (2.0 * 255.0));
    sg::add_plate(structure, plate);
  }
  return structure;
}

void BM_BridgeDistance(benchmark::State& state) {
  const sg::SphereIndex& index = bridge_index();
  const auto bodies = bridge_configs(1024, 1);
  std::vector<sg::SphereClearance> out(7);
  std::size_t c = 0;
  for (auto _ : state) {
    const std::span<const sg::QuerySphere> config(bodies.data() + 7 * c, 7);
    benchmark::DoNotOptimize(sg::distance_into(index, config, {}, out));
    c = (c + 1) & 1023;
  }
  state.counters["env_spheres"] = static_cast<double>(index.spheres().size());
}
BENCHMARK(BM_BridgeDistance);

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

void BM_IndexBuild(benchmark::State& state) {
  const sg::SphereSet set =
      sg::spherize(plate_stack(static_cast<std::size_t>(state.range(0))), {}).spheres;
  double builds = 0.0, cell = 0.0, bytes = 0.0;
  for (auto _ : state) {
    sg::SphereIndex index(set);
    benchmark::DoNotOptimize(index.nodes().data());
    builds = index.grid().builds();
    cell = index.grid().cell_size();
    bytes = static_cast<double>(index.memory_bytes());
  }
  state.counters["grid_builds"] = builds;  // full grid builds of the last index
  state.counters["cell_m"] = cell;
  state.counters["index_bytes_per_sphere"] = bytes / static_cast<double>(set.size());
  state.counters["spheres_per_second"] = benchmark::Counter(
      static_cast<double>(set.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IndexBuild)->Arg(1000000)->Arg(2000000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();  // one main for every file of this executable
