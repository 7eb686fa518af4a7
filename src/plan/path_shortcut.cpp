// Shortening a certified path: random shortcuts and waypoint pruning, each change kept only when
// every new segment is certified.
#include <utility>
#include <vector>

#include "plan/plan_checker.hpp"

namespace sphereguard::plan_detail {

void prune_waypoints(PlanChecker& checker, double min_gain, PlanPath& path) {
  std::vector<Eigen::VectorXd>& w = path.waypoints;
  std::vector<PlannedSegment>& segments = path.segments;
  const std::size_t m = w.size();
  if (m < 3) return;
  // A skip that gains little costs a certification like a large one (about 40 configurations
  // tested) and mostly replaces pieces that are cheaper to certify. 0: every skip is tried.
  const double least = min_gain * joint_path_length(w);
  // Compacted in place, with no allocation: kept waypoint k is swapped down to w[k] (the places
  // between are read no more) and its segment to the next kept one goes to segments[k].
  std::size_t kept = 0;  // w[kept]: the anchor
  for (std::size_t anchor = 0; anchor + 1 < m;) {
    // The farthest waypoint that certifies directly from the anchor, else the next one.
    std::size_t next = anchor + 1;
    PlannedSegment segment = segments[anchor];
    // along: the path's length from the anchor (now w[kept]) to waypoint j. The gain of skipping
    // to j, along - |w_j - w_kept|, never grows as j comes nearer (the triangle inequality).
    double along = (w[anchor + 1] - w[kept]).norm();
    for (std::size_t k = anchor + 1; k + 1 < m; ++k) along += (w[k + 1] - w[k]).norm();
    for (std::size_t j = m - 1; j > anchor + 1; --j) {
      if (j + 1 < m) along -= (w[j + 1] - w[j]).norm();
      if (least > 0.0 && (w[j] - w[kept]).norm() > along - least) break;
      if (checker.certify(w[kept], w[j], segment)) {
        next = j;
        break;
      }
    }
    segments[kept] = segment;
    if (kept + 1 != next) std::swap(w[kept + 1], w[next]);
    ++kept;
    anchor = next;
  }
  w.resize(kept + 1);
  segments.resize(kept);
}

void shortcut_path(PlanChecker& checker, PlanRandom& random, int iterations, double min_gain,
                   Clock::time_point deadline, bool defer_pieces, PlanPath& path) {
  Eigen::VectorXd& a = checker.scratch_a;
  Eigen::VectorXd& b = checker.scratch_b;
  for (int it = 0; it < iterations && Clock::now() < deadline; ++it) {
    std::vector<Eigen::VectorXd>& w = path.waypoints;
    const int segments = static_cast<int>(w.size()) - 1;
    if (segments < 2) return;  // one straight segment is as short as it gets
    // Two different segments (a shortcut within one straight segment gains nothing).
    int i = random.index(segments), j = random.index(segments - 1);
    if (j >= i) ++j;
    const double ti = random.uniform(), tj = random.uniform();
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
    // In place: waypoints i + 1 .. j become a, b (reusing their vectors); segments i .. j become
    // to_a, across, from_b.
    w[ui + 1] = a;
    if (j > i + 1) {
      w[ui + 2] = b;
      w.erase(w.begin() + i + 3, w.begin() + j + 1);
    } else {
      w.insert(w.begin() + i + 2, b);
    }
    std::vector<PlannedSegment>& s = path.segments;
    s.erase(s.begin() + i, s.begin() + j + 1);
    s.insert(s.begin() + i, {to_a, across, from_b});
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
