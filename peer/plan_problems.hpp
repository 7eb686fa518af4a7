#pragma once
// The planning problem set of `sphereguard bench --plan` (issue 14, docs/planning.md "Benchmark"):
// seeded start/goal pairs on the default bridge, stored as bench/data/plan_problems.csv. Each
// problem is a request a bridge-cleaning job makes: from the home pose to a cleaning path's start
// and back, from one path's end to the next path's start on the other beam (a J1 swing through the
// bay under the deck), from the web to the flange underside, and random collision-free pairs.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/pose/pose_problem.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/scene/scene.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::peer {

/// The default bridge as the planner takes it: default_scene(), the paper's five spheres, the
/// certified environment and the pose problem on them (the task's weights and tolerances, the
/// certificate's robot radius, the structure for messages). Not copyable: the problem refers to
/// the members.
struct BridgePlanning {
  BridgePlanning();
  BridgePlanning(const BridgePlanning&) = delete;
  BridgePlanning& operator=(const BridgePlanning&) = delete;

  Scene scene;
  RobotSpheres spheres;
  SpherizeResult spherized;
  SphereIndex environment;
  PoseProblem problem;
};

/// The default bridge, built once (thread-safe).
const BridgePlanning& bridge_planning();

/// The home configuration of the problem set (rad): the default scene's `robot.home_deg`
/// (scenes/bridge.yaml, [0, -30, 160, 0, 40, 0] deg), the arm folded in the bay under the deck.
const Eigen::VectorXd& plan_home_configuration(const BridgePlanning& bridge);

/// What a problem asks for.
enum class PlanProblemKind {
  kHomeToPath,   ///< home -> a cleaning path's first solved waypoint
  kPathToHome,   ///< a cleaning path's last solved waypoint -> home
  kPathToPath,   ///< one path's end -> the next path's start, on the other beam
  kWebToFlange,  ///< a configuration at a web -> one under the bottom flange
  kRandom,       ///< a random collision-free pair from the whole joint range
};

/// "home_to_path", "path_to_home", "path_to_path", "web_to_flange", "random".
const char* to_string(PlanProblemKind kind);

/// One start/goal pair (rad, 6 joints of the Denso).
struct PlanningProblem {
  int id = 0;  ///< 1-based, in generation order
  PlanProblemKind kind = PlanProblemKind::kRandom;
  /// The straight joint-space motion start -> goal is not certified by certify_segment (with the
  /// default SegmentCheckOptions): a planner has to find a way round.
  bool narrow = false;
  std::string note;  ///< where the ends come from, e.g. "set 2: right web end -> left A-F start"
  Eigen::VectorXd q_start, q_goal;
};

/// The seed of bench/data/plan_problems.csv.
constexpr std::uint32_t kPlanProblemSeed = 14;

/// The problem set (104 problems for every seed): the default scene's A-F path and three sets of
/// the six random bench paths (random_bridge_paths with seed, seed + 1, seed + 2) are solved with
/// track_path; then home -> each path's start and each path's end -> home (38), path end -> next
/// path start across the bay (13), web -> flange underside (13) and 40 random pairs, each end drawn
/// uniformly within the joint limits (a std::mt19937_64 of `seed` mapped by hand, the same numbers
/// with every standard library) and kept when every robot sphere is 5 mm clear. Every start and
/// goal is within the limits and collision-free; `narrow` is certify_segment's verdict.
std::vector<PlanningProblem> generate_plan_problems(const BridgePlanning& bridge,
                                                    std::uint32_t seed = kPlanProblemSeed);

/// The text of bench/data/plan_problems.csv, compiled in.
const char* stored_plan_problems_csv();

/// The stored set (bench/data/plan_problems.csv, seed kPlanProblemSeed): what the benchmark plans.
/// Regenerating it gives the same set with the GCC builds that wrote it; other compilers' rounding
/// can make the pose solver settle some path waypoints in other (equally verified) poses.
std::vector<PlanningProblem> stored_plan_problems();

/// The CSV of a set: header `id,kind,narrow,q1_start_deg..q6_start_deg,q1_goal_deg..q6_goal_deg,
/// note`, then one row a problem (degrees with 6 decimals, narrow 0 or 1).
std::string plan_problems_csv(const std::vector<PlanningProblem>& problems);

/// Parses plan_problems_csv's format (any joint count); InputError "<source>:<line>: ..." for a
/// bad header, a wrong cell count, an unknown kind or a number that does not parse.
std::vector<PlanningProblem> parse_plan_problems_csv(const std::string& text,
                                                     const std::string& source);

}  // namespace sphereguard::peer
