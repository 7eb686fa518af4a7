#pragma once
// Engine code: traversal of a SphereIndex for up to kLanes query bodies at once, eight float lanes
// wide (simd/float8.hpp). Tests check these kernels against brute force in double precision.
#include <cstdint>

#include "simd/float8.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard::internal {

constexpr int kLanes = 8;

/// Query bodies as lanes: centre (float, W) and a squared centre-distance limit per lane. Unused
/// lanes have limit2 < 0 so that nothing is ever within them.
struct Lanes {
  alignas(32) float x[kLanes];
  alignas(32) float y[kLanes];
  alignas(32) float z[kLanes];
  alignas(32) float limit2[kLanes];
};

#ifdef SPHEREGUARD_KERNEL_STATS
struct KernelStats {
  long leaves = 0, nodes = 0;
};
inline KernelStats& kernel_stats() {
  static KernelStats stats;
  return stats;
}
#endif

namespace detail {

using simd::Float8;

struct LaneCentres {
  Float8 x, y, z;
};

/// Squared distance from each lane's centre to the node's box of centres (0 inside).
inline Float8 box_distance2(const SphereIndex::Node& node, const LaneCentres& c) noexcept {
  using simd::broadcast;
  using simd::max;
  const Float8 zero = simd::zero();
  const Float8 dx = max(max(broadcast(node.lo[0]) - c.x, c.x - broadcast(node.hi[0])), zero);
  const Float8 dy = max(max(broadcast(node.lo[1]) - c.y, c.y - broadcast(node.hi[1])), zero);
  const Float8 dz = max(max(broadcast(node.lo[2]) - c.z, c.z - broadcast(node.hi[2])), zero);
  return dx * dx + dy * dy + dz * dz;
}

/// Squared distance from lane `l`'s centre to the node's box (scalar, for the seeding descent).
inline float box_distance2(const SphereIndex::Node& node, const Lanes& q, int l) noexcept {
  const float p[3] = {q.x[l], q.y[l], q.z[l]};
  float d2 = 0.0f;
  for (int k = 0; k < 3; ++k) {
    const float d = std::max(std::max(node.lo[k] - p[k], p[k] - node.hi[k]), 0.0f);
    d2 += d * d;
  }
  return d2;
}

/// Squared distances from every lane to environment centre j.
inline Float8 centre_distance2(const SphereSet& s, std::uint32_t j, const LaneCentres& c) noexcept {
  const Float8 dx = c.x - simd::broadcast(s.x()[j]);
  const Float8 dy = c.y - simd::broadcast(s.y()[j]);
  const Float8 dz = c.z - simd::broadcast(s.z()[j]);
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace detail

/// For each lane, the nearest centre with squared distance < limit2: on return limit2 holds that
/// squared distance and witness its index (witness unchanged, -1 on entry, when none is closer).
/// `active` lanes (the first ones) get a greedy descent first that tightens their limits.
inline void nearest_centres(const SphereIndex& index, Lanes& q, std::int32_t* witness,
                            int active) noexcept {
  const auto& nodes = index.nodes();
  if (nodes.empty()) return;
  const SphereSet& spheres = index.spheres();
  const detail::LaneCentres c{simd::load(q.x), simd::load(q.y), simd::load(q.z)};
  simd::Float8 limit = simd::load(q.limit2);
  simd::Int8 best = simd::load_int(witness);
  auto scan_leaf = [&](const SphereIndex::Node& node) {
#ifdef SPHEREGUARD_KERNEL_STATS
    ++kernel_stats().leaves;
#endif
    // Two independent running minima (even and odd spheres) halve the dependency chain.
    simd::Float8 limit_odd = limit;
    simd::Int8 best_odd = best;
    const std::uint32_t end = node.first + node.count;
    std::uint32_t j = node.first;
    for (; j + 1 < end; j += 2) {
      const simd::Float8 d0 = detail::centre_distance2(spheres, j, c);
      const simd::Float8 d1 = detail::centre_distance2(spheres, j + 1, c);
      best = simd::select_less(d0, limit, simd::broadcast_int(static_cast<std::int32_t>(j)), best);
      limit = simd::select_less(d0, limit, d0, limit);
      best_odd = simd::select_less(d1, limit_odd,
                                   simd::broadcast_int(static_cast<std::int32_t>(j + 1)), best_odd);
      limit_odd = simd::select_less(d1, limit_odd, d1, limit_odd);
    }
    if (j < end) {
      const simd::Float8 d0 = detail::centre_distance2(spheres, j, c);
      best = simd::select_less(d0, limit, simd::broadcast_int(static_cast<std::int32_t>(j)), best);
      limit = simd::select_less(d0, limit, d0, limit);
    }
    best = simd::select_less(limit_odd, limit, best_odd, best);
    limit = simd::select_less(limit_odd, limit, limit_odd, limit);
  };
  // Seed: follow each lane down to the leaf whose box is nearest at every level. The traversal
  // below skips these leaves.
  std::uint32_t seeded[kLanes];
  int seeds = 0;
  auto is_seeded = [&](std::uint32_t leaf) {
    for (int i = 0; i < seeds; ++i) {
      if (seeded[i] == leaf) return true;
    }
    return false;
  };
  for (int l = 0; l < active; ++l) {
    std::uint32_t current = 0;
    while (nodes[current].count == 0) {
      const std::uint32_t left = current + 1, right = nodes[current].first;
      current = detail::box_distance2(nodes[left], q, l) <= detail::box_distance2(nodes[right], q, l)
                    ? left
                    : right;
    }
    if (is_seeded(current)) continue;
    scan_leaf(nodes[current]);
    seeded[seeds++] = current;
  }
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t current = stack[--top];
    const SphereIndex::Node& node = nodes[current];
#ifdef SPHEREGUARD_KERNEL_STATS
    ++kernel_stats().nodes;
#endif
    if (simd::less_mask(detail::box_distance2(node, c), limit) == 0) continue;
    if (node.count > 0) {
      if (!is_seeded(current)) scan_leaf(node);
    } else {
      stack[top++] = node.first;
      stack[top++] = current + 1;
    }
  }
  simd::store(q.limit2, limit);
  simd::store_int(witness, best);
}

/// True when some lane has a centre with squared distance < limit2.
inline bool any_within(const SphereIndex& index, const Lanes& q) noexcept {
  const auto& nodes = index.nodes();
  if (nodes.empty()) return false;
  const SphereSet& spheres = index.spheres();
  const detail::LaneCentres c{simd::load(q.x), simd::load(q.y), simd::load(q.z)};
  const simd::Float8 limit = simd::load(q.limit2);
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t current = stack[--top];
    const SphereIndex::Node& node = nodes[current];
    if (simd::less_mask(detail::box_distance2(node, c), limit) == 0) continue;
    if (node.count > 0) {
      for (std::uint32_t j = node.first; j < node.first + node.count; ++j) {
        if (simd::less_mask(detail::centre_distance2(spheres, j, c), limit) != 0) return true;
      }
    } else {
      stack[top++] = node.first;
      stack[top++] = current + 1;
    }
  }
  return false;
}

}  // namespace sphereguard::internal
