#pragma once
// An allocator for large arrays that asks Linux for transparent huge pages (fewer page faults).
#include <cstddef>
#include <new>

namespace sphereguard {

/// Blocks of at least this many bytes are 2 MiB aligned; their whole 2 MiB pages are advised for
/// transparent huge pages.
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// Allocates `bytes` (huge-page advised from kHugePageBytes up); std::bad_alloc on failure.
void* allocate_large(std::size_t bytes);
/// Frees a block from allocate_large with the same `bytes`.
void deallocate_large(void* block, std::size_t bytes) noexcept;

/// std::allocator's interface over allocate_large: for vectors of millions of elements, whose
/// first touch would otherwise take one page fault per 4 KiB.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocate_large(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_large(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace sphereguard
