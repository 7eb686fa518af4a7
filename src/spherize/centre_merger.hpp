#pragma once
// Adds sphere centres to a set, merging those that coincide (shared corners and edges of faces).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard::internal {

// Centres closer than this are the same centre (shared corners and edges of neighbouring faces).
inline constexpr double kMergeQuantum = 1e-7;  // m

// splitmix64's finaliser: quantised lattice coordinates are highly regular, so mix them well.
inline std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Merges boundary centres shared by neighbouring faces: an open-addressing table keyed by the
/// centre quantised to kMergeQuantum, sized once for the expected number of boundary centres.
class CentreMerger {
 public:
  CentreMerger(SphereSet& set, std::size_t expected_shared) : set_(set) {
    std::size_t capacity = 64;
    while (capacity < 2 * expected_shared) capacity *= 2;
    slots_.assign(capacity, Slot{});
  }
  // Adds p (or finds a boundary centre already added at p) and returns its index.
  std::uint32_t add(const Vec3& p, bool shared) {
    if (!shared) return append(p);
    const Key key = {std::llround(p.x() / kMergeQuantum), std::llround(p.y() / kMergeQuantum),
                     std::llround(p.z() / kMergeQuantum)};
    if (2 * (used_ + 1) > slots_.size()) grow();
    Slot& slot = find(key);
    if (slot.index == kEmpty) {
      slot = {key, append(p)};
      ++used_;
    }
    return slot.index;
  }

 private:
  using Key = std::array<long long, 3>;
  static constexpr std::uint32_t kEmpty = UINT32_MAX;
  struct Slot {
    Key key{};
    std::uint32_t index = kEmpty;
  };

  Slot& find(const Key& key) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i =
        mix(static_cast<std::uint64_t>(key[0]) ^
            mix(static_cast<std::uint64_t>(key[1]) ^ mix(static_cast<std::uint64_t>(key[2])))) &
        mask;
    while (slots_[i].index != kEmpty && slots_[i].key != key) i = (i + 1) & mask;
    return slots_[i];
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    for (const Slot& slot : old) {
      if (slot.index != kEmpty) find(slot.key) = slot;
    }
  }
  std::uint32_t append(const Vec3& p) {
    set_.add(p);
    return static_cast<std::uint32_t>(set_.size() - 1);
  }
  SphereSet& set_;
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

}  // namespace sphereguard::internal
