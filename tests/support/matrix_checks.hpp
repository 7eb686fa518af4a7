#pragma once
// Small matrix helpers for the tests' tolerance checks.
#include <Eigen/Core>

namespace sphereguard::testing {

/// Largest absolute entry of a matrix or vector expression (0 for an empty one is not defined).
template <typename Derived>
double max_abs(const Eigen::MatrixBase<Derived>& m) {
  return m.cwiseAbs().maxCoeff();
}

}  // namespace sphereguard::testing
