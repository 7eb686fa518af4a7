#pragma once
// A scanned part of the structure: measured surface points in the world frame.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// Points measured on the real surface by a scanner, with what the scanner promises. Points are
/// float offsets p_C from origin_W (the cloud frame C, a pure translation of W: p_W = origin_W +
/// p_C), so that a cloud far from the world origin keeps its float precision. The assumptions
/// behind spheres made from it are in docs/safety.md section 8.
struct PointCloudSolid {
  std::string name;                     ///< Label used in outputs and certificates.
  std::string source;                   ///< File it was read from (for messages); may be empty.
  Vec3 origin_W = Vec3::Zero();         ///< Translation of the cloud frame C in W (m, finite).
  std::vector<Eigen::Vector3f> points;  ///< p_C = p_W - origin_W of each measured point (m).
  std::vector<Eigen::Vector3f>
      normals;                 ///< Empty or one per point (unit, W = C axes; 0 = unknown).
  double noise = 0.0;          ///< Sensor noise sigma, 1-sigma distance error of a point (m).
  double sampling_gap = 0.0;   ///< eps: surface-to-sample gap assumed (m); 0 = estimate from data.
  double cad_tolerance = 0.0;  ///< Points within this of the CAD solid are the CAD's (m); 0 = auto.
  Vec3 viewpoint_W = Vec3::Zero();  ///< Sensor origin in W (m): estimated normals face it.
  double prior_rounding =
      0.0;  ///< Bound on rounding in `points` before their last float store (m).
};

}  // namespace sphereguard
