#include "sphereguard/spheres/compact_centres.hpp"

#include <algorithm>
#include <cmath>

namespace sphereguard {

namespace {

constexpr float kUnits = 65535.0f;  // offsets span [0, 65535] units of scale
// The smallest scale relative to the block's largest |coordinate|: keeps the float rounding of
// the decoding below a quarter unit, so that the error stays a small multiple of the scale.
constexpr float kMinRelativeScale = 0x1p-21f;

}  // namespace

CompactCentres::CompactCentres(const SphereSet& spheres) {
  const std::size_t n = spheres.size();
  blocks_.resize(n / 8 + (n % 8 != 0));
  const float* axes[3] = {spheres.x(), spheres.y(), spheres.z()};
  double kappa = 0.0;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    CompactBlock& block = blocks_[b];
    block.scale = -1.0f;
    std::fill(&block.q[0][0], &block.q[0][0] + 24, std::uint16_t{0});
    std::fill(block.corner, block.corner + 3, 0.0f);
    if (8 * b + 8 > n) continue;  // the short last block reads floats
    float lo[3], hi[3], big = 0.0f;
    bool ok = true;
    for (int a = 0; a < 3; ++a) {
      lo[a] = *std::min_element(axes[a] + 8 * b, axes[a] + 8 * b + 8);
      hi[a] = *std::max_element(axes[a] + 8 * b, axes[a] + 8 * b + 8);
      ok = ok && std::isfinite(lo[a]) && std::isfinite(hi[a]) &&
           std::max(-lo[a], hi[a]) < SphereSet::kBuried * 0.5f;
      big = std::max(big, std::max(std::abs(lo[a]), std::abs(hi[a])));
    }
    if (!ok) continue;
    float extent = 0.0f;
    for (int a = 0; a < 3; ++a) extent = std::max(extent, hi[a] - lo[a]);
    const float scale =
        std::max({extent / kUnits * (1.0f + 1e-6f), big * kMinRelativeScale, 1e-30f});
    double worst = 0.0;  // the block's largest decoding error (m)
    for (int l = 0; l < 8; ++l) {
      double e_plain = 0.0, e_fused = 0.0;
      for (int a = 0; a < 3; ++a) {
        const float x = axes[a][8 * b + static_cast<std::size_t>(l)];
        const float units = std::clamp(std::nearbyint((x - lo[a]) / scale), 0.0f, kUnits);
        block.q[a][l] = static_cast<std::uint16_t>(units);
        const float plain = lo[a] + units * scale;  // baseline x86-64: never contracted
        const float fused = std::fma(units, scale, lo[a]);
        e_plain += std::pow(static_cast<double>(plain) - x, 2);
        e_fused += std::pow(static_cast<double>(fused) - x, 2);
      }
      worst = std::max({worst, std::sqrt(e_plain), std::sqrt(e_fused)});
    }
    for (int a = 0; a < 3; ++a) block.corner[a] = lo[a];
    block.scale = scale;
    kappa = std::max(kappa, worst / scale);
  }
  // Rounded up: kappa * scale, in float, must not fall below any lane's error.
  kappa_ = static_cast<float>(kappa * (1.0 + 1e-3) + 1e-3);
}

}  // namespace sphereguard
