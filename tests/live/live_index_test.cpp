// LiveIndex against brute force: randomized sequences of part additions and removals, far
// coordinates, tombstones in a grid, and negative controls (broken updates the check catches).
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "live/live_check.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/live/live_index.hpp"
#include "sphereguard/live/live_queries.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {
namespace {

using testing::check_live;
using testing::live_bodies;

constexpr double kR = 0.02;

// A patch: rows x cols centres 0.03 m apart on a plane at a random rotation about `at` (m, W),
// stored relative to origin_W.
SphereSet random_patch(std::mt19937& rng, const Vec3& at, int rows, int cols,
                       const Vec3& origin_W) {
  std::normal_distribution<double> g(0.0, 1.0);
  const Mat3 rotation = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().matrix();
  SphereSet set(kR, origin_W);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) set.add(at + rotation * Vec3(0.03 * i, 0.03 * j, 0.0));
  }
  return set;
}

// A random patch of 1 to 300 spheres somewhere in the cube [-1, 1]^3 around origin_W.
SphereSet random_part(std::mt19937& rng, const Vec3& origin_W) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> side(1, 17);
  return random_patch(rng, origin_W + Vec3(u(rng), u(rng), u(rng)), side(rng), side(rng), origin_W);
}

// The live centres of the reference parts, in W.
std::vector<Vec3> reference_centres(const std::map<PartId, SphereSet>& parts) {
  std::vector<Vec3> out;
  for (const auto& [id, set] : parts) {
    for (std::size_t k = 0; k < set.size(); ++k) out.push_back(set.center(k));
  }
  return out;
}

struct SequenceStats {
  std::size_t most_runs = 0;    // the largest number of runs seen
  std::size_t most_buried = 0;  // the most buried spheres seen (removals from shared runs)
};

// `ops` random additions and removals (a 2000-sphere base first), every step checked against brute
// force at 12 bodies.
SequenceStats run_sequence(const LiveIndexOptions& options, const Vec3& origin_W, int ops,
                           std::uint32_t seed) {
  std::mt19937 rng(seed);
  LiveIndex index(kR, origin_W, options);
  std::map<PartId, SphereSet> reference;
  const SphereSet base = random_patch(rng, origin_W + Vec3(-0.7, -0.7, 0.0), 40, 50, origin_W);
  reference.emplace(index.add(base), base);
  SequenceStats stats;
  for (int op = 0; op < ops; ++op) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    SphereSet removed;
    if (reference.empty() || (reference.size() < 40 && u(rng) < 0.55)) {
      SphereSet part = random_part(rng, origin_W);
      reference.emplace(index.add(part), std::move(part));
    } else {
      auto it = reference.begin();
      std::advance(it, std::uniform_int_distribution<std::size_t>(0, reference.size() - 1)(rng));
      index.remove(it->first);
      removed = std::move(it->second);
      reference.erase(it);
    }
    stats.most_runs = std::max(stats.most_runs, index.runs().size());
    stats.most_buried = std::max(stats.most_buried, index.buried_count());
    const std::vector<Vec3> centres = reference_centres(reference);
    EXPECT_EQ(index.size(), centres.size());
    std::vector<QuerySphere> bodies = live_bodies(rng, centres, 12);
    for (const QuerySphere& b : testing::grazing_bodies(centres, kR, removed, 6))
      bodies.push_back(b);
    const std::string failure = check_live(index, centres, bodies);
    EXPECT_EQ(failure, "") << "after operation " << op;
    if (!failure.empty()) break;
  }
  return stats;
}

TEST(LiveIndex, RandomUpdatesMatchBruteForce) {
  const SequenceStats stats = run_sequence({}, Vec3::Zero(), 3000, 1);
  EXPECT_GE(stats.most_runs, 3u);      // overlays were in play, not only compacted bases
  EXPECT_GT(stats.most_buried, 500u);  // and removals from shared runs
}

TEST(LiveIndex, RandomUpdatesWithForegroundCompactionMatchBruteForce) {
  LiveIndexOptions options;
  options.background = false;
  EXPECT_GT(run_sequence(options, Vec3::Zero(), 1500, 11).most_buried, 500u);
}

// A rebuild that finishes while parts come and go: every update waits for the one it started, so
// each install meets removals and additions made while it ran.
TEST(LiveIndex, CompactionInstalledAfterUpdatesMatchesBruteForce) {
  std::mt19937 rng(12);
  LiveIndexOptions options;
  options.compact_fraction = 0.1;
  LiveIndex index(kR, Vec3::Zero(), options);
  std::map<PartId, SphereSet> reference;
  int installs = 0;
  for (int op = 0; op < 400; ++op) {
    if (reference.size() < 6 || rng() % 2 == 0) {
      SphereSet part = random_part(rng, Vec3::Zero());
      reference.emplace(index.add(part), std::move(part));
    } else {
      auto it = reference.begin();
      std::advance(it, rng() % reference.size());
      index.remove(it->first);
      reference.erase(it);
    }
    if (op % 3 == 2 && index.compacting()) {  // two more updates made while it ran
      index.wait_for_compaction();
      ++installs;
    }
    const std::vector<Vec3> centres = reference_centres(reference);
    const std::string failure = check_live(index, centres, live_bodies(rng, centres, 12));
    ASSERT_EQ(failure, "") << "after operation " << op;
  }
  EXPECT_GT(installs, 20);
}

TEST(LiveIndex, RandomUpdatesWithoutMaintenanceMatchBruteForce) {
  LiveIndexOptions options;
  options.auto_maintain = false;  // every part its own run: many overlays
  const SequenceStats stats = run_sequence(options, Vec3::Zero(), 1500, 2);
  EXPECT_GE(stats.most_runs, 20u);
}

TEST(LiveIndex, RandomUpdatesWithEagerCompactionMatchBruteForce) {
  LiveIndexOptions options;
  options.compact_fraction = 0.05;
  options.merge_ratio = 8.0;
  options.background = false;
  // Every add compacts: removals bury in the base run's grid.
  EXPECT_GT(run_sequence(options, Vec3::Zero(), 300, 3).most_buried, 50u);
}

TEST(LiveIndex, RandomUpdatesAtFarCoordinatesMatchBruteForce) {
  EXPECT_GT(run_sequence({}, Vec3(451234.567, 5412345.678, 231.5), 1500, 4).most_buried,
            0u);  // UTM-like
}

TEST(LiveIndex, RemovingTheLastPartEmptiesIt) {
  std::mt19937 rng(5);
  LiveIndex index(kR);
  const PartId a = index.add(random_part(rng, Vec3::Zero()));
  index.remove(a);
  EXPECT_TRUE(index.empty());
  EXPECT_TRUE(index.runs().empty());
  const QuerySphere body{Vec3::Zero(), 0.1};
  EXPECT_FALSE(collide(index, std::span<const QuerySphere>(&body, 1)));
  EXPECT_TRUE(distance(index, std::span<const QuerySphere>(&body, 1)).bodies[0].beyond_cutoff);
  EXPECT_THROW(index.remove(a), InputError);
  EXPECT_THROW(index.add(SphereSet(0.03)), InputError);  // another radius
  EXPECT_THROW(index.add(SphereSet(kR)), InputError);    // no spheres
}

TEST(LiveIndex, PartsInAnotherFrameAreReRounded) {
  std::mt19937 rng(6);
  LiveIndex index(kR, Vec3(10.0, 0.0, 0.0));
  const SphereSet part = random_part(rng, Vec3::Zero());
  const PartId id = index.add(part);
  for (std::size_t k = 0; k < part.size(); ++k) {
    EXPECT_LT((index.center(live_sphere_id(id, k)) - part.center(k)).norm(), 1e-5);
  }
  const std::vector<Vec3> centres = reference_centres({{id, index.part_spheres(id)}});
  EXPECT_EQ(check_live(index, centres, live_bodies(rng, centres, 200)), "");
}

// ---- negative controls: the same check must catch broken updates ------------------------------

TEST(LiveIndexNegativeControl, SkippedInsertionIsCaught) {
  std::mt19937 rng(7);
  LiveIndex index(kR);
  std::map<PartId, SphereSet> reference;
  const SphereSet base = random_patch(rng, Vec3(-0.7, -0.7, 0.0), 40, 50, Vec3::Zero());
  reference.emplace(index.add(base), base);
  const SphereSet patch = random_patch(rng, Vec3(0.1, 0.2, 0.3), 10, 10, Vec3::Zero());
  reference.emplace(999, patch);  // in the reference, never added to the index
  const std::vector<Vec3> centres = reference_centres(reference);
  EXPECT_NE(check_live(index, centres, live_bodies(rng, centres, 200)), "");
}

TEST(LiveIndexNegativeControl, SkippedRemovalIsCaught) {
  std::mt19937 rng(8);
  LiveIndex index(kR);
  std::map<PartId, SphereSet> reference;
  const SphereSet base = random_patch(rng, Vec3(-0.7, -0.7, 0.0), 40, 50, Vec3::Zero());
  reference.emplace(index.add(base), base);
  const PartId kept = index.add(random_patch(rng, Vec3(0.1, 0.2, 0.3), 10, 10, Vec3::Zero()));
  EXPECT_TRUE(index.contains(kept));  // removed from the reference only
  const std::vector<Vec3> centres = reference_centres(reference);
  std::vector<QuerySphere> bodies;
  for (std::size_t k = 0; k < 100; ++k)
    bodies.push_back({index.center(live_sphere_id(kept, k)), 0.01});
  EXPECT_NE(check_live(index, centres, bodies), "");
}

// Burying spheres without making the grid cells that list them defer to the tree (what
// SphereIndex::bury does) leaves cells whose lists miss the nearest live centre: the brute-force
// check must see it, and must pass with the real bury.
TEST(LiveIndexNegativeControl, BuryWithoutGridDeferralIsCaught) {
  std::mt19937 rng(9);
  const SphereSet set = random_patch(rng, Vec3(-0.7, -0.7, 0.0), 60, 60, Vec3::Zero());
  const SphereIndex original(set);  // the same (deterministic) order as the two below
  SphereIndex broken(set), good(set);
  ASSERT_FALSE(good.grid().empty());
  // A removed object: every centre within 0.3 m of the patch's middle.
  Vec3 middle = Vec3::Zero();
  for (std::uint32_t i = 0; i < set.size(); ++i) middle += set.center(i) / double(set.size());
  std::vector<std::uint32_t> buried;
  for (std::uint32_t i = 0; i < set.size(); ++i) {
    if ((original.spheres().center(i) - middle).norm() < 0.3) buried.push_back(i);
  }
  for (const std::uint32_t i : buried) const_cast<SphereSet&>(broken.spheres()).bury(i);
  good.bury(buried);
  std::vector<Vec3> live;
  for (std::uint32_t i = 0; i < set.size(); ++i) {
    if (!good.spheres().buried(i)) live.push_back(good.spheres().center(i));
  }
  ASSERT_EQ(live.size(), set.size() - buried.size());
  int broken_misses = 0, good_misses = 0;
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (const std::uint32_t i : buried) {  // points next to each buried centre
    const QuerySphere q{original.spheres().center(i) + Vec3(u(rng), u(rng), u(rng)), 0.0};
    const double brute = testing::brute_live_clearance(live, kR, q);
    const auto one = std::span<const QuerySphere>(&q, 1);
    broken_misses += std::abs(distance(broken, one).bodies[0].clearance - brute) > 1e-6;
    good_misses += std::abs(distance(good, one).bodies[0].clearance - brute) > 1e-6;
  }
  EXPECT_EQ(good_misses, 0);
  EXPECT_GT(broken_misses, 0);
}

}  // namespace
}  // namespace sphereguard
