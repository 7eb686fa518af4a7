#include "sphereguard/spheres/sphere_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_invoke.h>

#include "sphereguard/core/huge_page_allocator.hpp"
#include "spheres/candidate_grid_build.hpp"

namespace sphereguard {

namespace {

// Ranges of at least this many spheres split their halves in parallel.
constexpr std::size_t kParallelSplit = 1 << 16;

// A sphere's centre (m, frame I) and its position in the input: median_order moves these, so that
// its bounds and splits read contiguous memory rather than the set through an index.
struct OrderRecord {
  float p[3];
  std::uint32_t index;
};

// Splits [first, last) at a multiple of the leaf size along the longest axis of its centres'
// bounds (a median split), recursively, so that leaves are compact patches of the surface.
void median_order(OrderRecord* first, OrderRecord* last) {
  const std::size_t n = static_cast<std::size_t>(last - first);
  if (n <= CandidateGrid::kBlock) return;
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const OrderRecord* r = first; r != last; ++r) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], r->p[k]);
      hi[k] = std::max(hi[k], r->p[k]);
    }
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  }
  // Left part: the largest power of two of leaves below the count, so that every aligned run of
  // 8^k leaves is one subtree (full tree nodes) and every leaf but the last is full; a leaf is
  // split into its two 8-sphere blocks the same way.
  const std::size_t unit =
      n <= SphereIndex::kLeafSize ? CandidateGrid::kBlock : SphereIndex::kLeafSize;
  const std::size_t units = (n + unit - 1) / unit;
  std::size_t left = 1;
  while (2 * left < units) left *= 2;
  OrderRecord* middle = first + left * unit;
  std::nth_element(first, middle, last, [axis](const OrderRecord& a, const OrderRecord& b) {
    return a.p[axis] < b.p[axis];
  });
  // The halves are disjoint: large ones split on two threads (the same order either way).
  if (n >= kParallelSplit) {
    tbb::parallel_invoke([&] { median_order(first, middle); }, [&] { median_order(middle, last); });
  } else {
    median_order(first, middle);
    median_order(middle, last);
  }
}

// The nodes SphereIndex::build makes for `leaf_count` (> 1) leaves: the same runs of leaves.
std::size_t node_count(std::uint32_t leaf_count) {
  std::uint32_t run = 1;
  while (static_cast<std::uint64_t>(run) * SphereIndex::kWidth < leaf_count)
    run *= SphereIndex::kWidth;
  std::size_t count = 1;
  for (std::uint32_t f = 0; f < leaf_count; f += run) {
    const std::uint32_t size = std::min(run, leaf_count - f);
    if (size > 1) count += node_count(size);
  }
  return count;
}

}  // namespace

SphereIndex::SphereIndex(SphereSet spheres, const GridOptions& grid,
                         std::vector<std::uint32_t>* order_out)
    : spheres_(std::move(spheres)), max_local_(spheres_.max_local_coordinate()) {
  if (spheres_.empty()) {
    if (order_out != nullptr) order_out->clear();
    return;
  }
  // Huge-page arrays: on first touch, 4 KiB pages would cost a fault each (millions of spheres).
  std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> order(spheres_.size());
  {
    std::vector<OrderRecord, HugePageAllocator<OrderRecord>> records(spheres_.size());
    for (std::uint32_t i = 0; i < records.size(); ++i)
      records[i] = {{spheres_.x()[i], spheres_.y()[i], spheres_.z()[i]}, i};
    median_order(records.data(), records.data() + records.size());
    for (std::size_t i = 0; i < records.size(); ++i) order[i] = records[i].index;
  }
  spheres_.permute(order);
  if (order_out != nullptr) order_out->assign(order.begin(), order.end());
  const auto leaves = static_cast<std::uint32_t>((spheres_.size() + kLeafSize - 1) / kLeafSize);
  nodes_.reserve(leaves == 1 ? 1 : node_count(leaves));
  if (leaves == 1) {
    // A root with the single leaf as its only child keeps every query on the same path.
    nodes_.push_back(Node{});
    Node& root = nodes_[0];
    std::fill(std::begin(root.child), std::end(root.child), kNoChild);
    std::fill(std::begin(root.lo_x), std::end(root.lo_x), INFINITY);
    std::fill(std::begin(root.lo_y), std::end(root.lo_y), INFINITY);
    std::fill(std::begin(root.lo_z), std::end(root.lo_z), INFINITY);
    std::fill(std::begin(root.hi_x), std::end(root.hi_x), -INFINITY);
    std::fill(std::begin(root.hi_y), std::end(root.hi_y), -INFINITY);
    std::fill(std::begin(root.hi_z), std::end(root.hi_z), -INFINITY);
    const float* axes[3] = {spheres_.x(), spheres_.y(), spheres_.z()};
    const std::uint32_t end = leaf_end(0);
    root.lo_x[0] = *std::min_element(axes[0], axes[0] + end);
    root.lo_y[0] = *std::min_element(axes[1], axes[1] + end);
    root.lo_z[0] = *std::min_element(axes[2], axes[2] + end);
    root.hi_x[0] = *std::max_element(axes[0], axes[0] + end);
    root.hi_y[0] = *std::max_element(axes[1], axes[1] + end);
    root.hi_z[0] = *std::max_element(axes[2], axes[2] + end);
    root.child[0] = -1;
  } else {
    build(0, leaves);
  }
  if (grid.enabled) grid_ = build_candidate_grid(*this, grid, memory_bytes());
}

std::uint32_t SphereIndex::leaf_end(std::uint32_t leaf) const noexcept {
  return std::min<std::uint32_t>((leaf + 1) * kLeafSize,
                                 static_cast<std::uint32_t>(spheres_.size()));
}

std::int32_t SphereIndex::build(std::uint32_t first_leaf, std::uint32_t leaf_count) {
  // Children: aligned runs of the largest power of 8 leaves below the count (each one subtree of
  // median_order's splits, so every inner node below is full), a single leaf each at the bottom.
  struct Range {
    std::uint32_t first, count;
  };
  std::uint32_t run = 1;
  while (static_cast<std::uint64_t>(run) * kWidth < leaf_count) run *= kWidth;
  Range ranges[kWidth];
  int n = 0;
  for (std::uint32_t f = 0; f < leaf_count; f += run)
    ranges[n++] = {first_leaf + f, std::min(run, leaf_count - f)};
  const auto index = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back(Node{});
  const float* axes[3] = {spheres_.x(), spheres_.y(), spheres_.z()};
  for (int k = 0; k < kWidth; ++k) {
    // A child's box: a leaf's from its centres, a subtree's as the union of its root's child boxes
    // (the same floats as over all its centres, each centre read once per build).
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    std::int32_t child = kNoChild;
    if (k < n && ranges[k].count == 1) {
      const std::uint32_t begin = leaf_first(ranges[k].first), end = leaf_end(ranges[k].first);
      for (int a = 0; a < 3; ++a) {
        lo[a] = *std::min_element(axes[a] + begin, axes[a] + end);
        hi[a] = *std::max_element(axes[a] + begin, axes[a] + end);
      }
      child = -static_cast<std::int32_t>(ranges[k].first) - 1;
    } else if (k < n) {
      child = build(ranges[k].first, ranges[k].count);
      const Node& sub = nodes_[static_cast<std::size_t>(child)];
      for (int c = 0; c < kWidth; ++c) {
        lo[0] = std::min(lo[0], sub.lo_x[c]);
        lo[1] = std::min(lo[1], sub.lo_y[c]);
        lo[2] = std::min(lo[2], sub.lo_z[c]);
        hi[0] = std::max(hi[0], sub.hi_x[c]);
        hi[1] = std::max(hi[1], sub.hi_y[c]);
        hi[2] = std::max(hi[2], sub.hi_z[c]);
      }
    }
    Node& node = nodes_[static_cast<std::size_t>(index)];  // build() may have grown nodes_
    node.lo_x[k] = lo[0];
    node.lo_y[k] = lo[1];
    node.lo_z[k] = lo[2];
    node.hi_x[k] = hi[0];
    node.hi_y[k] = hi[1];
    node.hi_z[k] = hi[2];
    node.child[k] = child;
  }
  return index;
}

}  // namespace sphereguard

namespace sphereguard {

void SphereIndex::bury(std::span<const std::uint32_t> positions) {
  std::vector<std::uint32_t> blocks;
  blocks.reserve(positions.size());
  for (const std::uint32_t i : positions) {
    spheres_.bury(i);
    blocks.push_back(i / CandidateGrid::kBlock);
  }
  if (grid_.empty() || blocks.empty()) return;
  std::sort(blocks.begin(), blocks.end());
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  defer_blocks_to_tree(grid_, blocks);
}

}  // namespace sphereguard
