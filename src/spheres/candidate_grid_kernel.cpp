// The SIMD kernels of the candidate grid builder: the tree walk that collects a cell's blocks
// (dominance tests of child boxes and of 8-sphere blocks) and the octant floors' nearest squared
// distances. Uses only simd/float8.hpp (no intrinsics); compiled once per instruction set
// (simd/kernels.hpp), every copy computing the same floats (no contraction into FMA), so that the
// grid is the same for every instruction set.
#include <algorithm>
#include <limits>

#include "simd/float8.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "spheres/bvh_search.hpp"
#include "spheres/grid_box.hpp"

namespace sphereguard::internal::SPHEREGUARD_KERNELS_NS {

namespace {

using simd::Float8;

// A box's dominators relative to its centre m and their terms of the sphere test:
// |c - m|^2 (1 + relative slack) + absolute slack; room for a box's 9 and one more (a sub-cell's
// middle, found by the walk).
struct Thresholds {
  int n = 0;
  float dom[10][3];
  float c[10];
};

Thresholds thresholds_of(const GridBox& box) {
  Thresholds out;
  for (int t = 0; t < box.dominators; ++t) {
    for (int a = 0; a < 3; ++a) out.dom[t][a] = box.dom[t][a];
    out.c[t] = box.dom2[t] * (1.0f + kDominanceRelativeSlack) + kDominanceAbsoluteSlack;
  }
  out.n = box.dominators;
  return out;
}

// Adds centre p (frame I) to the dominators `th` of `box`, unless it is one of them already.
void add_dominator(const GridBox& box, const float* p, Thresholds& th) {
  float d[3];
  for (int a = 0; a < 3; ++a) d[a] = p[a] - box.centre[a];
  for (int t = 0; t < th.n; ++t) {
    if (th.dom[t][0] == d[0] && th.dom[t][1] == d[1] && th.dom[t][2] == d[2]) return;
  }
  const float d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  for (int a = 0; a < 3; ++a) th.dom[th.n][a] = d[a];
  th.c[th.n++] = d2 * (1.0f + kDominanceRelativeSlack) + kDominanceAbsoluteSlack;
}

// Of `lanes`, those (spheres at x, y, z; l = x - the box's centre) that some dominator c of `th`
// beats everywhere in the box (all of them once found: the remaining dominators are not tried). |x
// - l|^2 - |x - c|^2 = 2 x.(c - l) + |l|^2 - |c|^2 is affine in x; its minimum over the cube
// [-e, e]^3 is |l|^2 - |c|^2 - 2 e |c - l|_1, so l is beaten when that exceeds the slack, relative
// to |l|^2 + |c|^2: 2 e |c - l|_1 + |c|^2 (1 + s) + s_abs < |l|^2 (1 - s).
unsigned dominated_spheres(const GridBox& box, const Thresholds& th, Float8 x, Float8 y, Float8 z,
                           unsigned lanes) {
  const Float8 lx = x - simd::broadcast(box.centre[0]), ly = y - simd::broadcast(box.centre[1]),
               lz = z - simd::broadcast(box.centre[2]);
  const Float8 l2 = (lx * lx + ly * ly + lz * lz) * simd::broadcast(1.0f - kDominanceRelativeSlack);
  const Float8 two_e = simd::broadcast(2.0f * box.half);
  unsigned excluded = 0;
  for (int t = 0; t < th.n; ++t) {
    const Float8 cx = simd::broadcast(th.dom[t][0]), cy = simd::broadcast(th.dom[t][1]),
                 cz = simd::broadcast(th.dom[t][2]);
    const Float8 l1 = simd::abs(cx - lx) + simd::abs(cy - ly) + simd::abs(cz - lz);
    excluded |= static_cast<unsigned>(simd::less_mask(two_e * l1 + simd::broadcast(th.c[t]), l2));
    if ((excluded & lanes) == lanes) break;
  }
  return excluded & lanes;
}

// Lanes (child boxes) whose squared distances d2[k] to every corner k exceed the limits of one
// dominator: points of the box are all strictly nearer to that dominator. A dominator stops being
// tried at the first corner where it beats no lane; the dominators, once all lanes are beaten.
unsigned dominated_lanes(const GridBox& box, const Float8 (&d2)[8]) {
  unsigned excluded = 0;
  for (int t = 0; t < box.dominators; ++t) {
    unsigned dominated = 0xffu;
    for (int k = 0; k < 8; ++k) {
      // dominated at corner k: d2 > limit (false for NaN, which keeps the lane)
      dominated &= static_cast<unsigned>(simd::less_mask(simd::broadcast(box.limit2[t][k]), d2[k]));
      if (dominated == 0) break;
    }
    excluded |= dominated;
    if (excluded == 0xffu) break;
  }
  return excluded;
}

// The 8 lanes of block `first` along one axis; the set's short last block (`valid` < 8 spheres)
// repeats its last centre.
Float8 block_axis(const float* axis, std::uint32_t first, std::uint32_t valid) {
  if (valid == CandidateGrid::kBlock) return simd::loadu(axis + first);
  alignas(32) float v[8];
  for (std::uint32_t l = 0; l < 8; ++l) v[l] = axis[first + std::min(l, valid - 1)];
  return simd::load(v);
}

}  // namespace

std::size_t grid_cell_blocks(const SphereIndex& index, const GridBox& whole, const GridBox* subs,
                             std::uint32_t* blocks, std::size_t capacity) noexcept {
  const auto& nodes = index.nodes();
  const SphereSet& s = index.spheres();
  const auto n = static_cast<std::uint32_t>(s.size());
  const float* axes[3] = {s.x(), s.y(), s.z()};
  const auto lanes_of = [&](std::uint32_t first, Float8(&l)[3]) {
    const std::uint32_t valid = std::min<std::uint32_t>(CandidateGrid::kBlock, n - first);
    for (int a = 0; a < 3; ++a) l[a] = block_axis(axes[a], first, valid);
    return (1u << valid) - 1u;
  };
  // 1. The walk: the blocks that `whole` keeps, into `blocks`.
  detail::Point8 corner[8];
  for (int c = 0; c < 8; ++c) corner[c] = detail::broadcast_point(whole.corner_xyz[c]);
  const Thresholds whole_th = thresholds_of(whole);
  std::size_t found = 0;
  std::int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const SphereIndex::Node& node = nodes[static_cast<std::size_t>(stack[--top])];
    Float8 d2[8];
    for (int c = 0; c < 8; ++c) d2[c] = detail::child_distance2(node, corner[c]);
    unsigned keep = ~dominated_lanes(whole, d2) & 0xffu;
    while (keep != 0) {
      const int slot = __builtin_ctz(keep);
      keep &= keep - 1;
      const std::int32_t child = node.child[slot];
      if (child == SphereIndex::kNoChild) continue;
      if (child >= 0) {
        stack[top++] = child;
        continue;
      }
      const auto leaf = static_cast<std::uint32_t>(-(child + 1));
      // The leaf's spheres [leaf_first, leaf_end), the end computed here (not a call a leaf).
      const std::uint32_t leaf_first = index.leaf_first(leaf);
      const std::uint32_t leaf_end = std::min(leaf_first + SphereIndex::kLeafSize, n);
      for (std::uint32_t first = leaf_first; first < leaf_end; first += CandidateGrid::kBlock) {
        Float8 l[3];
        const unsigned lanes = lanes_of(first, l);
        if (dominated_spheres(whole, whole_th, l[0], l[1], l[2], lanes) == lanes) continue;
        if (found < capacity) blocks[found] = first / CandidateGrid::kBlock;
        ++found;
      }
    }
  }
  if (found > capacity || found == 0) return found;
  // 2. Each sub-cell's middle: its nearest centre among those blocks (they hold the nearest centre
  // of every point of the cell), the first in walk and lane order at the smallest distance.
  Float8 mid[8][3];
  Float8 best[8];
  for (int k = 0; k < 8; ++k) {
    for (int a = 0; a < 3; ++a) mid[k][a] = simd::broadcast(subs[k].centre[a]);
    best[k] = simd::broadcast(std::numeric_limits<float>::infinity());
  }
  const auto distance2 = [&](const Float8(&l)[3], int k) {
    const Float8 dx = l[0] - mid[k][0], dy = l[1] - mid[k][1], dz = l[2] - mid[k][2];
    return dx * dx + dy * dy + dz * dz;
  };
  for (std::size_t i = 0; i < found; ++i) {
    Float8 l[3];
    lanes_of(blocks[i] * CandidateGrid::kBlock, l);  // a short block repeats a centre: no harm
    for (int k = 0; k < 8; ++k) best[k] = simd::min(best[k], distance2(l, k));
  }
  Thresholds sub_th[8];
  unsigned pending = 0xffu;  // the sub-cells whose middle's centre is still to be found
  for (int k = 0; k < 8; ++k) {
    sub_th[k] = thresholds_of(subs[k]);
    best[k] = simd::hmin(best[k]);
  }
  for (std::size_t i = 0; i < found && pending != 0; ++i) {
    const std::uint32_t first = blocks[i] * CandidateGrid::kBlock;
    Float8 l[3];
    const unsigned lanes = lanes_of(first, l);
    for (unsigned left = pending; left != 0; left &= left - 1) {
      const int k = __builtin_ctz(left);
      const auto hit = static_cast<unsigned>(simd::equal_mask(distance2(l, k), best[k])) & lanes;
      if (hit == 0) continue;
      const std::uint32_t id = first + static_cast<std::uint32_t>(__builtin_ctz(hit));
      const float p[3] = {s.x()[id], s.y()[id], s.z()[id]};
      add_dominator(subs[k], p, sub_th[k]);
      pending &= ~(1u << k);
    }
  }
  // 3. Of those, the blocks some sub-cell keeps, tried from the one that kept the last block
  // kept (the walk's blocks are near each other): the first that keeps one ends its tests.
  std::size_t kept_count = 0;
  int kept = 0;
  for (std::size_t i = 0; i < found; ++i) {
    Float8 l[3];
    const unsigned lanes = lanes_of(blocks[i] * CandidateGrid::kBlock, l);
    for (int m = 0; m < 8; ++m) {
      const int k = (kept + m) & 7;
      if (dominated_spheres(subs[k], sub_th[k], l[0], l[1], l[2], lanes) != lanes) {
        blocks[kept_count++] = blocks[i];
        kept = k;
        break;
      }
    }
  }
  return kept_count;
}

void grid_octant_nearest2(const SphereIndex& index, const std::uint32_t* blocks, std::size_t count,
                          const float* low, const float* mid, const float* high,
                          float* best2) noexcept {
  const SphereSet& s = index.spheres();
  const auto n = static_cast<std::uint32_t>(s.size());
  const float* axes[3] = {s.x(), s.y(), s.z()};
  Float8 lo[3], md[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = simd::broadcast(low[a]);
    md[a] = simd::broadcast(mid[a]);
    hi[a] = simd::broadcast(high[a]);
  }
  const Float8 zero = simd::zero();
  Float8 best[8];
  for (Float8& b : best) b = simd::broadcast(std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t first = blocks[i] * CandidateGrid::kBlock;
    const std::uint32_t valid = std::min<std::uint32_t>(CandidateGrid::kBlock, n - first);
    // Per axis, the squared distance of each centre to the lower and to the upper half.
    Float8 d2[3][2];
    for (int a = 0; a < 3; ++a) {
      const Float8 c = block_axis(axes[a], first, valid);
      const Float8 below = simd::max(simd::max(lo[a] - c, c - md[a]), zero);
      const Float8 above = simd::max(simd::max(md[a] - c, c - hi[a]), zero);
      d2[a][0] = below * below;
      d2[a][1] = above * above;
    }
    for (unsigned o = 0; o < 8; ++o) {
      best[o] = simd::min(best[o], d2[0][o & 1] + d2[1][(o >> 1) & 1] + d2[2][o >> 2]);
    }
  }
  for (unsigned o = 0; o < 8; ++o) best2[o] = simd::first(simd::hmin(best[o]));
}

}  // namespace sphereguard::internal::SPHEREGUARD_KERNELS_NS
