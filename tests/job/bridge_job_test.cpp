#include "sphereguard/job/bridge_job.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/path/trajectory_check.hpp"
#include "support/cli_runner.hpp"

namespace sphereguard {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::TempDir;

const BridgeRun& default_run() {
  static const BridgeRun run = run_bridge_job(default_scene(), {});
  return run;
}

int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(BridgeJob, DefaultSceneReproducesThePapersClaims) {
  const BridgeRun& run = default_run();
  const TrackResult& t = run.track;
  ASSERT_EQ(t.waypoints.size(), 88u);
  EXPECT_EQ(t.solved, 88);
  EXPECT_EQ(t.segments_certified, 87);
  EXPECT_TRUE(t.collision_free);
  for (std::size_t w = 0; w < t.waypoints.size(); ++w) {
    const WaypointResult& r = t.waypoints[w];
    ASSERT_TRUE(r.solved) << "waypoint " << w + 1 << ": " << r.failure;
    ASSERT_EQ(r.distances.size(), 7u);
    for (double d : r.distances) EXPECT_GT(d, 0.0) << "waypoint " << w + 1;  // every distance > 0
    EXPECT_TRUE(r.verification.joints_in_limits);
    EXPECT_LE(r.verification.aim_error, 0.002);
    EXPECT_LE(r.verification.standoff_error, 0.005);
    EXPECT_LE(r.verification.cone_angle, 45.0 * M_PI / 180 + 1e-12);
  }
  EXPECT_EQ(bridge_verdict(run).rfind("SAFE", 0), 0u);
}

TEST(BridgeJob, VerdictIsTheSameAtGeoreferencedCoordinates) {
  // The whole scene (structure, robot base, task path) moved to UTM coordinates: the sphere set
  // keeps its float precision about its own origin, so the job gives the same verdict and the same
  // distances (to float rounding of the solver's path) as at the origin.
  const Vec3 utm(512345.6, 6012345.7, 45.2);
  Scene far = default_scene();
  for (Box& box : far.structure.boxes) box.center += utm;
  for (MeshSolid& mesh : far.structure.meshes)
    transform_mesh(mesh.mesh, Mat3::Identity(), utm, 1.0);
  far.robot.model.X_WB.translation() += utm;
  for (Vec3& c : far.task.path.corners) c += utm;
  const BridgeRun moved = run_bridge_job(far, {});
  const BridgeRun& here = default_run();
  EXPECT_EQ(moved.certificate.sphere_count, here.certificate.sphere_count);
  EXPECT_NEAR(moved.certificate.guaranteed_clearance, here.certificate.guaranteed_clearance, 1e-6);
  EXPECT_EQ(moved.track.solved, here.track.solved);
  EXPECT_EQ(moved.track.segments_certified, here.track.segments_certified);
  EXPECT_EQ(moved.track.collision_free, here.track.collision_free);
  EXPECT_EQ(bridge_verdict(moved), bridge_verdict(here));
  ASSERT_EQ(moved.track.waypoints.size(), here.track.waypoints.size());
  for (std::size_t w = 0; w < here.track.waypoints.size(); ++w) {
    const auto& a = moved.track.waypoints[w].distances;
    const auto& b = here.track.waypoints[w].distances;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      EXPECT_NEAR(a[k], b[k], 1e-4) << "waypoint " << w + 1 << " distance " << k;
  }
}

TEST(BridgeJob, SpherizeProgressReachesTheCaller) {
  // The mesh example's beam mesh gets its certificate stages through the job's option.
  const Scene scene =
      load_scene_file(std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/mesh_example.yaml");
  BridgeJobOptions options;
  options.plan_motions = false;
  std::vector<std::string> lines;
  options.spherize_progress = [&lines](const std::string& line) { lines.push_back(line); };
  const BridgeRun run = run_bridge_job(scene, options);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("mesh certificate: 1 meshes, ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("mesh certificate round 1: ", 0), 0u) << lines[1];
  // Without meshes there is no mesh certificate, and nothing to say.
  std::vector<std::string> none;
  (void)certified_environment(default_scene(), default_run().spheres,
                              [&none](const std::string& line) { none.push_back(line); });
  EXPECT_TRUE(none.empty()) << none.front();
}

TEST(BridgeJob, SummaryHasTheDocumentedKeys) {
  const nlohmann::json s = bridge_summary(default_run());
  for (const char* key :
       {"waypoints", "solved", "collision_free", "segments_certified", "min_clearance_m",
        "max_joint_step_deg", "max_aim_error_m", "max_standoff_error_m", "max_cone_angle_deg",
        "joint_limits_respected", "solve_time_ms", "verdict"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  for (int k = 1; k <= 7; ++k) {
    EXPECT_GT(s["min_clearance_m"]["d" + std::to_string(k)].get<double>(), 0.0);
  }
  EXPECT_EQ(s["waypoints"], 88);
  EXPECT_TRUE(s["joint_limits_respected"].get<bool>());
  // Per link: the paper's five spheres each alone on its link, so each link's minimum is its
  // sphere's d, and every link moves.
  EXPECT_EQ(s["sphere_model"], "paper");
  const RobotSpheres& spheres = default_run().spheres;
  const nlohmann::json& by_link = s["min_clearance_by_link"];
  ASSERT_EQ(by_link.size(), spheres.spheres.size());
  for (std::size_t i = 0; i < spheres.spheres.size(); ++i) {
    const auto entry = std::find_if(by_link.begin(), by_link.end(), [&](const nlohmann::json& e) {
      return e["link"].get<int>() == spheres.spheres[i].link;
    });
    ASSERT_NE(entry, by_link.end()) << spheres.spheres[i].name;
    EXPECT_EQ((*entry)["spheres"], 1);
    EXPECT_TRUE((*entry)["moves"].get<bool>());
    EXPECT_EQ((*entry)["closest"], "d" + std::to_string(i + 1));
    EXPECT_EQ((*entry)["closest_sphere"], spheres.spheres[i].name);
    EXPECT_EQ((*entry)["min_clearance_m"], s["min_clearance_m"]["d" + std::to_string(i + 1)]);
  }
}

TEST(BridgeJob, OutputFilesHaveTheDocumentedFormat) {
  TempDir dir("bridge_outputs");
  write_bridge_outputs(default_run(), dir.path());
  const std::string trajectory = read_file(dir.path() / "trajectory.csv");
  EXPECT_EQ(trajectory.rfind("waypoint,t_s,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,kind\n", 0),
            0u);
  // The executed motion: home, the planned configurations out, the 88 waypoints, back, home.
  const BridgeRun& run = default_run();
  EXPECT_EQ(count_lines(trajectory), static_cast<int>(run.motion.size()) + 1);
  const std::string distances = read_file(dir.path() / "distances.csv");
  EXPECT_EQ(distances.rfind("waypoint,d1,d2,d3,d4,d5,d6,d7\n", 0), 0u);
  EXPECT_EQ(count_lines(distances), 89);
  // The trajectory round-trips: the first row is home at t = 0, the row of waypoint 1 holds its
  // joints in degrees; kinds are home, planned or waypoint, and the times increase.
  std::istringstream rows(trajectory);
  std::string line;
  std::getline(rows, line);
  std::getline(rows, line);
  EXPECT_EQ(line.rfind(",0.000000,0.000000,-30.000000,160.000000,", 0), 0u) << line;
  EXPECT_NE(line.find(",home"), std::string::npos) << line;
  int waypoints = 0, homes = 1;
  double t_last = 0.0;
  while (std::getline(rows, line)) {
    const double t = std::stod(line.substr(line.find(',') + 1));
    EXPECT_GE(t, t_last) << line;
    t_last = t;
    const std::string kind = line.substr(line.rfind(',') + 1);
    EXPECT_TRUE(kind == "waypoint" || kind == "planned" || kind == "home") << line;
    homes += kind == "home";
    if (kind != "waypoint") continue;
    ++waypoints;
    EXPECT_EQ(line.rfind(std::to_string(waypoints) + ",", 0), 0u) << line;
    if (waypoints == 1) {
      const std::size_t q1 = line.find(',', line.find(',') + 1) + 1;
      EXPECT_NEAR(std::stod(line.substr(q1)), run.track.waypoints[0].q[0] * 180 / M_PI, 1e-5);
    }
  }
  EXPECT_EQ(waypoints, 88);
  EXPECT_EQ(homes, 2);
  EXPECT_GT(t_last, 0.0);

  const nlohmann::json scene = nlohmann::json::parse(read_file(dir.path() / "scene.json"));
  EXPECT_EQ(scene["robot"]["joints"].size(), 6u);
  EXPECT_EQ(scene["robot"]["spheres"].size(), 5u);
  EXPECT_EQ(scene["path"]["waypoints"].size(), 88u);
  EXPECT_DOUBLE_EQ(scene["path"]["standoff"].get<double>(), 0.10);
  EXPECT_EQ(scene["env_spheres"]["count"].get<std::size_t>(),
            static_cast<std::size_t>(count_lines(read_file(dir.path() / "env_spheres.csv")) - 1));
  EXPECT_TRUE(
      nlohmann::json::parse(read_file(dir.path() / "certificate.json"))["safe"].get<bool>());
  // The certificate names its sphere file: the pair reads back verified, as the run's spheres.
  const SphereSetFiles set = read_sphere_set(dir.path());
  ASSERT_EQ(set.spheres.size(), default_run().environment.spheres().size());
  for (std::size_t i = 0; i < set.spheres.size(); i += 97) {
    EXPECT_EQ(set.spheres.center(i), default_run().environment.spheres().center(i)) << i;
  }
}

TEST(BridgeJob, UnreachablePathIsReportedFailedNotKept) {
  Scene scene = default_scene();
  scene.robot.model.X_WB.translation() = Vec3(5.0, 0.0, -0.30);  // 5 m away: out of reach
  TrackOptions fast;
  fast.restarts = 2;
  BridgeJobOptions options;
  options.track = fast;
  const BridgeRun run = run_bridge_job(scene, options);
  EXPECT_EQ(run.track.solved, 0);
  EXPECT_FALSE(run.track.collision_free);
  EXPECT_EQ(run.track.segments_certified, 0);
  for (const auto& s : run.track.segments) EXPECT_FALSE(s.checked);
  EXPECT_EQ(bridge_verdict(run).rfind("UNSAFE", 0), 0u);
  const nlohmann::json summary = bridge_summary(run);
  EXPECT_EQ(summary["failed_waypoints"].size(), 88u);
  EXPECT_FALSE(summary["failed_waypoints"][0]["reason"].get<std::string>().empty());
  // Each failure says how the best solve ended (the solve summary), never "converged on task
  // tolerances" for a target out of reach.
  const std::string& first = run.track.waypoints[0].failure;
  EXPECT_NE(first.find("[solver: "), std::string::npos) << first;
  EXPECT_EQ(first.find("converged on task tolerances"), std::string::npos) << first;
  EXPECT_EQ(run.track.waypoints[0].solver.iterations, run.track.waypoints[0].solver.jacobians - 1);
  // Why, once: the 88 failures are one range, out of reach with the margin, not an aim error.
  ASSERT_EQ(summary["failure_groups"].size(), 1u) << summary["failure_groups"].dump(1);
  const std::string group = summary["failure_groups"][0]["message"];
  EXPECT_EQ(group.rfind("waypoints 1-88: out of reach (margin -", 0), 0u) << group;
  EXPECT_NE(group.find("from the arm's base"), std::string::npos) << group;
  ASSERT_EQ(summary["unchecked_segment_groups"].size(), 1u);
  EXPECT_EQ(summary["unchecked_segment_groups"][0]["message"],
            "not checked: segments 1 -> 2 .. 87 -> 88: waypoints 1-88 failed");
  EXPECT_EQ(summary["uncertified_segments"][0]["reason"], "not checked: waypoints 1-2 failed");
  TempDir dir("bridge_failed");
  write_bridge_outputs(run, dir.path());
  std::istringstream rows(read_file(dir.path() / "trajectory.csv"));
  std::string line;
  std::getline(rows, line);
  std::getline(rows, line);
  EXPECT_NE(line.find(",home"), std::string::npos) << line;  // home has a pose
  std::getline(rows, line);
  EXPECT_EQ(line, "1,,,,,,,,waypoint");  // no pose and no time for a failed waypoint
}

// The configurations of a planned motion, as check_trajectory takes them.
std::vector<std::optional<Eigen::VectorXd>> configurations(const MotionPlan& plan) {
  return {plan.waypoints.begin(), plan.waypoints.end()};
}

// Re-checks every solved planned motion of `run` with check_trajectory on the run's own problem
// (independently of the planner's certificates): every configuration and segment SAFE, and the
// ends are the job's (home or the waypoints').
void expect_planned_motions_certified(const BridgeRun& run) {
  PoseProblem problem{run.scene.robot.model, run.spheres, run.environment, {}, {}, 1.0};
  problem.certified_robot_radius = run.certificate.robot_radius;
  for (const PlannedMotion& m : run.planned) {
    ASSERT_TRUE(m.plan.solved()) << m.from_waypoint << " -> " << m.to_waypoint << ": "
                                 << m.plan.message;
    const TrajectoryCheck check = check_trajectory(problem, configurations(m.plan));
    EXPECT_TRUE(check.safe) << trajectory_verdict(check);
    EXPECT_EQ(check.certified, static_cast<int>(m.plan.waypoints.size()) - 1);
    auto end = [&](int w) {
      return w == 0 ? run.scene.robot.home : run.track.waypoints[static_cast<std::size_t>(w - 1)].q;
    };
    EXPECT_EQ(m.plan.waypoints.front(), end(m.from_waypoint));
    EXPECT_EQ(m.plan.waypoints.back(), end(m.to_waypoint));
  }
}

TEST(BridgeJob, HomeMotionsArePlannedAndCertified) {
  const BridgeRun& run = default_run();
  ASSERT_EQ(run.scene.robot.home.size(), 6);
  ASSERT_GE(run.planned.size(), 2u);
  EXPECT_EQ(run.planned.front().from_waypoint, 0);
  EXPECT_EQ(run.planned.front().to_waypoint, 1);
  EXPECT_EQ(run.planned.back().from_waypoint, 88);
  EXPECT_EQ(run.planned.back().to_waypoint, 0);
  expect_planned_motions_certified(run);
  EXPECT_TRUE(bridge_safe(run));
  const nlohmann::json s = bridge_summary(run);
  EXPECT_EQ(s["planned_segments"].get<std::size_t>(), run.planned.size());
  EXPECT_EQ(s["planned_motions"][0]["from"], "home");
  EXPECT_EQ(s["planned_motions"][0]["status"], "solved");
  EXPECT_TRUE(s["motions_certified"].get<bool>());
  EXPECT_NE(bridge_verdict(run).find("both home motions planned and certified"), std::string::npos)
      << bridge_verdict(run);
  // The whole executed motion, as trajectory.csv holds it, is SAFE by check_trajectory too.
  std::vector<std::optional<Eigen::VectorXd>> rows;
  for (const MotionRow& row : run.motion) rows.push_back(row.q);
  PoseProblem problem{run.scene.robot.model, run.spheres, run.environment, {}, {}, 1.0};
  problem.certified_robot_radius = run.certificate.robot_radius;
  EXPECT_TRUE(check_trajectory(problem, rows).safe);
  // Negative control: without planning the home motions are missing and the verdict says so.
  BridgeJobOptions off;
  off.plan_motions = false;
  const BridgeRun unplanned = run_bridge_job(default_scene(), off);
  EXPECT_FALSE(bridge_safe(unplanned));
  EXPECT_NE(bridge_verdict(unplanned).find("2 home motion(s) not planned"), std::string::npos)
      << bridge_verdict(unplanned);
}

// The default scene with 8 waypoints (long segments), then a small box where one robot sphere
// passes mid-way through one segment, as far as can be from every sphere at every waypoint. Were
// the job re-run, the tracker would solve new poses around the box; here the poses are kept (the
// box is a part added after the path was solved: recheck_segments), so that segment's straight
// motion now collides, and the job's planning stage bridges it with a planned motion: the verdict
// is SAFE with every motion re-checked. Only segments certified before the box are candidates (the
// sparse path may already need a bridge). (On the 88-waypoint path no mid-segment point is clear
// of the neighbouring waypoints' spheres.)
TEST(BridgeJob, BlockedSegmentIsBridgedByThePlanner) {
  Scene sparse = default_scene();
  sparse.task.path.waypoints = 8;
  const BridgeRun base = run_bridge_job(sparse, {});
  ASSERT_EQ(base.track.solved, 8);
  EXPECT_TRUE(bridge_safe(base)) << bridge_verdict(base);
  const RobotModel& model = base.scene.robot.model;
  KinematicsData data = make_kinematics_data(model);
  auto centres = [&](const Eigen::VectorXd& q) {
    forward_kinematics(model, q, data);
    std::vector<Vec3> p;
    sphere_centres(base.spheres, data, p);
    return p;
  };
  std::vector<std::vector<Vec3>> at_waypoints;
  for (const WaypointResult& w : base.track.waypoints) at_waypoints.push_back(centres(w.q));
  double best = -1.0;
  std::size_t best_segment = 0;
  Vec3 best_point = Vec3::Zero();
  for (std::size_t s = 0; s + 1 < base.track.waypoints.size(); ++s) {
    if (!base.track.segments[s].certified) continue;  // already bridged without the box
    const std::vector<Vec3> mid =
        centres(0.5 * (base.track.waypoints[s].q + base.track.waypoints[s + 1].q));
    for (const Vec3& p : mid) {
      double gap = std::numeric_limits<double>::infinity();  // surface gap to every waypoint
      for (const auto& pose : at_waypoints) {
        for (std::size_t k = 0; k < pose.size(); ++k)
          gap = std::min(gap, (pose[k] - p).norm() - base.spheres.spheres[k].radius);
      }
      if (gap > best) {
        best = gap;
        best_segment = s;
        best_point = p;
      }
    }
  }
  // The box's environment spheres (centres on the box, radius R) stay clear of every waypoint's
  // robot spheres, with 5 mm to spare: the kept poses stay collision-free.
  const double half = 0.005;
  ASSERT_GT(best, std::sqrt(3.0) * half + base.certificate.env_radius + 0.005)
      << "no segment passes far enough from every waypoint";
  BridgeRun run = base;
  Box box;
  box.name = "blocker";
  box.center = best_point;
  box.half_extents = Vec3::Constant(half);
  box.rotation = Mat3::Identity();
  run.scene.structure.boxes.push_back(box);
  SpherizeResult env = certified_environment(run.scene, run.spheres);
  ASSERT_GT(env.spheres.size(), base.environment.spheres().size());
  run.certificate = env.certificate;
  run.environment = SphereIndex(std::move(env.spheres));
  const PoseProblem problem = bridge_pose_problem(run);
  recheck_segments(problem, run.track, {});
  for (std::size_t w = 0; w < run.track.waypoints.size(); ++w) {
    const std::vector<std::optional<Eigen::VectorXd>> pose = {run.track.waypoints[w].q};
    ASSERT_TRUE(check_trajectory(problem, pose).safe) << "waypoint " << w + 1;
  }
  // Negative control: the straight motion of that segment is no longer certified, and without
  // the planner the run is UNSAFE there.
  ASSERT_FALSE(run.track.segments[best_segment].certified);
  ASSERT_LT(run.track.segments_certified, base.track.segments_certified);
  const std::size_t blocked = static_cast<std::size_t>(7 - run.track.segments_certified);
  BridgeJobOptions off;
  off.plan_motions = false;
  BridgeRun unplanned = run;
  plan_bridge_motions(unplanned, off);
  EXPECT_FALSE(bridge_safe(unplanned));
  EXPECT_EQ(bridge_summary(unplanned)["uncertified_segments"].size(), blocked);

  plan_bridge_motions(run, {});
  ASSERT_EQ(run.planned.size(), 2 + blocked);  // home -> 1, the bridges, 8 -> home
  const PlannedMotion* bridge = bridge_for_segment(run, best_segment);
  ASSERT_NE(bridge, nullptr) << "segment " << best_segment + 1 << " was not planned";
  EXPECT_EQ(bridge_for_segment(base, best_segment), nullptr);  // the box made it a bridge
  ASSERT_TRUE(bridge->plan.solved()) << bridge->plan.message;
  EXPECT_FALSE(bridge->straight_failure.empty());
  EXPECT_GT(bridge->plan.waypoints.size(), 2u);  // not the straight motion
  expect_planned_motions_certified(run);
  EXPECT_TRUE(bridge_safe(run)) << bridge_verdict(run);
  EXPECT_NE(bridge_verdict(run).find("(" + std::to_string(blocked) + " by a planned motion)"),
            std::string::npos)
      << bridge_verdict(run);
  const nlohmann::json s = bridge_summary(run);
  EXPECT_EQ(s["planned_segments"].get<std::size_t>(), run.planned.size());
  EXPECT_TRUE(s["uncertified_segments"].empty()) << s["uncertified_segments"].dump();
  // trajectory.csv holds the bridge's planned configurations after the segment's first waypoint,
  // and the whole executed motion is SAFE by check_trajectory (the straight segment would not be).
  int planned_after = 0;
  bool after = false;
  std::vector<std::optional<Eigen::VectorXd>> rows;
  for (const MotionRow& row : run.motion) {
    if (row.waypoint > 0) after = row.waypoint == static_cast<int>(best_segment + 1);
    if (after && std::string(row.kind) == "planned") {
      ++planned_after;
      EXPECT_EQ(&run.planned[static_cast<std::size_t>(row.planned)], bridge);
    }
    rows.push_back(row.q);
  }
  EXPECT_EQ(planned_after, static_cast<int>(bridge->plan.waypoints.size()) - 2);
  EXPECT_TRUE(check_trajectory(problem, rows).safe);
  std::vector<std::optional<Eigen::VectorXd>> straight;
  for (const WaypointResult& w : run.track.waypoints) straight.push_back(w.q);
  EXPECT_FALSE(check_trajectory(problem, straight).safe);
}

TEST(BridgeJob, SceneWithoutTaskIsRejected) {
  Scene scene = default_scene();
  scene.has_task = false;
  EXPECT_THROW(run_bridge_job(scene, {}), InputError);
}

const BridgeRun& covering_run() {
  static const BridgeRun run = [] {
    TrackOptions fast;
    fast.restarts = 4;
    BridgeJobOptions options;
    options.robot_spheres = SphereModel::kCovering;
    options.track = fast;
    return run_bridge_job(default_scene(), options);
  }();
  return run;
}

TEST(BridgeJob, CoveringSpheresSetTheSpacingFromTheirSmallestRadius) {
  const BridgeRun& run = covering_run();
  EXPECT_GT(run.spheres.spheres.size(), 5u);
  EXPECT_DOUBLE_EQ(run.certificate.robot_radius, run.spheres.min_radius());
  EXPECT_GT(run.environment.spheres().size(), default_run().environment.spheres().size());
  EXPECT_TRUE(run.certificate.safe);
}

// A certificate for r = 0.044 m proves nothing for the covering model's 0.030 m spheres: every
// certified answer refuses them. Positive control: the same answers with the run's own r pass.
TEST(BridgeJob, ACertificateForLargerRobotSpheresIsRefused) {
  const BridgeRun& run = covering_run();
  ASSERT_NEAR(run.certificate.robot_radius, 0.030, 1e-12);
  std::size_t a = 0;
  while (a + 1 < run.track.segments.size() && !run.track.segments[a].certified) ++a;
  ASSERT_TRUE(run.track.segments[a].certified);
  const Eigen::VectorXd qa = run.track.waypoints[a].q, qb = run.track.waypoints[a + 1].q;
  PoseTarget target;
  target.target = run.path[a].position;
  target.normal = run.path[a].normal;
  target.task = run.scene.task.options;
  const std::string refusal =
      "UNSAFE: robot sphere 'nozzle_0' radius 0.03 m < certified robot "
      "radius 0.044 m";
  for (const double certified : {run.certificate.robot_radius, 0.044}) {
    SCOPED_TRACE(certified);
    const bool refused = certified > run.certificate.robot_radius;
    PoseProblem problem{run.scene.robot.model, run.spheres, run.environment, {}, {}, 1.0};
    problem.certified_robot_radius = certified;
    PoseWorkspace ws = make_pose_workspace(problem);
    const PoseVerification v = verify_pose(problem, target, qa, ws);
    EXPECT_EQ(v.ok, !refused) << v.failure;
    EXPECT_EQ(v.failure, refused ? refusal : "");
    const Eigen::MatrixXd lever = sphere_lever_arms(problem.model, problem.spheres);
    const SegmentCheck segment = certify_segment(problem, lever, qa, qb, {}, ws);
    EXPECT_EQ(segment.certified, !refused);
    EXPECT_EQ(segment.failure, refused ? refusal : "");
    const TrajectoryCheck check = check_trajectory(problem, {qa, qb});
    EXPECT_EQ(check.safe, !refused) << trajectory_verdict(check);
    if (refused) {
      EXPECT_NE(trajectory_verdict(check).find(refusal), std::string::npos);
    }
  }
  BridgeRun forged = run;
  forged.certificate.robot_radius = 0.044;
  EXPECT_EQ(bridge_verdict(forged).rfind(refusal, 0), 0u) << bridge_verdict(forged);
}

TEST(BridgeJob, ImplausibleStandOffAndPathsOffTheStructureAreRefused) {
  Scene scene = default_scene();
  scene.task.options.standoff = 1.9;  // beyond the arm's 1.678 m reach bound
  try {
    run_bridge_job(scene, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("task.standoff 1.9 m is larger than the arm's reach"),
              std::string::npos)
        << e.what();
  }
  // Path points within task.max_path_offset of the beam pass, farther ones are refused.
  const Scene base = default_scene();
  const std::vector<Waypoint> path = make_surface_path(base.task.path);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Waypoint> moved = path;
    const std::size_t w = std::uniform_int_distribution<std::size_t>(0, path.size() - 1)(rng);
    const double offset = std::uniform_real_distribution<double>(0.0, 0.1)(rng);
    moved[w].position += offset * Vec3(0, -1, 0);  // into the free space beside the web
    const double distance = nearest_structure_part(base.structure, moved[w].position).distance;
    if (std::abs(distance - base.task.max_path_offset) < 1e-6) continue;
    if (distance <= base.task.max_path_offset) {
      EXPECT_NO_THROW(require_path_on_structure(base.task.path, moved, base.structure,
                                                base.task.max_path_offset, "s.yaml"));
    } else {
      EXPECT_THROW(require_path_on_structure(base.task.path, moved, base.structure,
                                             base.task.max_path_offset, "s.yaml"),
                   InputError);
    }
  }
  scene = default_scene();
  scene.task.path.corners.back() += Vec3(0, 0, -0.69);
  try {
    run_bridge_job(scene, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("task.path.corners[6]"), std::string::npos) << message;
    EXPECT_NE(message.find("0.690 m from the structure"), std::string::npos) << message;
  }
}

// summary.json groups repeated failures and warns of large joint steps (made-up track results).
TEST(BridgeJob, SummaryGroupsFailuresAndWarnsOfLargeJointSteps) {
  BridgeRun run;
  run.scene = default_scene();
  run.spheres = paper_spheres(run.scene.robot.model);
  run.certificate.robot_radius = 0.044;
  const double deg = M_PI / 180;
  auto waypoint = [&](double q4_deg, const std::string& kind, double margin) {
    WaypointResult w;
    w.q = Eigen::VectorXd::Zero(6);
    w.q[3] = q4_deg * deg;
    w.solved = kind.empty();
    w.verification.failure_kind = kind;
    w.verification.reach_margin = margin;
    w.failure = kind.empty() ? "" : kind + " " + std::to_string(margin);
    return w;
  };
  run.track.waypoints = {waypoint(0, "", 1),
                         waypoint(0, "out of reach", -0.1),
                         waypoint(0, "out of reach", -0.3),
                         waypoint(0, "collision", 1),
                         waypoint(0, "", 1),
                         waypoint(95, "", 1),
                         waypoint(100, "", 1)};
  run.track.segments.resize(6);
  for (std::size_t s = 4; s < 6; ++s) run.track.segments[s].checked = true;
  const nlohmann::json summary = bridge_summary(run);
  const nlohmann::json& groups = summary["failure_groups"];
  ASSERT_EQ(groups.size(), 2u) << groups.dump(1);
  EXPECT_EQ(groups[0]["message"], "waypoints 2-3: out of reach -0.300000");  // the worst margin
  EXPECT_EQ(groups[0]["count"], 2);
  EXPECT_EQ(groups[1]["message"], "waypoint 4: collision 1.000000");
  ASSERT_EQ(summary["unchecked_segment_groups"].size(), 1u);
  EXPECT_EQ(summary["unchecked_segment_groups"][0]["message"],
            "not checked: segments 1 -> 2 .. 4 -> 5: waypoints 2-4 failed");
  ASSERT_EQ(summary["joint_step_warnings"].size(), 1u);  // 95 deg from waypoint 5 to 6
  EXPECT_EQ(summary["joint_step_warnings"][0]["from_waypoint"], 5);
  EXPECT_EQ(summary["joint_step_warnings"][0]["joint"], 4);
  EXPECT_DOUBLE_EQ(summary["max_joint_step_bound_deg"].get<double>(), 90.0);
  // Negative control: a bound above the step warns of nothing.
  run.scene.task.max_joint_step = 96 * deg;
  EXPECT_TRUE(bridge_summary(run)["joint_step_warnings"].empty());
}

TEST(DefaultScene, EmbeddedFileMatchesTheBuiltInBridge) {
  Scene scene = default_scene();
  Structure expected = default_bridge_structure();
  ASSERT_EQ(scene.structure.boxes.size(), expected.boxes.size());
  auto by_name = [](const Box& a, const Box& b) { return a.name < b.name; };
  std::sort(scene.structure.boxes.begin(), scene.structure.boxes.end(), by_name);
  std::sort(expected.boxes.begin(), expected.boxes.end(), by_name);
  for (std::size_t i = 0; i < expected.boxes.size(); ++i) {
    EXPECT_EQ(scene.structure.boxes[i].name, expected.boxes[i].name);
    EXPECT_LT((scene.structure.boxes[i].center - expected.boxes[i].center).norm(), 1e-12);
    EXPECT_LT((scene.structure.boxes[i].half_extents - expected.boxes[i].half_extents).norm(),
              1e-12);
  }
  EXPECT_TRUE(scene.has_task);
  EXPECT_EQ(scene.task.path.waypoints, 88);
  const SurfacePathSpec builtin = bridge_cleaning_path();
  ASSERT_EQ(scene.task.path.corners.size(), builtin.corners.size());
  for (std::size_t i = 0; i < builtin.corners.size(); ++i) {
    EXPECT_LT((scene.task.path.corners[i] - builtin.corners[i]).norm(), 1e-12);
  }
  EXPECT_EQ(scene.task.path.corner_labels, builtin.corner_labels);
  EXPECT_LT((scene.robot.model.X_WB.translation() - Vec3(0, 0, -0.30)).norm(), 1e-12);
  // The shipped file is the embedded one.
  EXPECT_EQ(read_file(std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/bridge.yaml"),
            default_scene_yaml());
}

TEST(SceneFile, RobotAndTaskErrorsNameLineAndKey) {
  const std::string base = default_scene_yaml();
  auto error_of = [](const std::string& text) {
    try {
      parse_scene(text, "test.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string text = base;
  text.replace(text.find("  spheres: paper"), 16, "  spheres: cubes");
  std::string message = error_of(text);
  EXPECT_NE(message.find("test.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("robot.spheres"), std::string::npos) << message;

  text = base;
  text.replace(text.find("  waypoints: 88"), 15, "  waypoints: many");
  message = error_of(text);
  EXPECT_NE(message.find("task.waypoints"), std::string::npos) << message;
  EXPECT_NE(message.find("expected a number"), std::string::npos) << message;
  text = base;
  text.replace(text.find("  waypoints: 88"), 15, "  waypoints: 1e8");  // the limit is named
  message = error_of(text);
  EXPECT_NE(message.find("expected a whole number from 2 to 1000000"), std::string::npos)
      << message;

  text = base;
  text.replace(text.find("  standoff: 0.10"), 16, "  stand_off: 0.10");
  message = error_of(text);
  EXPECT_NE(message.find("unknown key 'stand_off'"), std::string::npos) << message;

  text = base;
  text.replace(text.find("start_deg: [90, -10, 75, 0, 90, 0]"), 35, "start_deg: [90, -10, 75]");
  message = error_of(text);
  EXPECT_NE(message.find("robot.start_deg"), std::string::npos) << message;
  EXPECT_NE(message.find("6 numbers"), std::string::npos) << message;
}

TEST(BridgeCli, ExitCodesAndOutputs) {
  TempDir dir("bridge_cli");
  std::filesystem::create_directories(dir.path());
  const auto ok = run_cli("bridge --quiet --out " + dir.quoted());
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("verdict"), std::string::npos);
  EXPECT_NE(ok.out.find("SAFE"), std::string::npos);
  for (const char* file : {"trajectory.csv", "distances.csv", "summary.json", "env_spheres.csv",
                           "certificate.json", "scene.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / file)) << file;
  }
  // An unreachable robot: outputs still written, exit code 1.
  std::string scene = default_scene_yaml();
  scene.replace(scene.find("base_position: [0.0, 0.0, -0.30]"), 32,
                "base_position: [6.0, 0.0, -0.30]");
  std::ofstream(dir.path() / "far.yaml") << scene;
  const auto far = run_cli("bridge --quiet --scene " + dir.quoted() + "/far.yaml --out " +
                           dir.quoted() + "/far");
  EXPECT_EQ(far.code, 1) << far.out;
  EXPECT_NE(far.out.find("UNSAFE"), std::string::npos);
  EXPECT_NE(far.out.find("FAILED waypoints 1-88: out of reach (margin -"), std::string::npos)
      << far.out;
  EXPECT_EQ(far.out.find("NOT CERTIFIED"), std::string::npos) << far.out;  // none was checked
  EXPECT_NE(far.out.find("not checked: segments 1 -> 2 .. 87 -> 88"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "far" / "summary.json"));
  // Bad input: exit code 2, nothing written.
  std::ofstream(dir.path() / "bad.yaml") << "structure: {boxes: [{name: b}]}\n";
  const auto bad = run_cli("bridge --quiet --scene " + dir.quoted() + "/bad.yaml --out " +
                           dir.quoted() + "/bad");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad"));
  EXPECT_EQ(run_cli("bridge --robot-spheres cubes").code, 2);
  EXPECT_EQ(run_cli("bridge --help").code, 0);
}

}  // namespace
}  // namespace sphereguard
