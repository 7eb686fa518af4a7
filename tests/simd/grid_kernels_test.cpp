// The candidate grid builder's kernels (simd/kernels.hpp: grid_cell_blocks, grid_octant_nearest2)
// of every instruction set this CPU runs, against each other (the same output, bit for bit) and
// against brute force on randomized sets and boxes; and the grid each instruction set builds: the
// same bytes. Negative controls: a list without a needed block, the floors of a shifted box and a
// grid of another budget are caught.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "simd/kernels.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "spheres/candidate_grid_build.hpp"
#include "spheres/grid_box.hpp"
#include "support/brute_force.hpp"
#include "support/kernel_tables.hpp"

namespace sphereguard {
namespace {

using internal::GridBox;
using internal::Kernels;
using testing::available_kernels;

// Centre j of the index order in frame I (m), as the kernels read it.
Vec3 centre_I(const SphereSet& s, std::size_t j) {
  return Vec3(s.x()[j], s.y()[j], s.z()[j]);
}

// Index of the centre nearest p (frame I), over every sphere.
std::size_t brute_nearest(const SphereSet& s, const Vec3& p) {
  std::size_t best = 0;
  double best2 = INFINITY;
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double d2 = (centre_I(s, j) - p).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best = j;
    }
  }
  return best;
}

// The cube [lo, lo + size]^3 (frame I) with dominators `ids` (at most 9), filled in as the grid
// builder documents GridBox (spheres/grid_box.hpp), in double and then rounded.
GridBox box_of(const SphereSet& s, const Vec3& lo, double size,
               const std::vector<std::size_t>& ids) {
  GridBox b;
  for (int c = 0; c < 8; ++c) {
    for (int a = 0; a < 3; ++a)
      b.corner_xyz[c][a] = static_cast<float>(lo[a] + size * (c >> a & 1));
  }
  const Vec3 m = lo + Vec3::Constant(size / 2);
  for (int a = 0; a < 3; ++a) b.centre[a] = static_cast<float>(m[a]);
  b.half = static_cast<float>(size / 2 * (1.0 + 1e-6));
  b.dominators = static_cast<int>(ids.size());
  for (std::size_t t = 0; t < ids.size(); ++t) {
    const Vec3 c = centre_I(s, ids[t]);
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner(b.corner_xyz[k][0], b.corner_xyz[k][1], b.corner_xyz[k][2]);
      b.limit2[t][k] = static_cast<float>((corner - c).squaredNorm() *
                                              (1.0 + internal::kDominanceRelativeSlack) +
                                          internal::kDominanceAbsoluteSlack);
    }
    for (int a = 0; a < 3; ++a) b.dom[t][a] = static_cast<float>(c[a] - m[a]);
    b.dom2[t] = static_cast<float>((c - m).squaredNorm());
  }
  return b;
}

// The nearest centres of the box's 8 corners and its middle (distinct), or 1..9 random centres.
std::vector<std::size_t> dominators_of(std::mt19937& rng, const SphereSet& s, const Vec3& lo,
                                       double size, bool random) {
  std::vector<std::size_t> ids;
  auto add = [&](std::size_t id) {
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  };
  if (random) {
    std::uniform_int_distribution<std::size_t> pick(0, s.size() - 1);
    const int n = std::uniform_int_distribution<int>(1, 9)(rng);
    for (int i = 0; i < n; ++i) add(pick(rng));
    return ids;
  }
  for (int c = 0; c < 8; ++c) {
    add(brute_nearest(s, lo + size * Vec3(c & 1, c >> 1 & 1, c >> 2 & 1)));
  }
  add(brute_nearest(s, lo + Vec3::Constant(size / 2)));
  return ids;
}

// Whether some dominator of `b` beats centre l (frame I) everywhere in the box, in double, with a
// relative slack ten times the kernels' (so that the kernels' float rounding cannot beat a sphere
// this keeps): min over the cube of |x - l|^2 - |x - c|^2 = |l|^2 - |c|^2 - 2 e |c - l|_1.
bool beaten(const GridBox& b, const Vec3& l_I) {
  const Vec3 l = l_I - Vec3(b.centre[0], b.centre[1], b.centre[2]);
  for (int t = 0; t < b.dominators; ++t) {
    const Vec3 c(b.dom[t][0], b.dom[t][1], b.dom[t][2]);
    const double gap = l.squaredNorm() - c.squaredNorm() - 2.0 * b.half * (c - l).lpNorm<1>();
    if (gap > 10.0 * internal::kDominanceRelativeSlack * (l.squaredNorm() + c.squaredNorm()) + 1e-9)
      return true;
  }
  return false;
}

// The brute-force list: every block with a centre not beaten in the whole box and a centre (the
// same or another) not beaten in some sub-box (sorted).
std::vector<std::uint32_t> brute_blocks(const SphereSet& s, const GridBox& whole,
                                        const GridBox (&subs)[8]) {
  std::vector<std::uint32_t> out;
  for (std::size_t first = 0; first < s.size(); first += CandidateGrid::kBlock) {
    bool in_whole = false, in_sub = false;
    for (std::size_t j = first; j < std::min(s.size(), first + CandidateGrid::kBlock); ++j) {
      const Vec3 l = centre_I(s, j);
      in_whole |= !beaten(whole, l);
      in_sub |= std::any_of(std::begin(subs), std::end(subs),
                            [&](const GridBox& b) { return !beaten(b, l); });
    }
    if (in_whole && in_sub)
      out.push_back(static_cast<std::uint32_t>(first / CandidateGrid::kBlock));
  }
  return out;
}

// Sampled points of the box whose nearest centre's block `list` (sorted) misses.
int missing_nearest(std::mt19937& rng, const SphereSet& s, const Vec3& lo, double size,
                    const std::vector<std::uint32_t>& list) {
  std::uniform_real_distribution<double> u(0.0, size);
  int missing = 0;
  for (int i = 0; i < 64; ++i) {
    const Vec3 p = lo + Vec3(u(rng), u(rng), u(rng));
    const auto block = static_cast<std::uint32_t>(brute_nearest(s, p) / CandidateGrid::kBlock);
    missing += !std::binary_search(list.begin(), list.end(), block);
  }
  return missing;
}

// The kernel's list for a box and its 8 halves, raw (walk order), asking first with no room
// (the answer: the room it needs, at least the list's length), then with one block too little
// (asked again) and with the room it asked.
std::vector<std::uint32_t> cell_blocks(const Kernels& k, const SphereIndex& index,
                                       const GridBox& whole, const GridBox (&subs)[8]) {
  const std::size_t n = k.grid_cell_blocks(index, whole, subs, nullptr, 0);
  std::vector<std::uint32_t> out(n + 1, UINT32_MAX);
  if (n > 0) {
    EXPECT_EQ(k.grid_cell_blocks(index, whole, subs, out.data(), n - 1), n);
  }
  std::fill(out.begin(), out.end(), UINT32_MAX);
  const std::size_t m = k.grid_cell_blocks(index, whole, subs, out.data(), n);
  EXPECT_LE(m, n);
  EXPECT_EQ(out[n], UINT32_MAX);  // nothing written past the room given
  out.resize(m);
  return out;
}

std::vector<std::uint32_t> sorted_unique(std::vector<std::uint32_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

TEST(GridKernels, CellBlocksAreTheSameOnAnyIsaHoldEveryNearestCentreAndOnlyUnbeatenBlocks) {
  std::mt19937 rng(15);
  const auto all = available_kernels();
  int controls = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const double radius = 0.02;
    const std::size_t n = 300 + 97 * static_cast<std::size_t>(trial);  // a short last block too
    const SphereSet set = trial % 2 == 0 ? testing::random_cube_set(rng, n, radius, 2.0)
                                         : testing::random_plane_set(rng, n, radius);
    GridOptions none;
    none.enabled = false;
    const SphereIndex index(set, none);
    const SphereSet& s = index.spheres();
    for (int box = 0; box < 8; ++box) {
      const double size = std::uniform_real_distribution<double>(0.05, 0.6)(rng);
      std::uniform_int_distribution<std::size_t> pick(0, s.size() - 1);
      std::uniform_real_distribution<double> off(-0.5, 0.2);
      const Vec3 lo = centre_I(s, pick(rng)) + size * Vec3(off(rng), off(rng), off(rng));
      const bool random = box % 3 == 2;
      const GridBox whole = box_of(s, lo, size, dominators_of(rng, s, lo, size, random));
      GridBox subs[8];
      for (int c = 0; c < 8; ++c) {
        const Vec3 sub_lo = lo + size / 2 * Vec3(c & 1, c >> 1 & 1, c >> 2 & 1);
        subs[c] = box_of(s, sub_lo, size / 2, dominators_of(rng, s, sub_lo, size / 2, random));
      }
      const std::string where = "trial " + std::to_string(trial) + " box " + std::to_string(box);
      const std::vector<std::uint32_t> reference = cell_blocks(*all.front(), index, whole, subs);
      const std::vector<std::uint32_t> list = sorted_unique(reference);
      for (const Kernels* k : all) {
        EXPECT_EQ(cell_blocks(*k, index, whole, subs), reference)
            << where << " " << internal::isa_name(k->isa);
      }
      EXPECT_EQ(missing_nearest(rng, s, lo, size, list), 0) << where;
      const std::vector<std::uint32_t> brute = brute_blocks(s, whole, subs);
      EXPECT_TRUE(std::includes(brute.begin(), brute.end(), list.begin(), list.end())) << where;
      // Negative control: without the block of a sampled point's nearest centre, the check fails.
      const auto needed = static_cast<std::uint32_t>(
          brute_nearest(s, lo + Vec3::Constant(size / 2)) / CandidateGrid::kBlock);
      std::vector<std::uint32_t> short_list = list;
      std::erase(short_list, needed);
      const int missed =
          missing_nearest(rng, s, lo + Vec3::Constant(size / 2 - 1e-7), 2e-7, short_list);
      EXPECT_GT(missed, 0) << where;
      controls += missed > 0;
    }
  }
  EXPECT_EQ(controls, 24 * 8);
}

// Per octant (bit a: the upper half along axis a) of the cell [lo, lo + size)^3, the smallest
// squared distance from the octant's box to a centre of `blocks`, in double.
void brute_octants(const SphereSet& s, const std::vector<std::uint32_t>& blocks, const float* low,
                   const float* mid, const float* high, double* best2) {
  for (unsigned o = 0; o < 8; ++o) {
    best2[o] = INFINITY;
    for (const std::uint32_t b : blocks) {
      for (std::size_t j = b * CandidateGrid::kBlock;
           j < std::min<std::size_t>(s.size(), (b + 1) * CandidateGrid::kBlock); ++j) {
        const Vec3 c = centre_I(s, j);
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          const double from = o >> a & 1 ? mid[a] : low[a], to = o >> a & 1 ? high[a] : mid[a];
          const double d = std::max({from - c[a], c[a] - to, 0.0});
          d2 += d * d;
        }
        best2[o] = std::min(best2[o], d2);
      }
    }
  }
}

TEST(GridKernels, OctantNearestDistancesAreTheSameOnAnyIsaAndMatchBruteForce) {
  std::mt19937 rng(16);
  const auto all = available_kernels();
  int caught = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 50 + 37 * static_cast<std::size_t>(trial);
    const SphereSet set = testing::random_cube_set(rng, n, 0.02, 1.5);
    GridOptions none;
    none.enabled = false;
    const SphereIndex index(set, none);
    const SphereSet& s = index.spheres();
    const auto blocks_in_set = static_cast<std::uint32_t>((s.size() + 7) / 8);
    std::vector<std::uint32_t> blocks;
    for (std::uint32_t b = 0; b < blocks_in_set; ++b) {
      if (rng() % 3 == 0 || b + 1 == blocks_in_set) blocks.push_back(b);  // the short block too
    }
    const double size = std::uniform_real_distribution<double>(0.05, 0.5)(rng);
    std::uniform_real_distribution<double> u(-0.75, 0.75);
    float low[3], mid[3], high[3];
    for (int a = 0; a < 3; ++a) {
      const double lo = u(rng);
      low[a] = static_cast<float>(lo);
      mid[a] = static_cast<float>(lo + size / 2);
      high[a] = static_cast<float>(lo + size);
    }
    float reference[8];
    all.front()->grid_octant_nearest2(index, blocks.data(), blocks.size(), low, mid, high,
                                      reference);
    for (const Kernels* k : all) {
      float best2[8];
      k->grid_octant_nearest2(index, blocks.data(), blocks.size(), low, mid, high, best2);
      EXPECT_EQ(std::memcmp(best2, reference, sizeof best2), 0)
          << "trial " << trial << " " << internal::isa_name(k->isa);
    }
    double brute[8];
    brute_octants(s, blocks, low, mid, high, brute);
    for (unsigned o = 0; o < 8; ++o) {
      EXPECT_NEAR(reference[o], brute[o], 1e-5 * brute[o] + 1e-12) << "trial " << trial;
    }
    // Negative control: the octants of the cell moved by a tenth of its size differ.
    float moved[3][3];
    for (int a = 0; a < 3; ++a) {
      moved[0][a] = low[a] + static_cast<float>(0.1 * size);
      moved[1][a] = mid[a] + static_cast<float>(0.1 * size);
      moved[2][a] = high[a] + static_cast<float>(0.1 * size);
    }
    brute_octants(s, blocks, moved[0], moved[1], moved[2], brute);
    bool differs = false;
    for (unsigned o = 0; o < 8; ++o) {
      differs |= std::abs(reference[o] - brute[o]) > 1e-5 * brute[o] + 1e-12;
    }
    caught += differs;
  }
  EXPECT_GE(caught, 35);  // a move can leave a far cell's nearest distances nearly unchanged
}

// Whether two grids hold the same bytes: frame, cells, entries, floors.
bool same_grid(const CandidateGrid& a, const CandidateGrid& b) {
  if (a.cell_size() != b.cell_size() || a.cell_count() != b.cell_count() ||
      a.entry_count() != b.entry_count() || a.outside_floor() != b.outside_floor() ||
      a.floor_unit() != b.floor_unit() || a.memory_bytes() != b.memory_bytes())
    return false;
  for (int i = 0; i < 3; ++i) {
    if (a.dims()[i] != b.dims()[i] || a.origin()[i] != b.origin()[i]) return false;
  }
  if (a.entry_count() > 0 &&
      std::memcmp(a.entries(), b.entries(), a.entry_count() * sizeof(std::uint16_t)) != 0)
    return false;
  for (std::size_t c = 0; c < a.cell_count(); ++c) {
    const auto i = static_cast<std::int64_t>(c);
    if (a.cell(i).first != b.cell(i).first || a.cell(i).base != b.cell(i).base) return false;
    for (unsigned o = 0; o < 8; ++o) {
      if (a.clearance_floor(i, o) != b.clearance_floor(i, o)) return false;
    }
  }
  return true;
}

TEST(GridKernels, TheGridIsTheSameOnAnyIsa) {
  std::mt19937 rng(17);
  const auto all = available_kernels();
  for (int trial = 0; trial < 6; ++trial) {
    const Vec3 far = trial % 3 == 2 ? Vec3(1000.0, -700.0, 300.0) : Vec3::Zero();
    const std::size_t n = 2000 + 1500 * static_cast<std::size_t>(trial);
    const SphereSet local = trial % 2 == 0 ? testing::random_cube_set(rng, n, 0.02, 3.0)
                                           : testing::random_plane_set(rng, n, 0.02);
    GridOptions none;
    none.enabled = false;
    const SphereIndex index(testing::translated(local, far, far + Vec3(0.2, -0.1, 0.3)), none);
    GridOptions options;
    options.bytes_per_sphere = trial < 3 ? 40.0 : 24.0;
    options.sizing_samples = 16;  // the sampled sizing as well as the full builds
    const CandidateGrid reference =
        build_candidate_grid(index, options, index.memory_bytes(), *all.front());
    ASSERT_FALSE(reference.empty()) << "trial " << trial;
    for (const Kernels* k : all) {
      EXPECT_TRUE(
          same_grid(build_candidate_grid(index, options, index.memory_bytes(), *k), reference))
          << "trial " << trial << " " << internal::isa_name(k->isa);
    }
    // Negative control: a grid of another budget is told apart.
    options.bytes_per_sphere *= 1.5;
    EXPECT_FALSE(same_grid(build_candidate_grid(index, options, index.memory_bytes(), *all.back()),
                           reference))
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace sphereguard
