// Shortening a certified path: random shortcuts and waypoint pruning, each change kept only when
// every new segment is certified.
#include <utility>

#include "plan/plan_checker.hpp"

namespace sphereguard::plan_detail {

void prune_waypoints(PlanChecker& checker, PlanPath& path) {
  const std::size_t m = path.waypoints.size();
  if (m < 3) return;
  const std::vector<Eigen::VectorXd>& w = path.waypoints;
  PlanPath kept;
  kept.waypoints.reserve(m);
  kept.segments.reserve(m - 1);
  kept.waypoints.push_back(w[0]);
  for (std::size_t anchor = 0; anchor + 1 < m;) {
    // The farthest waypoint that certifies directly from the anchor, else the next one.
    std::size_t next = anchor + 1;
    PlannedSegment segment = path.segments[anchor];
    for (std::size_t j = m - 1; j > anchor + 1; --j) {
      if (checker.certify(w[anchor], w[j], segment)) {
        next = j;
        break;
      }
    }
    kept.segments.push_back(segment);
    kept.waypoints.push_back(w[next]);
    anchor = next;
  }
  path = std::move(kept);
}

void shortcut_path(PlanChecker& checker, PlanRandom& random, int iterations, double min_gain,
                   Clock::time_point deadline, bool defer_pieces, PlanPath& path) {
  Eigen::VectorXd a, b;
  for (int it = 0; it < iterations && Clock::now() < deadline; ++it) {
    std::vector<Eigen::VectorXd>& w = path.waypoints;
    const int segments = static_cast<int>(w.size()) - 1;
    if (segments < 2) return;  // one straight segment is as short as it gets
    int i = random.index(segments), j = random.index(segments);
    const double ti = random.uniform(), tj = random.uniform();
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    a = w[ui] + ti * (w[ui + 1] - w[ui]);
    b = w[uj] + tj * (w[uj + 1] - w[uj]);
    double along = (w[ui + 1] - a).norm() + (b - w[uj]).norm();
    for (std::size_t k = ui + 1; k < uj; ++k) along += (w[k + 1] - w[k]).norm();
    // Only shortcuts that gain at least min_gain of the path's length are tried: a small one
    // costs three certifications (about 250 configurations tested) like a large one.
    if ((b - a).norm() > along - min_gain * joint_path_length(w)) continue;
    PlannedSegment to_a, across, from_b;
    // The shortcut first (it is the one likely to fail); the pieces lie on certified segments.
    if (!checker.certify(a, b, across)) continue;
    if (!defer_pieces &&
        (!checker.certify(w[ui], a, to_a) || !checker.certify(b, w[uj + 1], from_b))) {
      continue;
    }
    PlanPath next;
    next.waypoints.reserve(w.size() + 2);
    next.segments.reserve(w.size() + 1);
    next.waypoints.insert(next.waypoints.end(), w.begin(), w.begin() + i + 1);
    next.waypoints.push_back(a);
    next.waypoints.push_back(b);
    next.waypoints.insert(next.waypoints.end(), w.begin() + j + 1, w.end());
    next.segments.insert(next.segments.end(), path.segments.begin(), path.segments.begin() + i);
    next.segments.push_back(to_a);
    next.segments.push_back(across);
    next.segments.push_back(from_b);
    next.segments.insert(next.segments.end(), path.segments.begin() + j + 1, path.segments.end());
    path = std::move(next);
  }
}

bool certify_deferred(PlanChecker& checker, PlanPath& path) {
  for (std::size_t k = 0; k < path.segments.size(); ++k) {
    if (certified(path.segments[k])) continue;
    if (!checker.certify(path.waypoints[k], path.waypoints[k + 1], path.segments[k])) {
      return false;
    }
  }
  return true;
}

}  // namespace sphereguard::plan_detail
