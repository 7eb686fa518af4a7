#include "sphereguard/pose/pose_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Cholesky>

#include "query/unchecked_queries.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

void clamp_to_limits(const RobotModel& model, Eigen::VectorXd& q) {
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    q[j] = std::clamp(q[j], joint.min, joint.max);
  }
}

std::string describe(const char* what, double value, double limit, const char* unit) {
  char text[160];
  std::snprintf(text, sizeof text, "%s %.4g %s exceeds %.4g %s", what, value, unit, limit, unit);
  return text;
}

// The geometric checks (aim, stand-off, cone) hold with a fraction of their tolerances to spare.
bool meets_tolerances(const PoseProblem& problem, const PoseTarget& target, const PoseTerms& terms,
                      double fraction) {
  const Vec3 e = target.target - terms.tip;
  const double along = e.dot(terms.axis);
  return along > 0.0 && (e - along * terms.axis).norm() < fraction * problem.tolerances.aim &&
         std::abs(e.norm() - target.task.standoff) < fraction * problem.tolerances.standoff &&
         terms.cone_angle < target.task.cone;
}

}  // namespace

std::string collision_message(const PoseProblem& problem,
                              const std::vector<SphereClearance>& clearances,
                              double min_clearance) {
  std::size_t worst = 0;
  for (std::size_t i = 1; i < clearances.size(); ++i) {
    if (clearances[i].clearance < clearances[worst].clearance) worst = i;
  }
  char text[320];
  std::snprintf(text, sizeof text, "collision (min robot-sphere clearance %.4f m)", min_clearance);
  std::string out = text;
  if (worst >= clearances.size() || worst >= problem.spheres.spheres.size()) return out;
  out += ": robot sphere '" + problem.spheres.spheres[worst].name + "'";
  const std::int64_t witness = clearances[worst].witness;
  if (witness < 0) return out;
  const Vec3 e = problem.environment.spheres().center(static_cast<std::size_t>(witness));
  out += " touches the environment sphere at (";
  std::snprintf(text, sizeof text, "%.3f, %.3f, %.3f)", e.x(), e.y(), e.z());
  out += text;
  if (problem.structure != nullptr) {
    const StructurePart part = nearest_structure_part(*problem.structure, e);
    if (!part.name.empty()) {
      std::snprintf(text, sizeof text, " on '%s' (%.4f m from it)", part.name.c_str(),
                    part.distance);
      out += text;
    }
  }
  return out;
}

PoseVerification verify_pose(const PoseProblem& problem, const PoseTarget& target,
                             const Eigen::VectorXd& q, PoseWorkspace& ws) {
  evaluate_pose_terms(problem, target, q, false, ws);
  const PoseTerms& t = ws.terms;
  PoseVerification v;
  const Vec3 e = target.target - t.tip;
  const double along = e.dot(t.axis);
  v.aim_error = (e - along * t.axis).norm();
  v.standoff_error = std::abs(e.norm() - target.task.standoff);
  v.cone_angle = t.cone_angle;
  v.target_in_front = along > 0.0;
  v.joints_in_limits = joints_in_limits(problem.model, q);
  v.collision_free = !internal::collide_unchecked(problem.environment, ws.bodies, {});
  v.min_clearance = problem.obstacle_cutoff;  // clearances above it are reported as the cutoff
  for (const SphereClearance& c : t.clearances)
    v.min_clearance = std::min(v.min_clearance, c.clearance);

  const PoseTolerances& tol = problem.tolerances;
  const std::string uncertified =
      uncertified_robot_sphere(problem.spheres, problem.certified_robot_radius);
  // The tip must be within [standoff - tol, standoff + tol] of the target, so at least `need` from
  // the arm's origin; the arm reaches at most tip_reach_bound.
  const double base_distance = (target.target - arm_origin_W(problem.model)).norm();
  const double need = std::max({0.0, base_distance - target.task.standoff - tol.standoff,
                                target.task.standoff - tol.standoff - base_distance});
  const double reach = tip_reach_bound(problem.model);
  v.reach_margin = reach - need;
  char text[320];
  if (!uncertified.empty()) {
    v.failure = uncertified;
    v.failure_kind = "uncertified robot sphere";
  } else if (v.reach_margin < 0.0) {
    std::snprintf(text, sizeof text,
                  "out of reach (margin %.3f m): the target is %.3f m from the arm's base, the "
                  "nozzle tip must be %.3f m from it for the %.3f m stand-off and reaches at most "
                  "%.3f m",
                  v.reach_margin, base_distance, need, target.task.standoff, reach);
    v.failure = text;
    v.failure_kind = "out of reach";
  } else if (!v.joints_in_limits) {
    v.failure =
        joint_limits_message(problem.model, q, first_joint_outside_limits(problem.model, q));
    v.failure_kind = "joint limits";
  } else if (!v.collision_free) {
    v.failure = collision_message(problem, t.clearances, v.min_clearance);
    v.failure_kind = "collision";
  } else if (!v.target_in_front) {
    std::snprintf(text, sizeof text,
                  "target behind the nozzle tip (%.3f m behind it along the nozzle axis)", -along);
    v.failure = text;
    v.failure_kind = "target behind the nozzle tip";
  } else if (v.aim_error > tol.aim) {
    v.failure = describe("aim error", v.aim_error * 1e3, tol.aim * 1e3, "mm");
    v.failure_kind = "aim error";
  } else if (v.standoff_error > tol.standoff) {
    v.failure = describe("stand-off error", v.standoff_error * 1e3, tol.standoff * 1e3, "mm");
    v.failure_kind = "stand-off error";
  } else if (v.cone_angle > target.task.cone) {
    v.failure =
        describe("cone angle", v.cone_angle * 180 / M_PI, target.task.cone * 180 / M_PI, "deg");
    v.failure_kind = "cone angle";
  }
  // Near the reach bound a failed aim or stand-off is most likely the arm's reach: say so.
  if ((v.failure_kind == "aim error" || v.failure_kind == "stand-off error" ||
       v.failure_kind == "target behind the nozzle tip") &&
      v.reach_margin < 0.1) {
    std::snprintf(text, sizeof text, " (near the arm's reach: margin %.3f m)", v.reach_margin);
    v.failure += text;
  }
  v.ok = v.failure.empty();
  return v;
}

PoseResult solve_pose_cold(const PoseProblem& problem, const PoseTarget& target,
                           const PoseSolverOptions& options, int attempts, std::mt19937& rng,
                           PoseWorkspace& ws) {
  // No warm start to stay close to: the continuity terms would only bias the answer.
  PoseProblem cold = problem;
  cold.weights.continuity = 0.0;
  PoseResult best;
  for (int attempt = 0; attempt < std::max(1, attempts); ++attempt) {
    Eigen::VectorXd start(problem.model.num_joints());
    for (int j = 0; j < start.size(); ++j) {
      const Joint& joint = problem.model.joints[static_cast<std::size_t>(j)];
      // First the middle of every joint range, then random configurations.
      start[j] = attempt == 0 ? 0.5 * (joint.min + joint.max)
                              : std::uniform_real_distribution<double>(joint.min, joint.max)(rng);
    }
    PoseResult result = solve_pose(cold, target, start, options, ws);
    result.iterations += best.iterations;
    if (result.success || attempt == 0 || result.cost < best.cost) best = std::move(result);
    if (best.success) break;
  }
  return best;
}

PoseResult solve_pose(const PoseProblem& problem, const PoseTarget& target,
                      const Eigen::VectorXd& q_start, const PoseSolverOptions& options,
                      PoseWorkspace& ws) {
  PoseResult result;
  SolveSummary& summary = result.summary;
  Eigen::VectorXd q = q_start;
  clamp_to_limits(problem.model, q);
  const Eigen::VectorXd q_ref = q;  // the continuity terms pull towards the (clamped) start
  Residuals r, r_new;
  ResidualJacobian J;
  evaluate_pose_terms(problem, target, q, true, ws);
  weighted_residuals(problem.weights, ws.terms, q, q_ref, r, &J);
  summary.evaluations = summary.jacobians = 1;
  double cost = 0.5 * r.squaredNorm();
  summary.initial_cost = cost;
  double lambda = options.initial_lambda;
  Eigen::VectorXd q_new(q.size());
  summary.stop = SolveStop::kMaxIterations;
  int iteration = 0;
  // A cost past double's range (the obstacle term's exp(-k D) of a body deep in the structure)
  // gives no usable gradient: no step is taken, and verification says why the start fails.
  if (!std::isfinite(cost) || !J.allFinite()) summary.stop = SolveStop::kNoDescent;
  for (; iteration < options.max_iterations && std::isfinite(cost) && J.allFinite(); ++iteration) {
    const JointMatrix A = J.transpose() * J;
    const JointVector g = J.transpose() * r;
    bool accepted = false, clamped = false;
    double step = 0.0, cost_new = cost;
    while (lambda < 1e12) {
      // Marquardt scaling with a floor: a joint the residuals barely see (the nozzle roll, q6,
      // of the Denso, when the nozzle lies on its axis) gets no large step from a tiny gradient.
      JointMatrix damped = A;
      const double floor = 1e-3 * A.diagonal().maxCoeff() + 1e-12;
      for (Eigen::Index i = 0; i < A.rows(); ++i) damped(i, i) += lambda * std::max(A(i, i), floor);
      const JointVector delta = -damped.llt().solve(g);  // damped: symmetric positive definite
      if (!delta.allFinite()) break;                     // not accepted: no descent
      q_new = q + delta;
      clamp_to_limits(problem.model, q_new);
      clamped = (q_new - (q + delta)).squaredNorm() > 0.25 * delta.squaredNorm();
      step = (q_new - q).norm();
      // A trial step needs only its residuals; the Jacobian is evaluated once it is accepted.
      evaluate_pose_terms(problem, target, q_new, false, ws);
      weighted_residuals(problem.weights, ws.terms, q_new, q_ref, r_new, nullptr);
      ++summary.evaluations;
      cost_new = 0.5 * r_new.squaredNorm();
      if (cost_new < cost) {
        accepted = true;
        break;
      }
      lambda *= 4.0;
      if (step < options.step_tolerance) break;
    }
    if (!accepted) {
      summary.stop = clamped                         ? SolveStop::kJointLimitStuck
                     : step < options.step_tolerance ? SolveStop::kStepTooSmall
                                                     : SolveStop::kNoDescent;
      break;
    }
    const double decrease = cost - cost_new;
    q = q_new;
    r = r_new;
    evaluate_pose_jacobian(problem, target, q, ws);  // the workspace still holds the trial step
    weighted_residuals(problem.weights, ws.terms, q, q_ref, r, &J);
    ++summary.jacobians;
    cost = cost_new;
    lambda = std::max(lambda / 3.0, 1e-12);
    const bool task = options.early_exit && meets_tolerances(problem, target, ws.terms, 0.25);
    if (task || step < options.step_tolerance || decrease < options.cost_tolerance) {
      summary.stop = task                            ? SolveStop::kTaskTolerances
                     : step < options.step_tolerance ? SolveStop::kStepTooSmall
                                                     : SolveStop::kCostConverged;
      ++iteration;
      break;
    }
  }
  summary.iterations = iteration;
  summary.final_cost = cost;
  result.q = q;
  result.iterations = iteration;
  result.cost = cost;
  result.verification = verify_pose(problem, target, q, ws);
  result.success = result.verification.ok;
  return result;
}

const char* to_string(SolveStop stop) {
  switch (stop) {
    case SolveStop::kTaskTolerances:
      return "converged on task tolerances";
    case SolveStop::kCostConverged:
      return "cost converged";
    case SolveStop::kStepTooSmall:
      return "step too small";
    case SolveStop::kJointLimitStuck:
      return "joint limit stuck";
    case SolveStop::kNoDescent:
      return "no descent";
    case SolveStop::kMaxIterations:
      return "max iterations";
  }
  return "unknown";
}

}  // namespace sphereguard
