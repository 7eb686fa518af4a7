#pragma once
// Engine code: a box of the candidate grid builder's half-cell lattice (a cell or one of its 8
// sub-cells) with its dominators, as the builder's kernels take it (simd/kernels.hpp): plain
// floats, the same layout for every instruction set.

namespace sphereguard::internal {

/// Relative and absolute slack of the dominance tests: a sphere is dropped only when it is farther
/// than the dominator by clearly more than float rounding (keeps the lists supersets).
constexpr float kDominanceRelativeSlack = 1e-5f;
constexpr float kDominanceAbsoluteSlack = 1e-10f;

/// A box of lattice points (m, frame I): its 8 corners (corner c at bit a of c: the upper end
/// along axis a) and up to 9 dominating centres (the nearest centres of its corners and, for a
/// cell, of its middle; grid_cell_blocks finds a sub-cell's middle's itself).
struct GridBox {
  float corner_xyz[8][3];
  int dominators = 0;
  /// Per dominator and corner: its squared distance (m^2), slack included (read for a cell's box
  /// only: the tree walk's child-box test; a sub-cell's spheres are tested by the bound below).
  float limit2[9][8];
  /// For the sphere test, relative to the box's centre m: the half-size e (every corner is
  /// m + (+-e, +-e, +-e) to float rounding), each dominator c - m and |c - m|^2.
  float centre[3];
  float half;
  float dom[9][3];
  float dom2[9];
};

}  // namespace sphereguard::internal
