#include "sphereguard/path/path_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "query/unchecked_queries.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/path/joint_steps.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

Eigen::VectorXd random_configuration(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    q[j] = std::uniform_real_distribution<double>(joint.min, joint.max)(rng);
  }
  return q;
}

}  // namespace

WaypointResult solve_waypoint(const PoseProblem& problem, const PoseTarget& target,
                              const Eigen::VectorXd& warm, const TrackOptions& options,
                              std::mt19937& rng, PoseWorkspace& ws) {
  WaypointResult out;
  PoseResult best;
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    Eigen::VectorXd start = warm;
    if (attempt > 0 && attempt <= options.restarts / 2) {
      std::uniform_real_distribution<double> jitter(-0.5, 0.5);
      for (int j = 0; j < start.size(); ++j) start[j] += jitter(rng) * attempt / 4.0;
    } else if (attempt > options.restarts / 2) {
      start = random_configuration(problem.model, rng);
    }
    PoseResult result = solve_pose(problem, target, start, options.solver, ws);
    out.attempts = attempt + 1;
    if (result.success) {
      best = std::move(result);
      break;
    }
    if (attempt == 0 || result.cost < best.cost) best = std::move(result);
  }
  // A random restart may land a full turn away: report the turn equivalent of every joint nearest
  // the previous waypoint (the same pose), verified again at the angles reported.
  out.q = nearest_turns(problem.model, warm, best.q);
  out.verification = out.q == best.q ? best.verification : verify_pose(problem, target, out.q, ws);
  out.solved = out.verification.ok;
  out.failure = out.verification.failure;
  out.solver = best.summary;
  if (!out.solved) {
    // Why the best attempt's solver stopped, so that a reader can tell "stuck at a joint limit"
    // from "no descent" or "out of iterations".
    char why[160];
    std::snprintf(why, sizeof why, " [solver: %s after %d iterations, cost %.3g -> %.3g; %d %s]",
                  to_string(best.summary.stop), best.summary.iterations, best.summary.initial_cost,
                  best.summary.final_cost, out.attempts,
                  out.attempts == 1 ? "attempt" : "attempts");
    out.failure += why;
  }
  return out;
}

std::vector<double> waypoint_distances(const PoseProblem& problem, const Eigen::VectorXd& q,
                                       PoseWorkspace& ws) {
  forward_kinematics(problem.model, q, ws.kinematics);
  sphere_centres(problem.spheres, ws.kinematics, ws.centres);
  std::vector<QuerySphere> bodies;
  bodies.reserve(ws.centres.size() + 2);
  for (std::size_t i = 0; i < ws.centres.size(); ++i) {
    bodies.push_back({ws.centres[i], problem.spheres.spheres[i].radius});
  }
  bodies.push_back({ws.kinematics.X_WL.back().translation(), 0.0});  // d6: flange centre
  bodies.push_back({ws.kinematics.X_WT.translation(), 0.0});         // d7: nozzle tip
  const DistanceResult result =
      distance(problem.environment, bodies, DistanceRequest{problem.distance_cutoff});
  std::vector<double> d;
  for (const SphereClearance& c : result.bodies) d.push_back(c.clearance);
  return d;
}

namespace {

SegmentResult check_segment(const PoseProblem& problem, const Eigen::MatrixXd& lever,
                            const WaypointResult& a, const WaypointResult& b,
                            const TrackOptions& options, PoseWorkspace& ws) {
  SegmentResult segment;
  if (!a.solved || !b.solved) return segment;  // only a motion between two poses can be checked
  segment.checked = true;
  segment.max_joint_step = (b.q - a.q).cwiseAbs().maxCoeff();
  // The paper's rule: intermediate configurations every 10 deg of the largest joint motion.
  const int pieces =
      std::max(1, static_cast<int>(std::ceil(segment.max_joint_step / options.intermediate_step)));
  segment.intermediate_points = pieces - 1;
  segment.intermediate_collision_free = true;
  for (int k = 1; k < pieces; ++k) {
    const Eigen::VectorXd q = a.q + (b.q - a.q) * (static_cast<double>(k) / pieces);
    forward_kinematics(problem.model, q, ws.kinematics);
    sphere_centres(problem.spheres, ws.kinematics, ws.centres);
    for (std::size_t i = 0; i < ws.centres.size(); ++i) {
      ws.bodies[i] = {ws.centres[i], problem.spheres.spheres[i].radius};
    }
    segment.intermediate_collision_free =
        segment.intermediate_collision_free &&
        !internal::collide_unchecked(problem.environment, ws.bodies, {});
  }
  segment.check = certify_segment(problem, lever, a.q, b.q, options.segments, ws);
  segment.certified = segment.check.certified && segment.intermediate_collision_free;
  return segment;
}

// The segments of `track` checked against problem.environment, with the counts that follow.
void check_segments(const PoseProblem& problem, TrackResult& track, const TrackOptions& options,
                    PoseWorkspace& ws) {
  const Eigen::MatrixXd lever = sphere_lever_arms(problem.model, problem.spheres);
  track.segments.clear();
  track.segments_certified = 0;
  track.max_joint_step = 0.0;
  for (std::size_t w = 0; w + 1 < track.waypoints.size(); ++w) {
    SegmentResult segment =
        check_segment(problem, lever, track.waypoints[w], track.waypoints[w + 1], options, ws);
    if (segment.checked)
      track.max_joint_step = std::max(track.max_joint_step, segment.max_joint_step);
    track.segments_certified += segment.certified ? 1 : 0;
    track.segments.push_back(segment);
  }
  track.collision_free = track.solved == static_cast<int>(track.waypoints.size()) &&
                         track.segments_certified == static_cast<int>(track.segments.size());
}

// One pass over the waypoints in the given order; results are stored in path order.
TrackResult track_pass(const PoseProblem& problem, const std::vector<Waypoint>& path,
                       const Eigen::VectorXd& q_start, const TrackOptions& options, bool backward,
                       PoseWorkspace& ws) {
  TrackResult out;
  out.backward = backward;
  out.waypoints.resize(path.size());
  std::mt19937 rng(options.seed);
  Eigen::VectorXd warm = q_start;
  for (std::size_t step = 0; step < path.size(); ++step) {
    const std::size_t w = backward ? path.size() - 1 - step : step;
    PoseTarget target;
    target.target = path[w].position;
    target.normal = path[w].normal;
    target.task = options.task;
    WaypointResult result = solve_waypoint(problem, target, warm, options, rng, ws);
    result.distances = waypoint_distances(problem, result.q, ws);
    if (result.solved) {
      warm = result.q;
      ++out.solved;
    }
    out.waypoints[w] = std::move(result);
    if (options.progress)
      options.progress(static_cast<int>(step + 1), static_cast<int>(path.size()), backward);
  }
  check_segments(problem, out, options, ws);
  return out;
}

bool better(const TrackResult& a, const TrackResult& b) {
  if (a.collision_free != b.collision_free) return a.collision_free;
  if (a.solved != b.solved) return a.solved > b.solved;
  if (a.segments_certified != b.segments_certified)
    return a.segments_certified > b.segments_certified;
  return a.max_joint_step < b.max_joint_step;
}

}  // namespace

void recheck_segments(const PoseProblem& problem, TrackResult& track, const TrackOptions& options) {
  PoseWorkspace ws = make_pose_workspace(problem);
  check_segments(problem, track, options, ws);
}

std::vector<int> update_waypoints(const PoseProblem& problem, const std::vector<Waypoint>& path,
                                  TrackResult& track, const std::vector<int>& resolve,
                                  const TrackOptions& options) {
  const std::size_t n = track.waypoints.size();
  if (path.size() != n) {
    throw InputError("update_waypoints: the path has " + std::to_string(path.size()) +
                     " waypoints, the track " + std::to_string(n));
  }
  std::vector<char> again(n, 0);
  for (int w : resolve) {
    if (w < 0 || static_cast<std::size_t>(w) >= n) {
      throw InputError("update_waypoints: waypoint index " + std::to_string(w) +
                       " is outside the track (0.." + std::to_string(n) + ")");
    }
    again[static_cast<std::size_t>(w)] = 1;
  }
  PoseWorkspace ws = make_pose_workspace(problem);
  auto target_of = [&](std::size_t w) {
    PoseTarget target;
    target.target = path[w].position;
    target.normal = path[w].normal;
    target.task = options.task;
    return target;
  };
  // The kept poses first, so that a waypoint solved again can start from a verified neighbour.
  for (std::size_t w = 0; w < n; ++w) {
    WaypointResult& r = track.waypoints[w];
    if (again[w] || !r.solved) {
      again[w] = 1;
      continue;
    }
    r.verification = verify_pose(problem, target_of(w), r.q, ws);
    r.distances = waypoint_distances(problem, r.q, ws);
    if (!r.verification.ok) again[w] = 1;
  }
  std::vector<int> solved_again;
  std::mt19937 rng(options.seed);
  for (std::size_t w = 0; w < n; ++w) {
    if (!again[w]) continue;
    Eigen::VectorXd warm = track.waypoints[w].q;
    if (!track.waypoints[w].solved) {  // the nearest neighbour that holds a kept pose
      for (std::size_t d = 1; d < n; ++d) {
        if (w >= d && !again[w - d]) {
          warm = track.waypoints[w - d].q;
          break;
        }
        if (w + d < n && !again[w + d]) {
          warm = track.waypoints[w + d].q;
          break;
        }
      }
    }
    WaypointResult result = solve_waypoint(problem, target_of(w), warm, options, rng, ws);
    result.distances = waypoint_distances(problem, result.q, ws);
    track.waypoints[w] = std::move(result);
    solved_again.push_back(static_cast<int>(w));
  }
  track.solved = 0;
  for (const WaypointResult& r : track.waypoints) track.solved += r.solved ? 1 : 0;
  return solved_again;
}

TrackResult track_path(const PoseProblem& problem, const std::vector<Waypoint>& path,
                       const Eigen::VectorXd& q_start, const TrackOptions& options) {
  PoseWorkspace ws = make_pose_workspace(problem);
  TrackResult forward = track_pass(problem, path, q_start, options, false, ws);
  if (!options.bidirectional || path.empty() ||
      (forward.collision_free && forward.max_joint_step <= options.smooth_step)) {
    return forward;
  }
  const Eigen::VectorXd& end =
      forward.waypoints.back().solved ? forward.waypoints.back().q : q_start;
  TrackResult backward = track_pass(problem, path, end, options, true, ws);
  return better(backward, forward) ? backward : forward;
}

}  // namespace sphereguard
