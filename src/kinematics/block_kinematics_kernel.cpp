// The SIMD kernels of block forward kinematics: eight configurations in the float lanes, and their
// angles' quarter-turn reduction. Use only simd/float8.hpp (no intrinsics); compiled once per
// instruction set (simd/kernels.hpp).
#include <algorithm>

#include "kinematics/block_kinematics.hpp"
#include "simd/float8.hpp"
#include "simd/kernels.hpp"

namespace sphereguard::internal::SPHEREGUARD_KERNELS_NS {

namespace {

using simd::Float8;

// A frame of eight configurations: rotation columns x, y, z and the origin, 3 lanes-vectors each.
struct Frame8 {
  Float8 m[12];
};

inline Float8 at(const float* values, std::size_t joint) {
  return simd::loadu(values + joint * kBlockLanes);
}

}  // namespace

void block_points(const BlockChain& chain, const PlacedChain& placed, const float* r,
                  const float* a, const float* b, float* out) {
  for (std::size_t i = 0; i < chain.base_slot.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      simd::storeu(out + (chain.base_slot[i] * 3 + static_cast<std::size_t>(k)) * kBlockLanes,
                   simd::broadcast(placed.base_points[3 * i + static_cast<std::size_t>(k)]));
    }
  }
  Frame8 J;
  for (int e = 0; e < 12; ++e) J.m[e] = simd::broadcast(placed.J0[static_cast<std::size_t>(e)]);
  const Float8 s3 = simd::broadcast(-1.6666654611e-1f), s5 = simd::broadcast(8.3321608736e-3f),
               s7 = simd::broadcast(-1.9515295891e-4f), c4 = simd::broadcast(4.166664568298827e-2f),
               c6 = simd::broadcast(-1.388731625493765e-3f),
               c8 = simd::broadcast(2.443315711809948e-5f), half = simd::broadcast(0.5f),
               one = simd::broadcast(1.0f);
  const auto joints = static_cast<std::size_t>(chain.joints);
  for (std::size_t k = 0; k < joints; ++k) {
    // sin and cos of theta: the polynomials of sincos_poly, then the quadrant.
    const Float8 rr = at(r, k), z = rr * rr;
    const Float8 sr = simd::fmadd(rr * z, simd::fmadd(z, simd::fmadd(z, s7, s5), s3), rr);
    const Float8 cr =
        simd::fmadd(z * z, simd::fmadd(z, simd::fmadd(z, c8, c6), c4), one - half * z);
    const Float8 ak = at(a, k), bk = at(b, k);
    const Float8 s = simd::fmadd(ak, sr, bk * cr), c = simd::fmadd(ak, cr, simd::zero() - bk * sr);
    // M = J Rz(theta).
    Frame8 M = J;
    for (int row = 0; row < 3; ++row) {
      M.m[row] = simd::fmadd(c, J.m[row], s * J.m[3 + row]);
      M.m[3 + row] = simd::fmadd(c, J.m[3 + row], simd::zero() - s * J.m[row]);
    }
    // The points on link k + 1: o + M v.
    for (std::uint32_t p = chain.point_first[k]; p < chain.point_first[k + 1]; ++p) {
      const Float8 v0 = simd::broadcast(chain.point_v[3 * p]),
                   v1 = simd::broadcast(chain.point_v[3 * p + 1]),
                   v2 = simd::broadcast(chain.point_v[3 * p + 2]);
      float* o = out + chain.point_slot[p] * 3 * kBlockLanes;
      for (int row = 0; row < 3; ++row) {
        simd::storeu(
            o + row * kBlockLanes,
            simd::fmadd(M.m[6 + row], v2,
                        simd::fmadd(M.m[3 + row], v1, simd::fmadd(M.m[row], v0, M.m[9 + row]))));
      }
    }
    if (k + 1 == joints) break;
    // J = M step_k.
    const FloatFrame& C = chain.step[k];
    for (int col = 0; col < 4; ++col) {
      const Float8 x = simd::broadcast(C[3 * col]), y = simd::broadcast(C[3 * col + 1]),
                   w = simd::broadcast(C[3 * col + 2]);
      for (int row = 0; row < 3; ++row) {
        const Float8 start = col == 3 ? M.m[9 + row] : simd::zero();
        J.m[3 * col + row] = simd::fmadd(
            M.m[6 + row], w, simd::fmadd(M.m[3 + row], y, simd::fmadd(M.m[row], x, start)));
      }
    }
  }
}

void block_angles(const BlockChain& chain, const double* q, std::size_t count, float* r, float* a,
                  float* b) {
  const auto n = static_cast<std::size_t>(chain.joints);
  alignas(32) double theta[kBlockLanes];
  for (std::size_t j = 0; j < n; ++j) {
    // theta = q + offset per lane as the scalar form adds it; lanes past count repeat the last.
    for (std::size_t lane = 0; lane < kBlockLanes; ++lane)
      theta[lane] = q[std::min(lane, count - 1) * n + j] + chain.offset[j];
    simd::quarter_turns(theta, r + j * kBlockLanes, a + j * kBlockLanes, b + j * kBlockLanes);
  }
}

void axis_distances(const float* point, const float* axes, std::size_t joints,
                    float* out) noexcept {
  const Float8 px = simd::loadu(point), py = simd::loadu(point + kBlockLanes),
               pz = simd::loadu(point + 2 * kBlockLanes);
  for (std::size_t j = 0; j < joints; ++j) {
    const float* o = axes + j * 6 * kBlockLanes;
    const float* u = o + 3 * kBlockLanes;
    const Float8 ox = simd::loadu(o), oy = simd::loadu(o + kBlockLanes),
                 oz = simd::loadu(o + 2 * kBlockLanes);
    const Float8 dx = simd::loadu(u) - ox, dy = simd::loadu(u + kBlockLanes) - oy,
                 dz = simd::loadu(u + 2 * kBlockLanes) - oz;
    const Float8 rx = px - ox, ry = py - oy, rz = pz - oz;
    const Float8 x = dy * rz - dz * ry, y = dz * rx - dx * rz, z = dx * ry - dy * rx;
    simd::storeu(out + j * kBlockLanes, simd::sqrt(x * x + y * y + z * z));
  }
}

}  // namespace sphereguard::internal::SPHEREGUARD_KERNELS_NS
