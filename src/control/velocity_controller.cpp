#include "sphereguard/control/velocity_controller.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/jacobians.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

void check_inputs(const PoseProblem& problem, const Eigen::VectorXd& q,
                  const JointDynamicsLimits& limits, const ControllerOptions& o) {
  const int n = problem.model.num_joints();
  if (q.size() != n || !q.allFinite()) {
    throw InputError("control_step: q needs " + std::to_string(n) + " finite joint values (rad)");
  }
  if (limits.velocity.size() != n || (limits.velocity.array() <= 0.0).any()) {
    throw InputError("control_step: one positive velocity limit per joint expected (rad/s)");
  }
  if (!(o.safety < o.influence) || !(o.env_margin < o.env_influence) || !(o.env_margin >= 0.0) ||
      !(o.env_influence <= problem.obstacle_cutoff) || !(o.damper_speed > 0.0) ||
      !(o.task_gain >= 0.0) || !(o.damping > 0.0)) {
    throw InputError(
        "control_step: need safety < influence, 0 <= env_margin < env_influence <= the "
        "problem's obstacle_cutoff (m), "
        "damper_speed > 0, task_gain >= 0 and damping > 0");
  }
}

// The damper rows: one per (robot sphere, near body), row n^T J_i, bound -xi (d - d_s) / (d_i -
// d_s) + n^T v_body.
class Dampers {
 public:
  Dampers(const PoseProblem& problem, const ControllerOptions& o, PoseWorkspace& ws)
      : problem_(problem), o_(o), ws_(ws) {}

  /// Adds a damper keeping robot sphere i, at clearance d (m) from a body whose nearest centre is
  /// `from` and which moves with v, at least d_s away once it is nearer than d_i.
  void add(std::size_t i, double d, double d_s, double d_i, const Vec3& from, const Vec3& v,
           ControlStep& step) {
    if (d >= d_i) return;
    const Vec3 away = ws_.centres[i] - from;
    if (away.norm() <= 0.0) return;
    const Vec3 n = away.normalized();
    point_jacobian(problem_.model, ws_.kinematics, problem_.spheres.spheres[i].link, ws_.centres[i],
                   ws_.J3);
    rows_.push_back(n.transpose() * ws_.J3);
    bounds_.push_back(-o_.damper_speed * (d - d_s) / (d_i - d_s) + n.dot(v));
    ++step.dampers;
  }

  const std::vector<Eigen::RowVectorXd>& rows() const { return rows_; }
  const std::vector<double>& bounds() const { return bounds_; }

 private:
  const PoseProblem& problem_;
  const ControllerOptions& o_;
  PoseWorkspace& ws_;
  std::vector<Eigen::RowVectorXd> rows_;
  std::vector<double> bounds_;
};

// Velocity limits and the joint room: qdot_j in [max(-v_j, gain (min_j + margin - q_j)),
// min(v_j, gain (max_j - margin - q_j))], as two rows each.
void add_joint_rows(const RobotModel& model, const Eigen::VectorXd& q,
                    const JointDynamicsLimits& limits, const ControllerOptions& o, DenseQp& qp,
                    Eigen::Index first) {
  const int n = model.num_joints();
  for (int j = 0; j < n; ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    const double v = limits.velocity[j];
    qp.A(first + 2 * j, j) = 1.0;
    qp.b[first + 2 * j] = std::max(-v, o.limit_gain * (joint.min + o.limit_margin - q[j]));
    qp.A(first + 2 * j + 1, j) = -1.0;
    qp.b[first + 2 * j + 1] = -std::min(v, o.limit_gain * (joint.max - o.limit_margin - q[j]));
  }
}

// The QP of one step, after ws holds the kinematics, sphere centres and clearances at q: min
// |J qdot - c|^2 + damping |qdot|^2 under the dampers and joint rows.
ControlStep damped_step(const PoseProblem& problem, const Eigen::VectorXd& q,
                        const Eigen::MatrixXd& J, const Eigen::VectorXd& c,
                        const std::vector<MovingSphere>& moving, const JointDynamicsLimits& limits,
                        const ControllerOptions& options, PoseWorkspace& ws) {
  const int n = problem.model.num_joints();
  ControlStep step;
  step.env_clearance = problem.obstacle_cutoff;
  step.moving_clearance = std::numeric_limits<double>::infinity();
  Dampers dampers(problem, options, ws);
  const SphereSet& env = problem.environment.spheres();
  for (std::size_t i = 0; i < ws.centres.size(); ++i) {
    const SphereClearance& cl = ws.terms.clearances[i];
    if (!cl.beyond_cutoff) {
      step.env_clearance = std::min(step.env_clearance, cl.clearance);
      dampers.add(i, cl.clearance, options.env_margin, options.env_influence,
                  env.center(static_cast<std::size_t>(cl.witness)), Vec3::Zero(), step);
    }
    for (const MovingSphere& m : moving) {
      const double d =
          (ws.centres[i] - m.center).norm() - problem.spheres.spheres[i].radius - m.radius;
      step.moving_clearance = std::min(step.moving_clearance, d);
      dampers.add(i, d, m.keep < 0.0 ? options.safety : m.keep, options.influence, m.center,
                  m.velocity, step);
    }
  }
  DenseQp qp;
  qp.H = J.transpose() * J + options.damping * Eigen::MatrixXd::Identity(n, n);
  qp.g = -J.transpose() * c;
  const auto rows = static_cast<Eigen::Index>(dampers.rows().size());
  qp.A = Eigen::MatrixXd::Zero(rows + 2 * n, n);
  qp.b = Eigen::VectorXd::Zero(rows + 2 * n);
  for (Eigen::Index k = 0; k < rows; ++k) {
    qp.A.row(k) = dampers.rows()[static_cast<std::size_t>(k)];
    qp.b[k] = dampers.bounds()[static_cast<std::size_t>(k)];
  }
  add_joint_rows(problem.model, q, limits, options, qp, rows);
  const QpResult solved = solve_dense_qp(qp, Eigen::VectorXd::Zero(n));
  step.qdot = solved.x;
  step.qp = solved.status;
  step.qp_iterations = solved.iterations;
  step.infeasible = solved.status == QpStatus::kInfeasible;
  return step;
}

}  // namespace

ControlStep control_step(const PoseProblem& problem, const PoseTarget& target,
                         const Eigen::VectorXd& q, const std::vector<MovingSphere>& moving,
                         const JointDynamicsLimits& limits, const ControllerOptions& options,
                         PoseWorkspace& ws) {
  check_inputs(problem, q, limits, options);
  evaluate_pose_terms(problem, target, q, true, ws);  // FK, centres, clearances, d f / d q
  // The task: aim (f0, f1), cone (f2), stand-off (f3), weighted as in the pose problem.
  const PoseWeights& w = problem.weights;
  const Eigen::Vector4d weight(w.aim, w.aim, w.cone, w.standoff);
  const Eigen::Vector4d r = weight.cwiseProduct(ws.terms.f.head<4>());
  const Eigen::MatrixXd J = weight.asDiagonal() * ws.terms.df.topRows<4>();
  ControlStep step =
      damped_step(problem, q, J, -options.task_gain * r, moving, limits, options, ws);
  step.task_error = r.norm();
  return step;
}

ControlStep control_step_to_reference(const PoseProblem& problem, const PathState& reference,
                                      const Eigen::VectorXd& q,
                                      const std::vector<MovingSphere>& moving,
                                      const JointDynamicsLimits& limits,
                                      const ControllerOptions& options, PoseWorkspace& ws) {
  check_inputs(problem, q, limits, options);
  const int n = problem.model.num_joints();
  if (reference.q.size() != n || reference.qd.size() != n || !reference.q.allFinite() ||
      !reference.qd.allFinite()) {
    throw InputError("control_step_to_reference: the reference needs " + std::to_string(n) +
                     " finite joint values and velocities");
  }
  forward_kinematics(problem.model, q, ws.kinematics);
  set_robot_bodies(problem, ws);
  ws.terms.clearances.resize(ws.bodies.size());
  distance_into(problem.environment, ws.bodies, DistanceRequest{problem.obstacle_cutoff},
                ws.terms.clearances);
  const Eigen::VectorXd error = reference.q - q;
  ControlStep step =
      damped_step(problem, q, Eigen::MatrixXd::Identity(n, n),
                  reference.qd + options.task_gain * error, moving, limits, options, ws);
  step.task_error = error.norm();
  return step;
}

}  // namespace sphereguard
