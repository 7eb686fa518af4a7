#pragma once
// A scene's robot: which kind of kinematic model, which sphere model, the spheres of the
// file-based models, link names, collision geometry and the first warm start (docs/formats.md).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/kinematics/robot_model.hpp"
#include "sphereguard/robot/link_frames.hpp"
#include "sphereguard/robot/link_geometry.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {

/// Where a robot's kinematic model comes from (a scene's robot.model).
enum class RobotModelKind {
  kDensoVm6083,  ///< "denso_vm6083": the built-in Denso VM-6083 DH table
  kDh,           ///< "dh": a DH table given in the scene
  kUrdf,         ///< "urdf": a URDF chain
};

/// A robot's collision-sphere model (a scene's robot.spheres, the CLI's --spheres and
/// --robot-spheres). See docs/formats.md.
enum class SphereModel {
  kPaper,     ///< "paper": the paper's five spheres on the Denso DH frames (paper_spheres)
  kCovering,  ///< "covering": spheres covering the Denso's link capsules (covering_spheres)
  kUrdf,      ///< "urdf": a spherized URDF's <sphere> collision elements
  kGenerate,  ///< "generate": spheres generated to cover the URDF's collision geometry
  kList,      ///< "list": spheres listed in the scene
  kCurobo,    ///< "curobo": spheres from a cuRobo-style collision_spheres file
};

/// "denso_vm6083", "dh" or "urdf" (the scene file's spelling).
const char* to_string(RobotModelKind kind);

/// "paper", "covering", "urdf", "generate", "list" or "curobo" (the scene file's spelling).
const char* to_string(SphereModel model);

/// The kind spelt `text`; InputError "<field>: expected 'denso_vm6083', 'dh' or 'urdf', got '..'"
/// (without "<field>: " when field is empty, for callers that name the location themselves).
RobotModelKind parse_robot_model_kind(const std::string& text, const std::string& field);

/// The sphere model spelt `text`; InputError "<field>: expected 'paper', 'covering', 'urdf',
/// 'generate', 'list' or 'curobo', got '..'" (without "<field>: " when field is empty).
SphereModel parse_sphere_model(const std::string& text, const std::string& field);

/// The robot of a scene: kinematic model, which sphere model, and the first warm start.
struct RobotConfig {
  RobotModel model = denso_vm6083();
  RobotModelKind model_kind = RobotModelKind::kDensoVm6083;
  /// kPaper and kCovering are made from the Denso DH frames when needed (robot_spheres_for); the
  /// others are made when the robot is read, into `spheres` (robot/sphere_models.hpp).
  SphereModel sphere_model = SphereModel::kPaper;
  RobotSpheres spheres;                ///< the spheres of the file-based sphere models
  LinkFrames frames;                   ///< link names ("base", "link1".. for DH models)
  std::vector<LinkGeometry> geometry;  ///< the URDF's collision geometry (model urdf)
  std::filesystem::path urdf_file;     ///< the URDF (model urdf): its meshes are relative to it
  std::vector<std::string> notes;      ///< warnings and coverage lines for the user
  Eigen::VectorXd start;               ///< warm start of the first waypoint (rad); empty = zeros
  /// Home (stow) configuration within the joint limits (rad); empty = none. The bridge job plans
  /// home -> first waypoint and last waypoint -> home when it is given.
  Eigen::VectorXd home;
  /// Per-joint speed limits (rad/s, > 0); empty = the model's default (io/scene_file.hpp,
  /// robot_dynamics_limits).
  Eigen::VectorXd velocity_limits;
  /// Per-joint acceleration limits (rad/s^2, > 0); empty = the model's default.
  Eigen::VectorXd acceleration_limits;
};

}  // namespace sphereguard
