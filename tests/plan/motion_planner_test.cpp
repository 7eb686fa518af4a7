// plan_motion: every returned path re-checked by dense sampling with brute-force clearances, the
// certificates re-derived, and the refusals (enclosed goal, colliding or out-of-limits ends, bad
// input) on the default bridge, the 7-joint test arm and random small scenes.
#include "sphereguard/plan/motion_planner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <string>
#include <thread>

#include "plan/plan_fixtures.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/plan_json.hpp"
#include "sphereguard/path/segment_certifier.hpp"
#include "sphereguard/path/trajectory_check.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {
namespace {

using testing::bridge;
using testing::dense_check;
using testing::DenseCheck;
using testing::from_deg;
using testing::kDeg;
using testing::PlanScene;

// The default job's first and last waypoints (trajectory.csv of `sphereguard bridge`): the nozzle
// at the web (A) and under the bottom flange past the web (F). The straight motion between them
// runs the arm through the beam.
Eigen::VectorXd web_pose() {
  return from_deg({91.555092, -13.523382, 70.502701, 93.888438, -3.148224, 205.751708});
}
Eigen::VectorXd under_flange_pose() {
  return from_deg({90.000321, 7.498657, 137.441670, 0.001155, -102.249713, 96.074458});
}

// Options whose budgets a sanitizer's slowdown does not reach: the plans are then the same in
// every build (the search stops on its iteration budget only).
PlanOptions generous(std::uint64_t seed = 1) {
  PlanOptions options;
  options.seed = seed;
  options.time_limit_ms = 60000.0;
  options.shortcut_time_limit_ms = 60000.0;
  return options;
}

// Everything a solved plan must satisfy, checked without the planner: the ends are the request's,
// one certificate per segment and each equal to SegmentCertifier's own of that segment (with the
// planner's options), check_trajectory (the distance-based certify_segment) calls it safe, and
// dense sampling (0.05 deg joint steps, brute-force clearances) finds every robot sphere at least
// `clearance` clear.
void expect_certified_and_clear(const PoseProblem& problem, const MotionPlan& plan,
                                const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                const PlanOptions& options = {}) {
  ASSERT_TRUE(plan.solved()) << plan.message;
  ASSERT_GE(plan.waypoints.size(), 2u);
  ASSERT_EQ(plan.segments.size(), plan.waypoints.size() - 1);
  EXPECT_EQ(plan.waypoints.front(), q_start);
  EXPECT_EQ(plan.waypoints.back(), q_goal);
  SegmentCertifier certifier(problem, options.segment, options.clearance);
  for (std::size_t k = 0; k < plan.segments.size(); ++k) {
    const SegmentCheck c = certifier.certify(plan.waypoints[k], plan.waypoints[k + 1]);
    ASSERT_TRUE(c.certified) << "segment " << k << ": " << c.failure;
    // Measured at the segment's ends and midpoint, all on the certified motion.
    EXPECT_GT(plan.segments[k].min_clearance, options.clearance) << "segment " << k;
    EXPECT_EQ(plan.segments[k].sub_segments, c.sub_segments) << "segment " << k;
    EXPECT_EQ(plan.segments[k].evaluations, c.evaluations) << "segment " << k;
    EXPECT_EQ(plan.segments[k].depth, c.depth) << "segment " << k;
  }
  std::vector<std::optional<Eigen::VectorXd>> configurations(plan.waypoints.begin(),
                                                             plan.waypoints.end());
  const TrajectoryCheck trajectory =
      check_trajectory(problem, configurations, {}, 10 * M_PI);  // no step warnings wanted here
  EXPECT_TRUE(trajectory.safe) << trajectory_verdict(trajectory);
  const DenseCheck dense =
      dense_check(problem.model, problem.spheres, problem.environment.spheres(), plan.waypoints);
  EXPECT_TRUE(dense.in_limits);
  EXPECT_GT(dense.min_clearance, 0.0);
  EXPECT_GE(dense.min_clearance, options.clearance - 1e-6);
  EXPECT_NEAR(plan.length, joint_path_length(plan.waypoints), 1e-12);
}

TEST(PlanStatus, NamesEveryValue) {
  EXPECT_STREQ(to_string(PlanStatus::kSolved), "solved");
  EXPECT_STREQ(to_string(PlanStatus::kTimeout), "timeout");
  EXPECT_STREQ(to_string(PlanStatus::kStartInvalid), "start_invalid");
  EXPECT_STREQ(to_string(PlanStatus::kGoalInvalid), "goal_invalid");
}

// Web to flange underside on the default bridge: the straight motion goes through the beam (dense
// sampling finds it colliding), the planner goes around, and every one of its motions is clear.
TEST(PlanMotion, BridgeNarrowProblemIsSolvedAndClearUnderDenseSampling) {
  const PlanScene& b = bridge();
  const Eigen::VectorXd a = web_pose(), g = under_flange_pose();
  const DenseCheck straight =
      dense_check(b.problem.model, b.spheres, b.environment.spheres(), {a, g});
  ASSERT_LT(straight.min_clearance, 0.0) << "the straight motion must collide";
  for (std::uint64_t seed : {1u, 2u}) {
    const MotionPlan plan = plan_motion(b.problem, a, g, generous(seed));
    expect_certified_and_clear(b.problem, plan, a, g);
    EXPECT_GT(plan.waypoints.size(), 2u);
    EXPECT_GT(plan.iterations, 0);
    EXPECT_GT(plan.states_checked, 0);
    EXPECT_GT(plan.segments_checked, 0);
    EXPECT_GT(plan.evaluations, 0);
    EXPECT_GE(plan.total_ms, plan.plan_ms);
    EXPECT_GE(plan.total_ms, plan.shortcut_ms);
    const nlohmann::json j = motion_plan_json(plan);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_EQ(j["waypoints"], plan.waypoints.size());
    ASSERT_EQ(j["per_segment"].size(), plan.segments.size());
    EXPECT_EQ(j["per_segment"].back()["to"], plan.waypoints.size());
    EXPECT_EQ(j["per_segment"][0]["sub_segments"], plan.segments[0].sub_segments);
    EXPECT_TRUE(j["invalid"].is_null());
    EXPECT_EQ(j["evaluations"], plan.evaluations);
  }
}

// The shortcuts' minimum gain: every plan is certified and clear whatever it is (0: every
// shortening shortcut tried), and a gain no shortcut reaches leaves the search's path as it is.
TEST(PlanMotion, ShortcutMinGainKeepsEveryPlanCertified) {
  const PlanScene& b = bridge();
  const Eigen::VectorXd a = web_pose(), g = under_flange_pose();
  int shortened = 0;  // plans the shortcuts changed: the gain of 0.99 below is what stops them
  for (std::uint64_t seed : {1u, 2u}) {
    PlanOptions unsmoothed = generous(seed);
    unsmoothed.shortcut_iterations = 0;
    const MotionPlan searched = plan_motion(b.problem, a, g, unsmoothed);
    ASSERT_TRUE(searched.solved()) << searched.message;
    for (double gain : {0.0, 0.05, 0.3}) {
      PlanOptions options = generous(seed);
      options.shortcut_min_gain = gain;
      const MotionPlan plan = plan_motion(b.problem, a, g, options);
      SCOPED_TRACE("seed " + std::to_string(seed) + ", gain " + std::to_string(gain));
      expect_certified_and_clear(b.problem, plan, a, g, options);
      EXPECT_LE(plan.length, searched.length + 1e-12);  // a shortcut only ever shortens
      shortened += plan.waypoints != searched.waypoints;
    }
    PlanOptions unreachable = generous(seed);
    unreachable.shortcut_min_gain = 0.99;
    const MotionPlan plan = plan_motion(b.problem, a, g, unreachable);
    EXPECT_EQ(plan.waypoints, searched.waypoints) << "seed " << seed;
  }
  EXPECT_GT(shortened, 0);
}

// A J1 swing from the right beam's web to the left one's (the mirrored pose) certifies directly:
// one segment, no search.
TEST(PlanMotion, BridgeDirectMotionIsOneSegment) {
  const PlanScene& b = bridge();
  const Eigen::VectorXd a = web_pose();
  Eigen::VectorXd g = a;
  g[0] -= M_PI;
  const MotionPlan plan = plan_motion(b.problem, a, g, generous());
  expect_certified_and_clear(b.problem, plan, a, g);
  EXPECT_EQ(plan.waypoints.size(), 2u);
  EXPECT_EQ(plan.iterations, 0);
  EXPECT_EQ(plan.tree_nodes, 0);
  EXPECT_EQ(plan.segments_checked, 1);
  // Start = goal: one segment of length 0.
  const MotionPlan still = plan_motion(b.problem, a, a, generous());
  expect_certified_and_clear(b.problem, still, a, a);
  EXPECT_EQ(still.length, 0.0);
}

// Random collision-free pairs on the bridge (fixed seed): all solved, all clear.
TEST(PlanMotion, BridgeRandomPairsAreClearUnderDenseSampling) {
  const PlanScene& b = bridge();
  std::mt19937 rng(11);
  int narrow = 0;
  const Eigen::MatrixXd lever = sphere_lever_arms(b.problem.model, b.spheres);
  PoseWorkspace ws = make_pose_workspace(b.problem);
  for (int pair = 0; pair < 4; ++pair) {
    const Eigen::VectorXd a = testing::random_free_q(rng, b.problem);
    const Eigen::VectorXd g = testing::random_free_q(rng, b.problem);
    narrow += !certify_segment(b.problem, lever, a, g, {}, ws).certified;
    const MotionPlan plan = plan_motion(b.problem, a, g, generous(pair + 1));
    SCOPED_TRACE("pair " + std::to_string(pair));
    expect_certified_and_clear(b.problem, plan, a, g);
  }
  EXPECT_GE(narrow, 2) << "most random pairs in the bay need a detour";
}

// A required clearance holds along every returned motion (dense sampling), and an end closer than
// it is refused.
TEST(PlanMotion, ClearanceOptionHoldsAlongThePath) {
  const PlanScene& b = bridge();
  PlanOptions options = generous();
  options.clearance = 0.02;
  const Eigen::VectorXd a = web_pose();  // 0.036 m clear
  std::mt19937 rng(3);
  const Eigen::VectorXd g = testing::random_free_q(rng, b.problem, 0.03);
  const MotionPlan plan = plan_motion(b.problem, a, g, options);
  expect_certified_and_clear(b.problem, plan, a, g, options);
  // The flange underside pose is 0.0094 m clear: below 0.02 m.
  const MotionPlan refused = plan_motion(b.problem, a, under_flange_pose(), options);
  EXPECT_EQ(refused.status, PlanStatus::kGoalInvalid);
  EXPECT_NE(refused.message.find("below the demanded 0.0200 m"), std::string::npos)
      << refused.message;
  EXPECT_NEAR(refused.invalid_clearance, 0.0094, 5e-4);
}

// The same seed gives the same plan; other seeds give other plans.
TEST(PlanMotion, SameSeedSamePlan) {
  const PlanScene& b = bridge();
  const Eigen::VectorXd a = web_pose(), g = under_flange_pose();
  const MotionPlan first = plan_motion(b.problem, a, g, generous(7));
  const MotionPlan again = plan_motion(b.problem, a, g, generous(7));
  ASSERT_TRUE(first.solved()) << first.message;
  ASSERT_EQ(first.waypoints.size(), again.waypoints.size());
  for (std::size_t k = 0; k < first.waypoints.size(); ++k) {
    EXPECT_EQ(first.waypoints[k], again.waypoints[k]) << "waypoint " << k;
  }
  EXPECT_EQ(first.iterations, again.iterations);
  EXPECT_EQ(first.states_checked, again.states_checked);
  EXPECT_EQ(first.segments_checked, again.segments_checked);
  EXPECT_EQ(first.evaluations, again.evaluations);
  // One MotionPlanner keeps its trees and buffers from request to request: after other requests
  // (another motion, another seed) it still gives the fresh call's plan.
  MotionPlanner planner(b.problem);
  ASSERT_TRUE(planner.plan(g, a, generous(3)).solved());
  ASSERT_TRUE(planner.plan(a, g, generous(11)).solved());
  const MotionPlan reused = planner.plan(a, g, generous(7));
  EXPECT_EQ(reused.waypoints, first.waypoints);
  EXPECT_EQ(reused.iterations, first.iterations);
  EXPECT_EQ(reused.tree_nodes, first.tree_nodes);
  EXPECT_EQ(reused.evaluations, first.evaluations);
  int different = 0;
  for (std::uint64_t seed : {8u, 9u, 10u}) {
    const MotionPlan other = plan_motion(b.problem, a, g, generous(seed));
    ASSERT_TRUE(other.solved()) << other.message;
    different += other.waypoints != first.waypoints;
  }
  EXPECT_GE(different, 1) << "the seed must change the search";
}

// Calls on one problem from several threads give the plans of sequential calls.
TEST(PlanMotion, ConcurrentCallsOnOneProblemAgree) {
  const PlanScene& b = bridge();
  const Eigen::VectorXd a = web_pose(), g = under_flange_pose();
  std::vector<MotionPlan> alone, together(3);
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    alone.push_back(plan_motion(b.problem, a, g, generous(seed)));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < together.size(); ++t) {
    threads.emplace_back([&, t] { together[t] = plan_motion(b.problem, a, g, generous(t + 1)); });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t t = 0; t < together.size(); ++t) {
    ASSERT_TRUE(together[t].solved()) << together[t].message;
    EXPECT_EQ(together[t].waypoints, alone[t].waypoints) << "seed " << t + 1;
    EXPECT_EQ(together[t].evaluations, alone[t].evaluations) << "seed " << t + 1;
  }
}

// The Denso with only its nozzle sphere; the goal puts the nozzle inside a closed shell of
// environment spheres (a cavity no continuous motion can enter), the start outside it.
struct EnclosedGoal {
  EnclosedGoal() : model(denso_vm6083()) {
    const RobotSpheres paper = paper_spheres(model);
    for (const RobotSphere& s : paper.spheres) {
      if (s.name == "nozzle") spheres.spheres.push_back(s);
    }
    goal = from_deg({30, 20, 60, 0, 45, 0});
    start = from_deg({-60, 0, 90, 0, 0, 0});
    KinematicsData data = make_kinematics_data(model);
    forward_kinematics(model, goal, data);
    std::vector<Vec3> c;
    sphere_centres(spheres, data, c);
    // 600 points of a Fibonacci sphere, 0.12 m around the nozzle: neighbours about 0.017 m apart,
    // so no 0.044 m sphere fits through (it needs a hole of radius 0.064 m between 0.02 m spheres).
    SphereSet shell(0.02);
    const int n = 600;
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
      const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
      shell.add(c[0] + 0.12 * Vec3(r * std::cos(phi), r * std::sin(phi), z));
    }
    index = SphereIndex(std::move(shell));
  }
  RobotModel model;
  RobotSpheres spheres;
  SphereIndex index;
  Eigen::VectorXd start, goal;
  PoseProblem problem() const { return {model, spheres, index, {}, {}, 1.0}; }
};

TEST(PlanMotion, EnclosedGoalEndsInTimeoutNeverAPlan) {
  const EnclosedGoal scene;
  const PoseProblem problem = scene.problem();
  // Both ends are valid: the goal's nozzle sits in the cavity, 0.056 m from the shell.
  const DenseCheck at_goal =
      dense_check(scene.model, scene.spheres, scene.index.spheres(), {scene.goal, scene.goal});
  ASSERT_NEAR(at_goal.min_clearance, 0.056, 1e-3);
  PlanOptions by_iterations = generous();
  by_iterations.max_iterations = 300;
  const MotionPlan plan = plan_motion(problem, scene.start, scene.goal, by_iterations);
  EXPECT_EQ(plan.status, PlanStatus::kTimeout);
  EXPECT_TRUE(plan.waypoints.empty());
  EXPECT_TRUE(plan.segments.empty());
  EXPECT_EQ(plan.iterations, 300);
  EXPECT_GT(plan.tree_nodes, 2);
  EXPECT_NE(plan.message.find("iteration budget of 300"), std::string::npos) << plan.message;
  PlanOptions by_time;
  by_time.time_limit_ms = 5.0;
  by_time.max_iterations = 1 << 30;
  const MotionPlan timed = plan_motion(problem, scene.start, scene.goal, by_time);
  EXPECT_EQ(timed.status, PlanStatus::kTimeout);
  EXPECT_TRUE(timed.waypoints.empty());
  EXPECT_NE(timed.message.find("time budget of 5 ms"), std::string::npos) << timed.message;
  EXPECT_LT(timed.plan_ms, 1000.0);  // it stopped (not a timing claim: a hang would fail)
}

// A start or goal in collision is refused, naming the robot sphere with its index, name, link and
// clearance; one outside the joint limits names the joint.
TEST(PlanMotion, InvalidEndsAreRefusedWithTheBodyNamed) {
  const PlanScene& b = bridge();
  const Eigen::VectorXd up = Eigen::VectorXd::Zero(6);  // straight up, through the deck
  ASSERT_LT(
      dense_check(b.problem.model, b.spheres, b.environment.spheres(), {up, up}).min_clearance,
      0.0);
  const MotionPlan start = plan_motion(b.problem, up, web_pose());
  EXPECT_EQ(start.status, PlanStatus::kStartInvalid);
  EXPECT_TRUE(start.waypoints.empty());
  ASSERT_GE(start.invalid_sphere, 0);
  EXPECT_LT(start.invalid_clearance, 0.0);
  const RobotSphere& sphere = b.spheres.spheres[static_cast<std::size_t>(start.invalid_sphere)];
  const std::string named = "robot sphere " + std::to_string(start.invalid_sphere + 1) + " of " +
                            std::to_string(b.spheres.spheres.size()) + " ('" + sphere.name +
                            "', link " + std::to_string(sphere.link) + ")";
  EXPECT_EQ(start.message.rfind("start configuration: " + named, 0), 0u) << start.message;
  EXPECT_NE(start.message.find("collision (min robot-sphere clearance"), std::string::npos)
      << start.message;
  EXPECT_NE(start.message.find("on 'deck'"), std::string::npos) << start.message;
  const nlohmann::json j = motion_plan_json(start);
  EXPECT_EQ(j["status"], "start_invalid");
  EXPECT_EQ(j["invalid"]["sphere"], start.invalid_sphere + 1);
  EXPECT_EQ(j["invalid"]["clearance_m"], start.invalid_clearance);
  EXPECT_EQ(j["per_segment"].size(), 0u);

  const MotionPlan goal = plan_motion(b.problem, web_pose(), up);
  EXPECT_EQ(goal.status, PlanStatus::kGoalInvalid);
  EXPECT_EQ(goal.invalid_sphere, start.invalid_sphere);
  EXPECT_EQ(goal.message.rfind("goal configuration: " + named, 0), 0u) << goal.message;

  Eigen::VectorXd beyond = web_pose();
  beyond[1] = 140 * kDeg;  // J2 limits [-90, 135] deg
  const MotionPlan limits = plan_motion(b.problem, beyond, web_pose());
  EXPECT_EQ(limits.status, PlanStatus::kStartInvalid);
  EXPECT_EQ(limits.invalid_joint, 1);
  EXPECT_EQ(limits.invalid_sphere, -1);
  EXPECT_EQ(motion_plan_json(limits)["invalid"]["joint"], 2);
  EXPECT_NE(limits.message.find("joint 2 'j2' at 140.0 deg, outside its limits [-90.0, 135.0]"),
            std::string::npos)
      << limits.message;
}

// The 7-joint URDF arm of tests/data/arms around its block: pairs whose straight motion is not
// certified are planned, and their paths are clear.
TEST(PlanMotion, SevenJointUrdfArmPlans) {
  const PlanScene& arm = testing::iiwa();
  ASSERT_EQ(arm.problem.model.num_joints(), 7);
  const Eigen::MatrixXd lever = sphere_lever_arms(arm.problem.model, arm.spheres);
  PoseWorkspace ws = make_pose_workspace(arm.problem);
  std::mt19937 rng(5);
  int planned = 0;
  for (int tries = 0; tries < 200 && planned < 2; ++tries) {
    const Eigen::VectorXd a = testing::random_free_q(rng, arm.problem);
    const Eigen::VectorXd g = testing::random_free_q(rng, arm.problem);
    if (certify_segment(arm.problem, lever, a, g, {}, ws).certified) continue;  // want a detour
    const MotionPlan plan = plan_motion(arm.problem, a, g, generous(tries + 1));
    SCOPED_TRACE("try " + std::to_string(tries));
    expect_certified_and_clear(arm.problem, plan, a, g);
    EXPECT_EQ(plan.waypoints.front().size(), 7);
    ++planned;
  }
  EXPECT_EQ(planned, 2);
}

// x, then y, then z from `u` (a constructor's arguments have no evaluation order: the scenes
// would differ between compilers).
Vec3 random_vec3(std::uniform_real_distribution<double>& u, std::mt19937& rng) {
  const double x = u(rng), y = u(rng), z = u(rng);
  return {x, y, z};
}

// A random DH arm of `joints` joints (limits +-pi) with one or two spheres per moving link.
struct RandomArm {
  RobotModel model;
  RobotSpheres spheres;
};

RandomArm random_arm(std::mt19937& rng, int joints) {
  std::uniform_real_distribution<double> len(-0.25, 0.25), angle(-M_PI, M_PI), c(-0.1, 0.1),
      radius(0.03, 0.06);
  RandomArm arm;
  arm.model.name = "random arm";
  const double scale = 6.0 / std::max(joints, 6);  // keep long chains within a metre or so
  for (int j = 0; j < joints; ++j) {
    const double alphas[] = {0.0, M_PI / 2, -M_PI / 2};
    arm.model.joints.push_back(
        dh_joint({scale * len(rng), alphas[rng() % 3], scale * len(rng), angle(rng), -M_PI, M_PI}));
  }
  for (int link = 1; link <= joints; ++link) {
    for (int k = 0; k < 1 + static_cast<int>(rng() % 2); ++k) {
      arm.spheres.spheres.push_back({"s" + std::to_string(arm.spheres.spheres.size()), link,
                                     random_vec3(c, rng), radius(rng)});
    }
  }
  return arm;
}

// Random arms (2 to 12 joints) among a few random boxes filled with environment spheres, placed
// where the arm's outer spheres reach at random configurations. Every solved plan is clear under
// dense sampling against brute force; timeouts return nothing.
TEST(PlanMotion, RandomSmallScenesAgainstBruteForce) {
  std::mt19937 rng(29);
  int solved = 0, narrow = 0, solved_narrow = 0, problems = 0;
  for (int joints : {2, 3, 5, 6, 7, 9, 12}) {
    const RandomArm arm = random_arm(rng, joints);
    KinematicsData data = make_kinematics_data(arm.model);
    SphereSet env(0.02);
    std::uniform_real_distribution<double> half(0.03, 0.08), offset(-0.1, 0.1);
    for (int box = 0; box < 3; ++box) {
      forward_kinematics(arm.model, testing::random_q(rng, arm.model), data);
      std::vector<Vec3> centres;
      sphere_centres(arm.spheres, data, centres);
      const Vec3 centre = centres.back() + random_vec3(offset, rng);
      if ((centre - arm_origin_W(arm.model)).norm() < 0.3) continue;  // keep the base free
      const Vec3 h = random_vec3(half, rng);
      for (double x = -h.x(); x <= h.x(); x += 0.03) {
        for (double y = -h.y(); y <= h.y(); y += 0.03) {
          for (double z = -h.z(); z <= h.z(); z += 0.03) env.add(centre + Vec3(x, y, z));
        }
      }
    }
    const SphereIndex index(env);
    const PoseProblem problem{arm.model, arm.spheres, index, {}, {}, 1.0};
    const Eigen::MatrixXd lever = sphere_lever_arms(arm.model, arm.spheres);
    PoseWorkspace ws = make_pose_workspace(problem);
    // One random pair, and one whose straight motion is not certified (up to 20 draws).
    for (int pair = 0; pair < 2; ++pair) {
      Eigen::VectorXd a, g;
      bool direct = true;
      for (int draw = 0; draw < (pair == 0 ? 1 : 20) && direct; ++draw) {
        a = testing::random_free_q(rng, problem, 0.005);
        g = testing::random_free_q(rng, problem, 0.005);
        ASSERT_TRUE(a.size() > 0 && g.size() > 0) << joints << " joints: no free configuration";
        direct = certify_segment(problem, lever, a, g, {}, ws).certified;
      }
      PlanOptions options = generous(pair + 1);
      options.max_iterations = 1000;
      const MotionPlan plan = plan_motion(problem, a, g, options);
      SCOPED_TRACE(std::to_string(joints) + " joints, pair " + std::to_string(pair));
      ++problems;
      narrow += !direct;
      if (!plan.solved()) {
        EXPECT_EQ(plan.status, PlanStatus::kTimeout) << plan.message;
        EXPECT_TRUE(plan.waypoints.empty());
        continue;
      }
      ++solved;
      solved_narrow += !direct;
      expect_certified_and_clear(problem, plan, a, g);
    }
  }
  // Some pairs are not joined within the budget. In the 6-joint scene they cannot be: a box cuts
  // the circle that the link-1 sphere sweeps (joint 1 stops at +-pi), with the start on one side
  // and the goal on the other. In the 5-joint scene the goal's tree stays small (37 and 66 nodes
  // against 548 and 560 from the start): a pocket, not proven here.
  EXPECT_GE(narrow, 6) << "the scenes must get in the way";
  EXPECT_GE(solved_narrow, 5);
  EXPECT_GE(solved, problems - 4);
}

// Bad requests are InputErrors naming the field.
TEST(PlanMotion, BadInputsAreInputErrors) {
  const PlanScene& b = bridge();
  const Eigen::VectorXd a = web_pose(), g = under_flange_pose();
  auto expect_error = [&](const Eigen::VectorXd& qa, const Eigen::VectorXd& qg,
                          const PlanOptions& options, const std::string& field) {
    try {
      plan_motion(b.problem, qa, qg, options);
      ADD_FAILURE() << "no InputError for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_error(Eigen::VectorXd::Zero(5), g, {}, "q_start: expected 6 joint values (rad), got 5");
  expect_error(a, Eigen::VectorXd::Zero(7), {}, "q_goal: expected 6 joint values (rad), got 7");
  Eigen::VectorXd nan = a;
  nan[3] = std::nan("");
  expect_error(nan, g, {}, "q_start joint 4");
  Eigen::VectorXd inf = g;
  inf[0] = INFINITY;
  expect_error(a, inf, {}, "q_goal joint 1");
  auto with = [](auto change) {
    PlanOptions o;
    change(o);
    return o;
  };
  expect_error(a, g, with([](PlanOptions& o) { o.time_limit_ms = 0; }), "options.time_limit_ms");
  expect_error(a, g, with([](PlanOptions& o) { o.time_limit_ms = NAN; }), "options.time_limit_ms");
  expect_error(a, g, with([](PlanOptions& o) { o.max_iterations = 0; }), "options.max_iterations");
  expect_error(a, g, with([](PlanOptions& o) { o.step = -0.1; }), "options.step");
  expect_error(a, g, with([](PlanOptions& o) { o.shortcut_iterations = -1; }),
               "options.shortcut_iterations");
  expect_error(a, g, with([](PlanOptions& o) { o.shortcut_min_gain = -0.01; }),
               "options.shortcut_min_gain");
  expect_error(a, g, with([](PlanOptions& o) { o.shortcut_min_gain = 1.0; }),
               "options.shortcut_min_gain: expected a fraction below 1");
  expect_error(a, g, with([](PlanOptions& o) { o.prune_min_gain = -0.01; }),
               "options.prune_min_gain");
  expect_error(a, g, with([](PlanOptions& o) { o.prune_min_gain = 1.0; }),
               "options.prune_min_gain: expected a fraction below 1");
  expect_error(a, g, with([](PlanOptions& o) { o.shortcut_time_limit_ms = -1; }),
               "options.shortcut_time_limit_ms");
  expect_error(a, g, with([](PlanOptions& o) { o.clearance = -0.01; }), "options.clearance");
  expect_error(a, g, with([](PlanOptions& o) { o.probe_step = NAN; }), "options.probe_step");
  expect_error(a, g, with([](PlanOptions& o) { o.segment.max_depth = 31; }),
               "options.segment.max_depth");
  expect_error(a, g, with([](PlanOptions& o) { o.segment.margin = -1; }), "options.segment.margin");
  // A robot sphere below the certificate's r: nothing can be certified.
  PoseProblem uncertified = b.problem;
  uncertified.certified_robot_radius = 0.05;
  EXPECT_THROW(plan_motion(uncertified, a, g), InputError);
  // No robot spheres, and more joints than a pose problem takes.
  const RobotSpheres none;
  const PoseProblem empty{b.problem.model, none, b.environment, {}, {}, 1.0};
  EXPECT_THROW(plan_motion(empty, a, g), InputError);
  RobotModel long_arm;
  RobotSpheres tip;
  for (int j = 0; j < kMaxPoseJoints + 1; ++j) long_arm.joints.push_back(dh_joint({0.1}));
  tip.spheres.push_back({"tip", kMaxPoseJoints + 1, Vec3::Zero(), 0.05});
  const PoseProblem too_long{long_arm, tip, b.environment, {}, {}, 1.0};
  const Eigen::VectorXd q13 = Eigen::VectorXd::Zero(kMaxPoseJoints + 1);
  EXPECT_THROW(plan_motion(too_long, q13, q13), InputError);
}

}  // namespace
}  // namespace sphereguard
