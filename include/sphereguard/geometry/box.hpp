#pragma once
// An oriented box, the primitive every polyhedral structure is built from.
#include <string>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// Oriented box B in the world W: p_W = rotation * p_B + center, |p_B[k]| <= half_extents[k] (m).
struct Box {
  std::string name;                  ///< Label used in outputs and certificates.
  Vec3 center = Vec3::Zero();        ///< Box centre in W (m).
  Vec3 half_extents = Vec3::Zero();  ///< Half side lengths along the box axes (m).
  Mat3 rotation = Mat3::Identity();  ///< R_WB: box axes expressed in W (columns).
};

/// Throws InputError if the box has non-finite values, non-positive extents or a non-rotation
/// matrix, or breaks the coordinate rule (core/world_range.hpp: centre within +-1e7 m, sides up to
/// 10 km).
void validate_box(const Box& box);

/// Distance from p_W to the box's surface (m): positive outside, negative inside (exact).
double signed_distance(const Box& box, const Vec3& p_W);

}  // namespace sphereguard
