#pragma once
// A robot arm from a URDF file (urdfdom): the chain of joints from a base link to a tip link, the
// names of its links, and the links' collision geometry. See docs/robot.md ("Robots from URDF").
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sphereguard/core/types.hpp"
#include "sphereguard/kinematics/robot_model.hpp"
#include "sphereguard/robot/link_frames.hpp"
#include "sphereguard/robot/link_geometry.hpp"

namespace sphereguard {

/// A URDF arm: the chain, its link names and all collision geometry.
struct UrdfRobot {
  /// Joints base_link..tip_link (fixed joints folded in), X_WB = I, the default tool (tip at the
  /// tip link's origin, along its z). Link frame k = the child link of movable joint k, except
  /// that link n is the tip link itself.
  RobotModel model;
  LinkFrames frames;                     ///< chain names and fixed-attached links
  std::vector<LinkGeometry> collisions;  ///< every link's collision elements, in file order
  std::vector<std::string> warnings;     ///< what urdfdom warned about
  std::string source;                    ///< the file (or name) it came from
};

/// Parses URDF text (`source` names it in errors) and takes the chain from base_link down to
/// tip_link. Revolute joints keep their limits, continuous joints get [-2 pi, 2 pi], fixed joints
/// are folded into their neighbours. InputError ("<source>:<line>:<col>: ...") for bad XML, what
/// urdfdom rejects (missing links, loops, several roots, malformed numbers), a base or tip link
/// that does not exist, a tip that is not below the base, no movable joint between them, a
/// prismatic, floating, planar or mimic joint in the chain, a zero axis or bad limits.
UrdfRobot parse_urdf_robot(const std::string& text, const std::string& source,
                           const std::string& base_link, const std::string& tip_link);

/// Reads a URDF file and calls parse_urdf_robot; InputError if it cannot be read.
UrdfRobot load_urdf_robot(const std::filesystem::path& path, const std::string& base_link,
                          const std::string& tip_link);

}  // namespace sphereguard
