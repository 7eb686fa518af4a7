// Every analytic Jacobian against central finite differences of forward_kinematics at many random
// joint vectors, on the Denso and on a random 7-joint chain; plus shapes and bad input.
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/jacobians.hpp"
#include "sphereguard/kinematics/robot_model.hpp"
#include "support/matrix_checks.hpp"

namespace sphereguard {
namespace {

constexpr double kStep = 1e-6;         // central-difference step (rad)
constexpr double kJacobianTol = 1e-6;  // allowed |analytic - numeric| per entry
constexpr int kSamples = 200;

// A 7-joint chain with random DH parameters, a tilted nozzle and a rotated, shifted base.
RobotModel random_chain(std::mt19937& rng) {
  std::uniform_real_distribution<double> len(-0.5, 0.5), ang(-std::numbers::pi, std::numbers::pi);
  RobotModel m;
  m.name = "random7";
  for (int i = 0; i < 7; ++i)
    m.joints.push_back(
        dh_joint({len(rng), ang(rng), len(rng), ang(rng), -std::numbers::pi, std::numbers::pi}));
  m.X_WB =
      Eigen::Translation3d(0.2, -0.1, 0.4) * Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized());
  m.tool.position_F = Vec3(0.03, -0.02, 0.2);
  m.tool.axis_F = Vec3(0.2, -0.1, 1.0).normalized();
  return m;
}

// A 7-joint URDF-style chain: each joint a random origin (shift and rotation) and a unit axis,
// axis-aligned (+-x, +-y, -z) for some joints and random for others; two DH joints mixed in.
RobotModel random_axis_chain(std::mt19937& rng) {
  std::uniform_real_distribution<double> len(-0.4, 0.4), ang(-std::numbers::pi, std::numbers::pi),
      unit(-1.0, 1.0);
  const Vec3 fixed_axes[] = {Vec3::UnitX(), -Vec3::UnitY(), -Vec3::UnitZ(), Vec3::UnitY(),
                             -Vec3::UnitX()};
  RobotModel m;
  m.name = "random_axis7";
  for (int i = 0; i < 7; ++i) {
    if (i == 2 || i == 5) {
      m.joints.push_back(
          dh_joint({len(rng), ang(rng), len(rng), ang(rng), -std::numbers::pi, std::numbers::pi}));
      continue;
    }
    const Eigen::Isometry3d origin =
        Eigen::Translation3d(len(rng), len(rng), len(rng)) *
        Eigen::AngleAxisd(ang(rng), Vec3(unit(rng), unit(rng), unit(rng)).normalized());
    const Vec3 axis =
        i % 2 == 0 ? fixed_axes[i / 2] : Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    m.joints.push_back(axis_joint(origin, axis, -std::numbers::pi, std::numbers::pi,
                                  "u" + std::to_string(i), ang(rng)));
  }
  m.X_WB =
      Eigen::Translation3d(-0.3, 0.2, 0.1) * Eigen::AngleAxisd(-1.1, Vec3(0.3, 1, -2).normalized());
  m.tool.position_F = Vec3(-0.01, 0.04, 0.12);
  m.tool.axis_F = Vec3(-0.3, 0.2, 1.0).normalized();
  return m;
}

Eigen::VectorXd random_q(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.num_joints());
  for (int i = 0; i < m.num_joints(); ++i) {
    // Limits plus 10 % beyond them: the kinematics do not care about limits.
    const double span = m.joints[i].max - m.joints[i].min;
    std::uniform_real_distribution<double> u(m.joints[i].min - 0.1 * span,
                                             m.joints[i].max + 0.1 * span);
    q[i] = u(rng);
  }
  return q;
}

// Calls f(q_plus, q_minus, j) column by column and returns the central difference of g.
template <int Rows, typename G>
Eigen::Matrix<double, Rows, Eigen::Dynamic> numeric(const RobotModel& m, const Eigen::VectorXd& q,
                                                    G g) {
  KinematicsData data = make_kinematics_data(m);
  Eigen::Matrix<double, Rows, Eigen::Dynamic> J(Rows, m.num_joints());
  for (int j = 0; j < m.num_joints(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += kStep;
    qm[j] -= kStep;
    forward_kinematics(m, qp, data);
    const Eigen::Matrix<double, Rows, 1> fp = g(data);
    forward_kinematics(m, qm, data);
    const Eigen::Matrix<double, Rows, 1> fm = g(data);
    J.col(j) = (fp - fm) / (2.0 * kStep);
  }
  return J;
}

// Angular velocity by differences: R(q + h e_j) R(q - h e_j)^T = exp([w]x 2h).
Jacobian3 numeric_angular(const RobotModel& m, const Eigen::VectorXd& q) {
  KinematicsData data = make_kinematics_data(m);
  Jacobian3 J(3, m.num_joints());
  for (int j = 0; j < m.num_joints(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += kStep;
    qm[j] -= kStep;
    forward_kinematics(m, qp, data);
    const Mat3 Rp = data.X_WT.linear();
    forward_kinematics(m, qm, data);
    const Eigen::AngleAxisd delta(Mat3(Rp * data.X_WT.linear().transpose()));
    J.col(j) = delta.angle() * delta.axis() / (2.0 * kStep);
  }
  return J;
}

using testing::max_abs;

class JacobianTest : public ::testing::TestWithParam<int> {
 protected:
  RobotModel model() {
    if (GetParam() == 0) return denso_vm6083();
    std::mt19937 rng(7);
    return GetParam() == 1 ? random_chain(rng) : random_axis_chain(rng);
  }
};

TEST_P(JacobianTest, PointJacobianMatchesFiniteDifferences) {
  const RobotModel m = model();
  const int n = m.num_joints();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-0.3, 0.3);
  KinematicsData data = make_kinematics_data(m);
  Jacobian3 J(3, n);
  double worst = 0.0;
  for (int sample = 0; sample < kSamples; ++sample) {
    const Eigen::VectorXd q = random_q(m, rng);
    for (int link = 0; link <= n; ++link) {
      const Vec3 p_L(coord(rng), coord(rng), coord(rng));
      forward_kinematics(m, q, data);
      const Vec3 p_W = data.X_WL[link] * p_L;
      point_jacobian(m, data, link, p_W, J);
      const Jacobian3 Jn =
          numeric<3>(m, q, [&](const KinematicsData& d) -> Vec3 { return d.X_WL[link] * p_L; });
      const double err = max_abs(J - Jn);
      worst = std::max(worst, err);
      ASSERT_LE(err, kJacobianTol) << "sample " << sample << " link " << link << "\n"
                                   << J << "\n"
                                   << Jn;
      // Joints after `link` do not move the point: exact zeros.
      for (int j = link; j < n; ++j) EXPECT_EQ(J.col(j).squaredNorm(), 0.0);
    }
  }
  std::ostringstream text;
  text << worst;
  RecordProperty("worst_error", text.str());
}

TEST_P(JacobianTest, DirectionJacobianMatchesFiniteDifferences) {
  const RobotModel m = model();
  const int n = m.num_joints();
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  KinematicsData data = make_kinematics_data(m);
  Jacobian3 J(3, n);
  for (int sample = 0; sample < kSamples; ++sample) {
    const Eigen::VectorXd q = random_q(m, rng);
    const int link = sample % (n + 1);
    const Vec3 v_L = Vec3(coord(rng), coord(rng), coord(rng)).normalized();
    forward_kinematics(m, q, data);
    direction_jacobian(m, data, link, data.X_WL[link].linear() * v_L, J);
    const Jacobian3 Jn = numeric<3>(
        m, q, [&](const KinematicsData& d) -> Vec3 { return d.X_WL[link].linear() * v_L; });
    ASSERT_LE(max_abs(J - Jn), kJacobianTol) << "sample " << sample << " link " << link;
  }
}

TEST_P(JacobianTest, ToolJacobianMatchesFiniteDifferences) {
  const RobotModel m = model();
  const int n = m.num_joints();
  std::mt19937 rng(13);
  KinematicsData data = make_kinematics_data(m);
  Jacobian6 J(6, n);
  for (int sample = 0; sample < kSamples; ++sample) {
    const Eigen::VectorXd q = random_q(m, rng);
    forward_kinematics(m, q, data);
    tool_jacobian(m, data, J);
    const Jacobian3 linear =
        numeric<3>(m, q, [](const KinematicsData& d) -> Vec3 { return d.X_WT.translation(); });
    ASSERT_LE(max_abs(J.topRows<3>() - linear), kJacobianTol) << "sample " << sample;
    ASSERT_LE(max_abs(J.bottomRows<3>() - numeric_angular(m, q)), kJacobianTol)
        << "sample " << sample;
    // The tip is on the flange: its linear part equals point_jacobian of the tip on link n.
    Jacobian3 Jp(3, n);
    point_jacobian(m, data, n, data.X_WT.translation(), Jp);
    EXPECT_LE(max_abs(J.topRows<3>() - Jp), 1e-15);
  }
}

TEST_P(JacobianTest, ToolAxisJacobiansMatchFiniteDifferences) {
  const RobotModel m = model();
  const int n = m.num_joints();
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  KinematicsData data = make_kinematics_data(m);
  Jacobian3 J(3, n);
  for (int sample = 0; sample < kSamples; ++sample) {
    const Eigen::VectorXd q = random_q(m, rng);
    const Vec3 axes[4] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(),
                          Vec3(coord(rng), coord(rng), coord(rng))};
    for (const Vec3& e_T : axes) {
      forward_kinematics(m, q, data);
      tool_axis_jacobian(m, data, e_T, J);
      const Jacobian3 Jn =
          numeric<3>(m, q, [&](const KinematicsData& d) -> Vec3 { return d.X_WT.linear() * e_T; });
      ASSERT_LE(max_abs(J - Jn), kJacobianTol) << "sample " << sample << " e_T " << e_T.transpose();
    }
  }
}

std::string robot_name(const ::testing::TestParamInfo<int>& info) {
  const char* names[] = {"Denso", "Random7", "RandomAxis7"};
  return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(Robots, JacobianTest, ::testing::Values(0, 1, 2), robot_name);

TEST(Jacobians, WriteIntoBlocksOfLargerMatrices) {
  const RobotModel denso = denso_vm6083();
  KinematicsData data = make_kinematics_data(denso);
  Eigen::VectorXd q(6);
  q << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  forward_kinematics(denso, q, data);
  Jacobian6 J6(6, 6);
  tool_jacobian(denso, data, J6);
  // A 3 x n block of a bigger residual Jacobian, as a solver would pass it.
  Eigen::MatrixXd big = Eigen::MatrixXd::Constant(10, 6, 7.0);
  point_jacobian(denso, data, 6, data.X_WT.translation(), big.middleRows(2, 3));
  EXPECT_LE(max_abs(big.middleRows(2, 3) - J6.topRows<3>()), 1e-15);
  EXPECT_EQ(big(0, 0), 7.0);
  EXPECT_EQ(big(9, 5), 7.0);
  Jacobian3 Jz(3, 6);
  tool_axis_jacobian(denso, data, Vec3::UnitZ(), Jz);
  // d z'/dq_j = w_j x z'.
  for (int j = 0; j < 6; ++j) {
    const Vec3 w = J6.col(j).tail<3>();
    EXPECT_LE((Jz.col(j) - w.cross(data.X_WT.linear().col(2))).norm(), 1e-15);
  }
}

TEST(Jacobians, BadInput) {
  const RobotModel denso = denso_vm6083();
  KinematicsData data = make_kinematics_data(denso);
  forward_kinematics(denso, Eigen::VectorXd::Zero(6), data);
  Jacobian3 J5(3, 5), J3(3, 6);
  Jacobian6 J65(6, 5);
  EXPECT_THROW(point_jacobian(denso, data, 3, Vec3::Zero(), J5), InputError);
  EXPECT_THROW(point_jacobian(denso, data, -1, Vec3::Zero(), J3), InputError);
  EXPECT_THROW(point_jacobian(denso, data, 7, Vec3::Zero(), J3), InputError);
  EXPECT_THROW(direction_jacobian(denso, data, 7, Vec3::UnitX(), J3), InputError);
  EXPECT_THROW(tool_jacobian(denso, data, J65), InputError);
  EXPECT_THROW(tool_axis_jacobian(denso, data, Vec3::UnitZ(), J5), InputError);
  KinematicsData empty;
  EXPECT_THROW(point_jacobian(denso, empty, 3, Vec3::Zero(), J3), InputError);
  EXPECT_NO_THROW(point_jacobian(denso, data, 0, Vec3::Zero(), J3));
  EXPECT_EQ(J3.squaredNorm(), 0.0);  // the base does not move
}

}  // namespace
}  // namespace sphereguard
