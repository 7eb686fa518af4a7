// run_plan_to_target_job: a goal given as a point to aim the nozzle at. The solved goal is checked
// without the solver (the forward kinematics' nozzle against the target, brute-force clearances),
// the motion by dense sampling; targets no pose can hold end in goal_invalid, never in a plan.
#include <cmath>

#include <gtest/gtest.h>

#include "plan/plan_fixtures.hpp"
#include "sphereguard/job/plan_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/path/surface_path.hpp"

namespace sphereguard {
namespace {

using testing::dense_check;

// Generous budgets: the plans are then the same under the sanitizers' slowdown.
PlanJobOptions generous() {
  PlanJobOptions options;
  options.plan.time_limit_ms = 60000.0;
  options.plan.shortcut_time_limit_ms = 60000.0;
  return options;
}

// The nozzle at q, checked with the double forward kinematics alone: the target's distance from
// the nozzle axis, its distance from the tip along the axis, and the axis' angle from -n.
struct NozzleAim {
  double off_axis = 0.0, along = 0.0, cone = 0.0;
};
NozzleAim nozzle_aim(const RobotModel& model, const Eigen::VectorXd& q, const PathTarget& t) {
  KinematicsData data = make_kinematics_data(model);
  forward_kinematics(model, q, data);
  const Vec3 tip = data.X_WT.translation(), axis = data.X_WT.linear().col(2);
  const Vec3 e = t.position - tip;
  return {(e - e.dot(axis) * axis).norm(), e.dot(axis),
          std::acos(std::clamp(axis.dot(-t.normal), -1.0, 1.0))};
}

TEST(PlanToTargetJob, GoalAimsTheNozzleAndTheMotionIsClear) {
  const Scene scene = default_scene();
  const std::vector<Waypoint> path = make_surface_path(scene.task.path);
  // Three targets of the default path: the web, the flange's tip, under the flange.
  for (std::size_t w : {std::size_t{0}, path.size() / 2, path.size() - 1}) {
    const PathTarget target{path[w].position, path[w].normal, "", ""};
    const PlanRun run = run_plan_to_target_job(scene, scene.robot.home, target, generous());
    ASSERT_TRUE(run.goal_target.has_value());
    ASSERT_TRUE(run.goal_pose.solved) << "waypoint " << w << ": " << run.goal_pose.failure;
    ASSERT_TRUE(run.plan.solved()) << "waypoint " << w << ": " << run.plan.message;
    EXPECT_EQ(run.q_goal, run.goal_pose.q);
    EXPECT_EQ(run.plan.waypoints.front(), scene.robot.home);
    EXPECT_EQ(run.plan.waypoints.back(), run.q_goal);
    // The pose, from the kinematics alone: the scene's tolerances (2 mm aim, 5 mm stand-off) and
    // its 45 deg cone.
    const NozzleAim aim = nozzle_aim(scene.robot.model, run.q_goal, target);
    EXPECT_LE(aim.off_axis, scene.task.tolerances.aim) << "waypoint " << w;
    EXPECT_NEAR(aim.along, scene.task.options.standoff, scene.task.tolerances.standoff)
        << "waypoint " << w;
    EXPECT_LE(aim.cone, scene.task.options.cone + 1e-9) << "waypoint " << w;
    // The motion, from dense sampling with brute-force clearances (the goal included).
    const testing::DenseCheck dense =
        dense_check(scene.robot.model, run.spheres, run.environment.spheres(), run.plan.waypoints);
    EXPECT_TRUE(dense.in_limits) << "waypoint " << w;
    EXPECT_GT(dense.min_clearance, 0.0) << "waypoint " << w;
    ASSERT_EQ(run.motion.size(), run.plan.waypoints.size());
    EXPECT_STREQ(run.motion.back().kind, "goal");
  }
}

TEST(PlanToTargetJob, SameSeedSameGoal) {
  const Scene scene = default_scene();
  const std::vector<Waypoint> path = make_surface_path(scene.task.path);
  const PathTarget target{path[20].position, path[20].normal, "", ""};
  const PlanRun a = run_plan_to_target_job(scene, scene.robot.home, target, generous());
  const PlanRun b = run_plan_to_target_job(scene, scene.robot.home, target, generous());
  ASSERT_TRUE(a.plan.solved()) << a.plan.message;
  EXPECT_EQ(a.q_goal, b.q_goal);
  EXPECT_EQ(a.plan.waypoints, b.plan.waypoints);
}

// Targets no pose holds: out of reach (3 m above the arm), and the deck's underside seen from
// inside the deck (normal up: the nozzle would be in the steel). Nothing is planned.
TEST(PlanToTargetJob, TargetsNoPoseHoldsEndInGoalInvalid) {
  const Scene scene = default_scene();
  const Vec3 underside(0.0, 0.0, 1.10);  // the deck: 1.10 to 1.30 m
  struct Case {
    PathTarget target;
    const char* why;
  };
  for (const Case& c : {Case{{Vec3(0.0, 0.7, 3.5), Vec3::UnitZ(), "", ""}, "out of reach"},
                        Case{{underside, Vec3::UnitZ(), "", ""}, "collision"}}) {
    const PlanRun run = run_plan_to_target_job(scene, scene.robot.home, c.target, generous());
    EXPECT_FALSE(run.goal_pose.solved);
    EXPECT_EQ(run.plan.status, PlanStatus::kGoalInvalid);
    EXPECT_TRUE(run.plan.waypoints.empty());
    EXPECT_TRUE(run.plan.segments.empty());
    EXPECT_NE(run.plan.message.find("no verified pose aimed at the target"), std::string::npos)
        << run.plan.message;
    EXPECT_NE(run.plan.message.find(c.why), std::string::npos) << run.plan.message;
    EXPECT_EQ(run.plan.message.find(run.goal_pose.failure),
              run.plan.message.size() - run.goal_pose.failure.size());
    ASSERT_EQ(run.motion.size(), 2u);
    EXPECT_EQ(run.motion[0].t_s, -1.0);
    EXPECT_EQ(plan_verdict(run).rfind("NOT PLANNED (goal_invalid)", 0), 0u) << plan_verdict(run);
  }
}

}  // namespace
}  // namespace sphereguard
