#pragma once
// The robot's collision model: spheres rigidly attached to the links of a RobotModel. Centres are
// stored in their link frame L (link 0 = base frame B, link k = frame after joint k, as in
// KinematicsData::X_WL) and mapped to W after forward_kinematics. Metres.
#include <string>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard {

/// One collision sphere on a link.
struct RobotSphere {
  std::string name;
  int link = 0;                  ///< 0 = base frame, k = frame after joint k
  Vec3 center_L = Vec3::Zero();  ///< centre in the link frame (m)
  double radius = 0.0;           ///< m, > 0
};

/// The robot's spheres, in the order of their clearances d1, d2, ... (docs/design.md section 4).
struct RobotSpheres {
  std::vector<RobotSphere> spheres;

  /// The smallest radius (m): the r of the spacing rule. +infinity when there are no spheres.
  double min_radius() const;
};

/// InputError unless every sphere has a link in [0, n], a finite centre and a finite radius > 0.
void validate_robot_spheres(const RobotSpheres& spheres, const RobotModel& model);

/// "" when every sphere has radius >= certified_radius (m), else the refusal for the smallest one:
/// "UNSAFE: robot sphere 'nozzle' radius 0.03 m < certified robot radius 0.044 m" (a certificate
/// for r proves nothing about smaller spheres, docs/safety.md section 2). certified_radius 0
/// (no certificate attached) accepts every sphere.
std::string uncertified_robot_sphere(const RobotSpheres& spheres, double certified_radius);

/// p_W[i] = data.X_WL[link_i] * center_L_i (m, W), after forward_kinematics. Resizes p_W (no
/// allocation once its capacity suffices). InputError if a sphere's link has no frame in data.
void sphere_centres(const RobotSpheres& spheres, const KinematicsData& data,
                    std::vector<Vec3>& p_W);

/// The paper's five spheres on the Denso (denso_vm6083), in the paper's order d1..d5 (radii m):
///   shoulder 0.20, elbow 0.18, forearm 0.10, nozzle 0.044, wrist 0.11.
/// The paper gives only the radii; the placement is ours, from the DH geometry (docs/robot.md):
///   shoulder: link 1 origin = on the J2 axis, the centre of the shoulder housing;
///   elbow:    link 2 origin = on the J3 axis, the centre of the elbow housing;
///   forearm:  link 3, (0, 0, d4 / 2) = half-way from the forearm root to the wrist centre;
///   nozzle:   link 6 (flange), on the nozzle axis 0.040 m back from the tip, so the tip (the
///             point measured as d7) lies 4 mm inside the 0.044 m sphere: the nozzle body is the
///             collision body, and while it has positive clearance the tip cannot touch anything;
///   wrist:    link 5 origin = the wrist centre (J4, J5, J6 axes meet there); the flange, 0.09 m
///             away, is inside its 0.11 m.
/// Derived from `denso`'s joints and tool, so another base pose or tool moves the spheres along.
/// InputError unless the model is valid and has 6 joints.
RobotSpheres paper_spheres(const RobotModel& denso);

/// A capsule on a link: the points within `radius` of the segment a_L-b_L (m, link frame).
struct LinkCapsule {
  std::string name;
  int link = 0;
  Vec3 a_L = Vec3::Zero();
  Vec3 b_L = Vec3::Zero();
  double radius = 0.0;  ///< capsule radius rc (m), > 0
};

/// How covering_spheres sizes its spheres.
struct CoveringOptions {
  /// Sphere radius rho = capsule radius + margin (m, > 0): the most the spheres bulge beyond the
  /// capsule. Smaller margins need more spheres (spacing 2 sqrt(rho^2 - rc^2)).
  double margin = 0.01;
  /// Lower bound on rho (m, >= 0), e.g. 0.044 to keep the paper's smallest robot radius r (the
  /// environment spacing grows with r: docs/safety.md section 1).
  double min_radius = 0.0;
};

/// Spheres whose union contains every capsule: per capsule, equal spheres of radius rho > rc
/// centred on the segment, one at each end and equally spaced at h <= 2 sqrt(rho^2 - rc^2) (a point
/// within rc of the segment is then within sqrt(h^2 / 4 + rc^2) <= rho of a centre). Names are
/// "<capsule>_<k>", in capsule order. InputError for a bad capsule (link outside [0, n], non-finite
/// point, radius <= 0) or bad options.
RobotSpheres covering_spheres(const RobotModel& model, const std::vector<LinkCapsule>& capsules,
                              const CoveringOptions& options = {});

/// Estimated link capsules of the Denso VM-6083 (denso_vm6083 with its default tool), from the DH
/// geometry and the arm's approximate outer dimensions (radii in docs/robot.md, not a datasheet):
/// turret 0.10, shoulder 0.10, upper_arm 0.08, elbow 0.08, forearm 0.06, wrist 0.05, nozzle 0.02.
std::vector<LinkCapsule> denso_link_capsules();

}  // namespace sphereguard
