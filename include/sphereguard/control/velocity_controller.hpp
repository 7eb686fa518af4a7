#pragma once
// Reactive avoidance at control rate: a velocity-level controller that tracks the nozzle task
// (aim, cone, stand-off: the pose problem's terms) while velocity dampers (Faverjon & Tournassoud,
// ICRA 1987) keep every robot sphere off the certified environment spheres (so at least Ds from
// the real surface) and at least Ds from moving spheres, one small QP per control step
// (docs/control.md). World frame W; metres, radians, seconds.
#include <vector>

#include <Eigen/Core>

#include "sphereguard/control/dense_qp.hpp"
#include "sphereguard/plan/time_parameterization.hpp"
#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard {

/// A sphere moving through the scene that the environment index does not hold (a late-found
/// obstacle, a hose): centre and velocity in W at this step.
struct MovingSphere {
  Vec3 center = Vec3::Zero();    ///< m, W
  double radius = 0.0;           ///< m, >= 0
  Vec3 velocity = Vec3::Zero();  ///< m/s, W
  /// The clearance its dampers keep (m); negative: ControllerOptions::safety (an exact body).
  /// A sphere of a certified covering of a moving solid keeps env_margin instead, like the
  /// environment's.
  double keep = -1.0;
};

/// Settings of the controller.
struct ControllerOptions {
  double task_gain = 10.0;  ///< 1/s: the task residual is asked to decay as exp(-gain t)
  double damping = 1e-4;    ///< weight of |dq/dt|^2 against the task (s^2/rad^2 . m^2)
  double influence = 0.05;  ///< d_i for moving spheres: one closer than this gets a damper (m)
  /// d_i for the environment spheres (m): smaller, so that a planned motion that passes them
  /// closely (its certificate allows any clearance >= 0) is not slowed down.
  double env_influence = 0.02;
  /// d_s for the environment spheres (m): the clearance kept to them. Their certificate turns any
  /// clearance >= 0 into >= Ds from the real surface; this is the margin for the discrete steps.
  double env_margin = 0.001;
  /// d_s for moving spheres (m): exact bodies, so the scene's Ds itself (plus the same margin when
  /// the steps' discretisation must not touch it).
  double safety = 0.007;
  double damper_speed = 0.1;   ///< xi: the approach speed allowed at d = d_i (m/s)
  double limit_margin = 0.01;  ///< kept from each joint limit (rad)
  double limit_gain = 5.0;     ///< 1/s: joints approach the margin no faster than gain * room
};

/// What one control step decided.
struct ControlStep {
  Eigen::VectorXd qdot;  ///< joint velocities to apply for the next period (rad/s)
  QpStatus qp = QpStatus::kSolved;
  int qp_iterations = 0;
  int dampers = 0;  ///< bodies within the influence distance (environment and moving)
  /// Smallest robot-sphere clearance to the environment spheres now (m; the pose problem's
  /// obstacle_cutoff when none is nearer): >= 0 means >= Ds from the real surface.
  double env_clearance = 0.0;
  /// Smallest robot-sphere clearance to a moving sphere now (m; +infinity without any).
  double moving_clearance = 0.0;
  /// The task's error now: |weighted residual| (aim, cone, stand-off) for a nozzle target, |q_ref
  /// - q| (rad) for a joint reference.
  double task_error = 0.0;
  /// The damper rows could not all be met (a moving sphere closes in faster than the arm can
  /// withdraw, or the clearance is already below d_s): qdot is the least-violating one.
  bool infeasible = false;
};

/// One control step at q (rad): evaluates the pose terms (forward kinematics and the clearance
/// queries), builds the QP
///   min |J_task qdot + k r_task|^2 + damping |qdot|^2
///   s.t. n_i^T (J_i qdot - v_o) >= -xi (d - d_s) / (d_influence - d_s)  per near body,
///        |qdot_j| <= velocity limit_j, joint room kept,
/// (n_i the unit direction from the body's witness to robot sphere i, J_i its centre's Jacobian)
/// and solves it. InputError when q or the limits do not fit the problem's robot.
ControlStep control_step(const PoseProblem& problem, const PoseTarget& target,
                         const Eigen::VectorXd& q, const std::vector<MovingSphere>& moving,
                         const JointDynamicsLimits& limits, const ControllerOptions& options,
                         PoseWorkspace& ws);

/// The same step tracking a joint-space reference instead (a timed trajectory's state: q_ref,
/// qd_ref): min |qdot - qd_ref - k (q_ref - q)|^2 + damping |qdot|^2 under the same dampers and
/// joint rows. InputError as control_step, or when the reference does not fit the robot.
ControlStep control_step_to_reference(const PoseProblem& problem, const PathState& reference,
                                      const Eigen::VectorXd& q,
                                      const std::vector<MovingSphere>& moving,
                                      const JointDynamicsLimits& limits,
                                      const ControllerOptions& options, PoseWorkspace& ws);

}  // namespace sphereguard
