// The paper's sphere model on the Denso: centres follow the links (checked by hand for single
// joints), radii and order, and what it looks like at q = 0 (no sphere swallows another's centre,
// only neighbours along the arm overlap, the tip sits inside the nozzle sphere).
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_vec_near(const Vec3& actual, const Vec3& expected, double tol) {
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tol)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

Eigen::VectorXd joint(int index, double angle) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[index] = angle;
  return q;
}

TEST(PaperSpheres, RadiiNamesOrderAndMinRadius) {
  const RobotSpheres spheres = paper_spheres(denso_vm6083());
  ASSERT_EQ(spheres.spheres.size(), 5u);
  const char* names[5] = {"shoulder", "elbow", "forearm", "nozzle", "wrist"};
  const double radii[5] = {0.20, 0.18, 0.10, 0.044, 0.11};
  const int links[5] = {1, 2, 3, 6, 5};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(spheres.spheres[i].name, names[i]);
    EXPECT_EQ(spheres.spheres[i].radius, radii[i]);
    EXPECT_EQ(spheres.spheres[i].link, links[i]);
  }
  EXPECT_EQ(spheres.min_radius(), 0.044);
  EXPECT_EQ(RobotSpheres{}.min_radius(), std::numeric_limits<double>::infinity());
  EXPECT_NO_THROW(validate_robot_spheres(spheres, denso_vm6083()));
}

TEST(PaperSpheres, CentresAtZeroPoseByHand) {
  // Base at (0, 0, -0.30); frames at q = 0 as in tests/kinematics/dh_chain_test.cpp.
  const RobotModel denso = denso_vm6083();
  const RobotSpheres spheres = paper_spheres(denso);
  KinematicsData data = make_kinematics_data(denso);
  forward_kinematics(denso, Eigen::VectorXd::Zero(6), data);
  std::vector<Vec3> p_W;
  sphere_centres(spheres, data, p_W);
  ASSERT_EQ(p_W.size(), 5u);
  expect_vec_near(p_W[0], Vec3(0.180, 0, 0.175), 1e-12);           // J2 axis, 0.475 up
  expect_vec_near(p_W[1], Vec3(0.180, 0, 0.560), 1e-12);           // J3 axis, + 0.385
  expect_vec_near(p_W[2], Vec3(0.080, 0, 0.560 + 0.2225), 1e-12);  // half-way up the forearm
  expect_vec_near(p_W[3], Vec3(0.080, 0, 1.095 + 0.110), 1e-12);   // 0.04 below the tip
  expect_vec_near(p_W[4], Vec3(0.080, 0, 1.005), 1e-12);           // wrist centre
}

TEST(PaperSpheres, CentresFollowSingleJoints) {
  const RobotModel denso = denso_vm6083(Vec3::Zero());
  const RobotSpheres spheres = paper_spheres(denso);
  KinematicsData data = make_kinematics_data(denso);
  std::vector<Vec3> p_W;
  for (double t : {-1.3, -0.4, 0.2, 0.9, 1.5}) {
    SCOPED_TRACE("t = " + std::to_string(t));
    const double c = std::cos(t), s = std::sin(t);
    // J1 turns everything about the base z axis: the shoulder centre (0.18, 0, 0.475) rotates.
    forward_kinematics(denso, joint(0, t), data);
    sphere_centres(spheres, data, p_W);
    expect_vec_near(p_W[0], Vec3(0.180 * c, 0.180 * s, 0.475), 1e-12);
    expect_vec_near(p_W[4], Vec3(0.080 * c, 0.080 * s, 1.305), 1e-12);
    // J2 leans the upper arm forward by t about the J2 axis (y) at (0.18, 0, 0.475): the elbow
    // centre goes to (0.18 + 0.385 sin t, 0, 0.475 + 0.385 cos t); the shoulder stays.
    forward_kinematics(denso, joint(1, t), data);
    sphere_centres(spheres, data, p_W);
    expect_vec_near(p_W[0], Vec3(0.180, 0, 0.475), 1e-12);
    expect_vec_near(p_W[1], Vec3(0.180 + 0.385 * s, 0, 0.475 + 0.385 * c), 1e-12);
    // J6 spins the flange about its own axis: nothing on the axis moves.
    forward_kinematics(denso, joint(5, t), data);
    sphere_centres(spheres, data, p_W);
    expect_vec_near(p_W[3], Vec3(0.080, 0, 1.395 + 0.110), 1e-12);
    expect_vec_near(p_W[4], Vec3(0.080, 0, 1.305), 1e-12);
  }
}

TEST(PaperSpheres, CentresAreLinkFramesTimesLocalCentres) {
  const RobotModel denso = denso_vm6083();
  const RobotSpheres spheres = paper_spheres(denso);
  KinematicsData data = make_kinematics_data(denso);
  std::mt19937 rng(3);
  std::vector<Vec3> p_W;
  p_W.reserve(5);
  const Vec3* storage = p_W.data();
  for (int sample = 0; sample < 100; ++sample) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = std::uniform_real_distribution<double>(denso.joints[j].min, denso.joints[j].max)(rng);
    }
    forward_kinematics(denso, q, data);
    sphere_centres(spheres, data, p_W);
    for (std::size_t i = 0; i < 5; ++i) {
      const RobotSphere& s = spheres.spheres[i];
      expect_vec_near(p_W[i], data.X_WL[s.link] * s.center_L, 0.0);
    }
    // Geometry that holds in every pose: the nozzle tip 0.04 m from the nozzle centre (inside
    // its 0.044 m), the flange 0.09 m from the wrist centre (inside its 0.11 m).
    EXPECT_NEAR((data.X_WT.translation() - p_W[3]).norm(), 0.040, 1e-12);
    EXPECT_NEAR((data.X_WL[6].translation() - p_W[4]).norm(), 0.090, 1e-12);
  }
  EXPECT_EQ(p_W.data(), storage);  // no reallocation
}

// What we checked at q = 0 (arm straight up): no sphere contains another's centre; spheres that
// are not neighbours along the arm (shoulder-elbow-forearm-wrist-nozzle) are apart; neighbours
// overlap by at most 0.04 m (elbow/forearm 0.036 m; shoulder/elbow have a 5 mm gap, wrist/forearm
// 12.5 mm, nozzle/wrist 46 mm); every sphere is above the base plane z_B = 0.
TEST(PaperSpheres, ZeroPoseDoesNotOverlapItselfWildly) {
  const RobotModel denso = denso_vm6083(Vec3::Zero());
  const RobotSpheres spheres = paper_spheres(denso);
  KinematicsData data = make_kinematics_data(denso);
  forward_kinematics(denso, Eigen::VectorXd::Zero(6), data);
  std::vector<Vec3> p;
  sphere_centres(spheres, data, p);
  const int chain_position[5] = {0, 1, 2, 4, 3};  // shoulder, elbow, forearm, nozzle, wrist
  for (int i = 0; i < 5; ++i) {
    const RobotSphere& si = spheres.spheres[i];
    EXPECT_GT(p[i].z() - si.radius, 0.0) << si.name;
    for (int j = i + 1; j < 5; ++j) {
      const RobotSphere& sj = spheres.spheres[j];
      const double dist = (p[i] - p[j]).norm();
      const double clearance = dist - si.radius - sj.radius;
      SCOPED_TRACE(si.name + " / " + sj.name);
      EXPECT_GT(dist, std::max(si.radius, sj.radius));
      if (std::abs(chain_position[i] - chain_position[j]) > 1) {
        EXPECT_GT(clearance, 0.05);
      } else {
        EXPECT_GT(clearance, -0.04);
      }
    }
  }
  EXPECT_NEAR((p[0] - p[1]).norm() - 0.38, 0.005, 1e-12);  // shoulder / elbow gap
}

TEST(PaperSpheres, FollowsTheModel) {
  RobotModel denso = denso_vm6083(Vec3(1, 2, 3));
  denso.tool.position_F = Vec3(0, 0.05, 0.2);
  const RobotSpheres spheres = paper_spheres(denso);
  expect_vec_near(spheres.spheres[3].center_L, Vec3(0, 0.05, 0.16), 1e-15);
  expect_vec_near(spheres.spheres[2].center_L, Vec3(0, 0, 0.2225), 1e-15);
  RobotModel three = denso;
  three.joints.resize(3);
  EXPECT_THROW(paper_spheres(three), InputError);
  RobotModel bad = denso;
  bad.tool.axis_F = Vec3(0, 0, 2);
  EXPECT_THROW(paper_spheres(bad), InputError);
}

TEST(RobotSpheres, BadInput) {
  const RobotModel denso = denso_vm6083();
  RobotSpheres spheres = paper_spheres(denso);
  spheres.spheres[1].link = 7;
  EXPECT_THROW(validate_robot_spheres(spheres, denso), InputError);
  KinematicsData data = make_kinematics_data(denso);
  std::vector<Vec3> p_W;
  EXPECT_THROW(sphere_centres(spheres, data, p_W), InputError);
  spheres.spheres[1].link = -1;
  EXPECT_THROW(sphere_centres(spheres, data, p_W), InputError);
  spheres = paper_spheres(denso);
  spheres.spheres[2].radius = 0.0;
  EXPECT_THROW(validate_robot_spheres(spheres, denso), InputError);
  spheres = paper_spheres(denso);
  spheres.spheres[0].center_L.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate_robot_spheres(spheres, denso), InputError);
}

}  // namespace
}  // namespace sphereguard
