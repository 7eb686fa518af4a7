// joint_trajectory.yaml read back by a YAML parser as a trajectory_msgs/JointTrajectory would be:
// the joint names, one point per configuration in rad, times as {sec, nanosec}, rest velocities.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "sphereguard/io/joint_trajectory_yaml.hpp"

namespace sphereguard {
namespace {

TEST(JointTrajectoryYaml, ReadsBackAsTheMessage) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), step(0.0, 2.5);
  const std::vector<std::string> names = {"shoulder_pan_joint", "j \"2\"", "wrist"};
  std::vector<Eigen::VectorXd> q;
  std::vector<double> t{0.0};
  for (int k = 0; k < 20; ++k) {
    q.push_back(Eigen::Vector3d(angle(rng), angle(rng), angle(rng)));
    if (k) t.push_back(t.back() + (k == 3 ? 0.0 : step(rng)));  // a repeated time is allowed
  }
  const YAML::Node msg = YAML::Load(joint_trajectory_yaml(names, q, t, "base_link"));
  EXPECT_EQ(msg["header"]["frame_id"].as<std::string>(), "base_link");
  EXPECT_EQ(msg["header"]["stamp"]["sec"].as<int>(), 0);
  ASSERT_EQ(msg["joint_names"].size(), names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    EXPECT_EQ(msg["joint_names"][j].as<std::string>(), names[j]);
  }
  ASSERT_EQ(msg["points"].size(), q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const YAML::Node p = msg["points"][k];
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(p["positions"][j].as<double>(), q[k][j], 1e-8);
      EXPECT_EQ(p["velocities"][j].as<double>(), 0.0);
    }
    EXPECT_EQ(p["accelerations"].size(), 0u);
    const long long ns = p["time_from_start"]["nanosec"].as<long long>();
    EXPECT_GE(ns, 0);
    EXPECT_LT(ns, 1000000000LL);
    EXPECT_NEAR(p["time_from_start"]["sec"].as<long long>() + 1e-9 * ns, t[k], 1e-9);
  }
}

TEST(JointTrajectoryYaml, RefusesInconsistentInput) {
  const std::vector<std::string> two = {"a", "b"};
  const std::vector<Eigen::VectorXd> q = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)};
  EXPECT_NO_THROW(joint_trajectory_yaml(two, q, {0.0, 1.0}, ""));  // the well-formed twin
  EXPECT_THROW(joint_trajectory_yaml(two, q, {0.0}, ""), std::invalid_argument);
  EXPECT_THROW(joint_trajectory_yaml(two, q, {1.0, 0.5}, ""), std::invalid_argument);
  EXPECT_THROW(joint_trajectory_yaml(two, q, {-1.0, 0.5}, ""), std::invalid_argument);
  EXPECT_THROW(joint_trajectory_yaml({"a"}, q, {0.0, 1.0}, ""), std::invalid_argument);
  const std::vector<Eigen::VectorXd> nan = {Eigen::Vector2d(0, std::nan(""))};
  EXPECT_THROW(joint_trajectory_yaml(two, nan, {0.0}, ""), std::invalid_argument);
  EXPECT_EQ(YAML::Load(joint_trajectory_yaml(two, {}, {}, ""))["points"].size(), 0u);
}

}  // namespace
}  // namespace sphereguard
