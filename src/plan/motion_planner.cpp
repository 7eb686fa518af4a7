// plan_motion: input checks, the start and goal checks, the direct segment, bidirectional
// RRT-Connect with certified edges, then shortcutting (docs/planning.md).
#include "sphereguard/plan/motion_planner.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plan/joint_tree.hpp"
#include "plan/plan_checker.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

using plan_detail::after_ms;
using plan_detail::Clock;
using plan_detail::elapsed_ms;
using plan_detail::JointTree;
using plan_detail::PlanChecker;
using plan_detail::PlanPath;
using plan_detail::PlanRandom;
using plan_detail::RrtConnect;

constexpr int kMaxSegmentDepth = 30;

// Throws "plan_motion: options.<field>: expected <expected>, got <value>" unless `ok`; the message
// is built only on failure (the options are checked on every request, and building the messages
// cost more than the checks).
void require_option(bool ok, const char* field, const char* expected, double value) {
  if (ok) return;
  char text[200];
  std::snprintf(text, sizeof text, "plan_motion: options.%s: expected %s, got %g", field, expected,
                value);
  throw InputError(text);
}

void validate_options(const PlanOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto fraction = [](double v) { return std::isfinite(v) && v >= 0.0 && v < 1.0; };
  constexpr const char* kPositive = "a finite number > 0";
  constexpr const char* kNonNegative = "a finite number >= 0";
  constexpr const char* kFraction = "a fraction below 1 (>= 0)";
  require_option(positive(o.time_limit_ms), "time_limit_ms", kPositive, o.time_limit_ms);
  require_option(o.max_iterations >= 1, "max_iterations", ">= 1",
                 static_cast<double>(o.max_iterations));
  require_option(positive(o.step), "step", kPositive, o.step);
  require_option(o.shortcut_iterations >= 0, "shortcut_iterations", ">= 0",
                 static_cast<double>(o.shortcut_iterations));
  require_option(fraction(o.shortcut_min_gain), "shortcut_min_gain", kFraction,
                 o.shortcut_min_gain);
  require_option(fraction(o.prune_min_gain), "prune_min_gain", kFraction, o.prune_min_gain);
  require_option(non_negative(o.shortcut_time_limit_ms), "shortcut_time_limit_ms", kNonNegative,
                 o.shortcut_time_limit_ms);
  require_option(non_negative(o.clearance), "clearance", kNonNegative, o.clearance);
  require_option(non_negative(o.probe_step), "probe_step", kNonNegative, o.probe_step);
  static_assert(kMaxSegmentDepth == 30, "the message below names the range");
  require_option(o.segment.max_depth >= 0 && o.segment.max_depth <= kMaxSegmentDepth,
                 "segment.max_depth", "0..30", static_cast<double>(o.segment.max_depth));
  require_option(non_negative(o.segment.margin), "segment.margin", kNonNegative, o.segment.margin);
}

void require_joint_vector(const Eigen::VectorXd& q, int dof, const char* field) {
  if (q.size() == dof && q.allFinite()) return;  // the messages below are built only when needed
  if (q.size() != dof) {
    throw InputError("plan_motion: " + std::string(field) + ": expected " + std::to_string(dof) +
                     " joint values (rad), got " + std::to_string(q.size()));
  }
  for (int j = 0; j < dof; ++j) {
    require_finite(q[j], "plan_motion: " + std::string(field) + " joint " + std::to_string(j + 1));
  }
}

// Fills the plan's invalid_* fields and message for the start or goal (`which`) at q, within the
// joint limits and within options.clearance of the environment: the robot sphere with the
// smallest clearance (double forward kinematics and distance).
void explain_colliding_end(PlanChecker& checker, const Eigen::VectorXd& q,
                           const PlanOptions& options, const char* which, MotionPlan& plan) {
  const PoseProblem& problem = checker.problem();
  PoseWorkspace& ws = checker.workspace();
  forward_kinematics(problem.model, q, ws.kinematics);
  set_robot_bodies(problem, ws);
  const DistanceResult d =
      distance(problem.environment, ws.bodies, DistanceRequest{problem.distance_cutoff});
  plan.invalid_sphere = d.min_body;
  plan.invalid_clearance = d.min_clearance;
  const RobotSphere& sphere = problem.spheres.spheres[static_cast<std::size_t>(d.min_body)];
  char text[200];
  std::snprintf(text, sizeof text,
                "%s configuration: robot sphere %d of %zu ('%s', link %d): ", which, d.min_body + 1,
                problem.spheres.spheres.size(), sphere.name.c_str(), sphere.link);
  plan.message = text;
  if (options.clearance > 0.0 && d.min_clearance > 0.0) {
    std::snprintf(text, sizeof text, "clearance %.4f m, below the demanded %.4f m", d.min_clearance,
                  options.clearance);
    plan.message += text;
  } else {
    plan.message += collision_message(problem, d.bodies, d.min_clearance);
  }
}

// Checks the start, then the goal: each inside the joint limits and clear by options.clearance.
// Returns kTimeout (the search's initial status) when both are valid, else kStartInvalid or
// kGoalInvalid with the plan's invalid_* fields and message filled. Both states are checked in one
// block of the float kinematics when both are within their limits.
PlanStatus check_ends(PlanChecker& checker, const Eigen::VectorXd& start,
                      const Eigen::VectorXd& goal, const PlanOptions& options, MotionPlan& plan) {
  const RobotModel& model = checker.problem().model;
  const auto outside = [&](const Eigen::VectorXd& q, int joint, const char* which) {
    plan.invalid_joint = joint;
    plan.message = std::string(which) + " configuration: " + joint_limits_message(model, q, joint);
  };
  const int start_joint = first_joint_outside_limits(model, start);
  if (start_joint >= 0) {
    outside(start, start_joint, "start");
    return PlanStatus::kStartInvalid;
  }
  const int goal_joint = first_joint_outside_limits(model, goal);
  const int invalid = goal_joint >= 0 ? (checker.state_valid(start) ? -1 : 0)
                                      : checker.first_invalid_state(start, goal);
  if (invalid == 0) {
    explain_colliding_end(checker, start, options, "start", plan);
    return PlanStatus::kStartInvalid;
  }
  if (goal_joint >= 0) {
    outside(goal, goal_joint, "goal");
    return PlanStatus::kGoalInvalid;
  }
  if (invalid == 1) {
    explain_colliding_end(checker, goal, options, "goal", plan);
    return PlanStatus::kGoalInvalid;
  }
  return PlanStatus::kTimeout;
}

enum class Extension { kTrapped, kAdvanced, kReached };

}  // namespace

namespace plan_detail {

// Bidirectional RRT-Connect (Kuffner and LaValle 2000) over the joint-limit box with lazy edge
// certification: while the trees grow, a new configuration is checked with collide and its edge
// with collide probes; when the trees meet, the edges of the path through them are certified, and
// an edge that fails is cut off with its subtree and the search goes on. One per MotionPlanner:
// its trees and buffers are allocated once and kept from request to request.
class RrtConnect {
 public:
  explicit RrtConnect(PlanChecker& checker)
      : checker_(checker),
        model_(checker.problem().model),
        trees_{JointTree(model_.num_joints()), JointTree(model_.num_joints())} {
    const int dof = model_.num_joints();
    from_.resize(dof);
    delta_.resize(dof);
    new_.resize(dof);
    sample_.resize(dof);
    target_.resize(dof);
    parent_q_.resize(dof);
  }

  // The search's path, kept by MotionPlanner::plan for a redo of the smoothing.
  PlanPath& searched() { return searched_; }

  // Searches from start to goal with `options` and `random` until the trees meet on a certified
  // path (true, the path in `out`), the deadline passes or max_iterations samples are drawn
  // (false).
  bool run(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, const PlanOptions& options,
           PlanRandom& random, Clock::time_point deadline, MotionPlan& stats, PlanPath& out) {
    options_ = &options;
    random_ = &random;
    JointTree& from_start = trees_[0];
    JointTree& from_goal = trees_[1];
    from_start.clear();
    from_goal.clear();
    from_start.add(start, -1);
    from_goal.add(goal, -1);
    JointTree* grow = &from_start;  // extended toward the sample
    JointTree* join = &from_goal;   // connected toward the new node
    bool found = false;
    for (int it = 0; it < options_->max_iterations && !found; ++it) {
      if (Clock::now() >= deadline) break;
      stats.iterations = it + 1;
      sample(sample_);
      if (extend(*grow, grow->nearest(sample_), sample_) != Extension::kTrapped) {
        grow->load(grow->last(), target_);
        int from = join->nearest(target_);
        Extension e;
        while ((e = extend(*join, from, target_, true)) == Extension::kAdvanced) {
          from = join->last();
          if (Clock::now() >= deadline) break;
        }
        // Both trees' last nodes are now the same configuration, where they met.
        found = e == Extension::kReached && certify_path(from_start, from_goal, out);
      }
      if (!found) std::swap(grow, join);
    }
    stats.tree_nodes = from_start.size() + from_goal.size();
    return found;
  }

 private:
  // A configuration drawn uniformly from the joint-limit box.
  void sample(Eigen::VectorXd& q) {
    for (int j = 0; j < q.size(); ++j) {
      const Joint& joint = model_.joints[static_cast<std::size_t>(j)];
      q[j] = joint.min + random_->uniform() * (joint.max - joint.min);
    }
  }

  // One step of at most options.step per joint from node `from` toward target; the new node is
  // added only when it is valid and the probes of the edge to it are clear.
  // `target_valid`: the target is a node of the other tree, so reaching it needs no state check.
  Extension extend(JointTree& tree, int from, const Eigen::VectorXd& target,
                   bool target_valid = false) {
    tree.load(from, from_);
    delta_ = target - from_;
    const double largest = delta_.cwiseAbs().maxCoeff();
    const bool reaches = largest <= options_->step;
    if (reaches) {
      new_ = target;
    } else {
      new_ = from_ + (options_->step / largest) * delta_;
    }
    if (!checker_.step_clear(from_, new_, !(reaches && target_valid))) {
      return Extension::kTrapped;
    }
    tree.add(new_, from);
    return reaches ? Extension::kReached : Extension::kAdvanced;
  }

  // The path through both trees, start root -> meeting node -> goal root, pruned as it is
  // certified: from each kept waypoint the farthest later one that certifies directly is the next
  // (probes first, so most misses cost a few collide calls); where none does, the tree edge to the
  // following waypoint is certified (once: the tree keeps its certificate). An edge that fails is
  // cut off with its subtree and the search goes on (false). Only the segments of the returned
  // path and the edges it keeps are certified. A goal-tree edge certified as parent -> child also
  // certifies child -> parent: the segment check's midpoints and inflations are the same numbers
  // in either direction.
  bool certify_path(JointTree& start_tree, JointTree& goal_tree, PlanPath& out) {
    // Waypoint k and, for k + 1 < m, the tree and node whose edge joins waypoints k and k + 1.
    branch_.clear();
    for (int i = start_tree.last(); i >= 0; i = start_tree.parent(i)) branch_.push_back(i);
    const int from_start = static_cast<int>(branch_.size());
    // waypoints_ keeps its vectors from path to path: the first m are this path's.
    std::vector<Eigen::VectorXd>& w = waypoints_;
    std::size_t m = 0;
    const auto put = [&](const JointTree& tree, int node) {
      if (w.size() == m) w.emplace_back(model_.num_joints());
      tree.load(node, w[m++]);
    };
    owners_.clear();
    for (int k = from_start - 1; k >= 0; --k) {
      put(start_tree, branch_[static_cast<std::size_t>(k)]);
      if (k > 0) owners_.push_back({&start_tree, branch_[static_cast<std::size_t>(k - 1)]});
    }
    for (int i = goal_tree.last(); goal_tree.parent(i) >= 0; i = goal_tree.parent(i)) {
      owners_.push_back({&goal_tree, i});
      put(goal_tree, goal_tree.parent(i));
    }
    PlanPath path;
    path.waypoints.push_back(w[0]);
    for (std::size_t anchor = 0; anchor + 1 < m;) {
      std::size_t next = anchor + 1;
      PlannedSegment segment;
      bool merged = false;
      for (std::size_t j = m - 1; j > anchor + 1 && !merged; --j) {
        if (anchor == 0 && j == m - 1) continue;  // start -> goal: failed before the search
        if (checker_.certify(w[anchor], w[j], segment)) {
          next = j;
          merged = true;
        }
      }
      if (!merged) {
        const auto [tree, child] = owners_[anchor];
        if (!tree->certified(child)) {
          tree->load(tree->parent(child), parent_q_);
          tree->load(child, from_);
          PlannedSegment edge;
          if (!checker_.certify(parent_q_, from_, edge)) {
            tree->cut(child);
            return false;
          }
          tree->set_certified(child, edge);
        }
        segment = tree->edge(child);
      }
      path.segments.push_back(segment);
      path.waypoints.push_back(w[next]);
      anchor = next;
    }
    out = std::move(path);
    return true;
  }

  PlanChecker& checker_;
  const RobotModel& model_;
  const PlanOptions* options_ = nullptr;  // those of the current run
  PlanRandom* random_ = nullptr;
  JointTree trees_[2];  // from the start, from the goal
  PlanPath searched_;
  Eigen::VectorXd from_, delta_, new_, sample_, target_, parent_q_;
  std::vector<int> branch_;
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<std::pair<JointTree*, int>> owners_;
};

}  // namespace plan_detail

namespace {

void finish(const PlanChecker& checker, Clock::time_point started, MotionPlan& plan) {
  plan.states_checked = checker.states_checked;
  plan.segments_checked = checker.segments_checked;
  plan.evaluations = checker.evaluations;
  plan.length = joint_path_length(plan.waypoints);
  plan.total_ms = elapsed_ms(started);
}

}  // namespace

namespace {

// The checker of a problem: InputError for no robot spheres, an uncertified one, a bad joint count
// or bad spheres.
std::unique_ptr<PlanChecker> make_checker(const PoseProblem& problem) {
  if (problem.spheres.spheres.empty()) {
    throw InputError("plan_motion: problem.spheres: expected at least one robot sphere, got none");
  }
  const std::string uncertified =
      uncertified_robot_sphere(problem.spheres, problem.certified_robot_radius);
  if (!uncertified.empty()) throw InputError("plan_motion: " + uncertified);
  return std::make_unique<PlanChecker>(problem);
}

}  // namespace

MotionPlan plan_motion(const PoseProblem& problem, const Eigen::VectorXd& q_start,
                       const Eigen::VectorXd& q_goal, const PlanOptions& options) {
  const Clock::time_point started = Clock::now();
  validate_options(options);
  MotionPlanner planner(problem);
  const double preparing_ms = elapsed_ms(started);  // counted as part of the search's time
  MotionPlan plan = planner.plan(q_start, q_goal, options);
  plan.plan_ms += preparing_ms;
  plan.total_ms += preparing_ms;
  return plan;
}

MotionPlanner::MotionPlanner(const PoseProblem& problem)
    : checker_(make_checker(problem)), search_(std::make_unique<RrtConnect>(*checker_)) {}
MotionPlanner::~MotionPlanner() = default;
MotionPlanner::MotionPlanner(MotionPlanner&&) noexcept = default;
MotionPlanner& MotionPlanner::operator=(MotionPlanner&&) noexcept = default;

MotionPlan MotionPlanner::plan(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                               const PlanOptions& options) {
  const Clock::time_point started = Clock::now();
  validate_options(options);
  PlanChecker& checker = *checker_;
  checker.configure(options);
  const PoseProblem& problem = checker.problem();
  const int dof = problem.model.num_joints();
  require_joint_vector(q_start, dof, "q_start");
  require_joint_vector(q_goal, dof, "q_goal");

  MotionPlan plan;
  plan.status = check_ends(checker, q_start, q_goal, options, plan);
  if (plan.status != PlanStatus::kTimeout) {  // an end is invalid
    plan.plan_ms = elapsed_ms(started);
    finish(checker, started, plan);
    return plan;
  }

  PlanPath path;
  PlannedSegment direct;
  if (checker.certify(q_start, q_goal, direct)) {
    path.waypoints = {q_start, q_goal};
    path.segments = {direct};
  } else {
    PlanRandom random(options.seed);
    const bool found = search_->run(q_start, q_goal, options, random,
                                    after_ms(started, options.time_limit_ms), plan, path);
    plan.plan_ms = elapsed_ms(started);
    if (!found) {
      char text[240];
      if (plan.iterations < options.max_iterations) {
        std::snprintf(text, sizeof text,
                      "no certified path within the time budget of %g ms: %d iterations, %d tree "
                      "nodes",
                      options.time_limit_ms, plan.iterations, plan.tree_nodes);
      } else {
        std::snprintf(text, sizeof text,
                      "no certified path within the iteration budget of %d samples (%d tree "
                      "nodes)",
                      options.max_iterations, plan.tree_nodes);
      }
      plan.message = text;
      finish(checker, started, plan);
      return plan;
    }
    const Clock::time_point smoothing = Clock::now();
    // Shortcuts leave their pieces (parts of certified segments) deferred: most are replaced by
    // later shortcuts or the pruning, and the rest are certified at the end. Should one fail
    // there, the smoothing is redone from the search's path certifying every piece at once.
    PlanPath& searched = search_->searched();
    plan_detail::copy_path(path, searched);
    const PlanRandom shortcut_random = random;
    const Clock::time_point deadline = after_ms(smoothing, options.shortcut_time_limit_ms);
    plan_detail::shortcut_path(checker, random, options.shortcut_iterations,
                               options.shortcut_min_gain, deadline, true, path);
    plan_detail::prune_waypoints(checker, options.prune_min_gain, path);
    if (!plan_detail::certify_deferred(checker, path)) {
      plan_detail::copy_path(searched, path);
      random = shortcut_random;
      plan_detail::shortcut_path(checker, random, options.shortcut_iterations,
                                 options.shortcut_min_gain, deadline, false, path);
      plan_detail::prune_waypoints(checker, options.prune_min_gain, path);
    }
    plan.shortcut_ms = elapsed_ms(smoothing);
  }
  if (plan.plan_ms == 0.0) plan.plan_ms = elapsed_ms(started);
  checker.measure_clearances(path.waypoints, path.segments);
  plan.status = PlanStatus::kSolved;
  plan.waypoints = std::move(path.waypoints);
  plan.segments = std::move(path.segments);
  finish(checker, started, plan);
  char text[200];
  std::snprintf(text, sizeof text,
                "solved: %zu waypoints, %zu certified segments, joint-space length %.3f rad",
                plan.waypoints.size(), plan.segments.size(), plan.length);
  plan.message = text;
  return plan;
}

bool recertify_plan(const PoseProblem& problem, MotionPlan& plan, const PlanOptions& options) {
  validate_options(options);
  if (!plan.solved() || plan.waypoints.size() < 2) return false;
  if (!uncertified_robot_sphere(problem.spheres, problem.certified_robot_radius).empty()) {
    return false;
  }
  PlanChecker checker(problem, options);
  for (const Eigen::VectorXd& q : plan.waypoints) {
    if (!checker.state_valid(q)) return false;  // certify needs valid ends
  }
  std::vector<PlannedSegment> segments(plan.waypoints.size() - 1);
  for (std::size_t k = 0; k + 1 < plan.waypoints.size(); ++k) {
    if (!checker.certify(plan.waypoints[k], plan.waypoints[k + 1], segments[k])) return false;
  }
  checker.measure_clearances(plan.waypoints, segments);
  plan.segments = std::move(segments);
  return true;
}

}  // namespace sphereguard
