#include "sphereguard/kinematics/robot_model.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

constexpr double kUnitTolerance = 1e-9;

std::string joint_field(const RobotModel& model, std::size_t i, const char* field) {
  return "robot '" + model.name + "' joint " + std::to_string(i + 1) + " " + field;
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

void require_finite_vec(const Vec3& v, const std::string& what) {
  for (int k = 0; k < 3; ++k) require_finite(v[k], what + "[" + std::to_string(k) + "]");
}

double deg(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

}  // namespace

void validate_robot_model(const RobotModel& model) {
  if (model.joints.empty()) {
    throw InputError("robot '" + model.name + "': expected at least one joint, got none");
  }
  for (std::size_t i = 0; i < model.joints.size(); ++i) {
    const DhJoint& j = model.joints[i];
    require_finite(j.a, joint_field(model, i, "a"));
    require_finite(j.alpha, joint_field(model, i, "alpha"));
    require_finite(j.d, joint_field(model, i, "d"));
    require_finite(j.offset, joint_field(model, i, "offset"));
    require_finite(j.min, joint_field(model, i, "min"));
    require_finite(j.max, joint_field(model, i, "max"));
    if (j.min > j.max) {
      throw InputError(joint_field(model, i, "limits") + ": expected min <= max, got min " +
                       format_number(j.min) + " > max " + format_number(j.max) + " (rad)");
    }
  }
  const std::string robot = "robot '" + model.name + "' ";
  const Eigen::Matrix4d& X = model.X_WB.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      require_finite(X(r, c), robot + "X_WB(" + std::to_string(r) + "," + std::to_string(c) + ")");
    }
  }
  const Mat3 R = model.X_WB.linear();
  const double orthogonality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > kUnitTolerance || R.determinant() < 0.0 ||
      X.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw InputError(robot +
                     "X_WB: expected a rigid transform (orthonormal rotation, det +1), got "
                     "|R^T R - I| = " +
                     format_number(orthogonality) + ", det = " + format_number(R.determinant()));
  }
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

RobotModel denso_vm6083(const Vec3& base_position_W) {
  constexpr double pi = std::numbers::pi;
  RobotModel model;
  model.name = "denso_vm6083";
  //                a       alpha    d      offset  min        max
  model.joints = {{0.180, -pi / 2, 0.475, 0.0, deg(-170), deg(170)},
                  {0.385, 0.0, 0.0, -pi / 2, deg(-90), deg(135)},
                  {-0.100, pi / 2, 0.0, pi / 2, deg(-10), deg(165)},
                  {0.0, -pi / 2, 0.445, 0.0, deg(-185), deg(185)},
                  {0.0, pi / 2, 0.0, 0.0, deg(-120), deg(120)},
                  {0.0, 0.0, 0.090, 0.0, deg(-360), deg(360)}};
  model.X_WB = Eigen::Isometry3d::Identity();
  model.X_WB.translation() = base_position_W;
  model.tool.position_F = Vec3(0.0, 0.0, 0.15);
  model.tool.axis_F = Vec3::UnitZ();
  validate_robot_model(model);
  return model;
}

}  // namespace sphereguard
