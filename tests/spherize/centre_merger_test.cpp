#include "spherize/centre_merger.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <vector>

namespace sg = sphereguard;

namespace {

// Against a std::map of quantised keys: shared centres merge, others are always appended, and the
// table grows past its expected size without losing entries.
TEST(CentreMerger, MatchesAMapOfQuantisedCentresWhileGrowing) {
  for (const std::size_t expected : {std::size_t{0}, std::size_t{10}, std::size_t{5000}}) {
    sg::SphereSet set(0.02);
    sg::internal::CentreMerger merger(set, expected);
    std::map<std::array<long long, 3>, std::uint32_t> reference;
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> cell(-40, 40), coin(0, 3);
    for (int n = 0; n < 20000; ++n) {
      const sg::Vec3 p(0.05 * cell(rng), 0.05 * cell(rng), 0.05 * cell(rng) + 1e3);
      const bool shared = coin(rng) != 0;
      const std::size_t before = set.size();
      const std::uint32_t index = merger.add(p, shared);
      if (!shared) {
        ASSERT_EQ(index, before);
        ASSERT_EQ(set.size(), before + 1);
        continue;
      }
      const std::array<long long, 3> key = {std::llround(p.x() / sg::internal::kMergeQuantum),
                                            std::llround(p.y() / sg::internal::kMergeQuantum),
                                            std::llround(p.z() / sg::internal::kMergeQuantum)};
      const auto [it, inserted] = reference.emplace(key, static_cast<std::uint32_t>(before));
      ASSERT_EQ(index, it->second) << "expected " << expected << ", add " << n;
      ASSERT_EQ(set.size(), before + (inserted ? 1 : 0));
      ASSERT_LT((set.center(index) - p).norm(), 1e-3);  // float storage at 1 km
    }
    EXPECT_GT(reference.size(), 5000u);  // the table grew past every expected size
  }
}

TEST(CentreMerger, CentresWithinTheQuantumMerge) {
  sg::SphereSet set(0.02);
  sg::internal::CentreMerger merger(set, 4);
  const std::uint32_t a = merger.add(sg::Vec3(1.0, 2.0, 3.0), true);
  EXPECT_EQ(merger.add(sg::Vec3(1.0 + 1e-9, 2.0, 3.0 - 1e-9), true), a);
  EXPECT_NE(merger.add(sg::Vec3(1.0 + 1e-6, 2.0, 3.0), true), a);
  EXPECT_EQ(set.size(), 2u);
}

}  // namespace
