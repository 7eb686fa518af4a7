// General (URDF-style) joints: axis_joint against origin * AngleAxis(q, axis) built independently,
// forward kinematics of a chain of them against the product of joint transforms, the DH fast path
// against dh_transform, and bad axes.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/robot_model.hpp"
#include "support/matrix_checks.hpp"

namespace sphereguard {
namespace {

using testing::max_abs;

Eigen::Isometry3d random_origin(std::mt19937& rng) {
  std::uniform_real_distribution<double> len(-0.5, 0.5), ang(-std::numbers::pi, std::numbers::pi),
      unit(-1, 1);
  return Eigen::Translation3d(len(rng), len(rng), len(rng)) *
         Eigen::AngleAxisd(ang(rng), Vec3(unit(rng), unit(rng), unit(rng)).normalized());
}

TEST(AxisJoint, IsOriginTimesRotationAboutTheAxis) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(-2 * std::numbers::pi, 2 * std::numbers::pi),
      unit(-1, 1);
  const Vec3 axes[] = {Vec3::UnitX(),
                       Vec3::UnitY(),
                       Vec3::UnitZ(),
                       -Vec3::UnitX(),
                       -Vec3::UnitY(),
                       -Vec3::UnitZ(),
                       Vec3(1, 1, 0).normalized()};
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 axis = trial < 7 ? axes[trial] : Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    const Eigen::Isometry3d origin = random_origin(rng);
    const double offset = trial % 3 == 0 ? 0.0 : ang(rng);
    const Joint joint = axis_joint(origin, axis, -1, 1, "j", offset);
    // The joint frame's z axis is the rotation axis, expressed in the parent frame.
    EXPECT_LE((joint.X_PJ.linear().col(2) - origin.linear() * axis).norm(), 1e-15);
    EXPECT_LE((joint.X_PJ.translation() - origin.translation()).norm(), 0.0);
    for (double q : {-3.0, -0.4, 0.0, 0.7, 2.9}) {
      const Eigen::Isometry3d expected = origin * Eigen::AngleAxisd(q + offset, axis);
      ASSERT_LE(max_abs(joint_transform(joint, q).matrix() - expected.matrix()), 1e-14)
          << "axis " << axis.transpose() << " q " << q;
    }
  }
  // Axis +z needs no alignment: X_JL is exactly the identity, X_PJ exactly the origin.
  const Eigen::Isometry3d origin = random_origin(rng);
  const Joint z = axis_joint(origin, Vec3::UnitZ(), -1, 1);
  EXPECT_EQ(z.X_JL.matrix(), Eigen::Matrix4d::Identity());
  EXPECT_EQ(z.X_PJ.matrix(), origin.matrix());
}

TEST(AxisJoint, ChainForwardKinematicsIsTheProductOfJointTransforms) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), unit(-1, 1);
  RobotModel m;
  m.name = "chain";
  for (int i = 0; i < 6; ++i) {
    m.joints.push_back(axis_joint(random_origin(rng),
                                  Vec3(unit(rng), unit(rng), unit(rng)).normalized(),
                                  -std::numbers::pi, std::numbers::pi));
  }
  m.X_WB = random_origin(rng);
  KinematicsData data = make_kinematics_data(m);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = ang(rng);
    forward_kinematics(m, q, data);
    Eigen::Isometry3d X = m.X_WB;
    for (int k = 1; k <= 6; ++k) {
      // Independent reference: origin * AngleAxis(q, axis in the origin frame), composed.
      const Joint& j = m.joints[k - 1];
      EXPECT_LE(max_abs(data.X_WJ[k - 1].matrix() - (X * j.X_PJ).matrix()), 1e-14);
      X = X * joint_transform(j, q[k - 1]);
      ASSERT_LE(max_abs(data.X_WL[k].matrix() - X.matrix()), 1e-14) << "frame " << k;
    }
  }
}

TEST(DhJoint, FastPathMatchesDhTransformBitForBit) {
  // The DH joints go through the same code as any other joint (X_PJ = I is skipped); the result
  // must equal the closed-form Rz Tz Tx Rx exactly, so that the default robot's numbers did not
  // change when the chain was generalised.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> len(-0.5, 0.5), ang(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 100; ++trial) {
    const DhJoint dh{len(rng), ang(rng), len(rng), ang(rng), -std::numbers::pi, std::numbers::pi};
    const double q = ang(rng);
    const double theta = q + dh.offset;
    const double ct = std::cos(theta), st = std::sin(theta);
    const double ca = std::cos(dh.alpha), sa = std::sin(dh.alpha);
    Eigen::Matrix4d closed = Eigen::Matrix4d::Identity();
    closed.topLeftCorner<3, 3>() << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
    closed.topRightCorner<3, 1>() << dh.a * ct, dh.a * st, dh.d;
    EXPECT_EQ(dh_transform(dh, q).matrix(), closed) << "trial " << trial;
    RobotModel one;
    one.name = "one";
    one.joints = {dh_joint(dh)};
    KinematicsData data = make_kinematics_data(one);
    forward_kinematics(one, Eigen::VectorXd::Constant(1, q), data);
    EXPECT_EQ(data.X_WL[1].matrix(), closed) << "trial " << trial;
  }
}

TEST(AxisJoint, RejectsBadAxes) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_THROW(axis_joint(I, Vec3::Zero(), -1, 1, "zero"), InputError);
  EXPECT_THROW(axis_joint(I, Vec3(0, 0, 2), -1, 1, "long"), InputError);
  EXPECT_THROW(axis_joint(I, Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 1), -1, 1, "nan"),
               InputError);
  try {
    axis_joint(I, Vec3(0, 0, 2), -1, 1, "elbow");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'elbow'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sphereguard
