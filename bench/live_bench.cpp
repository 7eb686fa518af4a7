// Benchmarks of the live environment (LiveIndex): adding and removing a 1,000-sphere patch on the
// default bridge and on a 10^6-sphere plate stack, 100 mixed updates with their merges and
// compactions, and the queries after them against a fresh SphereIndex of the same spheres.
#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_scenes.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/live/live_queries.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sg = sphereguard;

namespace {

// Scene 0: the default bridge (6028 spheres); scene 1: a plate stack of 1.17 M spheres.
const sg::SphereSet& base_set(int scene) {
  static const sg::SphereSet bridge = sg::spherize(sg::default_bridge_structure(), {}).spheres;
  static const sg::SphereSet stack = sg::spherize(sg::bench::plate_stack(1000000), {}).spheres;
  return scene == 0 ? bridge : stack;
}

// A 1,000-sphere patch (25 x 40 centres 0.02 m apart) at a random place of the scene: on the
// bridge a vertical patch in the bay next to a web (y = +-0.65), on the stack a horizontal one
// 0.05 to 0.3 m above or below the first plate.
sg::SphereSet random_patch(int scene, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const sg::SphereSet& base = base_set(scene);
  sg::SphereSet patch(base.radius(), base.origin());
  const double side = u(rng) < 0.5 ? -1.0 : 1.0;
  const sg::Vec3 corner =
      scene == 0
          ? sg::Vec3(-0.9 + 1.3 * u(rng), 0.65 * side, 0.5 + 0.1 * u(rng))
          : sg::Vec3(-0.9 + 1.0 * u(rng), -0.9 + 0.6 * u(rng), side * (0.05 + 0.25 * u(rng)));
  const sg::Vec3 a = sg::Vec3(0.02, 0.0, 0.0);
  const sg::Vec3 b = scene == 0 ? sg::Vec3(0.0, 0.0, 0.02) : sg::Vec3(0.0, 0.02, 0.0);
  for (int i = 0; i < 25; ++i) {
    for (int j = 0; j < 40; ++j) patch.add(corner + i * a + j * b);
  }
  return patch;
}

std::unique_ptr<sg::LiveIndex> live_base(int scene, const sg::LiveIndexOptions& options = {}) {
  const sg::SphereSet& base = base_set(scene);
  auto live = std::make_unique<sg::LiveIndex>(base.radius(), base.origin(), options);
  live->add(base);
  return live;
}

// Time (s) of the slowest of 100 updates, and the live index after them: adds of a random patch
// and removals of a random live patch (add when fewer than 8 patches are live or on a coin).
struct Updated {
  std::unique_ptr<sg::LiveIndex> live;
  double slowest = 0.0;
};
Updated hundred_updates(std::unique_ptr<sg::LiveIndex> live, int scene, std::uint32_t seed) {
  Updated out{std::move(live), 0.0};
  std::mt19937 rng(seed);
  std::vector<sg::PartId> patches;
  for (int k = 0; k < 100; ++k) {
    const bool add = patches.size() < 8 || rng() % 2 == 0;
    const sg::SphereSet patch = add ? random_patch(scene, rng) : sg::SphereSet();
    const std::size_t victim = add ? 0 : rng() % patches.size();
    const auto start = std::chrono::steady_clock::now();
    if (add) {
      patches.push_back(out.live->add(patch));
    } else {
      out.live->remove(patches[victim]);
      patches.erase(patches.begin() + static_cast<std::ptrdiff_t>(victim));
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.slowest = std::max(out.slowest, seconds);
  }
  return out;
}

// Arg 0: the scene. One add of a 1,000-sphere patch (its removal untimed).
void BM_LiveAddPatch(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  auto live = live_base(scene);
  std::mt19937 rng(1);
  const sg::SphereSet patch = random_patch(scene, rng);
  for (auto _ : state) {
    const sg::PartId id = live->add(patch);
    state.PauseTiming();
    live->remove(id);
    state.ResumeTiming();
  }
  state.counters["env_spheres"] = static_cast<double>(base_set(scene).size());
}
BENCHMARK(BM_LiveAddPatch)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Args: the scene, and 0: remove the patch from its own run; 1: from the base run it was compacted
// into (tombstones and the grid cells that defer to the tree). The add (and compaction) untimed.
void BM_LiveRemovePatch(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const bool compacted = state.range(1) != 0;
  auto live = live_base(scene);
  std::mt19937 rng(2);
  const sg::SphereSet patch = random_patch(scene, rng);
  for (auto _ : state) {
    state.PauseTiming();
    const sg::PartId id = live->add(patch);
    if (compacted) live->compact();
    state.ResumeTiming();
    live->remove(id);
  }
}
BENCHMARK(BM_LiveRemovePatch)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Iterations(20)
    ->Unit(benchmark::kMicrosecond);

// Args: the scene; 0 foreground or 1 background rebuilds. 100 mixed updates (merges and
// compactions included; a background rebuild still running at the end is not waited for).
void BM_LiveHundredUpdates(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  sg::LiveIndexOptions options;
  options.background = state.range(1) != 0;
  double slowest = 0.0;
  std::uint32_t seed = 10;
  for (auto _ : state) {
    state.PauseTiming();
    auto base = live_base(scene, options);  // the base's build is not an update
    state.ResumeTiming();
    Updated u = hundred_updates(std::move(base), scene, seed++);
    slowest = std::max(slowest, u.slowest);
    state.PauseTiming();
    u.live.reset();
    state.ResumeTiming();
  }
  state.counters["slowest_update_ms"] = 1e3 * slowest;
}
BENCHMARK(BM_LiveHundredUpdates)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

// The live index after 100 updates (seed 7) and a fresh SphereIndex over the same live spheres.
// Mode 1: rebuilds in the foreground, the index as the 100th update left it (deterministic);
// mode 2: rebuilds in the background, once the last one is installed (wait_for_compaction).
struct AfterUpdates {
  Updated updated;
  sg::SphereIndex fresh;
};
const AfterUpdates& after_updates(int scene, int mode) {
  static std::map<int, std::unique_ptr<AfterUpdates>> cache;
  auto& slot = cache[3 * scene + mode];
  if (!slot) {
    sg::LiveIndexOptions options;
    options.background = mode == 2;
    Updated u = hundred_updates(live_base(scene, options), scene, 7);
    u.live->wait_for_compaction();
    sg::SphereSet all(u.live->radius(), u.live->origin());
    for (const sg::PartId id : u.live->parts()) {
      const sg::SphereSet& s = u.live->part_spheres(id);
      for (std::size_t k = 0; k < s.size(); ++k)
        all.add_offset(Eigen::Vector3f(s.x()[k], s.y()[k], s.z()[k]));
    }
    slot =
        std::make_unique<AfterUpdates>(AfterUpdates{std::move(u), sg::SphereIndex(std::move(all))});
  }
  return *slot;
}

// Query bodies of the scene: arm-like configurations in the bridge's bay, or the bodies of
// BM_DistanceScaling next to the stack's first plate; 7 per configuration.
std::vector<sg::QuerySphere> scene_bodies(int scene) {
  if (scene == 0) return sg::bench::bridge_configs(1024, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.8, 0.8), h(0.05, 0.4);
  std::vector<sg::QuerySphere> bodies;
  for (int c = 0; c < 1024 * 7; ++c) {
    bodies.push_back(
        {sg::Vec3(u(rng), u(rng), (c % 2 ? 1 : -1) * h(rng)), sg::bench::kBodyRadii[c % 7]});
  }
  return bodies;
}

// Args: the scene; 0 distance (7 bodies) or 1 collide (the 5 spheres); 0 the fresh SphereIndex,
// 1 the live index after 100 updates with foreground rebuilds, 2 with background rebuilds, settled.
void BM_LiveQuery(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const bool collide = state.range(1) != 0, live = state.range(2) != 0;
  const AfterUpdates& after = after_updates(scene, static_cast<int>(state.range(2)));
  const auto bodies = scene_bodies(scene);
  std::vector<sg::SphereClearance> out(7);
  std::size_t c = 0, hits = 0;
  for (auto _ : state) {
    const std::span<const sg::QuerySphere> config(bodies.data() + 7 * c, collide ? 5 : 7);
    if (collide) {
      hits += live ? sg::collide(*after.updated.live, config) : sg::collide(after.fresh, config);
    } else if (live) {
      benchmark::DoNotOptimize(sg::distance_into(*after.updated.live, config, {}, out));
    } else {
      benchmark::DoNotOptimize(sg::distance_into(after.fresh, config, {}, out));
    }
    c = (c + 1) & 1023;
  }
  state.counters["env_spheres"] = static_cast<double>(after.fresh.spheres().size());
  state.counters["runs"] = static_cast<double>(after.updated.live->runs().size());
  state.counters["buried"] = static_cast<double>(after.updated.live->buried_count());
  state.counters["collision_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LiveQuery)->ArgsProduct({{0, 1}, {0, 1}, {0, 1, 2}})->Unit(benchmark::kNanosecond);

}  // namespace

namespace {

// Arg 0: the scene. compact() of the live index after 100 updates (base run with its grid).
void BM_LiveCompact(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  Updated u = hundred_updates(live_base(scene), scene, 7);
  u.live->wait_for_compaction();
  for (auto _ : state) u.live->compact();
  state.counters["spheres_per_second"] = benchmark::Counter(
      static_cast<double>(u.live->size()) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["env_spheres"] = static_cast<double>(u.live->size());
}
BENCHMARK(BM_LiveCompact)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond);

// Args: 1,000 spheres of a patch; 0 tree only, 1 with the candidate grid. SphereIndex build.
void BM_PatchIndexBuild(benchmark::State& state) {
  std::mt19937 rng(1);
  const sg::SphereSet patch = random_patch(0, rng);
  sg::GridOptions grid;
  grid.enabled = state.range(0) != 0;
  for (auto _ : state) {
    const sg::SphereIndex index(patch, grid);
    benchmark::DoNotOptimize(index.nodes().data());
  }
}
BENCHMARK(BM_PatchIndexBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
