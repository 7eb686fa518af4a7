// collide, which the candidate grid answers near the set, against brute force on randomized scenes:
// random rotations, offsets (far from the world origin too, stored about a nearby origin X_WI or
// about the world origin), set radii, body radii and paddings; and against the tree alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "query/unchecked_queries.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/query/queries.hpp"
#include "spheres/grid_search.hpp"
#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

using testing::brute_clearance;

// Bodies of random radius (a quarter of them points): half at contact distance +- `spread` from a
// random sphere, half anywhere in the set's bounds grown by 1 m (beyond the grid's 0.6 m margin
// too).
std::vector<QuerySphere> scene_bodies(const SphereSet& set, std::mt19937& rng, std::size_t n,
                                      double spread) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (std::size_t j = 0; j < set.size(); ++j) {
    lo = lo.cwiseMin(set.center(j));
    hi = hi.cwiseMax(set.center(j));
  }
  std::uniform_int_distribution<std::size_t> pick(0, set.size() - 1);
  std::uniform_real_distribution<double> delta(-spread, spread), radius(0.0, 0.2), u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<QuerySphere> bodies(n);
  for (std::size_t i = 0; i < n; ++i) {
    QuerySphere& b = bodies[i];
    b.radius = rng() % 4 == 0 ? 0.0 : radius(rng);
    if (i % 2 == 0) {
      const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
      b.center = set.center(pick(rng)) + (b.radius + set.radius() + delta(rng)) * dir;
    } else {
      for (int a = 0; a < 3; ++a) b.center[a] = lo[a] - 1.0 + u(rng) * (hi[a] - lo[a] + 2.0);
    }
  }
  return bodies;
}

// How the grid treats one body: -1 not answered (tree), 0 floor says free, 1 contact in the scan,
// 2 free after the scan; `reach` is collide's contact distance, allowance included.
int grid_path(const SphereIndex& index, const QuerySphere& b, const CollideRequest& request,
              double& reach) {
  reach = b.radius + index.radius() + request.padding + request.contact_tolerance;
  reach += index.rounding_allowance(reach);
  const Vec3 d = b.center - index.spheres().origin();
  const float p[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                      static_cast<float>(d.z())};
  const CandidateGrid& grid = index.grid();
  unsigned octant = 0;
  const std::int64_t c = grid.cell_of(p, octant);
  if (c < 0) return grid.outside_floor() >= static_cast<float>(reach) ? 0 : -1;
  if (grid.clearance_floor(c, octant) >= static_cast<float>(reach)) return 0;
  const int near = internal::grid_any_centre_within(index, p, static_cast<float>(reach),
                                                    static_cast<float>(reach * reach));
  return near < 0 ? -1 : near == 1 ? 1 : 2;
}

struct Tally {
  int paths[4] = {0, 0, 0, 0};  // tree, floor, scan contact, scan free
  int hits = 0, misses = 0;
};

// Single bodies and 5-body configurations: collide must say contact whenever an exact clearance is
// below the padding and free once every clearance exceeds padding + tolerance + 2 allowances; the
// grid-backed answer must equal the tree's (index without grid) outside that band.
void expect_exact(const SphereIndex& index, const SphereIndex& tree, std::mt19937& rng,
                  Tally& tally) {
  const SphereSet& s = index.spheres();
  // The largest padding takes some bodies outside the grid beyond its outside floor (the tree).
  for (const double padding : {0.0, 0.004, 0.03, 0.7}) {
    const CollideRequest request{padding};
    const std::vector<QuerySphere> bodies = scene_bodies(s, rng, 2000, 0.02);
    std::vector<double> clearance(bodies.size());
    double band = 0.0;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      clearance[i] = brute_clearance(s, bodies[i]);
      double reach = 0.0;
      ++tally.paths[grid_path(index, bodies[i], request, reach) + 1];
      band = std::max(band, request.contact_tolerance + 2.0 * index.rounding_allowance(reach));
    }
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const std::span<const QuerySphere> one(&bodies[i], 1);
      const bool hit = collide(index, one, request);
      const double c = clearance[i];
      if (c < padding) {
        EXPECT_TRUE(hit) << "body " << i << " clearance " << c << " padding " << padding;
        ++tally.hits;
      } else if (c > padding + band) {
        EXPECT_FALSE(hit) << "body " << i << " clearance " << c << " padding " << padding;
        ++tally.misses;
      }
      if (c < padding - 1e-7 || c > padding + band) {
        EXPECT_EQ(hit, collide(tree, one, request)) << "body " << i << " clearance " << c;
      }
    }
    for (std::size_t first = 0; first + 5 <= bodies.size(); first += 5) {
      const std::span<const QuerySphere> config(bodies.data() + first, 5);
      const double c =
          *std::min_element(clearance.begin() + static_cast<std::ptrdiff_t>(first),
                            clearance.begin() + static_cast<std::ptrdiff_t>(first + 5));
      const bool hit = collide(index, config, request);
      if (c < padding) {
        EXPECT_TRUE(hit) << "configuration " << first / 5 << " clearance " << c;
      }
      if (c > padding + band) {
        EXPECT_FALSE(hit) << "configuration " << first / 5;
      }
    }
  }
}

TEST(GridCollide, RandomScenesMatchBruteForceAndTheTree) {
  std::mt19937 rng(1501);
  GridOptions no_grid;
  no_grid.enabled = false;
  Tally tally;
  for (int scene = 0; scene < 4; ++scene) {
    SCOPED_TRACE(scene);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    const Vec3 offset(u(rng), u(rng), u(rng));
    const SphereSet set = testing::turned_plane_set(
        rng, 1500 + 1000 * static_cast<std::size_t>(scene), offset, Vec3::Zero());
    const SphereIndex index(set), tree(set, no_grid);
    ASSERT_FALSE(index.grid().empty());
    expect_exact(index, tree, rng, tally);
  }
  // Not vacuous: both sides of the padding, and every path of the grid search, are exercised.
  EXPECT_GT(tally.hits, 2000);
  EXPECT_GT(tally.misses, 2000);
  for (int k = 0; k < 4; ++k) EXPECT_GT(tally.paths[k], 100) << "path " << k;
}

TEST(GridCollide, FarFromTheOriginMatchesBruteForceAndTheTree) {
  // Georeferenced (UTM) and 1e5 m scenes stored about a nearby origin X_WI (the grid then works in
  // small local coordinates), and one stored about the world origin (coarse float steps: the floors
  // shrink by the lookup's rounding and the scan decides).
  std::mt19937 rng(1502);
  GridOptions no_grid;
  no_grid.enabled = false;
  struct Case {
    Vec3 at;
    bool near_origin;
  };
  for (const Case& k : {Case{Vec3(512345.6, 6012345.7, 45.2), true},
                        Case{Vec3(1e5, -2e5, 30.0), true}, Case{Vec3(1e5, 1e5, 0.0), false}}) {
    SCOPED_TRACE(::testing::Message() << k.at.transpose() << (k.near_origin ? " near" : " zero"));
    const Vec3 origin = k.near_origin ? Vec3(k.at.array().round()) : Vec3::Zero();
    const SphereSet set = testing::turned_plane_set(rng, 3000, k.at, origin);
    const SphereIndex index(set), tree(set, no_grid);
    ASSERT_FALSE(index.grid().empty());
    Tally tally;
    expect_exact(index, tree, rng, tally);
    EXPECT_GT(tally.hits, 1000);
    EXPECT_GT(tally.misses, 1000);
    EXPECT_GT(tally.paths[2], 100);  // contacts found by the grid's scan
    if (k.near_origin) {
      EXPECT_GT(tally.paths[1], 100);  // free by the clearance floor
    }
  }
}

TEST(GridCollide, TooHighFloorsOrAShortScanWouldBeCaught) {
  // Negative controls: on the bodies the tests above use, a clearance floor half a cell too high,
  // or a scan of only the cell's first block, would say free for bodies that overlap the set.
  std::mt19937 rng(1503);
  const SphereIndex index(testing::turned_plane_set(rng, 3000, Vec3(0.5, -1.0, 2.0), Vec3::Zero()));
  const CandidateGrid& grid = index.grid();
  const SphereSet& s = index.spheres();
  int high_floor_misses = 0, short_scan_misses = 0;
  for (const QuerySphere& b : scene_bodies(s, rng, 4000, 0.02)) {
    if (brute_clearance(s, b) >= 0.0) continue;
    double reach = 0.0;
    const int path = grid_path(index, b, {}, reach);
    ASSERT_NE(path, 0) << "the real floor says free for an overlapping body";
    if (path < 0) continue;
    const Vec3 d = b.center - s.origin();
    const float p[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                        static_cast<float>(d.z())};
    unsigned octant = 0;
    const std::int64_t c = grid.cell_of(p, octant);
    high_floor_misses += grid.clearance_floor(c, octant) + 0.5 * grid.cell_size() >= reach;
    const std::uint32_t first = (grid.cell(c).base + grid.entries()[grid.cell(c).first]) * 8;
    bool found = false;
    for (std::uint32_t j = first; j < std::min<std::uint32_t>(first + 8, s.size()); ++j)
      found = found || (s.center(j) - b.center).norm() < reach;
    short_scan_misses += !found;
  }
  EXPECT_GT(high_floor_misses, 20);
  EXPECT_GT(short_scan_misses, 20);
}

// Adversarial points for the octant floors: per sampled octant of a cell, the point of its box
// nearest to the set (the clamp of the nearest centre onto the box), moved by fractions of a float
// step along the axes where that centre lies beyond the box, so that some of the points lie just
// outside the box and the lookup's rounding still maps them into it. Every point that the lookup
// maps to the octant must keep the octant's floor at most its exact (double) distance to the
// nearest centre, and a body reaching just past that centre must collide.
struct FloorProbe {
  int checked = 0;  // points the lookup mapped to their octant
  int tight =
      0;  // of those with a floor above 0, within one floor unit of it (a unit higher fails)
  int outside_box = 0;  // of those, lying outside the octant's box in double
};

void probe_floors_at_nearest_points(const SphereIndex& index, std::mt19937& rng, int cells,
                                    FloorProbe& probe) {
  const CandidateGrid& grid = index.grid();
  const SphereSet& s = index.spheres();
  const Vec3 origin = s.origin();
  std::vector<Vec3> local(s.size());  // centres in frame I, double
  for (std::size_t j = 0; j < s.size(); ++j) local[j] = s.center(j) - origin;
  const double cell = grid.cell_size(), half = 0.5 * cell;
  std::uniform_int_distribution<std::size_t> pick(0, grid.cell_count() - 1);
  auto nearest = [&](const Vec3& c_W) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < s.size(); ++j) best = std::min(best, (c_W - s.center(j)).norm());
    return best;
  };
  for (int k = 0; k < cells; ++k) {
    const auto c = static_cast<std::int64_t>(pick(rng));
    const std::int64_t* dims = grid.dims();
    const std::int64_t ix = c % dims[0], iy = c / dims[0] % dims[1], iz = c / (dims[0] * dims[1]);
    const std::int64_t at[3] = {ix, iy, iz};
    for (unsigned octant = 0; octant < 8; ++octant) {
      Vec3 lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[a] = static_cast<double>(grid.origin()[a]) +
                (static_cast<double>(at[a]) + 0.5 * (octant >> a & 1u)) * cell;
        hi[a] = lo[a] + half;
      }
      std::size_t best_j = 0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < local.size(); ++j) {
        const double d = (local[j] - local[j].cwiseMax(lo).cwiseMin(hi)).norm();
        if (d < best) {
          best = d;
          best_j = j;
        }
      }
      const Vec3 e = local[best_j], q = e.cwiseMax(lo).cwiseMin(hi);
      // Per axis the moves: along the axes where e lies beyond the box, fractions of q's float
      // step.
      std::vector<double> moves[3];
      for (int a = 0; a < 3; ++a) {
        moves[a] = {0.0};
        if (e[a] >= lo[a] && e[a] <= hi[a]) continue;
        const auto f = static_cast<float>(q[a]);
        const double ulp =
            std::max(1e-12, static_cast<double>(std::nextafter(std::abs(f), INFINITY)) -
                                std::abs(static_cast<double>(f)));
        for (const double m : {-1.5, -0.49, 0.49, 1.5}) moves[a].push_back(m * ulp);
      }
      const float floor = grid.clearance_floor(c, octant);
      for (const double mx : moves[0]) {
        for (const double my : moves[1]) {
          for (const double mz : moves[2]) {
            const Vec3 c_W = origin + q + Vec3(mx, my, mz);
            const Vec3 d = c_W - origin;
            const float p[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                                static_cast<float>(d.z())};
            unsigned o = 0;
            if (grid.cell_of(p, o) != c || o != octant) continue;
            const double dist = nearest(c_W);
            ++probe.checked;
            probe.tight += floor > 0.0f && static_cast<double>(floor) + grid.floor_unit() > dist;
            probe.outside_box += (d.array() < lo.array()).any() || (d.array() >= hi.array()).any();
            EXPECT_LE(static_cast<double>(floor), dist + 1e-12)
                << "cell " << c << " octant " << octant << " at " << c_W.transpose();
            // Reaching 1 nm past the nearest centre: the clearance is below 0, so contact.
            const QuerySphere body{c_W, std::max(0.0, dist - s.radius() + 1e-9)};
            EXPECT_TRUE(collide(index, std::span(&body, 1)))
                << "cell " << c << " octant " << octant << " floor " << floor << " distance "
                << dist;
          }
        }
      }
    }
  }
}

TEST(GridCollide, FloorsHoldAtTheirOctantsNearestPoints) {
  // Near the origin, georeferenced about a nearby origin, and 1e5 m out about the world origin
  // (coarse float steps: points outside a box map into it, and the floors' slack binds). Near the
  // origin a floor one unit higher would be wrong at the `tight` points: the probe is that close.
  std::mt19937 rng(1506);
  struct Case {
    Vec3 at, origin;
  };
  for (const Case& k : {Case{Vec3(0.4, -0.7, 1.1), Vec3::Zero()},
                        Case{Vec3(512345.6, 6012345.7, 45.2), Vec3(512346.0, 6012346.0, 45.0)},
                        Case{Vec3(1e5, 1e5, 0.0), Vec3::Zero()}}) {
    SCOPED_TRACE(::testing::Message() << k.at.transpose());
    const SphereIndex index(testing::turned_plane_set(rng, 2500, k.at, k.origin));
    ASSERT_FALSE(index.grid().empty());
    FloorProbe probe;
    probe_floors_at_nearest_points(index, rng, 120, probe);
    EXPECT_GT(probe.checked, 1500);
    if (k.origin.isZero() && k.at.norm() > 1e4) {
      EXPECT_GT(probe.outside_box, 1000);  // the rounding case (the floors' slack binds)
    } else {
      EXPECT_GT(probe.tight, 1000);
    }
  }
}

TEST(GridCollide, UncheckedCollideCountsNonFiniteCentresAsContact) {
  // The library's own loops skip the entry checks; a centre that is not finite still never reads as
  // free. The public collide rejects it.
  std::mt19937 rng(1504);
  const SphereIndex index(testing::random_plane_set(rng, 2000, 0.02));
  for (const double bad : {NAN, INFINITY, -INFINITY}) {
    const QuerySphere body{Vec3(0.1, bad, 0.2), 0.05};
    EXPECT_TRUE(internal::collide_unchecked(index, std::span(&body, 1), {}));
    EXPECT_THROW(collide(index, std::span(&body, 1)), InputError);
  }
  const QuerySphere far{Vec3(50.0, 0.0, 0.0), 0.05};
  EXPECT_FALSE(internal::collide_unchecked(index, std::span(&far, 1), {}));
}

TEST(GridCollide, TheEntryCheckNamesTheBadBodyAmongGoodOnes) {
  // The one-pass check at the public entry finds a bad value in any body and any field; the error
  // names that body. A radius of -0 is a point, as before.
  std::mt19937 rng(1505);
  const SphereIndex index(testing::random_plane_set(rng, 500, 0.02));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<QuerySphere> bodies(5, QuerySphere{Vec3(5.0, 5.0, 5.0), 0.1});
  for (int field = 0; field < 4; ++field) {
    for (const double bad : {nan, inf, -inf, -0.5}) {
      if (field < 3 && bad == -0.5) continue;  // a negative coordinate is fine
      std::vector<QuerySphere> b = bodies;
      if (field < 3) {
        b[3].center[field] = bad;
      } else {
        b[3].radius = bad;
      }
      try {
        collide(index, b);
        ADD_FAILURE() << "no InputError, field " << field << " value " << bad;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("query body 3"), std::string::npos) << e.what();
      }
      EXPECT_THROW(distance(index, b), InputError);
    }
  }
  bodies[2].radius = -0.0;
  EXPECT_FALSE(collide(index, bodies));
}

}  // namespace
}  // namespace sphereguard
