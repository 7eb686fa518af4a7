#include "sphereguard/kinematics/robot_model.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

constexpr double kUnitTolerance = 1e-9;
constexpr double kAxisTolerance = 1e-6;

void require_finite_vec(const Vec3& v, const std::string& what) {
  for (int k = 0; k < 3; ++k) require_finite(v[k], what + "[" + std::to_string(k) + "]");
}

// InputError unless X is finite with an orthonormal, det +1 rotation and a (0, 0, 0, 1) last row.
void require_rigid(const Eigen::Isometry3d& X, const std::string& what) {
  const Eigen::Matrix4d& M = X.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      require_finite(M(r, c), what + "(" + std::to_string(r) + "," + std::to_string(c) + ")");
    }
  }
  const Mat3 R = X.linear();
  const double orthogonality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > kUnitTolerance || R.determinant() < 0.0 ||
      M.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw InputError(what +
                     ": expected a rigid transform (orthonormal rotation, det +1), got "
                     "|R^T R - I| = " +
                     format_number(orthogonality) + ", det = " + format_number(R.determinant()));
  }
}

double deg(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

}  // namespace

bool joints_in_limits(const RobotModel& model, const Eigen::VectorXd& q) {
  return first_joint_outside_limits(model, q) < 0;
}

int first_joint_outside_limits(const RobotModel& model, const Eigen::VectorXd& q) {
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    if (!(q[j] >= joint.min && q[j] <= joint.max)) return j;
  }
  return -1;
}

std::string joint_limits_message(const RobotModel& model, const Eigen::VectorXd& q, int j) {
  const Joint& joint = model.joints[static_cast<std::size_t>(j)];
  const double to_deg = 180.0 / std::numbers::pi;
  char text[200];
  std::snprintf(text, sizeof text, "%s at %.1f deg, outside its limits [%.1f, %.1f] deg",
                joint_label(model, static_cast<std::size_t>(j)).c_str(), q[j] * to_deg,
                joint.min * to_deg, joint.max * to_deg);
  return text;
}

Joint dh_joint(const DhJoint& dh, std::string name) {
  Joint joint;
  joint.name = std::move(name);
  const double ca = std::cos(dh.alpha), sa = std::sin(dh.alpha);
  joint.X_JL.linear() << 1.0, 0.0, 0.0,  //
      0.0, ca, -sa,                      //
      0.0, sa, ca;
  joint.X_JL.translation() << dh.a, 0.0, dh.d;
  joint.offset = dh.offset;
  joint.min = dh.min;
  joint.max = dh.max;
  return joint;
}

Joint axis_joint(const Eigen::Isometry3d& origin, const Vec3& axis, double min, double max,
                 std::string name, double offset) {
  const std::string what = "joint '" + name + "'";
  require_finite_vec(axis, what + " axis");
  const double norm = axis.norm();
  if (std::abs(norm - 1.0) > kAxisTolerance) {
    throw InputError(what + " axis: expected a unit vector, got norm " + format_number(norm));
  }
  Joint joint;
  joint.name = std::move(name);
  // A = [x y z] with z the axis, x the least aligned basis vector made orthogonal to it: well
  // conditioned for every axis, exact for +-x, +-y, +-z, and the identity for +z.
  const Vec3 z = axis / norm;
  const Vec3 reference = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (reference - reference.dot(z) * z).normalized();
  Mat3 A;
  A << x, z.cross(x), z;
  joint.X_PJ = origin;
  joint.X_PJ.linear() = origin.linear() * A;
  joint.X_JL.linear() = A.transpose();
  joint.offset = offset;
  joint.min = min;
  joint.max = max;
  return joint;
}

Eigen::Isometry3d joint_transform(const Joint& joint, double q) {
  const Eigen::Isometry3d R(Eigen::AngleAxisd(q + joint.offset, Vec3::UnitZ()));
  return joint.X_PJ * R * joint.X_JL;
}

std::string joint_label(const RobotModel& model, std::size_t i) {
  std::string label = "joint " + std::to_string(i + 1);
  if (i < model.joints.size() && !model.joints[i].name.empty()) {
    label += " '" + model.joints[i].name + "'";
  }
  return label;
}

void validate_robot_model(const RobotModel& model) {
  const std::string robot = "robot '" + model.name + "' ";
  if (model.joints.empty()) {
    throw InputError("robot '" + model.name + "': expected at least one joint, got none");
  }
  for (std::size_t i = 0; i < model.joints.size(); ++i) {
    const Joint& j = model.joints[i];
    const std::string what = robot + joint_label(model, i) + " ";
    require_finite(j.offset, what + "offset");
    require_finite(j.min, what + "min");
    require_finite(j.max, what + "max");
    if (std::abs(j.min) > kMaxJointLimit || std::abs(j.max) > kMaxJointLimit) {
      throw InputError(what + "limits: expected within +-1440 deg (4 turns each way), got min " +
                       format_number(j.min * 180.0 / std::numbers::pi) + " deg, max " +
                       format_number(j.max * 180.0 / std::numbers::pi) + " deg");
    }
    if (j.min > j.max) {
      throw InputError(what + "limits: expected min <= max, got min " + format_number(j.min) +
                       " > max " + format_number(j.max) + " (rad)");
    }
    require_rigid(j.X_PJ, what + "X_PJ");
    require_rigid(j.X_JL, what + "X_JL");
  }
  require_rigid(model.X_WB, robot + "X_WB");
  require_finite_vec(model.tool.position_F, robot + "tool.position_F");
  require_finite_vec(model.tool.axis_F, robot + "tool.axis_F");
  const double norm = model.tool.axis_F.norm();
  if (std::abs(norm - 1.0) > kUnitTolerance) {
    throw InputError(robot + "tool.axis_F: expected a unit vector, got norm " +
                     format_number(norm));
  }
}

Eigen::Isometry3d tool_pose_in_flange(const Tool& tool) {
  const Vec3 z = tool.axis_F.normalized();
  const Vec3 reference = std::abs(z.x()) > 0.9 ? Vec3::UnitY() : Vec3::UnitX();
  const Vec3 x = (reference - reference.dot(z) * z).normalized();
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  X_FT.linear().col(0) = x;
  X_FT.linear().col(1) = z.cross(x);
  X_FT.linear().col(2) = z;
  X_FT.translation() = tool.position_F;
  return X_FT;
}

std::vector<DhJoint> denso_vm6083_dh() {
  constexpr double pi = std::numbers::pi;
  //       a       alpha    d      offset  min        max
  return {{0.180, -pi / 2, 0.475, 0.0, deg(-170), deg(170)},
          {0.385, 0.0, 0.0, -pi / 2, deg(-90), deg(135)},
          {-0.100, pi / 2, 0.0, pi / 2, deg(-10), deg(165)},
          {0.0, -pi / 2, 0.445, 0.0, deg(-185), deg(185)},
          {0.0, pi / 2, 0.0, 0.0, deg(-120), deg(120)},
          {0.0, 0.0, 0.090, 0.0, deg(-360), deg(360)}};
}

RobotModel denso_vm6083(const Vec3& base_position_W) {
  RobotModel model;
  model.name = "denso_vm6083";
  const std::vector<DhJoint> table = denso_vm6083_dh();
  for (std::size_t i = 0; i < table.size(); ++i) {
    model.joints.push_back(dh_joint(table[i], "j" + std::to_string(i + 1)));
  }
  model.X_WB = Eigen::Isometry3d::Identity();
  model.X_WB.translation() = base_position_W;
  model.tool.position_F = Vec3(0.0, 0.0, 0.15);
  model.tool.axis_F = Vec3::UnitZ();
  validate_robot_model(model);
  return model;
}

Vec3 arm_origin_W(const RobotModel& model) {
  if (model.joints.empty()) return model.X_WB.translation();
  return (model.X_WB * model.joints.front().X_PJ).translation();
}

double tip_reach_bound(const RobotModel& model) {
  double reach = model.tool.position_F.norm();
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    reach += model.joints[j].X_JL.translation().norm();
    if (j > 0) reach += model.joints[j].X_PJ.translation().norm();
  }
  return reach;
}

}  // namespace sphereguard
