#pragma once
// Random robot models for the batch kinematics tests: DH chains, URDF-style chains (random joint
// origins and axes), random base poses, and random spheres on random links.
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "sphereguard/kinematics/robot_model.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard::testing {

/// A random rigid transform: translation in [-extent, extent]^3 (m), rotation about a random axis.
inline Eigen::Isometry3d random_pose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> len(-extent, extent),
      ang(-std::numbers::pi, std::numbers::pi), unit(-1, 1);
  return Eigen::Translation3d(len(rng), len(rng), len(rng)) *
         Eigen::AngleAxisd(ang(rng), Vec3(unit(rng), unit(rng), unit(rng)).normalized());
}

/// A chain of `joints` revolute joints: standard DH rows when `dh`, else URDF-style axis joints
/// with random origins (links up to 0.5 m) and axes; base at base_W (m) with a random rotation.
inline RobotModel random_robot(std::mt19937& rng, int joints, bool dh, const Vec3& base_W) {
  std::uniform_real_distribution<double> len(-0.5, 0.5), ang(-std::numbers::pi, std::numbers::pi),
      unit(-1, 1);
  RobotModel model;
  model.name = dh ? "random_dh" : "random_urdf";
  for (int j = 0; j < joints; ++j) {
    if (dh) {
      DhJoint row{len(rng), ang(rng), len(rng), ang(rng), -3.0, 3.0};
      model.joints.push_back(dh_joint(row));
    } else {
      const Vec3 axis = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
      model.joints.push_back(axis_joint(random_pose(rng, 0.5), axis, -3.0, 3.0, "", ang(rng)));
    }
  }
  model.X_WB = random_pose(rng, 0.0);
  model.X_WB.translation() = base_W;
  return model;
}

/// `count` spheres on random links 0..n with offsets up to 0.3 m and radii 0.02-0.2 m.
inline RobotSpheres random_spheres(std::mt19937& rng, const RobotModel& model, int count) {
  std::uniform_int_distribution<int> link(0, model.num_joints());
  std::uniform_real_distribution<double> off(-0.3, 0.3), radius(0.02, 0.2);
  RobotSpheres out;
  for (int i = 0; i < count; ++i) {
    // Appended, not "s" + to_string(i): GCC 12 reports a -Wstringop-overflow false positive there.
    std::string name = "s";
    name += std::to_string(i);
    out.spheres.push_back(
        {std::move(name), link(rng), Vec3(off(rng), off(rng), off(rng)), radius(rng)});
  }
  return out;
}

/// `count` configurations, row-major, each joint uniform in [-range, range] (rad).
inline std::vector<double> random_rows(std::mt19937& rng, int joints, std::size_t count,
                                       double range) {
  std::uniform_real_distribution<double> q(-range, range);
  std::vector<double> out(count * static_cast<std::size_t>(joints));
  for (double& v : out) v = q(rng);
  return out;
}

}  // namespace sphereguard::testing
