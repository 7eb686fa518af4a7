#include "sphereguard/core/huge_page_allocator.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

namespace sg = sphereguard;

namespace {

using BigVector = std::vector<std::uint32_t, sg::HugePageAllocator<std::uint32_t>>;

TEST(HugePageAllocator, LargeBlocksAreAlignedToTheHugePageSize) {
  for (const std::size_t bytes :
       {sg::kHugePageBytes, sg::kHugePageBytes + 1, 5 * sg::kHugePageBytes}) {
    void* block = sg::allocate_large(bytes);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(block) % sg::kHugePageBytes, 0u) << bytes;
    static_cast<unsigned char*>(block)[bytes - 1] = 1;  // the whole block is usable
    sg::deallocate_large(block, bytes);
  }
}

TEST(HugePageAllocator, SmallBlocksComeFromOperatorNew) {
  void* block = sg::allocate_large(100);
  ASSERT_NE(block, nullptr);
  static_cast<unsigned char*>(block)[99] = 1;
  sg::deallocate_large(block, 100);
  sg::deallocate_large(nullptr, 100);  // a no-op, as for operator delete
}

TEST(HugePageAllocator, VectorsKeepTheirValuesAcrossTheThresholdWhileGrowing) {
  BigVector values;
  const std::size_t n = 3 * sg::kHugePageBytes / sizeof(std::uint32_t);
  for (std::size_t i = 0; i < n; ++i) values.push_back(static_cast<std::uint32_t>(i * 7));
  for (std::size_t i = 0; i < n; i += 4099) ASSERT_EQ(values[i], i * 7);
  BigVector copy = values;  // copies allocate and free through the same allocator
  values.clear();
  values.shrink_to_fit();
  EXPECT_EQ(copy.back(), (n - 1) * 7);
  BigVector filled(n, 5u);
  EXPECT_EQ(std::accumulate(filled.begin(), filled.end(), std::uint64_t{0}), 5u * n);
}

TEST(HugePageAllocator, ImpossibleSizesThrowBadAlloc) {
  sg::HugePageAllocator<double> allocator;
  EXPECT_THROW(static_cast<void>(allocator.allocate(static_cast<std::size_t>(-1) / 4)),
               std::bad_alloc);
  EXPECT_THROW(static_cast<void>(sg::allocate_large(static_cast<std::size_t>(-1) - 16)),
               std::bad_alloc);
}

}  // namespace
