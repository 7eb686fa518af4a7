#pragma once
// Engine code: nearest-centre and any-centre-within searches of one query point in a SphereIndex's
// tree. A node's 8 child boxes are tested in one SIMD step (simd/float8.hpp); the nearest search
// visits children nearest first and skips any whose box is farther than the best centre found so
// far. Points and centres are in the sphere set's index frame I (float offsets from its origin).
// Tests check these kernels against brute force in double precision.
#include <algorithm>
#include <cstdint>

#include "simd/float8.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard::internal {
inline namespace SPHEREGUARD_ISA_NS {  // one copy per instruction set (simd/isa.hpp)

namespace detail {

using simd::Float8;

struct Point8 {
  Float8 x, y, z;
};

inline Point8 broadcast_point(const float* p) {
  return {simd::broadcast(p[0]), simd::broadcast(p[1]), simd::broadcast(p[2])};
}

/// Squared distance from the point to each child box of the node (0 inside, huge for no child).
inline Float8 child_distance2(const SphereIndex::Node& node, const Point8& p) noexcept {
  using simd::load;
  using simd::max;
  const Float8 zero = simd::zero();
  const Float8 dx = max(max(load(node.lo_x) - p.x, p.x - load(node.hi_x)), zero);
  const Float8 dy = max(max(load(node.lo_y) - p.y, p.y - load(node.hi_y)), zero);
  const Float8 dz = max(max(load(node.lo_z) - p.z, p.z - load(node.hi_z)), zero);
  return dx * dx + dy * dy + dz * dz;
}

/// Squared distances from the point to the 8 centres starting at sphere j.
inline Float8 centre_distance2(const SphereSet& s, std::uint32_t j, const Point8& p) noexcept {
  const Float8 dx = simd::loadu(s.x() + j) - p.x;
  const Float8 dy = simd::loadu(s.y() + j) - p.y;
  const Float8 dz = simd::loadu(s.z() + j) - p.z;
  return dx * dx + dy * dy + dz * dz;
}

inline float scalar_distance2(const SphereSet& s, std::uint32_t j, const float* p) noexcept {
  const float dx = s.x()[j] - p[0], dy = s.y()[j] - p[1], dz = s.z()[j] - p[2];
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace detail

/// Scans leaf `leaf` for a centre nearer than best2 (updating best2 and witness).
inline void scan_leaf_nearest(const SphereIndex& index, std::uint32_t leaf, const detail::Point8& q,
                              const float* p, float& best2, std::int32_t& witness) noexcept {
  const SphereSet& spheres = index.spheres();
  const std::uint32_t first = index.leaf_first(leaf), end = index.leaf_end(leaf);
  if (end - first == SphereIndex::kLeafSize) {
    const simd::Float8 a = detail::centre_distance2(spheres, first, q);
    const simd::Float8 b = detail::centre_distance2(spheres, first + 8, q);
    const simd::Float8 m = simd::hmin(simd::min(a, b));
    const float nearest = simd::first(m);
    if (nearest < best2) {
      const int in_a = simd::equal_mask(a, m);
      witness = static_cast<std::int32_t>(
          in_a != 0 ? first + __builtin_ctz(static_cast<unsigned>(in_a))
                    : first + 8 + __builtin_ctz(static_cast<unsigned>(simd::equal_mask(b, m))));
      best2 = nearest;
    }
    return;
  }
  for (std::uint32_t j = first; j < end; ++j) {
    const float dj = detail::scalar_distance2(spheres, j, p);
    if (dj < best2) {
      best2 = dj;
      witness = static_cast<std::int32_t>(j);
    }
  }
}

/// Scans the leaf that holds sphere `sphere` (a cheap upper bound before a search).
inline void seed_from_leaf(const SphereIndex& index, std::uint32_t sphere, const float* p,
                           float& best2, std::int32_t& witness) noexcept {
  scan_leaf_nearest(index, sphere / SphereIndex::kLeafSize, detail::broadcast_point(p), p, best2,
                    witness);
}

/// The nearest centre to p with squared distance < best2: on return best2 holds its squared
/// distance and witness its index (both unchanged when none is closer). Descends into the nearest
/// child at every node and keeps the other candidates on a stack with their box distances.
inline void nearest_centre(const SphereIndex& index, const float* p, float& best2,
                           std::int32_t& witness) noexcept {
  const auto& nodes = index.nodes();
  if (nodes.empty()) return;
  const detail::Point8 q = detail::broadcast_point(p);
  struct Entry {
    std::int32_t child;  // >= 0 node, < 0 leaf
    float d2;
  };
  Entry stack[128];  // depth <= 10 for any 32-bit size, at most 7 entries left per level
  int top = 0;
  alignas(32) float d2[SphereIndex::kWidth];
  std::int32_t current = 0;
  for (;;) {
    if (current < 0) {
      scan_leaf_nearest(index, static_cast<std::uint32_t>(-(current + 1)), q, p, best2, witness);
    } else {
      const SphereIndex::Node& node = nodes[static_cast<std::size_t>(current)];
      const simd::Float8 dist = detail::child_distance2(node, q);
      unsigned mask = static_cast<unsigned>(simd::less_mask(dist, simd::broadcast(best2)));
      if (mask != 0) {
        // Go on with the nearest child; remember the others.
        const simd::Float8 nearest = simd::hmin(dist);
        const int k_near =
            __builtin_ctz(static_cast<unsigned>(simd::equal_mask(dist, nearest)) & mask);
        simd::store(d2, dist);
        mask &= ~(1u << k_near);
        while (mask != 0) {
          const int k = __builtin_ctz(mask);
          mask &= mask - 1;
          stack[top++] = {node.child[k], d2[k]};
        }
        current = node.child[k_near];
        continue;
      }
    }
    // Next: the most recently remembered candidate still nearer than the best centre.
    while (top > 0 && stack[top - 1].d2 >= best2) --top;
    if (top == 0) return;
    current = stack[--top].child;
  }
}

/// True when some centre has squared distance < limit2 from p.
inline bool any_centre_within(const SphereIndex& index, const float* p, float limit2) noexcept {
  const auto& nodes = index.nodes();
  if (nodes.empty()) return false;
  const SphereSet& spheres = index.spheres();
  const detail::Point8 q = detail::broadcast_point(p);
  const simd::Float8 limit = simd::broadcast(limit2);
  std::int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const SphereIndex::Node& node = nodes[static_cast<std::size_t>(stack[--top])];
    unsigned mask = static_cast<unsigned>(simd::less_mask(detail::child_distance2(node, q), limit));
    while (mask != 0) {
      const int k = __builtin_ctz(mask);
      mask &= mask - 1;
      const std::int32_t child = node.child[k];
      if (child >= 0) {
        stack[top++] = child;
        continue;
      }
      const auto leaf = static_cast<std::uint32_t>(-(child + 1));
      const std::uint32_t first = index.leaf_first(leaf), end = index.leaf_end(leaf);
      if (end - first == SphereIndex::kLeafSize) {
        const simd::Float8 m = simd::min(detail::centre_distance2(spheres, first, q),
                                         detail::centre_distance2(spheres, first + 8, q));
        if (simd::less_mask(m, limit) != 0) return true;
      } else {
        for (std::uint32_t j = first; j < end; ++j) {
          if (detail::scalar_distance2(spheres, j, p) < limit2) return true;
        }
      }
    }
  }
  return false;
}

}  // namespace SPHEREGUARD_ISA_NS
}  // namespace sphereguard::internal
