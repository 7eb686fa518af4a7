#pragma once
// Lower bound over a triangle or segment piece from concave per-centre bounds (docs/safety.md,
// "From points to features"): a concave function lies above its chord, so over the piece each one
// is at least the affine interpolation of its corner values; for any weights lambda >= 0 summing
// to 1, the maximum of the functions is at least their lambda-weighted mean, an affine function
// whose minimum over the piece is at a corner. The bound is therefore valid for every lambda;
// the candidates below are the vertices where the best one lies (the value of the small matrix
// game), which converges quadratically in the piece size where several centres meet.
#include <algorithm>
#include <cmath>
#include <limits>

namespace sphereguard::internal {

/// min over corners k of sum_j w[j] f[j][k] / sum_j w[j]: the bound for weights w >= 0 (m).
template <int N>
double weighted_corner_min(const double (&f)[N][N], int count, const double* w) {
  double sum = 0.0;
  for (int j = 0; j < count; ++j) sum += w[j];
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < N; ++k) {
    double v = 0.0;
    for (int j = 0; j < count; ++j) v += w[j] * f[j][k];
    best = std::min(best, v / sum);
  }
  return best;
}

/// Best bound over the candidate weights for `count` (<= N) functions given by their values
/// f[j][k] at the N corners (N = 2: a segment, 3: a triangle) (m); `w_out` gets the weights.
template <int N>
double chord_game_bound(const double (&f)[N][N], int count, double (&w_out)[N]) {
  double best = -std::numeric_limits<double>::infinity();
  auto consider = [&](const double(&w)[N]) {
    for (int j = 0; j < count; ++j) {
      if (!(w[j] >= 0.0)) return;  // outside the simplex (or NaN): not a candidate
    }
    const double v = weighted_corner_min<N>(f, count, w);
    if (v > best) {
      best = v;
      for (int j = 0; j < N; ++j) w_out[j] = w[j];
    }
  };
  // Pure weights: each function's own minimum over the piece.
  for (int i = 0; i < count; ++i) {
    double w[N] = {};
    w[i] = 1.0;
    consider(w);
  }
  // Pairs: where the lines of two corners cross along the edge of the simplex.
  for (int i = 0; i < count; ++i) {
    for (int j = i + 1; j < count; ++j) {
      for (int k = 0; k < N; ++k) {
        for (int l = k + 1; l < N; ++l) {
          // lambda f_i + (1 - lambda) f_j equal at corners k and l.
          const double den = (f[i][k] - f[j][k]) - (f[i][l] - f[j][l]);
          if (den == 0.0) continue;
          const double lambda = (f[j][l] - f[j][k]) / den;
          if (!(lambda > 0.0 && lambda < 1.0)) continue;
          double w[N] = {};
          w[i] = lambda;
          w[j] = 1.0 - lambda;
          consider(w);
        }
      }
    }
  }
  if constexpr (N == 3) {
    if (count == 3) {
      // All three corners equal: sum_j w_j (f_j[0] - f_j[1]) = sum_j w_j (f_j[0] - f_j[2]) = 0.
      double a[3], b[3];
      for (int j = 0; j < 3; ++j) a[j] = f[j][0] - f[j][1], b[j] = f[j][0] - f[j][2];
      // w is the cross product of a and b (scaled to sum 1 by the bound itself).
      double w[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]};
      if (w[0] + w[1] + w[2] < 0.0) {
        for (double& x : w) x = -x;
      }
      if (w[0] + w[1] + w[2] > 0.0) consider(w);
    }
  }
  return best;
}

}  // namespace sphereguard::internal
