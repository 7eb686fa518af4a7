// Forward kinematics against poses worked out by hand: the Denso at q = 0, a planar 2-link arm,
// the DH transform itself, base offsets, the tip frame, and bad input.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;

void expect_vec_near(const Vec3& actual, const Vec3& expected, double tol) {
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tol)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

void expect_rot_near(const Mat3& actual, const Mat3& expected, double tol) {
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tol) << "actual\n"
                                                            << actual << "\nexpected\n"
                                                            << expected;
}

Mat3 rows(const Vec3& r0, const Vec3& r1, const Vec3& r2) {
  Mat3 m;
  m.row(0) = r0.transpose();
  m.row(1) = r1.transpose();
  m.row(2) = r2.transpose();
  return m;
}

Mat3 cols(const Vec3& x, const Vec3& y, const Vec3& z) {
  Mat3 m;
  m << x, y, z;
  return m;
}

// The Denso at q = 0, frame by frame, with T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), in B:
//   J1 theta = 0,     d = 0.475, a = 0.180, alpha = -pi/2:
//      o1 = (0.180, 0, 0.475); x1 = (1,0,0), y1 = (0,0,-1), z1 = (0,1,0)   [z1 = J2 axis]
//   J2 theta = -pi/2, a = 0.385: Rz(-pi/2) turns x1 into -y1 = (0,0,1):
//      o2 = o1 + 0.385 (0,0,1) = (0.180, 0, 0.860); x2 = (0,0,1), y2 = (1,0,0), z2 = (0,1,0)
//   J3 theta = +pi/2, a = -0.100, alpha = pi/2: Rz(pi/2) turns x2 into y2 = (1,0,0):
//      o3 = o2 - 0.100 (1,0,0) = (0.080, 0, 0.860); then Rx(pi/2): x3 = (1,0,0), y3 = z2 = (0,1,0),
//      z3 = -(Rz y2) = (0,0,1): frame 3 is parallel to B, the forearm points straight up
//   J4 d = 0.445, alpha = -pi/2: o4 = o3 + 0.445 z3 = (0.080, 0, 1.305) (the wrist centre);
//      x4 = (1,0,0), y4 = (0,0,-1), z4 = (0,1,0)
//   J5 alpha = pi/2: o5 = o4; x5 = (1,0,0), y5 = (0,1,0), z5 = (0,0,1)
//   J6 d = 0.090: o6 = o5 + 0.090 z5 = (0.080, 0, 1.395), R6 = I  <- the flange
//   nozzle tip: o6 + 0.15 z6 = (0.080, 0, 1.545) in B.
// With the default base at (0, 0, -0.30) in W: flange (0.080, 0, 1.095), tip (0.080, 0, 1.245).
TEST(DensoFk, ZeroPoseByHand) {
  const RobotModel denso = denso_vm6083();
  KinematicsData data = make_kinematics_data(denso);
  forward_kinematics(denso, Eigen::VectorXd::Zero(6), data);
  ASSERT_EQ(data.X_WL.size(), 7u);
  const Vec3 base(0, 0, -0.30);
  const Vec3 o[7] = {Vec3(0, 0, 0),         Vec3(0.180, 0, 0.475), Vec3(0.180, 0, 0.860),
                     Vec3(0.080, 0, 0.860), Vec3(0.080, 0, 1.305), Vec3(0.080, 0, 1.305),
                     Vec3(0.080, 0, 1.395)};
  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY(), ez = Vec3::UnitZ();
  const Mat3 R[7] = {Mat3::Identity(),  cols(ex, -ez, ey), cols(ez, ex, ey), Mat3::Identity(),
                     cols(ex, -ez, ey), Mat3::Identity(),  Mat3::Identity()};
  for (int k = 0; k < 7; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    expect_vec_near(data.X_WL[k].translation(), base + o[k], kTol);
    expect_rot_near(data.X_WL[k].linear(), R[k], kTol);
  }
  expect_vec_near(data.X_WL[6].translation(), Vec3(0.080, 0.0, 1.095), kTol);
  expect_vec_near(data.X_WT.translation(), Vec3(0.080, 0.0, 1.245), kTol);
  expect_rot_near(data.X_WT.linear(), Mat3::Identity(), kTol);
}

TEST(DensoModel, TableValues) {
  const RobotModel denso = denso_vm6083(Vec3(1, 2, 3));
  ASSERT_EQ(denso.num_joints(), 6);
  const double deg = kPi / 180.0;
  const double expected[6][6] = {{0.180, -kPi / 2, 0.475, 0, -170 * deg, 170 * deg},
                                 {0.385, 0, 0, -kPi / 2, -90 * deg, 135 * deg},
                                 {-0.100, kPi / 2, 0, kPi / 2, -10 * deg, 165 * deg},
                                 {0, -kPi / 2, 0.445, 0, -185 * deg, 185 * deg},
                                 {0, kPi / 2, 0, 0, -120 * deg, 120 * deg},
                                 {0, 0, 0.090, 0, -360 * deg, 360 * deg}};
  const std::vector<DhJoint> table = denso_vm6083_dh();
  ASSERT_EQ(table.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    const DhJoint& j = table[i];
    EXPECT_EQ(j.a, expected[i][0]);
    EXPECT_EQ(j.alpha, expected[i][1]);
    EXPECT_EQ(j.d, expected[i][2]);
    EXPECT_EQ(j.offset, expected[i][3]);
    EXPECT_DOUBLE_EQ(j.min, expected[i][4]);
    EXPECT_DOUBLE_EQ(j.max, expected[i][5]);
    // The model's joint i is that DH row: no fixed transform before the rotation, Tz Tx Rx after.
    const Joint& joint = denso.joints[i];
    EXPECT_EQ(joint.name, "j" + std::to_string(i + 1));
    EXPECT_EQ(joint.X_PJ.matrix(), Eigen::Matrix4d::Identity());
    const Eigen::Isometry3d X_JL = Eigen::Translation3d(0, 0, j.d) *
                                   Eigen::Translation3d(j.a, 0, 0) *
                                   Eigen::AngleAxisd(j.alpha, Vec3::UnitX());
    EXPECT_LE((joint.X_JL.matrix() - X_JL.matrix()).cwiseAbs().maxCoeff(), 1e-16);
    EXPECT_EQ(joint.offset, j.offset);
    EXPECT_EQ(joint.min, j.min);
    EXPECT_EQ(joint.max, j.max);
  }
  expect_vec_near(denso.X_WB.translation(), Vec3(1, 2, 3), 0.0);
  expect_rot_near(denso.X_WB.linear(), Mat3::Identity(), 0.0);
  expect_vec_near(denso.tool.position_F, Vec3(0, 0, 0.15), 0.0);
  expect_vec_near(denso.tool.axis_F, Vec3(0, 0, 1), 0.0);
}

TEST(DhTransform, IsRzTzTxRx) {
  DhJoint j;
  j.a = 0.31;
  j.alpha = -0.7;
  j.d = 0.22;
  j.offset = 0.4;
  for (double q : {-2.5, -0.3, 0.0, 1.1, 3.0}) {
    const Eigen::Isometry3d expected =
        Eigen::Isometry3d(Eigen::AngleAxisd(q + 0.4, Vec3::UnitZ())) *
        Eigen::Translation3d(0, 0, 0.22) * Eigen::Translation3d(0.31, 0, 0) *
        Eigen::AngleAxisd(-0.7, Vec3::UnitX());
    const Eigen::Isometry3d X = dh_transform(j, q);
    EXPECT_LE((X.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-15) << "q = " << q;
  }
}

RobotModel planar_arm(double l1, double l2) {
  RobotModel arm;
  arm.name = "planar";
  arm.joints = {dh_joint({l1, 0, 0, 0, -kPi, kPi}), dh_joint({l2, 0, 0, 0, -kPi, kPi})};
  arm.tool.position_F = Vec3::Zero();
  arm.tool.axis_F = Vec3::UnitX();
  return arm;
}

TEST(PlanarArm, SingleJointRotations) {
  const double l1 = 0.7, l2 = 0.4;
  const RobotModel arm = planar_arm(l1, l2);
  KinematicsData data = make_kinematics_data(arm);
  for (double t : {-2.0, -0.5, 0.3, 1.2, 3.0}) {
    SCOPED_TRACE("t = " + std::to_string(t));
    const double c = std::cos(t), s = std::sin(t);
    // Joint 1 alone: the straight arm swings about the base z axis.
    forward_kinematics(arm, Eigen::Vector2d(t, 0), data);
    expect_vec_near(data.X_WL[1].translation(), Vec3(l1 * c, l1 * s, 0), kTol);
    expect_vec_near(data.X_WL[2].translation(), Vec3((l1 + l2) * c, (l1 + l2) * s, 0), kTol);
    expect_rot_near(data.X_WL[2].linear(), rows(Vec3(c, -s, 0), Vec3(s, c, 0), Vec3(0, 0, 1)),
                    kTol);
    // Joint 2 alone: only the second link turns, about the elbow at (l1, 0, 0).
    forward_kinematics(arm, Eigen::Vector2d(0, t), data);
    expect_vec_near(data.X_WL[1].translation(), Vec3(l1, 0, 0), kTol);
    expect_vec_near(data.X_WL[2].translation(), Vec3(l1 + l2 * c, l2 * s, 0), kTol);
    // Both: the textbook formula.
    const double u = -0.8;
    forward_kinematics(arm, Eigen::Vector2d(t, u), data);
    expect_vec_near(data.X_WL[2].translation(),
                    Vec3(l1 * c + l2 * std::cos(t + u), l1 * s + l2 * std::sin(t + u), 0), kTol);
    // Tool along the flange x axis: the tip frame's z is the flange x.
    expect_vec_near(data.X_WT.linear().col(2), data.X_WL[2].linear().col(0), kTol);
  }
}

TEST(BaseOffset, MovesEveryFrame) {
  const RobotModel at_origin = denso_vm6083(Vec3::Zero());
  RobotModel moved = at_origin;
  moved.X_WB =
      Eigen::Translation3d(0.3, -1.2, 0.5) * Eigen::AngleAxisd(0.9, Vec3(1, 2, 3).normalized());
  KinematicsData a = make_kinematics_data(at_origin), b = make_kinematics_data(moved);
  Eigen::VectorXd q(6);
  q << 0.3, -0.4, 0.9, 1.7, -0.6, 2.2;
  forward_kinematics(at_origin, q, a);
  forward_kinematics(moved, q, b);
  for (int k = 0; k <= 6; ++k) {
    const Eigen::Isometry3d expected = moved.X_WB * a.X_WL[k];
    EXPECT_LE((b.X_WL[k].matrix() - expected.matrix()).cwiseAbs().maxCoeff(), kTol) << k;
  }
  EXPECT_LE((b.X_WT.matrix() - (moved.X_WB * a.X_WT).matrix()).cwiseAbs().maxCoeff(), kTol);
  // The default base only shifts z by -0.30.
  const RobotModel denso = denso_vm6083();
  KinematicsData c = make_kinematics_data(denso);
  forward_kinematics(denso, q, c);
  expect_vec_near(c.X_WT.translation(), a.X_WT.translation() + Vec3(0, 0, -0.30), kTol);
}

TEST(ToolFrame, OrthonormalRightHandedAndDeterministic) {
  const Vec3 axes[] = {Vec3::UnitZ(),
                       Vec3::UnitX(),
                       -Vec3::UnitX(),
                       Vec3::UnitY(),
                       Vec3(1, 1, 1).normalized(),
                       Vec3(0.95, 0.1, -0.3).normalized(),
                       Vec3(0.89, 0.3, 0.34).normalized()};
  for (const Vec3& axis : axes) {
    SCOPED_TRACE(axis.transpose());
    Tool tool{Vec3(0.01, -0.02, 0.15), axis};
    const Eigen::Isometry3d X_FT = tool_pose_in_flange(tool);
    const Mat3 R = X_FT.linear();
    expect_rot_near(R.transpose() * R, Mat3::Identity(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    expect_vec_near(R.col(2), axis, 1e-15);
    expect_vec_near(X_FT.translation(), tool.position_F, 0.0);
    // x comes from the flange x axis unless the nozzle is nearly along it, then from flange y.
    const Vec3 reference = std::abs(axis.x()) > 0.9 ? Vec3::UnitY() : Vec3::UnitX();
    EXPECT_GT(R.col(0).dot(reference), 0.0);
    EXPECT_NEAR(R.col(0).dot(reference), (reference - reference.dot(axis) * axis).norm(), 1e-15);
  }
  // Straight nozzle: the tip frame is the flange frame shifted along z.
  const Eigen::Isometry3d X_FT = tool_pose_in_flange(Tool{Vec3(0, 0, 0.15), Vec3::UnitZ()});
  expect_rot_near(X_FT.linear(), Mat3::Identity(), 0.0);
}

TEST(ForwardKinematics, BadInput) {
  const RobotModel denso = denso_vm6083();
  KinematicsData data = make_kinematics_data(denso);
  EXPECT_THROW(forward_kinematics(denso, Eigen::VectorXd::Zero(5), data), InputError);
  EXPECT_THROW(forward_kinematics(denso, Eigen::VectorXd::Zero(7), data), InputError);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(forward_kinematics(denso, q, data), InputError);
  q[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(forward_kinematics(denso, q, data), InputError);
  try {
    forward_kinematics(denso, Eigen::VectorXd::Zero(5), data);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 5"), std::string::npos) << e.what();
  }
  // A workspace made for another model.
  KinematicsData planar = make_kinematics_data(planar_arm(1, 1));
  EXPECT_THROW(forward_kinematics(denso, Eigen::VectorXd::Zero(6), planar), InputError);
  KinematicsData empty;
  EXPECT_THROW(forward_kinematics(denso, Eigen::VectorXd::Zero(6), empty), InputError);
}

TEST(RobotModel, ValidateRejectsBadModels) {
  const RobotModel good = denso_vm6083();
  EXPECT_NO_THROW(validate_robot_model(good));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto rejects = [](RobotModel m) {
    EXPECT_THROW(validate_robot_model(m), InputError);
    EXPECT_THROW(make_kinematics_data(m), InputError);
  };
  RobotModel m = good;
  m.joints.clear();
  rejects(m);
  m = good;
  m.joints[2].X_JL.translation().x() = nan;
  rejects(m);
  m = good;
  m.joints[0].X_JL.linear()(1, 2) = std::numeric_limits<double>::infinity();
  rejects(m);
  m = good;
  m.joints[4].X_PJ.translation().z() = nan;
  rejects(m);
  m = good;
  m.joints[4].X_PJ.linear()(0, 0) = 1.01;  // not a rotation
  rejects(m);
  m = good;
  m.joints[1].X_JL.linear() = Vec3(-1, 1, 1).asDiagonal();  // a reflection
  rejects(m);
  m = good;
  m.joints[1].offset = nan;
  rejects(m);
  m = good;
  m.joints[5].min = nan;
  rejects(m);
  m = good;
  m.joints[3].min = 1.0;
  m.joints[3].max = 0.5;
  rejects(m);
  m = good;
  m.joints[0].min = -1e300;  // limits past 4 turns: beyond the kinematics' range
  rejects(m);
  m = good;
  m.joints[5].max = kMaxJointLimit * (1.0 + 1e-12);
  rejects(m);
  m = good;
  m.joints[5].min = -kMaxJointLimit;  // 4 turns each way is allowed
  m.joints[5].max = kMaxJointLimit;
  EXPECT_NO_THROW(validate_robot_model(m));
  m = good;
  m.tool.axis_F = Vec3(0, 0, 1.01);
  rejects(m);
  m = good;
  m.tool.axis_F = Vec3::Zero();
  rejects(m);
  m = good;
  m.tool.position_F.x() = nan;
  rejects(m);
  m = good;
  m.X_WB.translation().y() = nan;
  rejects(m);
  m = good;
  m.X_WB.linear() = Vec3(1, 1, 1).asDiagonal();
  m.X_WB.linear()(0, 0) = 1.1;
  rejects(m);
  m = good;
  m.X_WB.linear() = Vec3(1, 1, -1).asDiagonal();  // a reflection
  rejects(m);
  m = good;
  m.joints[3].min = m.joints[3].max = 0.2;  // a locked joint is allowed
  EXPECT_NO_THROW(validate_robot_model(m));
}

TEST(ForwardKinematics, ReusesWorkspaceWithoutResizing) {
  const RobotModel denso = denso_vm6083();
  KinematicsData data = make_kinematics_data(denso);
  const Eigen::Isometry3d* frames = data.X_WL.data();
  Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.25);
  for (int i = 0; i < 10; ++i) {
    q[i % 6] += 0.1;
    forward_kinematics(denso, q, data);
  }
  EXPECT_EQ(data.X_WL.data(), frames);
  EXPECT_EQ(data.X_WL.size(), 7u);
}

}  // namespace
}  // namespace sphereguard
