#pragma once
// Adds sphere centres to a set, merging those that coincide (shared corners and edges of faces).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sphereguard/core/huge_page_allocator.hpp"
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
/// centre quantised to kMergeQuantum. The table holds 4-byte entry numbers (load <= 1/2); keys
/// live densely in insertion order, so memory grows with the centres actually added.
class CentreMerger {
 public:
  CentreMerger(SphereSet& set, std::size_t expected_shared) : set_(set) {
    std::size_t capacity = 64;
    while (capacity < 2 * expected_shared) capacity *= 2;
    slots_.assign(capacity, kEmpty);
    entries_.reserve(expected_shared);
  }
  // Adds p (or finds a boundary centre already added at p) and returns its index.
  std::uint32_t add(const Vec3& p, bool shared) {
    if (!shared) return append(p);
    const Key key = {std::llround(p.x() / kMergeQuantum), std::llround(p.y() / kMergeQuantum),
                     std::llround(p.z() / kMergeQuantum)};
    if (2 * (entries_.size() + 1) > slots_.size()) grow();
    std::uint32_t& slot = find(key);
    if (slot == kEmpty) {
      slot = static_cast<std::uint32_t>(entries_.size());
      entries_.push_back({key, append(p)});
    }
    return entries_[slot].index;
  }

 private:
  using Key = std::array<long long, 3>;
  static constexpr std::uint32_t kEmpty = UINT32_MAX;
  struct Entry {
    Key key;
    std::uint32_t index;  // in the sphere set
  };
  template <class T>
  using Array = std::vector<T, HugePageAllocator<T>>;

  // The slot holding key's entry number, or the empty slot where it belongs.
  std::uint32_t& find(const Key& key) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i =
        mix(static_cast<std::uint64_t>(key[0]) ^
            mix(static_cast<std::uint64_t>(key[1]) ^ mix(static_cast<std::uint64_t>(key[2])))) &
        mask;
    while (slots_[i] != kEmpty && entries_[slots_[i]].key != key) i = (i + 1) & mask;
    return slots_[i];
  }
  void grow() {
    slots_.assign(2 * slots_.size(), kEmpty);
    for (std::size_t e = 0; e < entries_.size(); ++e) {
      find(entries_[e].key) = static_cast<std::uint32_t>(e);
    }
  }
  std::uint32_t append(const Vec3& p) {
    set_.add(p);
    return static_cast<std::uint32_t>(set_.size() - 1);
  }
  SphereSet& set_;
  Array<std::uint32_t> slots_;  // entry numbers, kEmpty where free
  Array<Entry> entries_;        // shared centres in the order they were added
};

}  // namespace sphereguard::internal
