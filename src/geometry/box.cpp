#include "sphereguard/geometry/box.hpp"

#include <cmath>

#include <Eigen/LU>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

void validate_box(const Box& box) {
  const std::string where = "box '" + box.name + "'";
  for (int k = 0; k < 3; ++k) {
    require_finite(box.center[k], where + " center");
    require_positive(box.half_extents[k], where + " half_extents");
    for (int j = 0; j < 3; ++j) require_finite(box.rotation(k, j), where + " rotation");
  }
  const double orthogonality = (box.rotation.transpose() * box.rotation - Mat3::Identity()).norm();
  if (orthogonality > 1e-6 || box.rotation.determinant() < 0.0) {
    throw InputError(where + " rotation: expected a proper rotation matrix (R^T R = I, det = +1)");
  }
}

}  // namespace sphereguard
