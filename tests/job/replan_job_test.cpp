// Replanning a bridge run after the structure changed (issue 16 point 3): what the swept lookup
// finds broken against an independent full check of the old motion in the updated environment,
// the updated run checked again by check_trajectory and a dense sampler, untouched poses and
// motions kept bit for bit, the run read back from its output directory, randomized brackets,
// refusals. Negative control: the old motion in the updated environment is UNSAFE.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/job/replan_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/path/trajectory_check.hpp"
#include "sphereguard/query/queries.hpp"
#include "support/cli_runner.hpp"

namespace sphereguard {
namespace {

const BridgeRun& old_run() {
  static const BridgeRun r = run_bridge_job(default_scene(), {});
  return r;
}

// The default scene with a bracket on the right beam's web, in the wrist's way at waypoints 1 and
// 53 to 56 of the default run.
Scene with_box(const Vec3& center, const Vec3& half_extents) {
  Scene scene = default_scene();
  Box box;
  box.name = "bracket";
  box.center = center;
  box.half_extents = half_extents;
  scene.structure.boxes.push_back(box);
  return scene;
}

Scene bracket_scene() {
  return with_box(Vec3(0.10, 0.60, 0.80), Vec3(0.04, 0.09, 0.04));
}

const ReplanResult& bracket_replan() {
  static const ReplanResult r = replan_bridge_run(old_run(), bracket_scene(), {});
  return r;
}

std::vector<std::optional<Eigen::VectorXd>> motion_of(const BridgeRun& run) {
  std::vector<std::optional<Eigen::VectorXd>> q;
  for (const MotionRow& row : run.motion) q.push_back(row.q);
  return q;
}

// check_trajectory of `run`'s executed motion in `in`'s environment.
TrajectoryCheck check_motion(const BridgeRun& run, const BridgeRun& in) {
  return check_trajectory(bridge_pose_problem(in), motion_of(run));
}

// The 1-based waypoints of `run` whose poses collide in `in`'s environment (the full check).
std::vector<int> colliding_waypoints(const BridgeRun& run, const BridgeRun& in) {
  const TrajectoryCheck check = check_motion(run, in);
  std::vector<int> out;
  for (std::size_t i = 0; i < run.motion.size(); ++i) {
    const MotionRow& row = run.motion[i];
    if (row.q && row.waypoint > 0 && !check.configurations[i].collision_free) {
      out.push_back(row.waypoint);
    }
  }
  return out;
}

// Largest robot-sphere overlap (m, > 0 = collision) on dense samples of `run`'s motion in its own
// environment, every 0.25 deg of the largest joint motion; independent of the motion bound.
double dense_worst_overlap(const BridgeRun& run) {
  const PoseProblem problem = bridge_pose_problem(run);
  KinematicsData data = make_kinematics_data(problem.model);
  std::vector<Vec3> centres;
  double worst = -1.0;
  std::optional<Eigen::VectorXd> previous;
  for (const MotionRow& row : run.motion) {
    if (!row.q) {
      previous.reset();
      continue;
    }
    if (previous) {
      const double span = (*row.q - *previous).cwiseAbs().maxCoeff();
      const int steps = std::max(1, static_cast<int>(std::ceil(span / (0.25 * M_PI / 180))));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::VectorXd q = *previous + (*row.q - *previous) * (double(k) / steps);
        forward_kinematics(problem.model, q, data);
        sphere_centres(problem.spheres, data, centres);
        std::vector<QuerySphere> bodies;
        for (std::size_t i = 0; i < centres.size(); ++i) {
          bodies.push_back({centres[i], problem.spheres.spheres[i].radius});
        }
        const DistanceResult d = distance(run.environment, bodies);
        for (const SphereClearance& c : d.bodies) worst = std::max(worst, -c.clearance);
      }
    }
    previous = row.q;
  }
  return worst;
}

TEST(Replan, TheOldMotionIsUnsafeInTheUpdatedScene) {  // negative control
  const TrajectoryCheck check = check_motion(old_run(), bracket_replan().run);
  EXPECT_FALSE(check.safe);
  EXPECT_FALSE(colliding_waypoints(old_run(), bracket_replan().run).empty());
}

TEST(Replan, TheLookupFindsWhatTheFullCheckFinds) {
  const ReplanChanges& c = bracket_replan().changes;
  EXPECT_GT(c.added.size(), 10u);
  EXPECT_EQ(c.removed, 0u);
  EXPECT_EQ(c.broken_waypoints, colliding_waypoints(old_run(), bracket_replan().run));
  const TrajectoryCheck check = check_motion(old_run(), bracket_replan().run);
  std::vector<int> uncertified;
  for (std::size_t k = 0; k < check.segments.size(); ++k) {
    if (check.segments[k].checked && !check.segments[k].check.certified) {
      uncertified.push_back(static_cast<int>(k));
    }
  }
  EXPECT_EQ(c.broken_motions, uncertified);
  EXPECT_EQ(c.missed_by_lookup, 0);
  EXPECT_LT(c.candidate_rows, c.motion_rows / 4);  // only a small part is looked at
}

TEST(Replan, TheUpdatedRunIsSafeByAnIndependentCheck) {
  const ReplanResult& r = bracket_replan();
  ASSERT_TRUE(bridge_safe(r.run)) << bridge_verdict(r.run);
  EXPECT_TRUE(check_motion(r.run, r.run).safe);
  EXPECT_LT(dense_worst_overlap(r.run), 0.0);
  EXPECT_GT(dense_worst_overlap(old_run()), -1.0);  // the sampler runs on the old run too
}

TEST(Replan, UntouchedPosesAndMotionsAreKeptBitForBit) {
  const ReplanResult& r = bracket_replan();
  const std::vector<int>& again = r.changes.resolved_waypoints;
  ASSERT_FALSE(again.empty());
  for (std::size_t w = 0; w < r.run.track.waypoints.size(); ++w) {
    const bool resolved = std::find(again.begin(), again.end(), int(w + 1)) != again.end();
    if (resolved) continue;
    EXPECT_EQ(r.run.track.waypoints[w].q, old_run().track.waypoints[w].q) << "waypoint " << w + 1;
  }
  ASSERT_FALSE(r.changes.kept_motions.empty());
  for (const int m : r.changes.kept_motions) {
    const PlannedMotion& now = r.run.planned[static_cast<std::size_t>(m)];
    const auto before = std::find_if(
        old_run().planned.begin(), old_run().planned.end(), [&](const PlannedMotion& p) {
          return p.from_waypoint == now.from_waypoint && p.to_waypoint == now.to_waypoint;
        });
    ASSERT_NE(before, old_run().planned.end());
    EXPECT_EQ(now.plan.waypoints, before->plan.waypoints);
  }
  // A motion planned again had an old version that the updated environment breaks (recertify_plan
  // refused it): the old waypoints fail an independent check there.
  ASSERT_FALSE(r.changes.replanned_motions.empty());
  for (const int m : r.changes.replanned_motions) {
    const PlannedMotion& now = r.run.planned[static_cast<std::size_t>(m)];
    for (const PlannedMotion& p : old_run().planned) {
      if (p.from_waypoint != now.from_waypoint || p.to_waypoint != now.to_waypoint) continue;
      std::vector<std::optional<Eigen::VectorXd>> q(p.plan.waypoints.begin(),
                                                    p.plan.waypoints.end());
      EXPECT_FALSE(check_trajectory(bridge_pose_problem(r.run), q).safe);
    }
  }
}

TEST(Replan, NoChangeKeepsEverything) {
  const ReplanResult r = replan_bridge_run(old_run(), default_scene(), {});
  EXPECT_TRUE(r.changes.added.empty());
  EXPECT_EQ(r.changes.removed, 0u);
  EXPECT_TRUE(r.changes.resolved_waypoints.empty());
  EXPECT_TRUE(r.changes.replanned_motions.empty());
  EXPECT_EQ(r.changes.kept_motions.size(), old_run().planned.size());
  ASSERT_EQ(r.run.motion.size(), old_run().motion.size());
  for (std::size_t i = 0; i < r.run.motion.size(); ++i) {
    EXPECT_EQ(r.run.motion[i].q, old_run().motion[i].q);
    EXPECT_EQ(r.run.motion[i].t_s, old_run().motion[i].t_s);
  }
  EXPECT_EQ(bridge_verdict(r.run), bridge_verdict(old_run()));
}

TEST(Replan, RandomBracketsNeverGiveAnUncheckedSafe) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> x(-0.3, 0.3), y(0.45, 0.62), z(0.6, 1.0), h(0.02, 0.06);
  int safe = 0, broken = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Scene scene = with_box(Vec3(x(rng), y(rng), z(rng)), Vec3(h(rng), 0.06, h(rng)));
    ReplanResult r;
    try {
      r = replan_bridge_run(old_run(), scene, {});
    } catch (const InputError& e) {  // a box over a waypoint's target: the path is refused
      std::cout << "[replan] trial " << trial << " refused: " << e.what() << "\n";
      continue;
    }
    EXPECT_EQ(r.changes.broken_waypoints, colliding_waypoints(old_run(), r.run)) << trial;
    EXPECT_EQ(r.changes.missed_by_lookup, 0) << trial;
    broken += r.changes.broken_waypoints.empty() && r.changes.broken_motions.empty() ? 0 : 1;
    if (bridge_safe(r.run)) {
      ++safe;
      EXPECT_TRUE(check_motion(r.run, r.run).safe) << trial;
    }
  }
  std::cout << "[replan] " << safe << " of 6 random brackets replanned SAFE, " << broken
            << " broke something\n";
  EXPECT_GT(broken, 0);
}

TEST(Replan, ReadBackFromItsDirectoryItReplansTheSame) {
  testing::TempDir dir("replan_read");
  write_bridge_outputs(old_run(), dir.path());
  const BridgeRun restored = read_bridge_run(dir.path(), default_scene(), {});
  ASSERT_EQ(restored.track.waypoints.size(), old_run().track.waypoints.size());
  for (std::size_t w = 0; w < restored.track.waypoints.size(); ++w) {
    EXPECT_LT(
        (restored.track.waypoints[w].q - old_run().track.waypoints[w].q).cwiseAbs().maxCoeff(),
        1e-7);  // trajectory.csv holds 6 decimals of a degree
  }
  ASSERT_EQ(restored.planned.size(), old_run().planned.size());
  const ReplanResult r = replan_bridge_run(restored, bracket_scene(), {});
  EXPECT_EQ(r.changes.broken_waypoints, bracket_replan().changes.broken_waypoints);
  EXPECT_EQ(r.changes.resolved_waypoints, bracket_replan().changes.resolved_waypoints);
  EXPECT_EQ(r.changes.kept_motions.size(), bracket_replan().changes.kept_motions.size());
  EXPECT_TRUE(bridge_safe(r.run)) << bridge_verdict(r.run);
  for (std::size_t w = 0; w < r.run.track.waypoints.size(); ++w) {  // kept poses: as read
    if (std::find(r.changes.resolved_waypoints.begin(), r.changes.resolved_waypoints.end(),
                  int(w + 1)) != r.changes.resolved_waypoints.end())
      continue;
    EXPECT_EQ(r.run.track.waypoints[w].q, restored.track.waypoints[w].q);
  }
}

TEST(Replan, RefusesAnotherPathOrRobotAndBadRunDirectories) {
  Scene moved = bracket_scene();
  moved.task.path.corners[0].z() += 0.01;
  EXPECT_THROW(replan_bridge_run(old_run(), moved, {}), InputError);
  Scene fewer = bracket_scene();
  fewer.task.path.waypoints = 40;
  EXPECT_THROW(replan_bridge_run(old_run(), fewer, {}), InputError);
  testing::TempDir empty("replan_empty");
  try {
    read_bridge_run(empty.path(), default_scene(), {});
    ADD_FAILURE() << "an empty directory was read as a run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
  // A scene without a task has no path to read the run along: said so, not "2 corners".
  testing::TempDir dir("replan_no_task");
  write_bridge_outputs(old_run(), dir.path());
  Scene no_task = default_scene();
  no_task.has_task = false;
  no_task.task = {};
  try {
    read_bridge_run(dir.path(), no_task, {});
    ADD_FAILURE() << "a run was read along a scene without a task";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no 'task' section"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sphereguard
