#pragma once
// The pose problem of docs/design.md section 5: residuals f0..f5 for one target, their weights
// and slopes, and the workspace that evaluates them with analytic Jacobians.
#include <vector>

#include <Eigen/Core>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/jacobians.hpp"
#include "sphereguard/kinematics/robot_model.hpp"
#include "sphereguard/pose/task_options.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard {

/// A nozzle target: surface point t and outward unit normal n (W); approach direction z = -n.
struct PoseTarget {
  Vec3 target = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  TaskOptions task;  ///< stand-off |t - p| and the cone around z
};

/// Weights w_i (residual r_i = w_i f_i) and slopes k of the barrier terms.
struct PoseWeights {
  double aim = 1.0;              ///< f0, f1 (m)
  double cone = 0.01;            ///< f2 (dimensionless)
  double standoff = 1.0;         ///< f3 (m)
  double limits = 0.01;          ///< f4 (dimensionless)
  double obstacle = 0.01;        ///< f5 (dimensionless)
  double cone_slope = 10.0;      ///< k of f2 (1/rad)
  double limit_slope = 10.0;     ///< k_j of f4 (1/rad), the same for every joint
  double obstacle_slope = 50.0;  ///< k of f5 (1/m)
  /// Ours, not the paper's: residuals continuity * (q - q_start) (1/rad) keep joints the other
  /// terms barely see (the nozzle roll, q6 of the Denso) from drifting between waypoints. 0
  /// disables them.
  double continuity = 1e-3;
};

/// Acceptance tolerances of a verified pose.
struct PoseTolerances {
  double aim = 0.002;       ///< distance of the target from the nozzle axis (m)
  double standoff = 0.005;  ///< | |t - p| - standoff | (m)
};

/// Everything a pose solve needs that does not change between waypoints. References must outlive
/// it.
struct PoseProblem {
  const RobotModel& model;
  const RobotSpheres& spheres;
  const SphereIndex& environment;
  PoseWeights weights;
  PoseTolerances tolerances;
  double distance_cutoff = 1.0;  ///< cutoff of reported clearances and segment checks (m)
  /// Cutoff of the clearance queries inside f5 (m): beyond it exp(-k D) < exp(-k cutoff) is taken
  /// as constant (at the defaults, its weighted slope there is below 3e-5 per m).
  double obstacle_cutoff = 0.2;
  /// r of the environment's certificate (m): a robot sphere smaller than it carries no guarantee,
  /// so verify_pose, certify_segment and check_trajectory refuse it (uncertified_robot_sphere).
  /// 0 = no certificate attached (a bare sphere set): only the queries' own answers are given.
  double certified_robot_radius = 0.0;
  /// The structure the environment was made from, used only to name the part a robot sphere hits
  /// in failure messages (nearest_structure_part); null = unnamed. Must outlive the problem.
  const Structure* structure = nullptr;
};

/// The most joints a pose problem takes: its vectors and matrices are sized for it at compile time
/// (on the stack: no heap allocation) and hold the robot's n <= kMaxPoseJoints joints.
constexpr int kMaxPoseJoints = 12;
constexpr int kPoseTermCount = 6;  ///< f0 .. f5
using PoseTermVector = Eigen::Matrix<double, kPoseTermCount, 1>;
/// d f_i / d q_j: 6 x n.
using PoseTermJacobian =
    Eigen::Matrix<double, kPoseTermCount, Eigen::Dynamic, 0, kPoseTermCount, kMaxPoseJoints>;
/// A joint-space vector (rad), n entries.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPoseJoints, 1>;
/// A joint-space matrix, n x n.
using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPoseJoints, kMaxPoseJoints>;
/// w_i f_i (6), then continuity (n): 6 + n entries.
using Residuals = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kPoseTermCount + kMaxPoseJoints, 1>;
/// d r / d q: (6 + n) x n.
using ResidualJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                       kPoseTermCount + kMaxPoseJoints, kMaxPoseJoints>;

/// The unweighted terms f0..f5 at one q, and the geometry they came from (W).
struct PoseTerms {
  PoseTermVector f = PoseTermVector::Zero();  ///< f0 .. f5
  PoseTermJacobian df;                        ///< d f_i / d q_j (6 x n joints)
  Vec3 tip = Vec3::Zero();                    ///< nozzle tip p
  Vec3 axis = Vec3::UnitZ();                  ///< nozzle axis z'
  double cone_angle = 0.0;                    ///< angle between z' and -n (rad)
  std::vector<SphereClearance> clearances;    ///< one per robot sphere
};

/// Preallocated buffers for evaluating a PoseProblem (one per thread).
struct PoseWorkspace {
  KinematicsData kinematics;
  std::vector<Vec3> centres;
  std::vector<QuerySphere> bodies;
  Jacobian3 J3;
  Jacobian6 J6;
  PoseTerms terms;
};

/// Allocates a workspace for the problem's robot (InputError unless it has 1..kMaxPoseJoints
/// joints).
PoseWorkspace make_pose_workspace(const PoseProblem& problem);

/// After forward_kinematics into ws.kinematics: the robot spheres' centres (W, m) into ws.centres
/// and, with their radii, the query bodies into ws.bodies.
void set_robot_bodies(const PoseProblem& problem, PoseWorkspace& ws);

/// Evaluates f0..f5 at q (rad) and, when `jacobian`, their analytic derivatives, into ws.terms.
void evaluate_pose_terms(const PoseProblem& problem, const PoseTarget& target,
                         const Eigen::VectorXd& q, bool jacobian, PoseWorkspace& ws);

/// The derivatives d f_i / d q_j at the q of the last evaluate_pose_terms (from the workspace's
/// kinematics and clearances: no new forward kinematics or queries), into ws.terms.df.
void evaluate_pose_jacobian(const PoseProblem& problem, const PoseTarget& target,
                            const Eigen::VectorXd& q, PoseWorkspace& ws);

/// Weighted residuals of the last evaluation at q: r = (W f, continuity (q - q_start)), 6 + n
/// entries, and (when J is given) their (6 + n) x n Jacobian; r and J are resized to fit.
void weighted_residuals(const PoseWeights& weights, const PoseTerms& terms,
                        const Eigen::VectorXd& q, const Eigen::VectorXd& q_start, Residuals& r,
                        ResidualJacobian* J);

}  // namespace sphereguard
