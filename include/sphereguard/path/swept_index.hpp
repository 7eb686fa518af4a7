#pragma once
// What a change of the environment can break (issue 16): a spatial index of the space a
// trajectory's robot spheres sweep, so that added environment spheres find the configurations and
// segments they may touch in time proportional to the change, not to the trajectory. The swept
// bound of a straight joint-space segment is the motion bound of docs/design.md section 6: over a
// piece of it a sphere centre moves at most L_i = sum_j |dq_j| rho_ij. W frame, metres.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/path/segment_check.hpp"

namespace sphereguard {

/// The configurations and segments that may touch something new: candidates to re-check.
struct SweptCandidates {
  std::vector<int> configurations;  ///< indices into the trajectory (sorted, unique)
  std::vector<int> segments;        ///< k: the segment from configuration k to k + 1 (sorted)
};

/// The balls that bound every robot sphere over a trajectory (one per sphere per configuration,
/// one per sphere per piece of each segment), in a uniform hash grid.
class SweptIndex {
 public:
  /// Built for consecutive configurations (rad) of `model` with `spheres`; a segment is cut into
  /// pieces over which no sphere centre moves more than `piece_length` (m), so each ball is at
  /// most piece_length / 2 + r across. InputError for bad configurations or piece_length <= 0.
  SweptIndex(const RobotModel& model, const RobotSpheres& spheres,
             const std::vector<Eigen::VectorXd>& configurations, double piece_length = 0.05);

  /// Every configuration and segment whose bound comes within `radius` (m) of one of the
  /// `centres` (W, m) of added spheres: a superset of what the added spheres can collide with.
  SweptCandidates candidates(const std::vector<Vec3>& centres, double radius) const;

  std::size_t balls() const noexcept { return balls_.size(); }

 private:
  struct Ball {
    Vec3 center;
    double radius;
    std::int32_t configuration;  ///< >= 0 for a configuration's ball, else -1
    std::int32_t segment;        ///< >= 0 for a segment piece's ball, else -1
  };
  void insert(const Ball& ball);
  std::int64_t key(int x, int y, int z) const;
  double cell_ = 0.1;  // m
  std::size_t configurations_ = 0, segments_ = 0;
  std::vector<Ball> balls_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells_;  // cell -> balls
};

/// The motions a change broke: configurations that collide and segments that no longer certify.
struct BrokenMotions {
  std::vector<int> configurations;  ///< indices into the trajectory (sorted)
  std::vector<int> segments;        ///< k: configuration k -> k + 1 (sorted)
};

/// Re-checks the candidates against problem.environment (the updated environment): a
/// configuration is broken when its robot spheres collide (collide), a segment when
/// certify_segment no longer certifies it. Only the candidates are evaluated.
BrokenMotions recheck_candidates(const PoseProblem& problem,
                                 const std::vector<Eigen::VectorXd>& configurations,
                                 const SweptCandidates& candidates);

}  // namespace sphereguard
