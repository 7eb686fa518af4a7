// Cold-cache scaling (issue 15 point 5): distance and collide of robot bodies near a random plate
// of a plate stack of 10^3 .. 10^7 spheres. Consecutive queries sit at unrelated plates and 65,536
// distinct configurations cycle, so at 10^6 and 10^7 spheres (about 22 and 224 MB of spheres and
// index, against the 8 to 16 MB of last-level cache one core of the development machine gets)
// nearly every cache line a query touches comes from memory; at 10^3 the whole structure stays in
// L1/L2 (docs/benchmarks.md, "Cold-cache scaling").
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_scenes.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "spheres/grid_search.hpp"

namespace sg = sphereguard;

namespace {

constexpr std::size_t kColdConfigs = 1 << 16;
constexpr std::size_t kColdBodies = 7;  // 5 spheres, then the flange and tip points

// The plate stack of about `target` spheres and its index, built once per size for both rows.
const sg::SphereIndex& cold_index(std::size_t target) {
  static std::map<std::size_t, std::unique_ptr<sg::SphereIndex>> built;
  auto& slot = built[target];
  if (!slot) {
    built.clear();  // one large index at a time
    auto& fresh = built[target];
    fresh =
        std::make_unique<sg::SphereIndex>(sg::spherize(sg::bench::plate_stack(target), {}).spheres);
    return *fresh;
  }
  return *slot;
}

// kColdConfigs configurations, each of 7 bodies (W, m) near a random plate of plate_stack(target):
// 5 spheres with the paper's radii about -1 to +10 cm clear of one face (R: the environment
// spheres' radius), then two points 15 to 40 cm beyond that.
std::vector<sg::QuerySphere> cold_configs(std::size_t target, double R) {
  const double per_plate = 2 * 2.0 * 2.0 * 255.0;  // as plate_stack
  const auto plates = static_cast<int>(std::max(1.0, std::round(target / per_plate)));
  const int side = static_cast<int>(std::ceil(std::sqrt(plates)));
  const double half = target < per_plate ? 0.45 * std::sqrt(target / (2.0 * 255.0)) : 0.9;
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> pick(0, plates - 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), gap(-0.01, 0.10), far(0.15, 0.4);
  std::vector<sg::QuerySphere> out;
  out.reserve(kColdConfigs * kColdBodies);
  for (std::size_t c = 0; c < kColdConfigs; ++c) {
    const int i = pick(rng);
    const sg::Vec3 plate(2.5 * (i % side), 2.5 * (i / side), 0.0);
    const double u = 0.8 * half * unit(rng), v = 0.8 * half * unit(rng);
    const double face = unit(rng) < 0 ? -1.0 : 1.0;
    for (std::size_t b = 0; b < kColdBodies; ++b) {
      const double r = sg::bench::kBodyRadii[b];
      const double x = std::clamp(u + 0.2 * unit(rng), -half, half);
      const double y = std::clamp(v + 0.2 * unit(rng), -half, half);
      const double off = 0.005 + R + (b < 5 ? r + gap(rng) : far(rng));
      out.push_back({plate + sg::Vec3(x, y, face * off), r});
    }
  }
  return out;
}

// Counters: the set's size, its working set (centres, tree and grid) and the share of the bodies
// whose grid cell answers (the rest walk the tree).
void cold_counters(benchmark::State& state, const sg::SphereIndex& index,
                   const std::vector<sg::QuerySphere>& bodies) {
  const double n = static_cast<double>(index.spheres().size());
  std::size_t answered = 0, listed = 0;
  for (const sg::QuerySphere& b : bodies) {
    const sg::Vec3 d = b.center - index.spheres().origin();
    const float p[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                        static_cast<float>(d.z())};
    float best2 = 1e30f;
    std::int32_t witness = -1;
    answered += sg::internal::grid_nearest_centre(index, p, best2, witness);
    const std::int64_t c = index.grid().cell_of(p);
    if (c >= 0) listed += index.grid().count(c);
  }
  // Distinct 64-byte lines the grid searches of one configuration read (cells, lists, centres),
  // over the first 4096 configurations; and the same if each block's x, y, z were one 96-byte run.
  std::size_t lines = 0, lines_interleaved = 0;
  const std::size_t configs = std::min<std::size_t>(4096, bodies.size() / kColdBodies);
  for (std::size_t q = 0; q < configs; ++q) {
    std::vector<std::uintptr_t> seen, seen_i;
    for (std::size_t k = 0; k < kColdBodies; ++k) {
      const sg::Vec3 d = bodies[q * kColdBodies + k].center - index.spheres().origin();
      const float p[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                          static_cast<float>(d.z())};
      const std::int64_t c = index.grid().cell_of(p);
      if (c < 0) continue;
      const auto& cell = index.grid().cell(c);
      auto line = [](const void* a) { return reinterpret_cast<std::uintptr_t>(a) / 64; };
      for (auto* v : {&seen, &seen_i}) {
        v->push_back(line(&cell));
        v->push_back(line(index.grid().entries() + cell.first));
      }
      if (cell.base == sg::CandidateGrid::kTree) continue;
      for (std::uint32_t e = 0; e < index.grid().count(c); ++e) {
        const std::size_t j =
            8 * ((cell.base & ~sg::CandidateGrid::kStale) + index.grid().entries()[cell.first + e]);
        for (const float* a : {index.spheres().x(), index.spheres().y(), index.spheres().z()})
          seen.push_back(line(a + j));
        seen_i.push_back((j * 12) / 64 + (std::uintptr_t{1} << 60));
        seen_i.push_back((j * 12 + 95) / 64 + (std::uintptr_t{1} << 60));
      }
    }
    for (auto* v : {&seen, &seen_i}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    lines += seen.size();
    lines_interleaved += seen_i.size();
  }
  state.counters["lines_per_query"] = static_cast<double>(lines) / static_cast<double>(configs);
  state.counters["lines_if_interleaved"] =
      static_cast<double>(lines_interleaved) / static_cast<double>(configs);
  state.counters["blocks_per_body"] =
      static_cast<double>(listed) / static_cast<double>(bodies.size());
  state.counters["cell_m"] = index.grid().cell_size();
  state.counters["grid_answered"] =
      static_cast<double>(answered) / static_cast<double>(bodies.size());
  state.counters["env_spheres"] = n;
  state.counters["working_set_MB"] =
      static_cast<double>(index.spheres().memory_bytes() + index.memory_bytes()) / 1e6;
}

// Distance of 5 spheres + 2 points (cutoff 1 m), one random configuration after another.
void BM_ColdDistance(benchmark::State& state) {
  const auto target = static_cast<std::size_t>(state.range(0));
  const sg::SphereIndex& index = cold_index(target);
  const auto bodies = cold_configs(target, index.radius());
  std::vector<sg::SphereClearance> out(kColdBodies);
  std::size_t c = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        sg::distance_into(index, std::span(bodies).subspan(kColdBodies * c, kColdBodies), {}, out));
    c = (c + 1) % kColdConfigs;
  }
  cold_counters(state, index, bodies);
}

// Counters of the grid path of collide (grid_any_centre_within) over the first 4096
// configurations, the bodies in collide's order until the first contact: bodies tested a query,
// the share of them whose octant floor answers without a scan (`floor_answered`), the blocks
// scanned a scanned body until its answer (one block at a time), the runs of consecutive blocks
// in a scanned body's list (`list_runs`), the bodies whose cell defers to the tree (`tree_cells`)
// and the distinct 64-byte lines read a query (floors, cell records, list entries, the scanned
// blocks' x, y and z; `collide_lines`).
void cold_collide_counters(benchmark::State& state, const sg::SphereIndex& index,
                           const std::vector<sg::QuerySphere>& bodies) {
  const sg::CandidateGrid& grid = index.grid();
  const std::size_t configs = std::min<std::size_t>(4096, bodies.size() / kColdBodies);
  std::size_t tested = 0, floored = 0, scanned = 0, blocks = 0, lines = 0, tree = 0;
  std::size_t runs = 0;
  auto line = [](const void* a) { return reinterpret_cast<std::uintptr_t>(a) / 64; };
  for (std::size_t q = 0; q < configs; ++q) {
    std::vector<std::uintptr_t> seen;
    for (std::size_t k = 0; k < 5; ++k) {
      const sg::QuerySphere& b = bodies[q * kColdBodies + k];
      double limit = b.radius + index.radius() + sg::CollideRequest{}.contact_tolerance;
      limit += index.rounding_allowance(limit);
      const auto limit_f = static_cast<float>(limit), limit2 = static_cast<float>(limit * limit);
      const sg::Vec3 d = b.center - index.spheres().origin();
      const float p[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                          static_cast<float>(d.z())};
      ++tested;
      unsigned octant = 0;
      const std::int64_t c = grid.cell_of(p, octant);
      if (c < 0) continue;
      // The floors: 8 bytes a cell in their own array (an address of its own here).
      seen.push_back((std::uintptr_t{1} << 61) + static_cast<std::uintptr_t>(c) / 8);
      if (grid.clearance_floor(c, octant) >= limit_f) {
        ++floored;
        continue;
      }
      const auto& cell = grid.cell(c);
      seen.push_back(line(&cell));
      seen.push_back(line(&cell + 1));
      if (cell.base == sg::CandidateGrid::kTree) {
        ++tree;
        continue;
      }
      ++scanned;
      const std::uint32_t base = cell.base & ~sg::CandidateGrid::kStale;
      for (std::uint32_t e = 0; e < grid.count(c); ++e) {
        const std::uint32_t v = grid.entries()[cell.first + e];
        const std::uint32_t prev = e == 0 ? 0 : grid.entries()[cell.first + e - 1];
        runs += e == 0 || v - prev > 1;
      }
      bool hit = false;
      for (std::uint32_t e = 0; e < grid.count(c) && !hit; ++e) {
        seen.push_back(line(grid.entries() + cell.first + e));
        const std::size_t j = 8 * (base + grid.entries()[cell.first + e]);
        ++blocks;
        for (const float* a : {index.spheres().x(), index.spheres().y(), index.spheres().z()})
          seen.push_back(line(a + j));
        for (std::size_t i = j; i < std::min(j + 8, index.spheres().size()); ++i) {
          const float dx = index.spheres().x()[i] - p[0], dy = index.spheres().y()[i] - p[1],
                      dz = index.spheres().z()[i] - p[2];
          hit = hit || dx * dx + dy * dy + dz * dz < limit2;
        }
      }
      if (hit) break;
    }
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    lines += seen.size();
  }
  const auto per = [](std::size_t a, std::size_t b) {
    return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b);
  };
  state.counters["collide_bodies_tested"] = per(tested, configs);
  state.counters["floor_answered"] = per(floored, tested);
  state.counters["tree_cells"] = per(tree, tested);
  state.counters["blocks_scanned"] = per(blocks, scanned);
  state.counters["collide_lines"] = per(lines, configs);
  state.counters["list_runs"] = per(runs, scanned);
}

// Collide of the 5 spheres, the same configurations.
void BM_ColdCollide(benchmark::State& state) {
  const auto target = static_cast<std::size_t>(state.range(0));
  const sg::SphereIndex& index = cold_index(target);
  const auto bodies = cold_configs(target, index.radius());
  std::size_t c = 0, hits = 0;
  for (auto _ : state) {
    hits += sg::collide(index, std::span(bodies).subspan(kColdBodies * c, 5));
    c = (c + 1) % kColdConfigs;
  }
  cold_counters(state, index, bodies);
  cold_collide_counters(state, index, bodies);
  state.counters["collision_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}

// The machine's memory in the same run: `chases` independent pointer chases through a random cycle
// of 64-byte lines over 256 MB (far beyond the LLC); time per line. One chase: the latency of a
// dependent miss; many: the floor that memory-level parallelism leaves per line.
void BM_MemoryLines(benchmark::State& state) {
  const auto chases = static_cast<std::size_t>(state.range(0));
  constexpr std::size_t kLines = (std::size_t{256} << 20) / 64;
  static const std::vector<std::uint32_t> next = [] {
    std::vector<std::uint32_t> order(kLines), out(kLines * 16);
    for (std::size_t i = 0; i < kLines; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::shuffle(order.begin(), order.end(), std::mt19937(5));
    for (std::size_t i = 0; i < kLines; ++i) out[16 * order[i]] = order[(i + 1) % kLines];
    return out;
  }();
  std::vector<std::uint32_t> at(chases);
  for (std::size_t k = 0; k < chases; ++k) at[k] = next[16 * (k * 7919 % kLines)];
  for (auto _ : state) {
    for (std::size_t k = 0; k < chases; ++k) at[k] = next[16 * std::size_t{at[k]}];
  }
  benchmark::DoNotOptimize(at.data());
  state.counters["ns_per_line"] =
      benchmark::Counter(static_cast<double>(state.iterations() * chases),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MemoryLines)->Arg(1)->Arg(16)->Arg(32);

// Both rows at one size before the next size's index replaces it.
void register_cold_rows() {
  for (std::int64_t n = 1000; n <= 10000000; n *= 10) {
    benchmark::RegisterBenchmark("BM_ColdDistance", BM_ColdDistance)->Arg(n);
    benchmark::RegisterBenchmark("BM_ColdCollide", BM_ColdCollide)->Arg(n);
  }
}
const int cold_rows_registered = (register_cold_rows(), 0);

}  // namespace
