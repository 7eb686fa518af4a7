#include "sphereguard/core/huge_page_allocator.hpp"

#include <cstdlib>

#include <stdlib.h>  // posix_memalign

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace sphereguard {

void* allocate_large(std::size_t bytes) {
  if (bytes < kHugePageBytes) return ::operator new(bytes);
  if (bytes > static_cast<std::size_t>(-1) - kHugePageBytes) throw std::bad_alloc();
  void* block = nullptr;
  if (::posix_memalign(&block, kHugePageBytes, bytes) != 0) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Only whole huge pages inside the block: the tail keeps 4 KiB pages, so no more memory becomes
  // resident than the block's own bytes. Advice only: where THP is off, nothing changes.
  ::madvise(block, bytes / kHugePageBytes * kHugePageBytes, MADV_HUGEPAGE);
#endif
  return block;
}

void deallocate_large(void* block, std::size_t bytes) noexcept {
  if (bytes < kHugePageBytes) {
    ::operator delete(block);
  } else {
    std::free(block);
  }
}

}  // namespace sphereguard
