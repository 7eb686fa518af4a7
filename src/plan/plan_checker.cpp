#include "plan/plan_checker.hpp"

#include <algorithm>

#include "sphereguard/query/queries.hpp"

namespace sphereguard::plan_detail {

PlanChecker::PlanChecker(const PoseProblem& problem, const PlanOptions& options)
    : problem_(problem),
      ws_(make_pose_workspace(problem)),
      certifier_(problem, options.segment, options.clearance),
      probe_step_(options.probe_step) {
  certifier_.set_explain_failures(false);  // the planner never reads why a segment was refused
}

void PlanChecker::configure(const PlanOptions& options) {
  certifier_.set_options(options.segment, options.clearance);
  probe_step_ = options.probe_step;
  states_checked = 0;
  segments_checked = 0;
  segments_remembered = 0;
  evaluations = 0;
  memory_ends_.clear();
  memory_.clear();
}

bool PlanChecker::step_clear(const Eigen::VectorXd& a, const Eigen::VectorXd& b, bool check_b) {
  // b alone first: most rejected steps end there, at the cost of one lane.
  if (check_b && !state_valid(b)) return false;
  if (probe_step_ <= 0.0) return true;
  const double span = (b - a).cwiseAbs().maxCoeff();
  int levels = 0;
  while (span / static_cast<double>(1 << levels) > probe_step_ && levels < 16) ++levels;
  if (levels == 0) return true;
  // Level by level, coarse to fine: the points k / 2^level with k odd, as (1 - t) a + t b.
  const auto n = static_cast<std::size_t>(a.size());
  const int count = (1 << levels) - 1;
  probes_.resize(static_cast<std::size_t>(count) * n);
  double* row = probes_.data();
  for (int level = 1; level <= levels; ++level) {
    const int points = 1 << level;
    for (int k = 1; k < points; k += 2, row += n) {
      const double t = static_cast<double>(k) / points;
      for (std::size_t j = 0; j < n; ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        row[j] = (1.0 - t) * a[jj] + t * b[jj];
      }
    }
  }
  const int invalid = certifier_.first_invalid(probes_.data(), count);
  // Every configuration of the blocks up to the first invalid one was checked.
  states_checked += invalid < 0 ? count : std::min(count, (invalid / 8 + 1) * 8);
  return invalid < 0;
}

bool PlanChecker::state_valid(const Eigen::VectorXd& q) {
  ++states_checked;
  return certifier_.first_invalid(q.data(), 1) < 0;
}

int PlanChecker::first_invalid_state(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  states_checked += 2;
  const auto n = static_cast<std::size_t>(a.size());
  probes_.resize(2 * n);
  std::copy(a.data(), a.data() + n, probes_.data());
  std::copy(b.data(), b.data() + n, probes_.data() + n);
  return certifier_.first_invalid(probes_.data(), 2);
}

const std::pair<bool, PlannedSegment>* PlanChecker::remembered(const Eigen::VectorXd& a,
                                                               const Eigen::VectorXd& b) const {
  const auto n = static_cast<std::size_t>(a.size());
  const auto same = [n](const double* x, const Eigen::VectorXd& q) {
    for (std::size_t j = 0; j < n; ++j) {
      if (x[j] != q[static_cast<Eigen::Index>(j)]) return false;
    }
    return true;
  };
  const double* ends = memory_ends_.data();
  for (std::size_t k = 0; k < memory_.size(); ++k, ends += 2 * n) {
    if ((same(ends, a) && same(ends + n, b)) || (same(ends, b) && same(ends + n, a))) {
      return &memory_[k];
    }
  }
  return nullptr;
}

bool PlanChecker::certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, PlannedSegment& out) {
  if (const auto* known = remembered(a, b)) {
    ++segments_remembered;
    if (known->first) out = known->second;
    return known->first;
  }
  ++segments_checked;
  const SegmentCheck check = certifier_.certify(a, b);
  evaluations += check.evaluations;
  const PlannedSegment certificate{check.min_clearance, check.sub_segments, check.evaluations,
                                   check.depth};
  if (memory_.size() < kRememberedSegments) {
    memory_ends_.insert(memory_ends_.end(), a.data(), a.data() + a.size());
    memory_ends_.insert(memory_ends_.end(), b.data(), b.data() + b.size());
    memory_.emplace_back(check.certified, certificate);
  }
  if (!check.certified) return false;
  out = certificate;
  return true;
}

void PlanChecker::measure_clearances(const std::vector<Eigen::VectorXd>& waypoints,
                                     std::vector<PlannedSegment>& segments) {
  if (waypoints.empty()) return;
  // Configuration 2 k is waypoint k, 2 k + 1 the midpoint of segment k: the robot's spheres of
  // all of them (double forward kinematics) in one distance query.
  const std::size_t configurations = 2 * waypoints.size() - 1;
  measured_bodies_.clear();
  for (std::size_t c = 0; c < configurations; ++c) {
    const Eigen::VectorXd& q = waypoints[c / 2];
    if (c % 2 == 0) {
      forward_kinematics(problem_.model, q, ws_.kinematics);
    } else {
      mid_ = 0.5 * (q + waypoints[c / 2 + 1]);
      forward_kinematics(problem_.model, mid_, ws_.kinematics);
    }
    set_robot_bodies(problem_, ws_);
    measured_bodies_.insert(measured_bodies_.end(), ws_.bodies.begin(), ws_.bodies.end());
  }
  const std::size_t k = measured_bodies_.size() / configurations;  // spheres per configuration
  measured_clearances_.resize(measured_bodies_.size());
  distance_into(problem_.environment, measured_bodies_, DistanceRequest{problem_.distance_cutoff},
                measured_clearances_);
  const auto least_at = [&](std::size_t c) {
    double least = measured_clearances_[c * k].clearance;
    for (std::size_t i = 1; i < k; ++i)
      least = std::min(least, measured_clearances_[c * k + i].clearance);
    return least;
  };
  for (std::size_t s = 0; s < segments.size(); ++s) {
    segments[s].min_clearance =
        std::min({least_at(2 * s), least_at(2 * s + 1), least_at(2 * s + 2)});
  }
}

}  // namespace sphereguard::plan_detail
