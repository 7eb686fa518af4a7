// Benchmarks of the kinematics kernels the pose solver calls in its inner loop: forward kinematics
// and the tool Jacobian of the Denso (built-in DH model), over a fixed set of random joint vectors.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/jacobians.hpp"
#include "sphereguard/kinematics/robot_model.hpp"

namespace sg = sphereguard;

namespace {

std::vector<Eigen::VectorXd> random_configurations(const sg::RobotModel& robot, int count) {
  std::mt19937 rng(7);
  std::vector<Eigen::VectorXd> out;
  for (int c = 0; c < count; ++c) {
    Eigen::VectorXd q(robot.num_joints());
    for (int j = 0; j < robot.num_joints(); ++j) {
      q[j] = std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
    }
    out.push_back(q);
  }
  return out;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const sg::RobotModel robot = sg::denso_vm6083();
  sg::KinematicsData data = sg::make_kinematics_data(robot);
  const std::vector<Eigen::VectorXd> qs = random_configurations(robot, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    sg::forward_kinematics(robot, qs[i++ & 255], data);
    benchmark::DoNotOptimize(data.X_WT);
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_ForwardKinematicsAndToolJacobian(benchmark::State& state) {
  const sg::RobotModel robot = sg::denso_vm6083();
  sg::KinematicsData data = sg::make_kinematics_data(robot);
  sg::Jacobian6 J(6, robot.num_joints());
  const std::vector<Eigen::VectorXd> qs = random_configurations(robot, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    sg::forward_kinematics(robot, qs[i++ & 255], data);
    sg::tool_jacobian(robot, data, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_ForwardKinematicsAndToolJacobian);

}  // namespace
