// The query kernels: collide and distance over a body list, the nearest centres of a point list,
// the collide step of a configuration block and the grid builder's tree search. Compiled once per
// instruction set (simd/kernels.hpp); the searches are the header kernels of spheres/ and query/.
#include <algorithm>

#include "query/point_queries.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard::internal::SPHEREGUARD_KERNELS_NS {

namespace {

// The query point p_W (m) in the index frame I as the float kernels take it: p_I = p_W - origin,
// the difference in double, then rounded to float.
void to_index_frame(const SphereIndex& index, const Vec3& p_W, float* p_I) {
  const Vec3 d = p_W - index.spheres().origin();
  p_I[0] = static_cast<float>(d.x());
  p_I[1] = static_cast<float>(d.y());
  p_I[2] = static_cast<float>(d.z());
}

}  // namespace

bool collide_bodies(const SphereIndex& index, std::span<const QuerySphere> bodies,
                    const CollideRequest& request) noexcept {
  if (index.empty()) return false;
  for (const QuerySphere& body : bodies) {
    double limit = body.radius + index.radius() + request.padding + request.contact_tolerance;
    if (limit <= 0.0) continue;
    // Widened by the float kernel's rounding bound, so that an exact (double) clearance below
    // padding always counts as contact, at any distance of the set from the world origin.
    limit += index.rounding_allowance(limit);
    float p[3];
    to_index_frame(index, body.center, p);
    if (!body.center.allFinite()) return true;  // no clearance can be shown: the safe side
    if (point_collides(index, p, static_cast<float>(limit), static_cast<float>(limit * limit)))
      return true;
  }
  return false;
}

double distance_bodies(const SphereIndex& index, std::span<const QuerySphere> bodies,
                       const DistanceRequest& request, std::span<SphereClearance> out) noexcept {
  const double R = index.radius();
  // In chunks of bodies: first every body's cell list (the lookups' loads overlap), then the
  // scans (each one's length known when it starts, so a mispredicted loop exit costs little), and
  // at the end every winner's clearance in double.
  constexpr std::size_t kChunk = 8;
  for (std::size_t start = 0; start < bodies.size(); start += kChunk) {
    const std::size_t m = std::min(kChunk, bodies.size() - start);
    float p[kChunk][3];
    GridCellList list[kChunk];  // the first m set below
    for (std::size_t k = 0; k < m; ++k) {
      to_index_frame(index, bodies[start + k].center, p[k]);
      list[k] = grid_cell_list(index.grid(), p[k]);
    }
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = start + k;
      const double limit = bodies[i].radius + R + request.cutoff;  // centre distance of the cutoff
      float best2 = static_cast<float>(limit * limit);
      std::int32_t witness = -1;
      // Bodies of one robot sit close together: the previous body's witness leaf gives a tight
      // starting bound for the tree (an upper bound by real centres, so the search stays exact).
      point_nearest(index, list[k], p[k], best2, witness, i > 0 ? out[i - 1].witness : -1);
      out[i].witness = witness;
    }
  }
  double minimum = request.cutoff;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    SphereClearance& c = out[i];
    c.beyond_cutoff = c.witness < 0;
    if (c.beyond_cutoff) {
      c.clearance = request.cutoff;
      continue;
    }
    // Recompute the winner in double so the reported value is not limited by float squares.
    const Vec3 e = index.spheres().center(static_cast<std::size_t>(c.witness));
    c.clearance = (bodies[i].center - e).norm() - bodies[i].radius - R;
    minimum = std::min(minimum, c.clearance);
  }
  return minimum;
}

void nearest_points(const SphereIndex& index, const float* p, std::size_t point_stride,
                    std::size_t axis_stride, std::size_t n, float* best2,
                    std::int32_t* witness) noexcept {
  std::int64_t seed = -1;
  for (std::size_t i = 0; i < n; ++i, p += point_stride) {
    const float q[3] = {p[0], p[axis_stride], p[2 * axis_stride]};
    point_nearest(index, q, best2[i], witness[i], seed);
    if (witness[i] >= 0) seed = witness[i];
  }
}

void tree_nearest(const SphereIndex& index, const float* p, float& best2, std::int32_t& witness,
                  std::int64_t seed) noexcept {
  if (seed >= 0) seed_from_leaf(index, static_cast<std::uint32_t>(seed), p, best2, witness);
  nearest_centre(index, p, best2, witness);
}

bool point_collides_at(const SphereIndex& index, const float* p, float limit,
                       float limit2) noexcept {
  return point_collides(index, p, limit, limit2);
}

// Lanes from which collide_lanes clears a slot's lanes by their floors in one step.
constexpr int kFloorStepLanes = 3;

void collide_lanes(const SphereIndex& index, const LaneGroups& g, const float* points,
                   std::size_t count, std::uint8_t* out) noexcept {
  const CandidateGrid& grid = index.grid();
  const unsigned lanes = (1u << count) - 1u;
  // Of the lanes `wanted` of a slot, those that their octant floors do not clear, all 8 in one step
  // (for a few lanes the one-point test, which checks the floor first, costs less); the one-point
  // test decides those.
  auto misses = [&](std::size_t slot, unsigned wanted) -> unsigned {
    if (!g.active[slot]) return 0;
    if (__builtin_popcount(wanted) < kFloorStepLanes) return wanted;
    const float* s = points + slot * 3 * kBlockWidth;
    return grid_floor_misses(grid, s, s + kBlockWidth, s + 2 * kBlockWidth, g.min_steps[slot],
                             wanted);
  };
  auto within = [&](std::size_t slot, unsigned lane) {
    const float* s = points + slot * 3 * kBlockWidth + lane;
    const float p[3] = {s[0], s[kBlockWidth], s[2 * kBlockWidth]};
    return point_collides(index, p, g.reach[slot], g.reach2[slot]);
  };
  unsigned hit = 0;
  for (std::size_t k = 0; k < g.count && hit != lanes; ++k) {
    // Lanes whose group bound is within reach; a bound out of reach clears every member (it holds
    // them).
    unsigned near = misses(g.slot[k], lanes & ~hit);
    for (unsigned m = near; m != 0; m &= m - 1) {
      const auto lane = static_cast<unsigned>(__builtin_ctz(m));
      if (!within(g.slot[k], lane)) near &= ~(1u << lane);
    }
    const std::uint32_t begin = g.first[k], end = g.first[k + 1];
    if (end - begin == 1) {
      hit |= near;  // an ungrouped sphere: the bound was the sphere itself
      continue;
    }
    for (std::uint32_t e = begin; e < end && near != 0; ++e) {
      for (unsigned m = misses(g.member[e], near); m != 0; m &= m - 1) {
        const auto lane = static_cast<unsigned>(__builtin_ctz(m));
        if (!within(g.member[e], lane)) continue;
        near &= ~(1u << lane);
        hit |= 1u << lane;
      }
    }
  }
  for (std::size_t lane = 0; lane < count; ++lane)
    out[lane] = static_cast<std::uint8_t>(hit >> lane & 1u);
}

}  // namespace sphereguard::internal::SPHEREGUARD_KERNELS_NS
