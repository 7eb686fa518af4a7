#pragma once
// Places a closed face lattice on a rectangle of the world and adds its centres.
#include <cstdint>
#include <vector>

#include "sphereguard/spherize/face_lattice.hpp"
#include "spherize/centre_merger.hpp"

namespace sphereguard::internal {

/// How faces get their lattice: a fixed in-row spacing, or (spacing 0) the fewest points whose
/// covering radius stays below `covering_target` (m).
struct LatticeChoice {
  Layout layout = Layout::kHex;
  double spacing = 0.0;          ///< m; 0 = fitted
  double covering_target = 0.0;  ///< m
};

/// Lattice over origin + a u + b v, a in [0, lu], b in [0, lv] (m); its centres go through the
/// merger (boundary ones shared) and `ids` receives their indices in the set.
inline FaceLattice place_lattice(CentreMerger& merger, const Vec3& origin, const Vec3& u,
                                 const Vec3& v, double lu, double lv, const LatticeChoice& choice,
                                 std::vector<std::uint32_t>& ids) {
  FaceLattice lattice = choice.spacing > 0.0
                            ? make_face_lattice(lu, lv, choice.layout, choice.spacing)
                            : fit_face_lattice(lu, lv, choice.layout, choice.covering_target);
  ids.resize(lattice.points.size());
  for (std::size_t i = 0; i < lattice.points.size(); ++i) {
    const Eigen::Vector2d& ab = lattice.points[i];
    const bool boundary = ab.x() == 0.0 || ab.x() == lu || ab.y() == 0.0 || ab.y() == lv;
    ids[i] = merger.add(origin + ab.x() * u + ab.y() * v, boundary);
  }
  return lattice;
}

}  // namespace sphereguard::internal
