#include "sphereguard/robot/robot_spheres.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

double RobotSpheres::min_radius() const {
  double r = std::numeric_limits<double>::infinity();
  for (const RobotSphere& s : spheres) r = std::min(r, s.radius);
  return r;
}

void validate_robot_spheres(const RobotSpheres& spheres, const RobotModel& model) {
  for (std::size_t i = 0; i < spheres.spheres.size(); ++i) {
    const RobotSphere& s = spheres.spheres[i];
    const std::string what = "robot sphere " + std::to_string(i) + " '" + s.name + "'";
    if (s.link < 0 || s.link > model.num_joints()) {
      throw InputError(what + " link: expected 0.." + std::to_string(model.num_joints()) +
                       " for robot '" + model.name + "', got " + std::to_string(s.link));
    }
    for (int k = 0; k < 3; ++k) {
      require_finite(s.center_L[k], what + " center_L[" + std::to_string(k) + "]");
    }
    require_positive(s.radius, what + " radius");
  }
}

std::string uncertified_robot_sphere(const RobotSpheres& spheres, double certified_radius) {
  const RobotSphere* smallest = nullptr;
  for (const RobotSphere& s : spheres.spheres) {
    if (s.radius < certified_radius && (smallest == nullptr || s.radius < smallest->radius))
      smallest = &s;
  }
  if (smallest == nullptr) return "";
  char text[200];
  std::snprintf(text, sizeof text,
                "UNSAFE: robot sphere '%s' radius %.4g m < certified robot radius %.4g m",
                smallest->name.c_str(), smallest->radius, certified_radius);
  return text;
}

void sphere_centres(const RobotSpheres& spheres, const KinematicsData& data,
                    std::vector<Vec3>& p_W) {
  p_W.resize(spheres.spheres.size());
  const int frames = static_cast<int>(data.X_WL.size());
  for (std::size_t i = 0; i < spheres.spheres.size(); ++i) {
    const RobotSphere& s = spheres.spheres[i];
    if (s.link < 0 || s.link >= frames) {
      throw InputError("sphere_centres: sphere '" + s.name + "' is on link " +
                       std::to_string(s.link) + ", the kinematics data has links 0.." +
                       std::to_string(frames - 1));
    }
    p_W[i] = data.X_WL[s.link] * s.center_L;
  }
}

}  // namespace sphereguard
