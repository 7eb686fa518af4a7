#include "sphereguard/path/trajectory_check.hpp"
#include "sphereguard/io/trajectory_check_json.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <nlohmann/json.hpp>

#include "sphereguard/core/error.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

// The bridge job's own trajectory, checked again here, and the problem to check it with.
struct Fixture {
  BridgeRun run = run_bridge_job(default_scene(), {});
  PoseProblem problem{run.scene.robot.model, run.spheres, run.environment, {}, {}, 1.0};
  std::vector<std::optional<Eigen::VectorXd>> configurations() const {
    std::vector<std::optional<Eigen::VectorXd>> out;
    for (const WaypointResult& w : run.track.waypoints) out.emplace_back(w.q);
    return out;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

TEST(TrajectoryCheck, TheJobsTrajectoryIsSafeWithBruteForceClearances) {
  const Fixture& f = fixture();
  ASSERT_TRUE(f.run.track.collision_free);
  const TrajectoryCheck check = check_trajectory(f.problem, f.configurations());
  EXPECT_TRUE(check.safe);
  EXPECT_EQ(check.collision_free, 88);
  EXPECT_EQ(check.in_limits, 88);
  EXPECT_EQ(check.certified, 87);
  EXPECT_EQ(trajectory_verdict(check).rfind("SAFE: all 88 configurations", 0), 0u);
  PoseWorkspace ws = make_pose_workspace(f.problem);
  for (std::size_t w = 0; w < 88; w += 7) {
    const ConfigurationCheck& c = check.configurations[w];
    forward_kinematics(f.problem.model, *f.configurations()[w], ws.kinematics);
    sphere_centres(f.problem.spheres, ws.kinematics, ws.centres);
    for (std::size_t i = 0; i < ws.centres.size(); ++i) {
      const QuerySphere body{ws.centres[i], f.problem.spheres.spheres[i].radius};
      EXPECT_NEAR(c.clearances[i].clearance,
                  std::min(1.0, testing::brute_clearance(f.run.environment.spheres(), body)), 1e-6);
    }
  }
}

TEST(TrajectoryCheck, ACollidingMissingOrOutOfLimitsConfigurationIsUnsafe) {
  const Fixture& f = fixture();
  auto configurations = f.configurations();
  configurations[4] = Eigen::VectorXd::Zero(6);  // the zero pose: the wrist hits the beam
  configurations[10].reset();                    // a failed waypoint
  (*configurations[20])[1] = f.problem.model.joints[1].max + 0.01;
  const TrajectoryCheck check = check_trajectory(f.problem, configurations);
  EXPECT_FALSE(check.safe);
  EXPECT_FALSE(check.configurations[4].collision_free);
  EXPECT_LT(check.configurations[4].min_clearance, 0.0);
  EXPECT_FALSE(check.configurations[10].present);
  EXPECT_FALSE(check.segments[9].checked);
  EXPECT_FALSE(check.segments[10].checked);
  EXPECT_FALSE(check.segments[3].check.certified);
  EXPECT_FALSE(check.configurations[20].joints_in_limits);
  EXPECT_EQ(check.collision_free, 86);
  EXPECT_EQ(check.in_limits, 86);
  const std::string verdict = trajectory_verdict(check);
  EXPECT_NE(verdict.find("UNSAFE: 86/88 configurations collision-free (87 present)"),
            std::string::npos)
      << verdict;
  EXPECT_NE(verdict.find("first: configuration 5: collision (min robot-sphere clearance -"),
            std::string::npos)
      << verdict;
  EXPECT_NE(verdict.find(": robot sphere 'wrist' touches the environment sphere at"),
            std::string::npos)
      << verdict;
  EXPECT_NE(check.configurations[20].failure.find("joint 2 'j2' at 135.6 deg, outside its limits"),
            std::string::npos)
      << check.configurations[20].failure;
  const nlohmann::json json = trajectory_check_json(check, f.problem.spheres);
  EXPECT_FALSE(json["safe"].get<bool>());
  EXPECT_EQ(json["min_clearance_at"]["configuration"].get<int>(), 5);
  EXPECT_EQ(json["per_configuration"][10]["present"].get<bool>(), false);
  EXPECT_EQ(json["per_segment"].size(), 87u);
}

TEST(TrajectoryCheck, AnOutOfLimitsConfigurationAloneMakesItUnsafe) {
  // The job's trajectory, every configuration collision-free and every segment certified, with
  // joint 2's upper limit moved just below its highest value: only that configuration leaves its
  // limits, and the trajectory is not SAFE.
  const Fixture& f = fixture();
  const auto configurations = f.configurations();
  std::vector<double> j2;
  for (const auto& q : configurations) j2.push_back((*q)[1]);
  const auto highest =
      static_cast<std::size_t>(std::max_element(j2.begin(), j2.end()) - j2.begin());
  std::vector<double> others = j2;
  others.erase(others.begin() + static_cast<std::ptrdiff_t>(highest));
  const double next = *std::max_element(others.begin(), others.end());
  ASSERT_GT(j2[highest], next);
  RobotModel model = f.problem.model;
  model.joints[1].max = 0.5 * (j2[highest] + next);
  const PoseProblem problem{model, f.problem.spheres, f.problem.environment, {}, {}, 1.0};
  const TrajectoryCheck check = check_trajectory(problem, configurations);
  ASSERT_EQ(check.collision_free, 88);
  ASSERT_EQ(check.certified, 87);
  EXPECT_EQ(check.in_limits, 87);
  EXPECT_FALSE(check.configurations[highest].joints_in_limits);
  EXPECT_FALSE(check.safe);
  EXPECT_EQ(trajectory_verdict(check).rfind("UNSAFE", 0), 0u) << trajectory_verdict(check);
}

TEST(TrajectoryCheck, AMotionThroughACollisionIsNeverCertified) {
  // The zero pose collides (the wrist sphere in the beam). Ends q0 -+ t e_j that are both
  // collision-free put it in the middle of their straight segment, which must not be certified.
  const Fixture& f = fixture();
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6);
  ASSERT_FALSE(check_trajectory(f.problem, {q0}).configurations[0].collision_free);
  int found = 0;
  for (int j = 0; j < 6; ++j) {
    for (double t = 0.05; t < 1.5; t += 0.05) {
      const Eigen::VectorXd step = t * Eigen::VectorXd::Unit(6, j);
      const TrajectoryCheck check = check_trajectory(f.problem, {q0 - step, q0 + step});
      if (!check.configurations[0].collision_free || !check.configurations[1].collision_free)
        continue;
      ++found;
      EXPECT_TRUE(check.segments[0].checked);
      EXPECT_FALSE(check.segments[0].check.certified) << "joint " << j + 1 << ", t " << t;
      EXPECT_FALSE(check.safe);
      break;
    }
  }
  EXPECT_GE(found, 1);
  EXPECT_THROW(check_trajectory(f.problem, {Eigen::VectorXd::Zero(5)}), InputError);
  // An empty list is an input error (it was an UNSAFE verdict of nothing); one missing
  // configuration is a list, checked and not SAFE.
  EXPECT_THROW(check_trajectory(f.problem, {}), InputError);
  EXPECT_FALSE(check_trajectory(f.problem, {std::nullopt}).safe);
}

TEST(TrajectoryCheck, ANonFiniteJointValueIsRefusedAtTheEntry) {
  // The per-configuration collide skips its own checks: the entry names the bad value instead.
  const Fixture& f = fixture();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(f.problem.model.num_joints());
  q[2] = std::numeric_limits<double>::quiet_NaN();
  try {
    check_trajectory(f.problem, {Eigen::VectorXd::Zero(q.size()), q});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("configuration 2 joint 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sphereguard
