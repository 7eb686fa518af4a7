#pragma once
// Collide and distance for many joint configurations at once, forward kinematics included: the
// robot's sphere centres are computed for blocks of 8 configurations in float SIMD lanes (exact to
// a bound of about 1e-5 m or better against the double forward_kinematics, docs/queries.md), then
// queried against the index. Validation happens once, here at the batch entry, not per
// configuration. Configurations are the rows of a row-major array: q[c * n + j] is joint j of
// configuration c (rad).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/kinematics/robot_model.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard {

namespace internal {
struct BlockChain;
struct BatchModel;
}  // namespace internal

/// A robot model with its spheres, validated (validate_robot_model, validate_robot_spheres) and
/// prepared for configuration batches: the chain's constants rounded to float once. Immutable;
/// usable from several threads.
class BatchRobot {
 public:
  /// InputError for an invalid model or spheres (named as by the validators).
  BatchRobot(const RobotModel& model, const RobotSpheres& spheres);
  ~BatchRobot();
  BatchRobot(BatchRobot&&) noexcept;
  BatchRobot& operator=(BatchRobot&&) noexcept;

  int num_joints() const noexcept;
  std::size_t num_spheres() const noexcept { return radii_.size(); }
  /// Sphere radii (m), in the order of the robot's spheres.
  const std::vector<double>& radii() const noexcept { return radii_; }
  /// The engine's constants (block_kinematics.hpp).
  const internal::BlockChain& chain() const noexcept;
  /// The kinematics and the sphere groups of the collide test (src/robot/batch_model.hpp).
  const internal::BatchModel& model() const noexcept { return *model_; }

 private:
  std::unique_ptr<internal::BatchModel> model_;
  std::vector<double> radii_;
};

/// The nearest environment sphere of one configuration's robot.
struct ConfigurationDistance {
  double min_clearance = 0.0;  ///< min over the spheres of |c - e| - r - R (m); cutoff if beyond
  int min_body = -1;           ///< robot sphere with the minimum (first of equals), -1: none
  std::int64_t witness = -1;   ///< its nearest environment sphere (index order), -1 beyond cutoff
  bool beyond_cutoff = true;   ///< no environment sphere within the cutoff of any robot sphere
};

/// Sphere centres (m, W) of every configuration from the float block kinematics: out[c * k + i] is
/// sphere i of configuration c (k spheres). InputError unless q holds whole configurations of
/// finite angles with |q| <= 1e6 rad.
std::vector<Vec3> batch_sphere_centres(const BatchRobot& robot, std::span<const double> q,
                                       const BatchOptions& options = {});

/// Per configuration 1 when some robot sphere has clearance < padding + contact_tolerance (+ the
/// index's rounding allowance + the float kinematics' error bound) to an environment sphere, else
/// 0: never 0 when the exact (double) kinematics gives a clearance < padding. InputError as
/// batch_sphere_centres, or for a bad request. Joint limits are not checked.
std::vector<std::uint8_t> collide_configurations(const SphereIndex& index, const BatchRobot& robot,
                                                 std::span<const double> q,
                                                 const CollideRequest& request = {},
                                                 const BatchOptions& options = {});

/// Per configuration the smallest clearance of the robot's spheres and where it is. Clearances are
/// those of the float sphere centres (recomputed in double from them): within the kinematics'
/// error bound of the double forward_kinematics' ones. InputError as batch_sphere_centres, or for
/// a cutoff <= 0.
std::vector<ConfigurationDistance> distance_configurations(const SphereIndex& index,
                                                           const BatchRobot& robot,
                                                           std::span<const double> q,
                                                           const DistanceRequest& request = {},
                                                           const BatchOptions& options = {});

/// The largest float kinematics error bound (m) of any of the robot's spheres when its points are
/// computed relative to origin_W (m, W): what collide_configurations widens its reach by.
double batch_error_bound(const BatchRobot& robot, const Vec3& origin_W);

}  // namespace sphereguard
