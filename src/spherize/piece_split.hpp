#pragma once
// How the mesh certificate's branch and bound cuts a triangle piece (docs/safety.md, "From points
// to features"): into pieces that cover it, well shaped even where the mesh triangle is a sliver.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sphereguard/core/types.hpp"

namespace sphereguard::internal {

/// A piece whose longest edge exceeds this many times its height is a sliver.
constexpr double kSliverRatio = 4.0;
/// A sliver is cut across into at most this many strips at a time (more made a 100 m face's
/// certificate slower: the pieces away from the lattice holes are accepted while still long).
constexpr int kMaxStrips = 8;

/// Splits a triangle piece (corners in W, m), calling emit(child) for each of the triangles that
/// tile it. A well-shaped one is bisected on its longest edge. A sliver (half of a 100 m by
/// 0.3 m face) would stay a sliver under bisection, and need hundreds of times more pieces to
/// reach the spacing's size: it is cut at the foot of its height into two right triangles, and a
/// right-angled or needle-like one into strips across its length (points at equal fractions along
/// its two long edges, each strip two triangles).
template <class Emit>
void split_triangle(const Vec3 (&t)[3], Emit&& emit) {
  int k = 0;  // the edge t[k] -> t[k + 1] is the longest
  double longest = -1.0;
  for (int e = 0; e < 3; ++e) {
    const double l = (t[(e + 1) % 3] - t[e]).squaredNorm();
    if (l > longest) longest = l, k = e;
  }
  const Vec3& p = t[k];
  const Vec3& q = t[(k + 1) % 3];
  const Vec3& r = t[(k + 2) % 3];
  const Vec3 pq = q - p;
  const double f = longest > 0.0 ? (r - p).dot(pq) / longest : 0.5;  // the foot: p + f pq
  const Vec3 foot = p + f * pq;
  const double length = std::sqrt(longest), height = (r - foot).norm();
  if (!(length > kSliverRatio * height)) {
    const Vec3 m = 0.5 * (p + q);
    const Vec3 c0[3] = {p, m, r}, c1[3] = {m, q, r};
    emit(c0), emit(c1);
    return;
  }
  if (std::min(f, 1.0 - f) * length > height) {
    // Both sides of the foot are long: two right triangles.
    const Vec3 c0[3] = {p, foot, r}, c1[3] = {foot, q, r};
    emit(c0), emit(c1);
    return;
  }
  // A needle: apex c opposite its shortest edge a b; strips at fractions i / n from the apex.
  int s = 0;  // the edge t[s] -> t[s + 1] is the shortest
  double shortest = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const double l = (t[(e + 1) % 3] - t[e]).squaredNorm();
    if (l < shortest) shortest = l, s = e;
  }
  const Vec3& ea = t[s];
  const Vec3& eb = t[(s + 1) % 3];
  const Vec3& apex = t[(s + 2) % 3];
  const double ratio = length / std::max(std::sqrt(shortest), height);
  const int n = std::clamp(static_cast<int>(std::ceil(ratio)), 2, kMaxStrips);
  Vec3 prev_a = apex, prev_b = apex;
  for (int i = 1; i <= n; ++i) {
    const double w = static_cast<double>(i) / n;
    const Vec3 na = i == n ? ea : apex + w * (ea - apex);
    const Vec3 nb = i == n ? eb : apex + w * (eb - apex);
    if (i == 1) {
      const Vec3 c0[3] = {apex, na, nb};
      emit(c0);
    } else {
      const Vec3 c0[3] = {prev_a, na, nb}, c1[3] = {prev_a, nb, prev_b};
      emit(c0), emit(c1);
    }
    prev_a = na, prev_b = nb;
  }
}

}  // namespace sphereguard::internal
