#include "sphereguard/path/segment_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "path/segment_certifier_bound.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

// |v| as hypot(hypot(x, y), z): for (a, 0, d) exactly std::hypot(a, d).
double length(const Vec3& v) {
  return std::hypot(std::hypot(v.x(), v.y()), v.z());
}

// Clearance of every robot sphere at q (m; the cutoff stands for "at least the cutoff") and its
// centre's distance from every joint axis (m, spheres x joints; 0 for joints after its link).
void clearances_at(const PoseProblem& problem, const Eigen::VectorXd& q, PoseWorkspace& ws,
                   Eigen::VectorXd& out, Eigen::MatrixXd& axis) {
  forward_kinematics(problem.model, q, ws.kinematics);
  set_robot_bodies(problem, ws);
  distance_into(problem.environment, ws.bodies, DistanceRequest{problem.distance_cutoff},
                ws.terms.clearances);
  const auto k = static_cast<Eigen::Index>(ws.centres.size());
  const int n = problem.model.num_joints();
  out.resize(k);
  axis.setZero(k, n);
  for (Eigen::Index i = 0; i < k; ++i) {
    out[i] = ws.terms.clearances[static_cast<std::size_t>(i)].clearance;
    const Vec3& p = ws.centres[static_cast<std::size_t>(i)];
    const int link = problem.spheres.spheres[static_cast<std::size_t>(i)].link;
    for (int j = 0; j < std::min(link, n); ++j) {
      const Eigen::Isometry3d& J = ws.kinematics.X_WJ[static_cast<std::size_t>(j)];
      axis(i, j) = J.linear().col(2).cross(p - J.translation()).norm();
    }
  }
}

struct Bisection {
  const PoseProblem& problem;
  const Eigen::MatrixXd& lever;
  const SegmentCheckOptions& options;
  PoseWorkspace& ws;
  SegmentWorkspace& buffers;
  SegmentCheck& check;
  internal::MotionBound bound;

  // qa -> qb at `depth`; a midpoint goes to buffers.q[depth] (the sub-segments use the deeper
  // slots only, so the midpoint stays put for the second half).
  // The ends' clearances c and axis distances D (clearances_at).
  struct End {
    const Eigen::VectorXd& q;
    const Eigen::VectorXd& c;
    const Eigen::MatrixXd& axis;
  };

  // Whether every sphere is clear on a -> b: c_a + c_b > L_i + margin (the lever-arm bound), or
  // (c_a - margin) M_b + (c_b - margin) M_a > M_a M_b with M = sum_j dq_j min(rho_ij, D_ij) at
  // each end (the axis-distance bound from either end, design.md section 6).
  bool clear(const End& a, const End& b) {
    buffers.reach.noalias() = lever * buffers.dq;  // L_i per sphere
    buffers.reach_a.noalias() = a.axis.cwiseMin(lever) * buffers.dq;
    buffers.reach_b.noalias() = b.axis.cwiseMin(lever) * buffers.dq;
    // Half the axis-distance bound is not a bound: the tests' negative control only.
    const double scale = bound == internal::MotionBound::kHalvedAxisDistance ? 0.5 : 1.0;
    for (Eigen::Index i = 0; i < a.c.size(); ++i) {
      if (a.c[i] + b.c[i] > buffers.reach[i] + options.margin) continue;
      if (bound == internal::MotionBound::kLeverArms) return false;
      const double ma = scale * buffers.reach_a[i], mb = scale * buffers.reach_b[i];
      if ((a.c[i] - options.margin) * mb + (b.c[i] - options.margin) * ma > ma * mb) continue;
      return false;
    }
    return true;
  }

  bool run(const End& a, const End& b, int depth) {
    check.depth = std::max(check.depth, depth);
    if (a.c.minCoeff() <= 0.0 || b.c.minCoeff() <= 0.0) return false;  // an end touches
    buffers.dq = (b.q - a.q).cwiseAbs();
    if (clear(a, b)) {
      ++check.sub_segments;
      return true;
    }
    if (depth >= options.max_depth) return false;
    Eigen::VectorXd& qm = buffers.q[static_cast<std::size_t>(depth)];
    Eigen::VectorXd& cm = buffers.c[static_cast<std::size_t>(depth)];
    Eigen::MatrixXd& dm = buffers.axis[static_cast<std::size_t>(depth)];
    qm = 0.5 * (a.q + b.q);
    clearances_at(problem, qm, ws, cm, dm);
    ++check.evaluations;
    check.min_clearance = std::min(check.min_clearance, cm.minCoeff());
    const End m{qm, cm, dm};
    return run(a, m, depth + 1) && run(m, b, depth + 1);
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
  return internal::certify_segment_with(problem, lever_arms, q_a, q_b, options, ws, buffers,
                                        internal::MotionBound::kAxisDistance);
}

SegmentCheck internal::certify_segment_with(const PoseProblem& problem,
                                            const Eigen::MatrixXd& lever_arms,
                                            const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                                            const SegmentCheckOptions& options, PoseWorkspace& ws,
                                            SegmentWorkspace& buffers, MotionBound bound) {
  SegmentCheck check;
  check.failure = uncertified_robot_sphere(problem.spheres, problem.certified_robot_radius);
  if (!check.failure.empty()) return check;  // the certificate says nothing about this robot
  Eigen::VectorXd& ca = buffers.c_a;
  Eigen::VectorXd& cb = buffers.c_b;
  clearances_at(problem, q_a, ws, ca, buffers.axis_a);
  clearances_at(problem, q_b, ws, cb, buffers.axis_b);
  check.evaluations = 2;
  check.min_clearance = std::min(ca.minCoeff(), cb.minCoeff());
  // The float search may name a centre up to twice the index's rounding allowance farther than
  // the nearest (docs/queries.md): every bound demands that much more slack.
  SegmentCheckOptions demand = options;
  double largest = 0.0;
  for (const RobotSphere& s : problem.spheres.spheres) largest = std::max(largest, s.radius);
  demand.margin += 2.0 * problem.environment.rounding_allowance(problem.distance_cutoff + largest +
                                                                problem.environment.radius());
  // One slot per depth, sized before the bisection: it holds references into them.
  const auto depths = static_cast<std::size_t>(std::max(options.max_depth, 0));
  if (buffers.q.size() < depths) {
    buffers.q.resize(depths);
    buffers.c.resize(depths);
    buffers.axis.resize(depths);
  }
  Bisection bisection{problem, lever_arms, demand, ws, buffers, check, bound};
  check.certified = bisection.run({q_a, ca, buffers.axis_a}, {q_b, cb, buffers.axis_b}, 0);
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
