#pragma once
// Levenberg-Marquardt over the six joints (Ceres' tiny-solver idea), then verification: a pose is a
// success only when every check holds; otherwise it is reported failed with the reason.
#include <random>
#include <string>

#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard {

/// Solver settings.
struct PoseSolverOptions {
  int max_iterations = 60;
  double initial_lambda = 1e-3;   ///< LM damping, relative to the diagonal of J^T J
  double step_tolerance = 1e-10;  ///< stop when the step is below this (rad)
  double cost_tolerance = 1e-16;  ///< stop when the cost drops by less than this
  /// Stop as soon as aim, stand-off and cone hold with 3/4 of their tolerances to spare (the
  /// barrier terms are then only polished, which verification does not need).
  bool early_exit = true;
};

/// The checks of a pose (docs/design.md section 5: aim <= 2 mm, stand-off <= 5 mm, cone, limits,
/// every robot sphere clear of every environment sphere).
struct PoseVerification {
  double aim_error = 0.0;        ///< distance of the target from the nozzle axis (m)
  double standoff_error = 0.0;   ///< | |t - p| - standoff | (m)
  double cone_angle = 0.0;       ///< angle between nozzle axis and -n (rad)
  bool target_in_front = false;  ///< the target lies ahead of the tip along the nozzle axis
  bool joints_in_limits = false;
  bool collision_free = false;  ///< collide() of the robot spheres is false
  double min_clearance = 0.0;   ///< smallest robot-sphere clearance (m), capped at obstacle_cutoff
  /// tip_reach_bound minus the distance the tip must be from arm_origin_W to hold the stand-off
  /// (m); negative: no pose can reach the target.
  double reach_margin = 0.0;
  bool ok = false;      ///< all of the above within tolerance
  std::string failure;  ///< first failed check and why, empty when ok
  /// The failed check's kind, for grouping repeated failures: "uncertified robot sphere", "out of
  /// reach", "joint limits", "collision", "target behind the nozzle tip", "aim error", "stand-off
  /// error", "cone angle"; empty when ok.
  std::string failure_kind;
};

/// Why the Levenberg-Marquardt iteration stopped.
enum class SolveStop {
  kTaskTolerances,   ///< aim, stand-off and cone met with room to spare (early exit)
  kCostConverged,    ///< the cost decreased by less than cost_tolerance
  kStepTooSmall,     ///< the accepted step was below step_tolerance
  kJointLimitStuck,  ///< no descent: every improving step is cut off by a joint limit
  kNoDescent,        ///< no step decreased the cost, whatever the damping
  kMaxIterations,    ///< max_iterations accepted steps
};

/// "converged on task tolerances", "max iterations", ...: for messages.
const char* to_string(SolveStop stop);

/// How one LM solve went: stop reason, costs (0.5 |r|^2) and counts.
struct SolveSummary {
  SolveStop stop = SolveStop::kMaxIterations;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;   ///< accepted steps
  int evaluations = 0;  ///< residual evaluations (trial steps included)
  int jacobians = 0;    ///< Jacobian evaluations: the start and each accepted step only
};

/// Outcome of one solve.
struct PoseResult {
  Eigen::VectorXd q;  ///< joint angles (rad), the solver's last iterate
  PoseVerification verification;
  bool success = false;  ///< == verification.ok
  int iterations = 0;    ///< accepted steps (over all attempts of a cold solve)
  double cost = 0.0;     ///< 0.5 |r|^2 at q
  SolveSummary summary;  ///< of the solve that gave q
};

/// "collision (min robot-sphere clearance -0.0123 m): robot sphere 'elbow' touches the environment
/// sphere at (x, y, z) on 'deck' (0.0000 m from it)": the robot sphere with the smallest of
/// `clearances` (one per problem.spheres, as distance_into gives them), its witness and (with
/// problem.structure) the structure part nearest to the witness centre.
std::string collision_message(const PoseProblem& problem,
                              const std::vector<SphereClearance>& clearances, double min_clearance);

/// Checks q against the target and the environment. The first failed check is named with why: a
/// robot sphere below problem.certified_robot_radius, a target out of reach (with the margin), the
/// colliding robot sphere and the structure part (when problem.structure is set), then the errors.
PoseVerification verify_pose(const PoseProblem& problem, const PoseTarget& target,
                             const Eigen::VectorXd& q, PoseWorkspace& ws);

/// Cold solve, no warm start: LM from the middle of the joint ranges, then from up to
/// attempts - 1 random configurations (drawn from rng) until one verifies; continuity off.
/// `iterations` counts all attempts; the result is the first success or the lowest-cost failure.
PoseResult solve_pose_cold(const PoseProblem& problem, const PoseTarget& target,
                           const PoseSolverOptions& options, int attempts, std::mt19937& rng,
                           PoseWorkspace& ws);

/// LM from q_start (warm start), joints kept inside their limits, then verify_pose.
PoseResult solve_pose(const PoseProblem& problem, const PoseTarget& target,
                      const Eigen::VectorXd& q_start, const PoseSolverOptions& options,
                      PoseWorkspace& ws);

}  // namespace sphereguard
