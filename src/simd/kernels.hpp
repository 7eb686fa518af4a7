#pragma once
// Engine code: the run-time choice of instruction set. The SIMD kernels (the query loops of
// collide and distance, the collide step of configuration blocks, the grid builder's tree search,
// tree walk and octant floors, the block kinematics) are compiled once per instruction set
// (src/CMakeLists.txt, sphereguard_simd_kernels), each copy in namespace kernels_<isa>; kernels()
// is the table of the copy this process uses, chosen once from the CPU's features
// (__builtin_cpu_supports) or forced by the environment variable
// SPHEREGUARD_ISA=scalar|avx2|avx512.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace sphereguard {
class SphereIndex;
struct QuerySphere;
struct CollideRequest;
struct DistanceRequest;
struct SphereClearance;
}  // namespace sphereguard

namespace sphereguard::internal {

struct BlockChain;
struct PlacedChain;
struct GridBox;

/// The instruction sets, slowest first.
enum class Isa { scalar, avx2, avx512 };
inline constexpr Isa kAllIsas[] = {Isa::scalar, Isa::avx2, Isa::avx512};

/// "scalar", "avx2" or "avx512".
std::string_view isa_name(Isa isa) noexcept;

/// Configurations per block of the block kinematics (kinematics/block_kinematics.hpp kBlockLanes).
inline constexpr std::size_t kBlockWidth = 8;

/// The collide step of a block of configurations (ConfigurationCollider): groups of slots of the
/// block's points, each group's bounding slot tested first (robot/batch_model.hpp), and per slot
/// the widened reach (m, and its square) and whether it is tested at all.
struct LaneGroups {
  const std::uint32_t* slot = nullptr;    ///< per group: its bounding slot
  const std::uint32_t* first = nullptr;   ///< per group + 1: first member entry
  const std::uint32_t* member = nullptr;  ///< member slots
  std::size_t count = 0;                  ///< groups
  const float* reach = nullptr;
  const float* reach2 = nullptr;
  const std::uint8_t* active = nullptr;
  /// Per slot: CandidateGrid::floor_steps_reaching(reach), the floor that clears it.
  const std::uint32_t* min_steps = nullptr;
};

/// One instruction set's kernels.
struct Kernels {
  Isa isa;
  /// collide_unchecked (query/unchecked_queries.hpp).
  bool (*collide_bodies)(const SphereIndex& index, std::span<const QuerySphere> bodies,
                         const CollideRequest& request) noexcept;
  /// distance_into without its checks: out[i] per body, returns the smallest clearance (m).
  double (*distance_bodies)(const SphereIndex& index, std::span<const QuerySphere> bodies,
                            const DistanceRequest& request,
                            std::span<SphereClearance> out) noexcept;
  /// For points i < n at p + i * point_stride (x, y, z axis_stride apart; frame I, finite): the
  /// nearest centre with squared distance < best2[i], updating best2[i] and witness[i] (untouched
  /// when none); the last witness found seeds the next point's tree search.
  void (*nearest_points)(const SphereIndex& index, const float* p, std::size_t point_stride,
                         std::size_t axis_stride, std::size_t n, float* best2,
                         std::int32_t* witness) noexcept;
  /// The tree's nearest centre to p (frame I) below best2, `seed` >= 0 a sphere near p (the grid
  /// is not consulted: the grid builder's search).
  void (*tree_nearest)(const SphereIndex& index, const float* p, float& best2,
                       std::int32_t& witness, std::int64_t seed) noexcept;
  /// out[lane] = whether configuration `lane` (< count) of a block collides: its points at
  /// points[(slot * 3 + axis) * kBlockWidth + lane] (frame
  /// I), tested group by group.
  void (*collide_lanes)(const SphereIndex& index, const LaneGroups& groups, const float* points,
                        std::size_t count, std::uint8_t* out) noexcept;
  /// point_collides (query/point_queries.hpp): some centre within `limit` (m; limit2 its
  /// square) of p (frame I, finite).
  bool (*point_collides)(const SphereIndex& index, const float* p, float limit,
                         float limit2) noexcept;
  /// block_points (kinematics/block_kinematics.hpp).
  void (*block_points)(const BlockChain& chain, const PlacedChain& placed, const float* r,
                       const float* a, const float* b, float* out);
  /// The grid builder's tree walk for one cell (spheres/grid_box.hpp; frame I): the blocks with a
  /// sphere that no dominator of `whole` beats everywhere in it and a sphere that no dominator of
  /// some sub-cell subs[k] (k < 8) beats everywhere in that sub-cell, child boxes beaten at all 8
  /// corners of `whole` passed over. A sub-cell's dominators are its own and the nearest centre of
  /// its middle among the blocks `whole` keeps (the first in walk and lane order at the smallest
  /// float distance). Uses `blocks` (room for `capacity`) for the blocks `whole` keeps; returns
  /// how many of those there are when more than `capacity` (call again with that much room), else
  /// writes the list (walk order, unsorted) to `blocks` and returns its length.
  std::size_t (*grid_cell_blocks)(const SphereIndex& index, const GridBox& whole,
                                  const GridBox* subs, std::uint32_t* blocks,
                                  std::size_t capacity) noexcept;
  /// Per octant o of a cell (bit a of o: the upper half [mid, high] along axis a, else [low,
  /// mid]; m, frame I), best2[o] = the smallest squared distance (m^2, float) from that box to a
  /// centre of blocks[i], i < count (infinity for none); a short last block counts its spheres.
  void (*grid_octant_nearest2)(const SphereIndex& index, const std::uint32_t* blocks,
                               std::size_t count, const float* low, const float* mid,
                               const float* high, float* best2) noexcept;
  /// block_angles (kinematics/block_kinematics.hpp) with the lanes' quarter-turn reduction in one
  /// step per joint: the same bits as the scalar block_angles.
  void (*block_angles)(const BlockChain& chain, const double* q, std::size_t count, float* r,
                       float* a, float* b);
  /// axis_distances (kinematics/block_kinematics.hpp).
  void (*axis_distances)(const float* point, const float* axes, std::size_t joints,
                         float* out) noexcept;
};

/// The kernels of `isa`; nullptr when they were not built or this CPU lacks the instruction set.
const Kernels* kernels_for(Isa isa) noexcept;

/// The instruction set chosen for this process: SPHEREGUARD_ISA when set (InputError when it names
/// no instruction set, or one kernels_for refuses), else the fastest kernels_for offers.
Isa chosen_isa();

/// The kernels of chosen_isa(); a bad SPHEREGUARD_ISA ends the process with chosen_isa's message
/// on stderr (entries that can report it, the command-line tool's, call chosen_isa first).
const Kernels& resolve_kernels() noexcept;

/// resolve_kernels(), once per process.
inline const Kernels& kernels() noexcept {
  static const Kernels& table = resolve_kernels();
  return table;
}

// The entry points each instruction set's kernel sources define.
#define SPHEREGUARD_KERNEL_ENTRIES                                                                 \
  bool collide_bodies(const SphereIndex& index, std::span<const QuerySphere> bodies,               \
                      const CollideRequest& request) noexcept;                                     \
  double distance_bodies(const SphereIndex& index, std::span<const QuerySphere> bodies,            \
                         const DistanceRequest& request, std::span<SphereClearance> out) noexcept; \
  void nearest_points(const SphereIndex& index, const float* p, std::size_t point_stride,          \
                      std::size_t axis_stride, std::size_t n, float* best2,                        \
                      std::int32_t* witness) noexcept;                                             \
  void tree_nearest(const SphereIndex& index, const float* p, float& best2, std::int32_t& witness, \
                    std::int64_t seed) noexcept;                                                   \
  void collide_lanes(const SphereIndex& index, const LaneGroups& groups, const float* points,      \
                     std::size_t count, std::uint8_t* out) noexcept;                               \
  bool point_collides_at(const SphereIndex& index, const float* p, float limit,                    \
                         float limit2) noexcept;                                                   \
  void block_points(const BlockChain& chain, const PlacedChain& placed, const float* r,            \
                    const float* a, const float* b, float* out);                                   \
  std::size_t grid_cell_blocks(const SphereIndex& index, const GridBox& whole,                     \
                               const GridBox* subs, std::uint32_t* blocks,                         \
                               std::size_t capacity) noexcept;                                     \
  void grid_octant_nearest2(const SphereIndex& index, const std::uint32_t* blocks,                 \
                            std::size_t count, const float* low, const float* mid,                 \
                            const float* high, float* best2) noexcept;                             \
  void block_angles(const BlockChain& chain, const double* q, std::size_t count, float* r,         \
                    float* a, float* b);                                                           \
  void axis_distances(const float* point, const float* axes, std::size_t joints,                   \
                      float* out) noexcept;

namespace kernels_scalar {
SPHEREGUARD_KERNEL_ENTRIES
}
namespace kernels_avx2 {
SPHEREGUARD_KERNEL_ENTRIES
}
namespace kernels_avx512 {
SPHEREGUARD_KERNEL_ENTRIES
}

}  // namespace sphereguard::internal
