#include "sphereguard/job/replan_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/io/trajectory_file.hpp"
#include "sphereguard/path/swept_index.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard {

namespace {

double ms_since(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

nlohmann::json xyz(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

// The robot of `updated` is the run's: the same joint count and names.
void require_same_robot(const RobotModel& run, const RobotModel& updated,
                        const std::string& source) {
  if (run.num_joints() != updated.num_joints()) {
    throw InputError(source + ": the run's robot has " + std::to_string(run.num_joints()) +
                     " joints, the updated scene's " + std::to_string(updated.num_joints()) +
                     ": replan keeps the robot (run `sphereguard bridge` for another one)");
  }
  for (std::size_t j = 0; j < run.joints.size(); ++j) {
    if (run.joints[j].name != updated.joints[j].name) {
      throw InputError(source + ": joint " + std::to_string(j + 1) + " is '" + run.joints[j].name +
                       "' in the run, '" + updated.joints[j].name +
                       "' in the updated scene: replan keeps the robot");
    }
  }
}

// The updated scene's cleaning path is the run's: the same waypoints within 1e-9 m.
void require_same_path(const std::vector<Waypoint>& run, const std::vector<Waypoint>& updated,
                       const std::string& source) {
  if (run.size() != updated.size()) {
    throw InputError(source + ": the updated scene's path has " + std::to_string(updated.size()) +
                     " waypoints, the run's " + std::to_string(run.size()) +
                     ": replan keeps the cleaning path (run `sphereguard bridge` for a new one)");
  }
  for (std::size_t w = 0; w < run.size(); ++w) {
    const double moved = (run[w].position - updated[w].position).norm();
    const double turned = (run[w].normal - updated[w].normal).norm();
    if (moved > 1e-9 || turned > 1e-9) {
      char text[240];
      std::snprintf(text, sizeof text,
                    ": waypoint %zu of the updated scene's path is %.3g m from the run's (normal "
                    "%.3g apart): replan keeps the cleaning path",
                    w + 1, moved, turned);
      throw InputError(source + text);
    }
  }
}

// Quantised centre (cells of kSameSphere) -> spheres of `set` in that cell.
std::unordered_map<std::int64_t, std::vector<std::uint32_t>> sphere_cells(const SphereSet& set) {
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  cells.reserve(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    const Vec3 c = set.center(i);
    const auto q = [](double x) { return static_cast<std::int64_t>(std::floor(x / kSameSphere)); };
    const std::int64_t key = (q(c.x()) * 73856093) ^ (q(c.y()) * 19349663) ^ (q(c.z()) * 83492791);
    cells[key].push_back(static_cast<std::uint32_t>(i));
  }
  return cells;
}

// True when `set` (with its cells) has a sphere of radius r within kSameSphere of c.
bool has_sphere_near(const SphereSet& set,
                     const std::unordered_map<std::int64_t, std::vector<std::uint32_t>>& cells,
                     const Vec3& c, double r) {
  if (std::abs(set.radius() - r) > kSameSphere) return false;
  const auto q = [](double x) { return static_cast<std::int64_t>(std::floor(x / kSameSphere)); };
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const std::int64_t key = ((q(c.x()) + dx) * 73856093) ^ ((q(c.y()) + dy) * 19349663) ^
                                 ((q(c.z()) + dz) * 83492791);
        const auto it = cells.find(key);
        if (it == cells.end()) continue;
        for (const std::uint32_t i : it->second) {
          if ((set.center(i) - c).norm() <= kSameSphere) return true;
        }
      }
    }
  }
  return false;
}

// The spheres of `after` not in `before` (indices), and the count of `before`'s not in `after`.
void diff_spheres(const SphereSet& before, const SphereSet& after, ReplanChanges& changes) {
  const auto before_cells = sphere_cells(before);
  const auto after_cells = sphere_cells(after);
  for (std::size_t i = 0; i < after.size(); ++i) {
    if (after.buried(i)) continue;
    if (!has_sphere_near(before, before_cells, after.center(i), after.radius())) {
      changes.added.push_back(static_cast<int>(i));
    }
  }
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before.buried(i)) continue;
    if (!has_sphere_near(after, after_cells, before.center(i), before.radius())) ++changes.removed;
  }
  changes.old_spheres = before.size();
  changes.new_spheres = after.size();
  if (changes.added.empty()) return;
  changes.added_min = changes.added_max = after.center(static_cast<std::size_t>(changes.added[0]));
  for (const int i : changes.added) {
    const Vec3 c = after.center(static_cast<std::size_t>(i));
    changes.added_min = changes.added_min.cwiseMin(c);
    changes.added_max = changes.added_max.cwiseMax(c);
  }
}

// The swept lookup over the old run's executed motion: which of its rows and motions the added
// spheres break in the new run's environment.
void lookup_broken(const BridgeRun& old, const BridgeRun& run, ReplanChanges& changes) {
  std::vector<Eigen::VectorXd> rows;
  std::vector<int> waypoint;  // 1-based cleaning waypoint of each row, 0 for another kind
  std::vector<char> joined;   // row k -> k + 1 is a motion (no failed waypoint between them)
  std::vector<std::string> label;
  bool gap = false;
  std::string end = "home";  // the last home or waypoint row
  int inner = 0;             // planned rows since it
  for (const MotionRow& row : old.motion) {
    const std::string kind = row.kind;
    if (kind != "planned") {
      end = kind == "home" ? "home" : "waypoint " + std::to_string(row.waypoint);
      inner = 0;
    }
    if (!row.q) {
      gap = true;
      continue;
    }
    if (!rows.empty()) joined.push_back(gap ? 0 : 1);
    gap = false;
    rows.push_back(*row.q);
    waypoint.push_back(kind == "waypoint" ? row.waypoint : 0);
    label.push_back(kind == "planned"
                        ? "planned configuration " + std::to_string(++inner) + " after " + end
                        : end);
  }
  changes.motion_rows = rows.size();
  if (rows.empty() || changes.added.empty()) return;
  const SphereSet& env = run.environment.spheres();
  std::vector<Vec3> centres;
  centres.reserve(changes.added.size());
  for (const int i : changes.added) centres.push_back(env.center(static_cast<std::size_t>(i)));
  const auto built = std::chrono::steady_clock::now();
  const SweptIndex swept(old.scene.robot.model, old.spheres, rows);
  changes.index_ms = ms_since(built);
  SweptCandidates candidates = swept.candidates(centres, env.radius());
  std::erase_if(candidates.segments,
                [&](int k) { return joined[static_cast<std::size_t>(k)] == 0; });
  changes.candidate_rows = candidates.configurations.size();
  changes.candidate_motions = candidates.segments.size();
  const PoseProblem problem = bridge_pose_problem(run);
  const BrokenMotions broken = recheck_candidates(problem, rows, candidates);
  changes.broken_rows = broken.configurations;
  changes.broken_motions = broken.segments;
  for (const int k : broken.configurations) {
    changes.broken_row_labels.push_back(label[static_cast<std::size_t>(k)]);
  }
  for (const int k : broken.segments) {
    const auto a = static_cast<std::size_t>(k);
    changes.broken_motion_labels.push_back(label[a] + " -> " + label[a + 1]);
  }
  for (const int k : broken.configurations) {
    const int w = waypoint[static_cast<std::size_t>(k)];
    if (w > 0) changes.broken_waypoints.push_back(w);
  }
}

}  // namespace

ReplanResult find_what_breaks(const BridgeRun& old, const Scene& updated) {
  if (!updated.has_task) {
    throw InputError(updated.source + ": the scene has no 'task' section (a path to clean)");
  }
  require_same_robot(old.scene.robot.model, updated.robot.model, updated.source);
  ReplanResult out;
  out.old_motion = old.motion;
  ReplanChanges& changes = out.changes;
  BridgeRun& run = out.run;
  run.scene = updated;
  run.path = make_surface_path(updated.task.path);
  require_same_path(old.path, run.path, updated.source);
  require_path_on_structure(updated.task.path, run.path, updated.structure,
                            updated.task.max_path_offset, updated.source);
  run.spheres = old.spheres;
  run.sphere_model = old.sphere_model;
  spherize_run_environment(run);

  auto start = std::chrono::steady_clock::now();
  diff_spheres(old.environment.spheres(), run.environment.spheres(), changes);
  changes.diff_ms = ms_since(start);
  start = std::chrono::steady_clock::now();
  lookup_broken(old, run, changes);
  changes.lookup_ms = ms_since(start) - changes.index_ms;
  return out;
}

ReplanResult replan_bridge_run(const BridgeRun& old, const Scene& updated,
                               const BridgeJobOptions& options) {
  ReplanResult out = find_what_breaks(old, updated);
  ReplanChanges& changes = out.changes;
  BridgeRun& run = out.run;

  // Waypoints: the broken ones solved again (warm from their old poses), every other one kept and
  // verified again in the updated environment.
  const PoseProblem problem = bridge_pose_problem(run);
  TrackOptions track = options.track;
  track.task = updated.task.options;
  run.track = old.track;
  std::vector<int> resolve;
  for (const int w : changes.broken_waypoints) resolve.push_back(w - 1);
  auto start = std::chrono::steady_clock::now();
  const std::vector<int> again = update_waypoints(problem, run.path, run.track, resolve, track);
  changes.resolve_ms = ms_since(start);
  for (const int w : again) {
    changes.resolved_waypoints.push_back(w + 1);
    const bool listed =
        std::binary_search(changes.broken_waypoints.begin(), changes.broken_waypoints.end(), w + 1);
    const WaypointResult* before = static_cast<std::size_t>(w) < old.track.waypoints.size()
                                       ? &old.track.waypoints[w]
                                       : nullptr;
    if (!listed && before != nullptr && before->solved) ++changes.missed_by_lookup;
  }
  start = std::chrono::steady_clock::now();
  recheck_segments(problem, run.track, track);
  changes.recheck_ms = ms_since(start);
  for (std::size_t s = 0; s < run.track.segments.size() && s < old.track.segments.size(); ++s) {
    if (old.track.segments[s].certified && !run.track.segments[s].certified) {
      changes.broken_segments.push_back(static_cast<int>(s + 1));
    }
  }

  // Motions: the old ones kept where their ends are unchanged and they still certify.
  start = std::chrono::steady_clock::now();
  changes.kept_motions = plan_bridge_motions(run, options, old.planned);
  const double planning = ms_since(start);
  for (std::size_t m = 0; m < run.planned.size(); ++m) {
    if (!std::binary_search(changes.kept_motions.begin(), changes.kept_motions.end(),
                            static_cast<int>(m))) {
      changes.replanned_motions.push_back(static_cast<int>(m));
    }
  }
  double planning_new = 0.0;  // the rest of `planning` re-certified the kept motions
  for (const int m : changes.replanned_motions) {
    planning_new += run.planned[static_cast<std::size_t>(m)].plan.total_ms;
  }
  changes.plan_ms = planning_new;
  changes.recheck_ms += std::max(0.0, planning - planning_new);
  run.solve_ms = changes.resolve_ms + changes.recheck_ms;
  return out;
}

BridgeRun read_bridge_run(const std::filesystem::path& dir, const Scene& scene,
                          const BridgeJobOptions& options) {
  const std::filesystem::path summary_path = dir / "summary.json";
  const std::filesystem::path trajectory_path = dir / "trajectory.csv";
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(read_text_file(summary_path, "run summary"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(summary_path.string() + ": not valid JSON: " + e.what());
  }
  if (!summary.is_object() || !summary.contains("planned_motions") ||
      !summary.contains("sphere_model") || !summary.contains("waypoints")) {
    throw InputError(summary_path.string() +
                     ": expected the summary.json of `sphereguard bridge` (with waypoints, "
                     "sphere_model and planned_motions)");
  }
  if (!scene.has_task) {  // the run's path comes from the scene's task, as in find_what_breaks
    throw InputError(scene.source + ": the scene has no 'task' section (a path to clean)");
  }
  BridgeRun run;
  run.scene = scene;
  run.path = make_surface_path(scene.task.path);
  std::optional<SphereModel> model = options.robot_spheres;
  if (!model) {
    model = parse_sphere_model(summary["sphere_model"].get<std::string>(),
                               summary_path.string() + ": sphere_model");
  }
  run.spheres = robot_spheres_for(scene.robot, model);
  run.sphere_model = *model;
  SphereSetFiles files = read_sphere_set(dir);
  run.environment = SphereIndex(std::move(files.spheres));

  // trajectory.csv: the joint columns (checked by the trajectory reader) and the kind column.
  const std::string text = read_text_file(trajectory_path, "run trajectory");
  const JointTrajectory trajectory =
      parse_trajectory_csv(text, trajectory_path.string(), scene.robot.model.num_joints(), {},
                           joint_name_list(scene.robot.model));
  std::vector<std::string> lines;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    lines.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  const auto kind_of = [&](int line) {
    std::string row = lines.at(static_cast<std::size_t>(line - 1));
    if (!row.empty() && row.back() == '\r') row.pop_back();
    return row.substr(row.rfind(',') + 1);
  };
  if (lines.empty() || kind_of(1) != "kind") {
    throw InputError(trajectory_path.string() +
                     ":1: expected the trajectory.csv of `sphereguard bridge` (a last column "
                     "'kind')");
  }
  const std::size_t n = summary["waypoints"].get<std::size_t>();
  if (n != run.path.size()) {
    throw InputError(summary_path.string() + ": the run has " + std::to_string(n) +
                     " waypoints, the scene's path " + std::to_string(run.path.size()) +
                     ": replan keeps the cleaning path");
  }
  run.track.waypoints.resize(n);
  run.track.segments.resize(n > 0 ? n - 1 : 0);
  // Planned rows between two motion ends belong to the motion between them.
  struct Span {
    int from = 0, to = 0;
    std::vector<Eigen::VectorXd> inner;
  };
  std::vector<Span> spans;
  Span current;
  int seen_waypoints = 0;
  std::vector<std::optional<Eigen::VectorXd>> end_q(n + 1);  // [w]: 1-based waypoint, [0]: home
  for (std::size_t i = 0; i < trajectory.configurations.size(); ++i) {
    const std::string kind = kind_of(trajectory.lines[i]);
    const std::optional<Eigen::VectorXd>& q = trajectory.configurations[i];
    const std::string at = trajectory_path.string() + ":" + std::to_string(trajectory.lines[i]);
    if (kind == "planned") {
      if (!q) throw InputError(at + ": a planned row without a configuration");
      current.inner.push_back(*q);
    } else if (kind == "waypoint" || kind == "home") {
      const int w = kind == "home" ? 0 : ++seen_waypoints;
      if (w > static_cast<int>(n)) {
        throw InputError(at + ": more waypoint rows than the summary's " + std::to_string(n));
      }
      if (kind == "home") {
        if (!q) throw InputError(at + ": a home row without a configuration");
        end_q[0] = *q;
      } else {
        WaypointResult& r = run.track.waypoints[static_cast<std::size_t>(w - 1)];
        r.solved = q.has_value();
        r.q = q ? *q : Eigen::VectorXd::Zero(scene.robot.model.num_joints());
        if (!q) r.failure = "failed in the run";
        end_q[static_cast<std::size_t>(w)] = q;
      }
      if (i > 0) {
        current.to = w;
        spans.push_back(std::move(current));
      }
      current = Span{};
      current.from = w;
    } else {
      throw InputError(at + ": kind '" + kind + "': expected home, waypoint or planned");
    }
  }
  if (seen_waypoints != static_cast<int>(n)) {
    throw InputError(trajectory_path.string() + ": " + std::to_string(seen_waypoints) +
                     " waypoint rows, the summary says " + std::to_string(n));
  }
  for (const WaypointResult& r : run.track.waypoints) run.track.solved += r.solved ? 1 : 0;
  // The summary's planned motions, solved ones with their rows.
  for (const auto& m : summary["planned_motions"]) {
    PlannedMotion motion;
    motion.from_waypoint = m["from_waypoint"].is_null() ? 0 : m["from_waypoint"].get<int>();
    motion.to_waypoint = m["to_waypoint"].is_null() ? 0 : m["to_waypoint"].get<int>();
    motion.straight_failure = m.value("straight_failure", "");
    motion.plan.message = m.value("message", "");
    if (m.value("status", "") == "solved") {
      const std::optional<Eigen::VectorXd>& a =
          end_q[static_cast<std::size_t>(std::clamp(motion.from_waypoint, 0, static_cast<int>(n)))];
      const std::optional<Eigen::VectorXd>& b =
          end_q[static_cast<std::size_t>(std::clamp(motion.to_waypoint, 0, static_cast<int>(n)))];
      const auto span = std::find_if(spans.begin(), spans.end(), [&](const Span& s) {
        return s.from == motion.from_waypoint && s.to == motion.to_waypoint;
      });
      if (!a || !b || span == spans.end()) {
        throw InputError(summary_path.string() + ": planned motion " +
                         planned_end_label(motion.from_waypoint) + " -> " +
                         planned_end_label(motion.to_waypoint) +
                         " is solved, but trajectory.csv does not hold it");
      }
      motion.plan.status = PlanStatus::kSolved;
      motion.plan.waypoints.push_back(*a);
      for (const Eigen::VectorXd& q : span->inner) motion.plan.waypoints.push_back(q);
      motion.plan.waypoints.push_back(*b);
      motion.plan.segments.resize(motion.plan.waypoints.size() - 1);
      motion.plan.length = joint_path_length(motion.plan.waypoints);
    }
    run.planned.push_back(std::move(motion));
  }
  // The old run's certified straight segments: those with two poses and no planned motion (the
  // run planned one around every segment that did not certify).
  for (std::size_t s = 0; s + 1 < n; ++s) {
    SegmentResult& segment = run.track.segments[s];
    segment.checked = run.track.waypoints[s].solved && run.track.waypoints[s + 1].solved;
    segment.certified = segment.checked && bridge_for_segment(run, s) == nullptr;
  }
  for (const auto& u : summary.value("uncertified_segments", nlohmann::json::array())) {
    const int from = u.value("from_waypoint", 0);
    if (from >= 1 && static_cast<std::size_t>(from) < n) {
      run.track.segments[static_cast<std::size_t>(from - 1)].certified = false;
    }
  }
  for (SegmentResult& segment : run.track.segments) segment.check.certified = segment.certified;
  run.limits = robot_dynamics_limits(scene.robot);
  run.motion.clear();
  for (std::size_t i = 0; i < trajectory.configurations.size(); ++i) {
    MotionRow row;
    row.q = trajectory.configurations[i];
    const std::string kind = kind_of(trajectory.lines[i]);
    row.kind = kind == "home" ? "home" : kind == "planned" ? "planned" : "waypoint";
    run.motion.push_back(row);
  }
  int w = 0;
  for (MotionRow& row : run.motion) {
    if (std::string(row.kind) == "waypoint") row.waypoint = ++w;
  }
  return run;
}

nlohmann::json replan_json(const ReplanResult& result) {
  const ReplanChanges& c = result.changes;
  nlohmann::json kept = nlohmann::json::array(), planned = nlohmann::json::array();
  const auto label = [&](int m) {
    const PlannedMotion& motion = result.run.planned[static_cast<std::size_t>(m)];
    return planned_end_label(motion.from_waypoint) + " -> " + planned_end_label(motion.to_waypoint);
  };
  for (const int m : c.kept_motions) kept.push_back(label(m));
  for (const int m : c.replanned_motions) planned.push_back(label(m));
  return {{"old_env_spheres", c.old_spheres},
          {"new_env_spheres", c.new_spheres},
          {"added_spheres", c.added.size()},
          {"removed_spheres", c.removed},
          {"added_min", c.added.empty() ? nlohmann::json(nullptr) : xyz(c.added_min)},
          {"added_max", c.added.empty() ? nlohmann::json(nullptr) : xyz(c.added_max)},
          {"motion_rows", c.motion_rows},
          {"candidate_rows", c.candidate_rows},
          {"candidate_motions", c.candidate_motions},
          {"broken_rows", c.broken_row_labels},
          {"broken_motions", c.broken_motion_labels},
          {"broken_waypoints", c.broken_waypoints},
          {"resolved_waypoints", c.resolved_waypoints},
          {"missed_by_lookup", c.missed_by_lookup},
          {"broken_segments", c.broken_segments},
          {"kept_motions", kept},
          {"replanned_motions", planned},
          {"diff_ms", c.diff_ms},
          {"index_ms", c.index_ms},
          {"lookup_ms", c.lookup_ms},
          {"resolve_ms", c.resolve_ms},
          {"recheck_ms", c.recheck_ms},
          {"plan_ms", c.plan_ms}};
}

void add_replan_outputs(const ReplanResult& result, OutputSet& set) {
  add_bridge_outputs(result.run, set);
  nlohmann::json summary = bridge_summary(result.run);
  summary["replan"] = replan_json(result);
  set.add("summary.json", summary.dump(2) + "\n");
  std::string csv = "x,y,z,r\n";
  const SphereSet& env = result.run.environment.spheres();
  char line[128];
  for (const int i : result.changes.added) {
    const Vec3 c = env.center(static_cast<std::size_t>(i));
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g\n", c.x(), c.y(), c.z(), env.radius());
    csv += line;
  }
  set.add("added_spheres.csv", csv);
}

}  // namespace sphereguard
