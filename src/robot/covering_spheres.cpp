// Spheres covering link capsules, and the Denso's estimated capsules (docs/robot.md).
#include <algorithm>
#include <cmath>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {

namespace {
constexpr int kMaxSpheresPerCapsule = 100000;  // a guard against a vanishing margin
}

RobotSpheres covering_spheres(const RobotModel& model, const std::vector<LinkCapsule>& capsules,
                              const CoveringOptions& options) {
  require_positive(options.margin, "covering_spheres: options.margin");
  require_finite(options.min_radius, "covering_spheres: options.min_radius");
  if (options.min_radius < 0.0) {
    throw InputError("covering_spheres: options.min_radius: expected >= 0, got " +
                     std::to_string(options.min_radius));
  }
  RobotSpheres out;
  for (std::size_t c = 0; c < capsules.size(); ++c) {
    const LinkCapsule& cap = capsules[c];
    const std::string what = "capsule " + std::to_string(c) + " '" + cap.name + "'";
    if (cap.link < 0 || cap.link > model.num_joints()) {
      throw InputError(what + " link: expected 0.." + std::to_string(model.num_joints()) +
                       " for robot '" + model.name + "', got " + std::to_string(cap.link));
    }
    for (int k = 0; k < 3; ++k) {
      require_finite(cap.a_L[k], what + " a_L[" + std::to_string(k) + "]");
      require_finite(cap.b_L[k], what + " b_L[" + std::to_string(k) + "]");
    }
    require_positive(cap.radius, what + " radius");

    const double rho = std::max(cap.radius + options.margin, options.min_radius);
    const double max_spacing = 2.0 * std::sqrt((rho - cap.radius) * (rho + cap.radius));
    const double length = (cap.b_L - cap.a_L).norm();
    // Intervals of equal length <= max_spacing; the 1e-12 keeps an exact multiple from adding one.
    const double needed =
        length > 0.0 ? std::max(1.0, std::ceil(length / max_spacing - 1e-12)) : 0.0;
    if (!(needed <= kMaxSpheresPerCapsule)) {
      throw InputError(what + ": options.margin " + std::to_string(options.margin) +
                       " m would need more than " + std::to_string(kMaxSpheresPerCapsule) +
                       " spheres for this capsule");
    }
    const int intervals = static_cast<int>(needed);
    for (int k = 0; k <= intervals; ++k) {
      const double t = intervals > 0 ? static_cast<double>(k) / intervals : 0.0;
      const Vec3 center_L = cap.a_L + t * (cap.b_L - cap.a_L);
      out.spheres.push_back({cap.name + "_" + std::to_string(k), cap.link, center_L, rho});
    }
  }
  return out;
}

std::vector<LinkCapsule> denso_link_capsules() {
  // Frames of denso_vm6083 (standard DH). Frame 1: origin on the J2 axis at shoulder height, x
  // radial, y = -z_B, so the J1 axis is at (-0.180, 0.475 - h, 0) for height h above the base.
  // Frame 2: origin on the J3 axis, the upper arm runs along -x back to the J2 axis (a2 = 0.385).
  // Frame 3: origin at the forearm root, the elbow offset a3 = -0.100 puts the J3 axis at
  // (0.100, 0, 0); the forearm runs along z to the wrist centre (d4 = 0.445). Frame 5: origin at
  // the wrist centre, z along J6 to the flange (d6 = 0.090). Frame 6 = flange F: the nozzle along
  // z; it ends 0.02 m (its radius) before the 0.15 m tip so that the capsule's cap ends at the tip.
  return {
      {"turret", 1, Vec3(-0.180, 0.375, 0.0), Vec3(-0.180, 0.0, 0.0), 0.10},
      {"shoulder", 1, Vec3(-0.180, 0.0, 0.0), Vec3(0.0, 0.0, 0.0), 0.10},
      {"upper_arm", 2, Vec3(-0.385, 0.0, 0.0), Vec3(0.0, 0.0, 0.0), 0.08},
      {"elbow", 3, Vec3(0.100, 0.0, 0.0), Vec3(0.0, 0.0, 0.0), 0.08},
      {"forearm", 3, Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.445), 0.06},
      {"wrist", 5, Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.090), 0.05},
      {"nozzle", 6, Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.130), 0.02},
  };
}

}  // namespace sphereguard
