#pragma once
// Compact copy of a sphere set's centres for the grid searches: per 8-sphere block one 64-byte
// line of 16-bit offsets from the block's corner (docs/queries.md, "Compact centres").
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard {

/// Block b (spheres [8b, 8b + 8) of the set) as one cache line: lane l's centre is decoded in float
/// as corner[a] + float(q[a][l]) * scale (fused or not), within error() (m) of the stored float
/// centre. scale < 0: the block is not encoded (non-finite or buried centres, or a short last
/// block) and its searches read the float centres.
struct alignas(64) CompactBlock {
  std::uint16_t q[3][8];  ///< per axis x, y, z and lane: offset from corner, in units of scale
  float corner[3];        ///< m, frame I
  float scale;            ///< m per unit; < 0: not encoded
};

/// The compact centres of a set (empty unless GridOptions::compact_centres asked for them).
class CompactCentres {
 public:
  CompactCentres() = default;
  /// Encodes every full block of `spheres` (index order, frame I).
  explicit CompactCentres(const SphereSet& spheres);
  bool empty() const noexcept { return blocks_.empty(); }
  const CompactBlock* blocks() const noexcept { return blocks_.data(); }
  /// Bound (m) on the distance between a block's decoded centre and its stored float centre:
  /// kappa() * the block's scale, measured over every encoded lane at the build (both decodings).
  float kappa() const noexcept { return kappa_; }
  float error(const CompactBlock& b) const noexcept { return kappa_ * b.scale; }
  std::size_t memory_bytes() const noexcept { return blocks_.capacity() * sizeof(CompactBlock); }
  /// Marks block b not encoded (its centres changed: SphereIndex::bury); no-op when empty.
  void forget(std::size_t b) noexcept {
    if (b < blocks_.size()) blocks_[b].scale = -1.0f;
  }

 private:
  std::vector<CompactBlock> blocks_;
  float kappa_ = 0.0f;
};

}  // namespace sphereguard
