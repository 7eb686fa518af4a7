#include "sphereguard/pose/pose_problem.hpp"

#include <cmath>

#include "sphereguard/core/error.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

PoseWorkspace make_pose_workspace(const PoseProblem& problem) {
  const int dof = problem.model.num_joints();
  if (dof < 1 || dof > kMaxPoseJoints) {
    throw InputError("pose problem: expected a robot with 1.." + std::to_string(kMaxPoseJoints) +
                     " joints, got " + std::to_string(dof) + " joints");
  }
  validate_robot_spheres(problem.spheres, problem.model);
  PoseWorkspace ws;
  ws.kinematics = make_kinematics_data(problem.model);
  const std::size_t n = problem.spheres.spheres.size();
  ws.centres.reserve(n);
  ws.bodies.resize(n);
  ws.J3.resize(3, dof);
  ws.J6.resize(6, dof);
  ws.terms.df.setZero(kPoseTermCount, dof);
  ws.terms.clearances.resize(n);
  return ws;
}

void set_robot_bodies(const PoseProblem& problem, PoseWorkspace& ws) {
  sphere_centres(problem.spheres, ws.kinematics, ws.centres);
  ws.bodies.resize(ws.centres.size());
  for (std::size_t i = 0; i < ws.centres.size(); ++i) {
    ws.bodies[i] = {ws.centres[i], problem.spheres.spheres[i].radius};
  }
}

void evaluate_pose_terms(const PoseProblem& problem, const PoseTarget& target,
                         const Eigen::VectorXd& q, bool jacobian, PoseWorkspace& ws) {
  const RobotModel& model = problem.model;
  const PoseWeights& w = problem.weights;
  PoseTerms& out = ws.terms;
  forward_kinematics(model, q, ws.kinematics);
  const Eigen::Isometry3d& X_WT = ws.kinematics.X_WT;
  const Vec3 p = X_WT.translation();
  const Vec3 x = X_WT.linear().col(0), y = X_WT.linear().col(1), zt = X_WT.linear().col(2);
  const Vec3 e = target.target - p;
  const Vec3 z = -target.normal;
  out.tip = p;
  out.axis = zt;

  // f0, f1: target on the nozzle axis.
  out.f[0] = e.dot(x);
  out.f[1] = e.dot(y);
  // f2: nozzle within the cone around the approach direction z = -n.
  const Vec3 cross = zt.cross(z);
  const double s = cross.norm(), c = zt.dot(z);
  const double a = std::atan2(s, c);
  out.cone_angle = a;
  const double k2 = w.cone_slope;
  const double low = std::exp(-k2 * (a + target.task.cone)),
               high = std::exp(k2 * (a - target.task.cone));
  out.f[2] = low + high;
  // f3: stand-off distance.
  const double range = e.norm();
  out.f[3] = range - target.task.standoff;
  // f4: joint limits.
  const double k4 = w.limit_slope;
  out.f[4] = 0.0;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    out.f[4] += std::exp(-k4 * (q[j] - joint.min)) + std::exp(k4 * (q[j] - joint.max));
  }
  // f5: obstacles, from the clearance of every robot sphere.
  set_robot_bodies(problem, ws);
  distance_into(problem.environment, ws.bodies, DistanceRequest{problem.obstacle_cutoff},
                out.clearances);
  const double k5 = w.obstacle_slope;
  out.f[5] = 0.0;
  for (const SphereClearance& clearance : out.clearances)
    out.f[5] += std::exp(-k5 * clearance.clearance);
  if (jacobian) evaluate_pose_jacobian(problem, target, q, ws);
}

void evaluate_pose_jacobian(const PoseProblem& problem, const PoseTarget& target,
                            const Eigen::VectorXd& q, PoseWorkspace& ws) {
  const RobotModel& model = problem.model;
  PoseTerms& out = ws.terms;
  const Eigen::Isometry3d& X_WT = ws.kinematics.X_WT;
  const Vec3 x = X_WT.linear().col(0), y = X_WT.linear().col(1), zt = X_WT.linear().col(2);
  const Vec3 e = target.target - X_WT.translation();
  const Vec3 z = -target.normal;
  const Vec3 cross = zt.cross(z);
  const double s = cross.norm(), c = zt.dot(z), a = out.cone_angle, range = e.norm();
  const double k2 = problem.weights.cone_slope, k4 = problem.weights.limit_slope,
               k5 = problem.weights.obstacle_slope;
  const double low = std::exp(-k2 * (a + target.task.cone)),
               high = std::exp(k2 * (a - target.task.cone));
  tool_jacobian(model, ws.kinematics, ws.J6);
  for (int j = 0; j < model.num_joints(); ++j) {
    const Vec3 dp = ws.J6.block<3, 1>(0, j);
    const Vec3 omega = ws.J6.block<3, 1>(3, j);
    // d(e . x') = -x' . dp + e . (omega x x') = -x' . dp + omega . (x' x e).
    out.df(0, j) = -x.dot(dp) + omega.dot(x.cross(e));
    out.df(1, j) = -y.dot(dp) + omega.dot(y.cross(e));
    // a = atan2(s, c): da = c ds - s dc, dc = omega . (z' x z), ds = (cross / s) . ((omega x z') x
    // z).
    double da = 0.0;
    if (s > 1e-12) {
      const double dc = omega.dot(cross);
      const double ds = cross.dot(omega.cross(zt).cross(z)) / s;
      da = c * ds - s * dc;
    }
    out.df(2, j) = k2 * (high - low) * da;
    out.df(3, j) = range > 0.0 ? -e.dot(dp) / range : 0.0;
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    out.df(4, j) = k4 * (std::exp(k4 * (q[j] - joint.max)) - std::exp(-k4 * (q[j] - joint.min)));
    out.df(5, j) = 0.0;
  }
  // f5: dD_i/dq = g_i . d c_i / dq with g_i the unit vector from the witness to the centre.
  for (std::size_t i = 0; i < ws.centres.size(); ++i) {
    const SphereClearance& clearance = out.clearances[i];
    if (clearance.beyond_cutoff) continue;
    const Vec3 away = ws.centres[i] - problem.environment.spheres().center(
                                          static_cast<std::size_t>(clearance.witness));
    const double norm = away.norm();
    if (norm <= 0.0) continue;
    point_jacobian(model, ws.kinematics, problem.spheres.spheres[i].link, ws.centres[i], ws.J3);
    const double scale = -k5 * std::exp(-k5 * clearance.clearance) / norm;
    out.df.row(5) += scale * (away.transpose() * ws.J3);
  }
}

void weighted_residuals(const PoseWeights& w, const PoseTerms& terms, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& q_start, Residuals& r, ResidualJacobian* J) {
  const Eigen::Index dof = q.size();
  PoseTermVector weight;
  weight << w.aim, w.aim, w.cone, w.standoff, w.limits, w.obstacle;
  r.resize(kPoseTermCount + dof);
  r.head<kPoseTermCount>() = weight.cwiseProduct(terms.f);
  r.tail(dof) = w.continuity * (q - q_start);
  if (J == nullptr) return;
  J->resize(kPoseTermCount + dof, dof);
  J->topRows<kPoseTermCount>() = weight.asDiagonal() * terms.df;
  J->bottomRows(dof) = w.continuity * JointMatrix::Identity(dof, dof);
}

}  // namespace sphereguard
