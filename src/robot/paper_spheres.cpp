// The paper's five robot spheres placed on the Denso's DH geometry (reasons in docs/robot.md).
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {

namespace {
constexpr double kNozzleTipInset = 0.040;  // tip this far inside the 0.044 m sphere's centre (m)
}

RobotSpheres paper_spheres(const RobotModel& denso) {
  validate_robot_model(denso);
  if (denso.num_joints() != 6) {
    throw InputError("paper_spheres: expected a 6-joint arm (the Denso VM-6083), robot '" +
                     denso.name + "' has " + std::to_string(denso.num_joints()) + " joints");
  }
  // Wrist centre in frame 3: the origin of frame 4 (its position does not depend on q4 when a4 = 0,
  // as for the Denso; otherwise this is the q4 = 0 position).
  const Vec3 p_3W = joint_transform(denso.joints[3], 0.0).translation();
  const Vec3 nozzle_F = denso.tool.position_F - kNozzleTipInset * denso.tool.axis_F;
  RobotSpheres out;
  out.spheres = {{"shoulder", 1, Vec3::Zero(), 0.20},
                 {"elbow", 2, Vec3::Zero(), 0.18},
                 {"forearm", 3, 0.5 * p_3W, 0.10},
                 {"nozzle", 6, nozzle_F, 0.044},
                 {"wrist", 5, Vec3::Zero(), 0.11}};
  return out;
}

}  // namespace sphereguard
