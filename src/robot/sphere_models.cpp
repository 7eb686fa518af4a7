// A robot's sphere models: the Denso DH ones, a URDF's sphere elements, generated coverings.
#include "sphereguard/robot/sphere_models.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// "" when the chain has the Denso VM-6083's DH frames (a, alpha, d and offset of every joint;
// limits may differ), else the first difference, for messages.
std::string denso_frames_mismatch(const RobotModel& model) {
  const RobotModel denso = denso_vm6083();
  if (model.num_joints() != denso.num_joints()) {
    return "the chain has " + std::to_string(model.num_joints()) + " joints, the Denso 6";
  }
  for (std::size_t j = 0; j < denso.joints.size(); ++j) {
    const Joint &a = model.joints[j], &b = denso.joints[j];
    if (!a.X_PJ.matrix().isApprox(b.X_PJ.matrix(), 1e-9) ||
        !a.X_JL.matrix().isApprox(b.X_JL.matrix(), 1e-9) || std::abs(a.offset - b.offset) > 1e-9) {
      return joint_label(model, j) + " differs from the Denso's DH row";
    }
  }
  return "";
}

// The paper and covering spheres are placed on the Denso's own link frames: refuse them for a
// URDF chain or a DH table that is not the Denso's.
void require_denso_frames(const RobotConfig& robot, SphereModel kind) {
  const std::string name = to_string(kind);
  if (robot.model_kind == RobotModelKind::kUrdf) {
    throw InputError("spheres '" + name +
                     "' sit on the built-in Denso DH frames; a URDF robot needs spheres urdf, "
                     "generate, list or curobo");
  }
  if (robot.model_kind != RobotModelKind::kDh) return;
  const std::string mismatch = denso_frames_mismatch(robot.model);
  if (!mismatch.empty()) {
    throw InputError("spheres '" + name +
                     "' sit on the built-in Denso VM-6083's DH frames, but this 'dh' table is "
                     "another arm's (" +
                     mismatch + "); give the arm's own spheres: list or curobo");
  }
}

}  // namespace

void set_robot_spheres(RobotConfig& robot, SphereModel kind, const GenerateOptions& options) {
  const std::string name = to_string(kind);
  if (kind == SphereModel::kPaper || kind == SphereModel::kCovering) {
    require_denso_frames(robot, kind);
    robot.sphere_model = kind;
    robot.spheres = {};
    return;
  }
  if (kind != SphereModel::kUrdf && kind != SphereModel::kGenerate) {
    throw InputError("spheres: expected paper, covering, urdf or generate, got '" + name +
                     "' (list and curobo spheres are given: {list: [...]} or {curobo: FILE})");
  }
  if (robot.model_kind != RobotModelKind::kUrdf) {
    throw InputError("spheres '" + name + "' need model: urdf");
  }
  RobotSpheres spheres;
  if (kind == SphereModel::kUrdf) {
    spheres = collision_sphere_elements(robot.geometry, robot.notes);
    if (spheres.spheres.empty()) {
      throw InputError(
          "spheres 'urdf': the URDF has no <sphere> collision elements on the "
          "base..tip chain");
    }
  } else {
    spheres = generate_geometry_spheres(robot.geometry, options, robot.notes);
    if (spheres.spheres.empty()) {
      throw InputError("spheres 'generate': the URDF has no collision geometry on the chain");
    }
    const CoverageReport coverage = check_geometry_coverage(spheres, robot.geometry);
    char line[200];
    std::snprintf(line, sizeof line,
                  "generated %zu spheres (margin %.3f m): %.2f %% of %d sampled points of the "
                  "collision geometry covered, worst gap %.4f m, spheres reach %.4f m beyond it",
                  spheres.spheres.size(), options.margin, 100.0 * coverage.fraction,
                  coverage.samples, coverage.worst_uncovered, coverage.max_reach);
    robot.notes.push_back(line);
  }
  validate_robot_spheres(spheres, robot.model);
  robot.sphere_model = kind;
  robot.spheres = std::move(spheres);
}

RobotSpheres robot_spheres_for(const RobotConfig& robot, std::optional<SphereModel> requested) {
  const SphereModel kind = requested.value_or(robot.sphere_model);
  const std::string name = to_string(kind), own = to_string(robot.sphere_model);
  RobotSpheres spheres;
  if (kind == SphereModel::kPaper || kind == SphereModel::kCovering) {
    if (robot.model_kind == RobotModelKind::kUrdf) {
      throw InputError("robot spheres '" + name +
                       "' sit on the built-in Denso DH frames, not on the URDF robot '" +
                       robot.model.name + "'; use the scene's spheres (" + own + ")");
    }
    require_denso_frames(robot, kind);
    spheres = kind == SphereModel::kPaper ? paper_spheres(robot.model)
                                          : covering_spheres(robot.model, denso_link_capsules());
  } else if (kind == robot.sphere_model && !robot.spheres.spheres.empty()) {
    spheres = robot.spheres;
  } else {
    throw InputError("robot spheres: expected paper, covering or the scene's own (" + own +
                     "), got '" + name + "'");
  }
  validate_robot_spheres(spheres, robot.model);
  return spheres;
}

}  // namespace sphereguard
