#include "sphereguard/kinematics/jacobians.hpp"

#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

void check_shape(const RobotModel& model, const KinematicsData& data, Eigen::Index cols,
                 const char* what) {
  const std::size_t n = model.joints.size();
  if (data.X_WL.size() != n + 1 || data.X_WJ.size() != n) {
    throw InputError(std::string(what) + ": KinematicsData holds " +
                     std::to_string(data.X_WL.size()) + " frames, robot '" + model.name +
                     "' needs " + std::to_string(n + 1));
  }
  if (static_cast<std::size_t>(cols) != n) {
    throw InputError(std::string(what) + ": expected a Jacobian with " + std::to_string(n) +
                     " columns, got " + std::to_string(cols));
  }
}

void check_link(const RobotModel& model, int link, const char* what) {
  if (link < 0 || link > model.num_joints()) {
    throw InputError(std::string(what) + ": expected a link in [0, " +
                     std::to_string(model.num_joints()) + "], got " + std::to_string(link));
  }
}

}  // namespace

void point_jacobian(const RobotModel& model, const KinematicsData& data, int link, const Vec3& p_W,
                    Eigen::Ref<Jacobian3> J) {
  check_shape(model, data, J.cols(), "point_jacobian");
  check_link(model, link, "point_jacobian");
  for (int j = 1; j <= model.num_joints(); ++j) {
    if (j <= link) {
      const Eigen::Isometry3d& X = data.X_WJ[j - 1];
      J.col(j - 1) = X.linear().col(2).cross(p_W - X.translation());
    } else {
      J.col(j - 1).setZero();
    }
  }
}

void direction_jacobian(const RobotModel& model, const KinematicsData& data, int link,
                        const Vec3& v_W, Eigen::Ref<Jacobian3> J) {
  check_shape(model, data, J.cols(), "direction_jacobian");
  check_link(model, link, "direction_jacobian");
  for (int j = 1; j <= model.num_joints(); ++j) {
    if (j <= link) {
      J.col(j - 1) = data.X_WJ[j - 1].linear().col(2).cross(v_W);
    } else {
      J.col(j - 1).setZero();
    }
  }
}

void tool_jacobian(const RobotModel& model, const KinematicsData& data, Eigen::Ref<Jacobian6> J) {
  check_shape(model, data, J.cols(), "tool_jacobian");
  const Vec3 p_WT = data.X_WT.translation();
  for (int j = 1; j <= model.num_joints(); ++j) {
    const Eigen::Isometry3d& X = data.X_WJ[j - 1];
    const Vec3 z = X.linear().col(2);
    J.col(j - 1).head<3>() = z.cross(p_WT - X.translation());
    J.col(j - 1).tail<3>() = z;
  }
}

void tool_axis_jacobian(const RobotModel& model, const KinematicsData& data, const Vec3& e_T,
                        Eigen::Ref<Jacobian3> J) {
  check_shape(model, data, J.cols(), "tool_axis_jacobian");
  direction_jacobian(model, data, model.num_joints(), data.X_WT.linear() * e_T, J);
}

}  // namespace sphereguard
