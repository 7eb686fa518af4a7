#include "plan/plan_checker.hpp"

#include "query/unchecked_queries.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard::plan_detail {

PlanChecker::PlanChecker(const PoseProblem& problem, const PlanOptions& options)
    : problem_(problem),
      ws_(make_pose_workspace(problem)),
      lever_(sphere_lever_arms(problem.model, problem.spheres)),
      segment_(options.segment) {
  // c_a + c_b > L_i + margin + 2 clearance keeps every point of the segment above the clearance
  // (docs/planning.md, "The guarantee").
  segment_.margin += 2.0 * options.clearance;
  request_.padding = options.clearance;
  probe_step_ = options.probe_step;
  probe_.resize(problem.model.num_joints());
}

bool PlanChecker::probes_clear(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (probe_step_ <= 0.0) return true;
  const double span = (b - a).cwiseAbs().maxCoeff();
  int levels = 0;
  while (span / static_cast<double>(1 << levels) > probe_step_ && levels < 16) ++levels;
  for (int level = 1; level <= levels; ++level) {
    const int count = 1 << level;
    for (int k = 1; k < count; k += 2) {
      probe_ = a + (static_cast<double>(k) / count) * (b - a);
      if (!state_valid(probe_)) return false;
    }
  }
  return true;
}

bool PlanChecker::state_valid(const Eigen::VectorXd& q) {
  ++states_checked;
  forward_kinematics(problem_.model, q, ws_.kinematics);
  set_robot_bodies(problem_, ws_);
  return !internal::collide_unchecked(problem_.environment, ws_.bodies, request_);
}

bool PlanChecker::certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, PlannedSegment& out,
                          bool probe) {
  ++segments_checked;
  if (probe && !probes_clear(a, b)) return false;
  const SegmentCheck check =
      certify_segment(problem_, lever_, a, b, segment_, ws_, segment_buffers_);
  evaluations += check.evaluations;
  if (!check.certified) return false;
  out = {check.min_clearance, check.sub_segments, check.evaluations, check.depth};
  return true;
}

}  // namespace sphereguard::plan_detail
