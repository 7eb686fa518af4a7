#include "sphereguard/geometry/box.hpp"

#include <cmath>

#include <Eigen/LU>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard {

void validate_box(const Box& box) {
  const std::string where = "box '" + box.name + "'";
  require_world_point(box.center, where + " center");
  for (int k = 0; k < 3; ++k) {
    require_positive(box.half_extents[k], where + " half_extents");
    require_extent(2.0 * box.half_extents[k], where + " size (2 half_extents)");
    for (int j = 0; j < 3; ++j) require_finite(box.rotation(k, j), where + " rotation");
  }
  const double orthogonality = (box.rotation.transpose() * box.rotation - Mat3::Identity()).norm();
  if (orthogonality > 1e-6 || box.rotation.determinant() < 0.0) {
    throw InputError(where + " rotation: expected a proper rotation matrix (R^T R = I, det = +1)");
  }
}

double signed_distance(const Box& box, const Vec3& p_W) {
  const Vec3 q = (box.rotation.transpose() * (p_W - box.center)).cwiseAbs() - box.half_extents;
  const double outside = q.cwiseMax(0.0).norm();
  return outside > 0.0 ? outside : q.maxCoeff();
}

}  // namespace sphereguard
