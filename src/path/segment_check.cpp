#include "sphereguard/path/segment_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

// |v| as hypot(hypot(x, y), z): for (a, 0, d) exactly std::hypot(a, d).
double length(const Vec3& v) {
  return std::hypot(std::hypot(v.x(), v.y()), v.z());
}

// Clearance of every robot sphere at q (m); the cutoff stands for "at least the cutoff".
void clearances_at(const PoseProblem& problem, const Eigen::VectorXd& q, PoseWorkspace& ws,
                   Eigen::VectorXd& out) {
  forward_kinematics(problem.model, q, ws.kinematics);
  set_robot_bodies(problem, ws);
  distance_into(problem.environment, ws.bodies, DistanceRequest{problem.distance_cutoff},
                ws.terms.clearances);
  out.resize(static_cast<Eigen::Index>(ws.centres.size()));
  for (std::size_t i = 0; i < ws.centres.size(); ++i)
    out[static_cast<Eigen::Index>(i)] = ws.terms.clearances[i].clearance;
}

struct Bisection {
  const PoseProblem& problem;
  const Eigen::MatrixXd& lever;
  const SegmentCheckOptions& options;
  PoseWorkspace& ws;
  SegmentWorkspace& buffers;
  SegmentCheck& check;

  // qa -> qb at `depth`; a midpoint goes to buffers.q[depth] (the sub-segments use the deeper
  // slots only, so the midpoint stays put for the second half).
  bool run(const Eigen::VectorXd& qa, const Eigen::VectorXd& ca, const Eigen::VectorXd& qb,
           const Eigen::VectorXd& cb, int depth) {
    check.depth = std::max(check.depth, depth);
    if (ca.minCoeff() <= 0.0 || cb.minCoeff() <= 0.0) return false;  // an end touches
    buffers.dq = (qb - qa).cwiseAbs();
    buffers.reach.noalias() = lever * buffers.dq;  // L_i per sphere
    if (((ca + cb).array() > buffers.reach.array() + options.margin).all()) {
      ++check.sub_segments;
      return true;
    }
    if (depth >= options.max_depth) return false;
    Eigen::VectorXd& qm = buffers.q[static_cast<std::size_t>(depth)];
    Eigen::VectorXd& cm = buffers.c[static_cast<std::size_t>(depth)];
    qm = 0.5 * (qa + qb);
    clearances_at(problem, qm, ws, cm);
    ++check.evaluations;
    check.min_clearance = std::min(check.min_clearance, cm.minCoeff());
    return run(qa, ca, qm, cm, depth + 1) && run(qm, cm, qb, cb, depth + 1);
  }
};

}  // namespace

Eigen::MatrixXd sphere_lever_arms(const RobotModel& model, const RobotSpheres& spheres) {
  const int n = model.num_joints();
  Eigen::MatrixXd rho = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(spheres.spheres.size()), n);
  for (std::size_t i = 0; i < spheres.spheres.size(); ++i) {
    const RobotSphere& s = spheres.spheres[i];
    // Joint j (1-based) turns about the z axis of its joint frame J_j through its origin; the
    // chain centre -> L_link -> J_link -> L_{link-1} -> J_{link-1} -> ... -> J_j of frame origins
    // has the lengths |center_L|, |X_JL.t|, |X_PJ.t|, ... whatever the angles (for a DH joint
    // |X_JL.t| = sqrt(a^2 + d^2) and X_PJ = I).
    double tail = s.center_L.norm();
    for (int j = s.link; j >= 1; --j) {
      const Joint& joint = model.joints[static_cast<std::size_t>(j - 1)];
      tail += length(joint.X_JL.translation());
      rho(static_cast<Eigen::Index>(i), j - 1) = tail;
      tail += length(joint.X_PJ.translation());
    }
  }
  return rho;
}

SegmentCheck certify_segment(const PoseProblem& problem, const Eigen::MatrixXd& lever_arms,
                             const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                             const SegmentCheckOptions& options, PoseWorkspace& ws) {
  SegmentWorkspace buffers;
  return certify_segment(problem, lever_arms, q_a, q_b, options, ws, buffers);
}

SegmentCheck certify_segment(const PoseProblem& problem, const Eigen::MatrixXd& lever_arms,
                             const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                             const SegmentCheckOptions& options, PoseWorkspace& ws,
                             SegmentWorkspace& buffers) {
  SegmentCheck check;
  check.failure = uncertified_robot_sphere(problem.spheres, problem.certified_robot_radius);
  if (!check.failure.empty()) return check;  // the certificate says nothing about this robot
  Eigen::VectorXd& ca = buffers.c_a;
  Eigen::VectorXd& cb = buffers.c_b;
  clearances_at(problem, q_a, ws, ca);
  clearances_at(problem, q_b, ws, cb);
  check.evaluations = 2;
  check.min_clearance = std::min(ca.minCoeff(), cb.minCoeff());
  // One slot per depth, sized before the bisection: it holds references into them.
  const auto depths = static_cast<std::size_t>(std::max(options.max_depth, 0));
  if (buffers.q.size() < depths) {
    buffers.q.resize(depths);
    buffers.c.resize(depths);
  }
  Bisection bisection{problem, lever_arms, options, ws, buffers, check};
  check.certified = bisection.run(q_a, ca, q_b, cb, 0);
  if (!check.certified) {
    char text[200];
    if (check.min_clearance <= 0.0) {
      std::snprintf(text, sizeof text,
                    "a robot sphere touches the environment on the motion (clearance %.4f m)",
                    check.min_clearance);
    } else {
      std::snprintf(text, sizeof text,
                    "the motion bound does not hold after %d bisections (smallest clearance "
                    "%.4f m)",
                    options.max_depth, check.min_clearance);
    }
    check.failure = text;
  }
  return check;
}

}  // namespace sphereguard
