#pragma once
// Uniform-grid cells of float points packed into 64-bit keys, and an open-addressing table from a
// key to a 32-bit value: the hash grid behind the point-cloud spherizer, gap estimate and normals.
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/core/error.hpp"

namespace sphereguard::internal {

/// Integer cell coordinates relative to a grid origin.
struct Cell {
  std::int32_t x = 0, y = 0, z = 0;
};

/// A grid of cubic cells of side `cell` (m) around an origin; cells within +-2^20 of it.
class GridFrame {
 public:
  static constexpr std::int32_t kReach = (1 << 20) - 2;  // keeps every neighbour in range

  GridFrame() = default;
  GridFrame(const Eigen::Vector3f& origin, double cell)
      : origin_(origin.cast<double>()), cell_(cell), inverse_(1.0 / cell) {}

  double cell() const noexcept { return cell_; }
  /// The cell holding p; InputError (naming `what`) when p is beyond the grid's reach.
  Cell cell_of(const Eigen::Vector3f& p, const char* what) const {
    Cell c;
    if (!try_cell_of(p, c)) {
      throw InputError(std::string(what) + ": the points span more than 2^21 cells of " +
                       std::to_string(cell_) + " m along an axis");
    }
    return c;
  }
  /// As cell_of, returning false instead of throwing.
  bool try_cell_of(const Eigen::Vector3f& p, Cell& c) const noexcept {
    const double fx = std::floor((p.x() - origin_.x()) * inverse_);
    const double fy = std::floor((p.y() - origin_.y()) * inverse_);
    const double fz = std::floor((p.z() - origin_.z()) * inverse_);
    if (!(std::fabs(fx) <= kReach && std::fabs(fy) <= kReach && std::fabs(fz) <= kReach))
      return false;
    c = {static_cast<std::int32_t>(fx), static_cast<std::int32_t>(fy),
         static_cast<std::int32_t>(fz)};
    return true;
  }
  /// Position of p inside its cell, each axis in [0, 1).
  Eigen::Vector3d fraction(const Eigen::Vector3f& p, const Cell& c) const noexcept {
    return Eigen::Vector3d((p.x() - origin_.x()) * inverse_ - c.x,
                           (p.y() - origin_.y()) * inverse_ - c.y,
                           (p.z() - origin_.z()) * inverse_ - c.z);
  }
  static std::uint64_t key(const Cell& c) noexcept {
    constexpr std::uint64_t kOffset = 1u << 20, kMask = (1u << 21) - 1;
    return ((static_cast<std::uint64_t>(c.x + kOffset) & kMask) << 42) |
           ((static_cast<std::uint64_t>(c.y + kOffset) & kMask) << 21) |
           (static_cast<std::uint64_t>(c.z + kOffset) & kMask);
  }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0, inverse_ = 1.0;
};

/// Open-addressing map from a cell key to a 32-bit value; grows at half load. Key and value share
/// a slot, so a lookup touches one cache line.
class CellTable {
 public:
  static constexpr std::uint32_t kNone = UINT32_MAX;

  explicit CellTable(std::size_t expected = 64) {
    std::size_t capacity = 64;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, Slot{});
  }
  std::size_t size() const noexcept { return used_; }

  /// The value stored for key, or kNone.
  std::uint32_t find(std::uint64_t key) const noexcept {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(key) & mask;; i = (i + 1) & mask) {
      if (slots_[i].key == key) return slots_[i].value;
      if (slots_[i].key == kEmptyKey) return kNone;
    }
  }
  /// The value slot for key, inserting `fresh` first when the key is new.
  std::uint32_t& find_or_insert(std::uint64_t key, std::uint32_t fresh, bool& inserted) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = hash(key) & mask;
    while (slots_[i].key != key && slots_[i].key != kEmptyKey) i = (i + 1) & mask;
    inserted = slots_[i].key == kEmptyKey;
    if (inserted) {
      slots_[i] = {key, fresh};
      ++used_;
    }
    return slots_[i].value;
  }

 private:
  static constexpr std::uint64_t kEmptyKey = UINT64_MAX;  // no packed key has all 64 bits set
  struct Slot {
    std::uint64_t key = kEmptyKey;
    std::uint32_t value = kNone;
  };
  static std::uint64_t hash(std::uint64_t x) noexcept {  // splitmix64's finaliser
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& slot : old) {
      if (slot.key == kEmptyKey) continue;
      std::size_t i = hash(slot.key) & mask;
      while (slots_[i].key != kEmptyKey) i = (i + 1) & mask;
      slots_[i] = slot;
    }
  }
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

/// Points bucketed by cell (counting sort): the points of cell id c are
/// order[start[c] .. start[c + 1]), in input order; `table` maps a cell key to its id.
struct PointBuckets {
  GridFrame frame;
  CellTable table;
  std::vector<std::uint32_t> start, order;
};

/// Buckets `points` into cells of side `cell` (m); InputError (naming `what`) when the points
/// span too many cells.
PointBuckets bucket_points(std::span<const Eigen::Vector3f> points, double cell, const char* what);

}  // namespace sphereguard::internal
