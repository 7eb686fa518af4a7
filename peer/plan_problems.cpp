#include "peer/plan_problems.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>

#include "peer/bench_paths.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/segment_check.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard::peer {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kPathSets = 3;            // sets of the six random bench paths
constexpr int kRandomPairs = 40;        // random collision-free pairs
constexpr double kRandomClear = 0.005;  // m: every robot sphere of a random end this clear

// A cleaning path's ends and a configuration from its middle (rad), from track_path.
struct PathEnds {
  std::string name;
  bool solved = false;  // at least one waypoint solved
  Eigen::VectorXd first, middle, last;
};

PathEnds solve_ends(const PoseProblem& problem, const TaskOptions& task, const BenchPath& path,
                    std::string name) {
  TrackOptions track;
  track.task = task;
  const SolvedPath solved = solve_bench_path(problem, path, track);
  PathEnds ends;
  ends.name = std::move(name);
  ends.solved = !solved.configurations.empty();
  if (ends.solved) {
    ends.first = solved.configurations.front();
    ends.middle = solved.configurations[solved.configurations.size() / 2];
    ends.last = solved.configurations.back();
  }
  return ends;
}

// Uniform numbers from a 64-bit Mersenne Twister, mapped by hand (the 53 high bits): the same
// numbers with every standard library.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(engine_() >> 11) * 0x1p-53);
  }

 private:
  std::mt19937_64 engine_;
};

// Whether q is within the limits and every robot sphere is more than `padding` (m) clear.
bool clear_at(const PoseProblem& problem, const Eigen::VectorXd& q, double padding,
              PoseWorkspace& ws) {
  if (!joints_in_limits(problem.model, q)) return false;
  forward_kinematics(problem.model, q, ws.kinematics);
  set_robot_bodies(problem, ws);
  CollideRequest request;
  request.padding = padding;
  return !collide(problem.environment, ws.bodies, request);
}

std::string format_deg(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", rad / kDeg);
  return text;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

BridgePlanning::BridgePlanning()
    : scene(default_scene()),
      spheres(robot_spheres_for(scene.robot)),
      spherized(certified_environment(scene, spheres)),
      environment(spherized.spheres),
      problem{scene.robot.model,     spheres, environment, scene.task.weights,
              scene.task.tolerances, 1.0} {
  problem.certified_robot_radius = spherized.certificate.robot_radius;
  problem.structure = &scene.structure;
}

const BridgePlanning& bridge_planning() {
  static const auto bridge = std::make_unique<BridgePlanning>();
  return *bridge;
}

const Eigen::VectorXd& plan_home_configuration(const BridgePlanning& bridge) {
  if (bridge.scene.robot.home.size() == 0) {
    throw InputError("plan problems: the scene has no robot.home_deg");
  }
  return bridge.scene.robot.home;
}

const char* to_string(PlanProblemKind kind) {
  switch (kind) {
    case PlanProblemKind::kHomeToPath:
      return "home_to_path";
    case PlanProblemKind::kPathToHome:
      return "path_to_home";
    case PlanProblemKind::kPathToPath:
      return "path_to_path";
    case PlanProblemKind::kWebToFlange:
      return "web_to_flange";
    case PlanProblemKind::kRandom:
      return "random";
  }
  return "?";
}

std::vector<PlanningProblem> generate_plan_problems(const BridgePlanning& bridge,
                                                    std::uint32_t seed) {
  const PoseProblem& problem = bridge.problem;
  const Scene& scene = bridge.scene;
  if (problem.model.num_joints() != 6) {
    throw InputError("plan problems: expected the default bridge's 6-joint arm");
  }
  // The paths: the scene's A-F route (from its warm start), then kPathSets sets of six.
  std::vector<PathEnds> paths;
  paths.push_back(solve_ends(problem, scene.task.options,
                             {"A-F", scene.task.path, scene.robot.start}, "default A-F"));
  for (int s = 0; s < kPathSets; ++s) {
    const std::vector<BenchPath> set = random_bridge_paths(seed + static_cast<std::uint32_t>(s));
    for (std::size_t k = 0; k < set.size(); ++k) {
      paths.push_back(
          solve_ends(problem, scene.task.options, set[k],
                     "set " + std::to_string(s + 1) + " path " + std::to_string(k + 1)));
    }
  }
  auto set_path = [&paths](int s, int k) -> const PathEnds& { return paths[1 + 6 * s + k]; };

  std::vector<PlanningProblem> out;
  PoseWorkspace ws = make_pose_workspace(problem);
  const Eigen::MatrixXd lever = sphere_lever_arms(problem.model, problem.spheres);
  auto add = [&](PlanProblemKind kind, std::string note, const Eigen::VectorXd& a,
                 const Eigen::VectorXd& b) {
    if (a.size() == 0 || b.size() == 0 || a == b) return;
    if (!clear_at(problem, a, 0.0, ws) || !clear_at(problem, b, 0.0, ws)) return;
    PlanningProblem p;
    p.id = static_cast<int>(out.size()) + 1;
    p.kind = kind;
    p.note = std::move(note);
    p.q_start = a;
    p.q_goal = b;
    p.narrow = !certify_segment(problem, lever, a, b, {}, ws).certified;
    out.push_back(std::move(p));
  };

  const Eigen::VectorXd& home = plan_home_configuration(bridge);
  for (const PathEnds& p : paths) {
    if (p.solved) add(PlanProblemKind::kHomeToPath, "home -> " + p.name + " start", home, p.first);
  }
  for (const PathEnds& p : paths) {
    if (p.solved) add(PlanProblemKind::kPathToHome, p.name + " end -> home", p.last, home);
  }
  // Across the bay: random_bridge_paths' paths 1 (right web), 2 (left A-F), 6 (right A-F), 5
  // (left web), 4 (right flange underside) in that order; the default A-F route (right beam) is
  // followed by set 1's left A-F route.
  auto across = [&](const PathEnds& from, const PathEnds& to) {
    if (from.solved && to.solved) {
      add(PlanProblemKind::kPathToPath, from.name + " end -> " + to.name + " start", from.last,
          to.first);
    }
  };
  across(paths[0], set_path(0, 1));
  for (int s = 0; s < kPathSets; ++s) {
    const int order[] = {0, 1, 5, 4, 3};
    for (int k = 0; k + 1 < 5; ++k) across(set_path(s, order[k]), set_path(s, order[k + 1]));
  }
  // Web to flange underside: each A-F route's first waypoint (web, 20 mm below the top flange) to
  // its last (under the bottom flange), and the middles of the right web and the right flange
  // underside paths, and of the left web and the left A-F route's end.
  auto web_flange = [&](const PathEnds& web, const Eigen::VectorXd& q_web, const char* at_web,
                        const PathEnds& flange, const Eigen::VectorXd& q_flange,
                        const char* at_flange) {
    if (web.solved && flange.solved) {
      add(PlanProblemKind::kWebToFlange,
          web.name + " " + at_web + " (web) -> " + flange.name + " " + at_flange +
              " (under the flange)",
          q_web, q_flange);
    }
  };
  web_flange(paths[0], paths[0].first, "start", paths[0], paths[0].last, "end");
  for (int s = 0; s < kPathSets; ++s) {
    for (int k : {1, 5}) {
      const PathEnds& af = set_path(s, k);
      web_flange(af, af.first, "start", af, af.last, "end");
    }
    web_flange(set_path(s, 0), set_path(s, 0).middle, "middle", set_path(s, 3),
               set_path(s, 3).middle, "middle");
    web_flange(set_path(s, 4), set_path(s, 4).middle, "middle", set_path(s, 1), set_path(s, 1).last,
               "end");
  }
  // Random pairs.
  Uniform uniform(seed);
  auto random_clear = [&] {
    Eigen::VectorXd q(6);
    for (;;) {
      for (int j = 0; j < 6; ++j) {
        const Joint& joint = problem.model.joints[static_cast<std::size_t>(j)];
        q[j] = uniform(joint.min, joint.max);
      }
      if (clear_at(problem, q, kRandomClear, ws)) return q;
    }
  };
  for (int k = 0; k < kRandomPairs; ++k) {
    const Eigen::VectorXd a = random_clear();
    const Eigen::VectorXd b = random_clear();
    add(PlanProblemKind::kRandom, "random pair " + std::to_string(k + 1), a, b);
  }
  return out;
}

std::vector<PlanningProblem> stored_plan_problems() {
  return parse_plan_problems_csv(stored_plan_problems_csv(), "bench/data/plan_problems.csv");
}

std::string plan_problems_csv(const std::vector<PlanningProblem>& problems) {
  const int n = problems.empty() ? 6 : static_cast<int>(problems.front().q_start.size());
  std::string out = "id,kind,narrow";
  for (const char* end : {"start", "goal"}) {
    for (int j = 1; j <= n; ++j) out += ",q" + std::to_string(j) + "_" + end + "_deg";
  }
  out += ",note\n";
  for (const PlanningProblem& p : problems) {
    if (p.q_start.size() != n || p.q_goal.size() != n) {
      throw InputError("plan problems: problem " + std::to_string(p.id) + " has " +
                       std::to_string(p.q_start.size()) + "/" + std::to_string(p.q_goal.size()) +
                       " joints, expected " + std::to_string(n));
    }
    if (p.note.find_first_of(",\n") != std::string::npos) {
      throw InputError("plan problems: note of problem " + std::to_string(p.id) +
                       ": expected no comma or line break");
    }
    out += std::to_string(p.id) + "," + to_string(p.kind) + "," + (p.narrow ? "1" : "0");
    for (const Eigen::VectorXd* q : {&p.q_start, &p.q_goal}) {
      for (int j = 0; j < n; ++j) out += "," + format_deg((*q)[j]);
    }
    out += "," + p.note + "\n";
  }
  return out;
}

std::vector<PlanningProblem> parse_plan_problems_csv(const std::string& text,
                                                     const std::string& source) {
  std::stringstream in(text);
  std::string line;
  int line_number = 1;
  auto fail = [&](const std::string& what) -> InputError {
    return InputError(source + ":" + std::to_string(line_number) + ": " + what);
  };
  if (!std::getline(in, line)) throw fail("expected a header row");
  const std::vector<std::string> header = split(line);
  const int n = (static_cast<int>(header.size()) - 4) / 2;
  if (n < 1 || static_cast<int>(header.size()) != 4 + 2 * n || header[0] != "id" ||
      header[1] != "kind" || header[2] != "narrow" || header.back() != "note") {
    throw fail("expected the header id,kind,narrow,q1_start_deg..,q1_goal_deg..,note");
  }
  std::vector<PlanningProblem> out;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      throw fail("expected " + std::to_string(header.size()) + " cells, got " +
                 std::to_string(cells.size()));
    }
    auto number = [&](std::size_t c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v)) {
        throw fail("column " + header[c] + ": expected a finite number, got '" + cells[c] + "'");
      }
      return v;
    };
    PlanningProblem p;
    p.id = static_cast<int>(number(0));
    bool known = false;
    for (PlanProblemKind kind :
         {PlanProblemKind::kHomeToPath, PlanProblemKind::kPathToHome, PlanProblemKind::kPathToPath,
          PlanProblemKind::kWebToFlange, PlanProblemKind::kRandom}) {
      if (cells[1] == to_string(kind)) {
        p.kind = kind;
        known = true;
      }
    }
    if (!known) throw fail("column kind: unknown kind '" + cells[1] + "'");
    if (cells[2] != "0" && cells[2] != "1") throw fail("column narrow: expected 0 or 1");
    p.narrow = cells[2] == "1";
    p.q_start.resize(n);
    p.q_goal.resize(n);
    for (int j = 0; j < n; ++j) {
      p.q_start[j] = number(3 + static_cast<std::size_t>(j)) * kDeg;
      p.q_goal[j] = number(3 + static_cast<std::size_t>(n + j)) * kDeg;
    }
    p.note = cells.back();
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace sphereguard::peer
