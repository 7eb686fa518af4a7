#pragma once
// Engine code: the collide step of collide_configurations for one block of up to 8
// configurations, prepared once for an index, a robot and a request (checked by the caller) and
// allocation-free per call: collide_configurations runs it per block, and a loop that checks a few
// configurations at a time can hold one (a trial in the planner's probes gave no measurable gain:
// docs/benchmarks.md).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kinematics/block_kinematics.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/robot/configuration_queries.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard::internal {

/// The centre-distance reach (m) that a collide test of a point gives a body: `limit` (m, its
/// radius + the index radius + padding + contact tolerance) widened by the index's float rounding
/// allowance and by the point's float kinematics error bound (m, PlacedChain::error_bound).
inline double widened_reach(const SphereIndex& index, double limit, double error_bound) {
  return limit + index.rounding_allowance(limit) + error_bound;
}

/// A block's points (3 x 8 floats a slot) and angles, and one lane's nearest-centre searches (a
/// squared distance and a witness per sphere); one per thread.
struct BlockScratch {
  std::vector<float> points, r, a, b, best2;
  std::vector<std::int32_t> witness;
};

class ConfigurationCollider {
 public:
  /// `request` must be valid (validate_collide_request); index and robot must outlive this.
  ConfigurationCollider(const SphereIndex& index, const BatchRobot& robot,
                        const CollideRequest& request);

  /// Scratch sized for this robot.
  BlockScratch make_scratch() const;

  /// out[c] = 1 when configuration c of rows (count <= 8 rows of the robot's joints, rad, finite,
  /// |q| <= 1e6) collides as collide_configurations decides, else 0.
  void collide_block(const double* rows, std::size_t count, BlockScratch& scratch,
                     std::uint8_t* out) const;

 private:
  const SphereIndex& index_;
  const BatchRobot& robot_;
  PlacedChain placed_;
  std::vector<float> reach_, reach2_;
  std::vector<std::uint8_t> active_;
  std::vector<std::uint32_t> min_steps_;  ///< per slot: the floor units that clear its reach
  /// The model's groups in the order collide_block tests them (BatchModel's layout).
  std::vector<std::uint32_t> slot_, first_, member_;
};

/// The points of the rows (count <= 8 configurations) into scratch.points.
void compute_block(const BatchRobot& robot, const PlacedChain& placed, const double* rows,
                   std::size_t count, BlockScratch& scratch);

}  // namespace sphereguard::internal
