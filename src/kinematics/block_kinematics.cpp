#include "kinematics/block_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "simd/float8.hpp"

namespace sphereguard::internal {

namespace {

constexpr double kU = 0x1p-24;  // float unit roundoff
/// |sin| and |cos| errors of sincos_poly with r rounded to float (checked by the tests).
constexpr double kSinCosError = 4.0 * kU;

FloatFrame float_frame(const Eigen::Isometry3d& X) {
  FloatFrame f{};
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) f[3 * c + r] = static_cast<float>(X.linear()(r, c));
  }
  for (int r = 0; r < 3; ++r) f[9 + r] = static_cast<float>(X.translation()[r]);
  return f;
}

// The float arithmetic of one lane: frames as 12 floats, as in the kernel.
struct LaneFrame {
  float m[12];
};

// M = J Rz(theta): columns x, y turn, z and the origin stay.
LaneFrame rotate(const LaneFrame& J, float s, float c) {
  LaneFrame M = J;
  for (int r = 0; r < 3; ++r) {
    M.m[r] = c * J.m[r] + s * J.m[3 + r];
    M.m[3 + r] = c * J.m[3 + r] - s * J.m[r];
  }
  return M;
}

// p = M v (a point given in M's frame).
void place(const LaneFrame& M, const float* v, float* p) {
  for (int r = 0; r < 3; ++r)
    p[r] = M.m[9 + r] + M.m[r] * v[0] + M.m[3 + r] * v[1] + M.m[6 + r] * v[2];
}

// M C (C a constant frame).
LaneFrame compose(const LaneFrame& M, const FloatFrame& C) {
  LaneFrame out;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) {
      out.m[3 * c + r] = M.m[r] * C[3 * c] + M.m[3 + r] * C[3 * c + 1] + M.m[6 + r] * C[3 * c + 2];
    }
  }
  for (int r = 0; r < 3; ++r) out.m[9 + r] += M.m[9 + r];
  return out;
}

}  // namespace

BlockChain make_block_chain(const RobotModel& model, std::span<const int> links,
                            std::span<const Vec3> points_L) {
  BlockChain chain;
  const int n = model.num_joints();
  chain.joints = n;
  chain.slots = links.size();
  chain.X_WJ0 = model.X_WB * model.joints[0].X_PJ;
  for (int k = 0; k < n; ++k) {
    const Joint& joint = model.joints[static_cast<std::size_t>(k)];
    chain.offset.push_back(joint.offset);
    if (k + 1 < n) {
      const Eigen::Isometry3d step =
          joint.X_JL * model.joints[static_cast<std::size_t>(k) + 1].X_PJ;
      chain.step.push_back(float_frame(step));
      chain.step_length.push_back(step.translation().norm());
    }
  }
  chain.point_first.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int k = 0; k < n; ++k) {
    chain.point_first[static_cast<std::size_t>(k)] =
        static_cast<std::uint32_t>(chain.point_slot.size());
    const Eigen::Isometry3d& X_JL = model.joints[static_cast<std::size_t>(k)].X_JL;
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (links[i] != k + 1) continue;
      const Vec3 v = X_JL * points_L[i];
      for (int r = 0; r < 3; ++r) chain.point_v.push_back(static_cast<float>(v[r]));
      chain.point_length.push_back(v.norm());
      chain.point_slot.push_back(static_cast<std::uint32_t>(i));
    }
  }
  chain.point_first[static_cast<std::size_t>(n)] =
      static_cast<std::uint32_t>(chain.point_slot.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i] != 0) continue;
    chain.base_points_W.push_back(model.X_WB * points_L[i]);
    chain.base_slot.push_back(static_cast<std::uint32_t>(i));
  }
  return chain;
}

// The error bound, to first order in u with a factor 2 on top. Rotation error e (spectral norm of
// computed - exact) and position error eps of the current frame, |origin| <= P:
//  - J_0 rounded: e = sqrt(3) u, eps = sqrt(3) u |t_0|;
//  - Rz: sin/cos off by kSinCosError each (sqrt(2) of it in norm), the 6 turned entries c a - s b
//    with 3 roundings each (3 u sqrt(6) in norm);
//  - a point p = o + M v: e |v| + sqrt(3) u |v| (rounded v) + 6 roundings of 3 coordinates of size
//    <= P + sqrt(3) |v| (6 u sqrt(3) (P + sqrt(3) |v|));
//  - the step M C: e + sqrt(3) u (rounded C) + 3 products and 2 sums per entry (4 u * 3 in norm);
//    its origin as a point.
PlacedChain place_chain(const BlockChain& chain, const Vec3& origin_W) {
  PlacedChain placed;
  placed.origin_W = origin_W;
  Eigen::Isometry3d J0 = chain.X_WJ0;
  J0.translation() -= origin_W;
  placed.J0 = float_frame(J0);
  for (const Vec3& p : chain.base_points_W) {
    for (int r = 0; r < 3; ++r)
      placed.base_points.push_back(static_cast<float>(p[r] - origin_W[r]));
  }
  placed.error_bound.assign(chain.slots, 0.0);
  const double sqrt3 = std::sqrt(3.0);
  auto position_error = [&](double e, double P, double length) {
    return e * length + sqrt3 * kU * length + 6.0 * kU * sqrt3 * (P + sqrt3 * length);
  };
  for (std::size_t i = 0; i < chain.base_slot.size(); ++i) {
    const double size = (chain.base_points_W[i] - origin_W).norm();
    placed.error_bound[chain.base_slot[i]] = 2.0 * sqrt3 * kU * size;
  }
  double P = J0.translation().norm();
  double e = sqrt3 * kU, eps = sqrt3 * kU * P;
  for (int k = 0; k < chain.joints; ++k) {
    const double e_M = e + std::sqrt(2.0) * kSinCosError + 3.0 * kU * std::sqrt(6.0);
    for (std::uint32_t p = chain.point_first[static_cast<std::size_t>(k)];
         p < chain.point_first[static_cast<std::size_t>(k) + 1]; ++p) {
      const double length = chain.point_length[p];
      placed.error_bound[chain.point_slot[p]] = 2.0 * (eps + position_error(e_M, P, length));
    }
    if (k + 1 == chain.joints) break;
    const double length = chain.step_length[static_cast<std::size_t>(k)];
    eps += position_error(e_M, P, length);
    P += length;
    e = e_M + sqrt3 * kU + 12.0 * kU;
  }
  return placed;
}

void block_angles(const BlockChain& chain, const double* q, std::size_t count, float* r, float* a,
                  float* b) {
  const auto n = static_cast<std::size_t>(chain.joints);
  double theta[kBlockLanes];
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t lane = 0; lane < kBlockLanes; ++lane)
      theta[lane] = q[std::min(lane, count - 1) * n + j] + chain.offset[j];
    // The scalar form of the reduction (this file is compiled for baseline x86-64).
    simd::quarter_turns(theta, r + j * kBlockLanes, a + j * kBlockLanes, b + j * kBlockLanes);
  }
}

void points_reference(const BlockChain& chain, const PlacedChain& placed, const double* q,
                      float* out) {
  std::vector<float> r(static_cast<std::size_t>(chain.joints) * kBlockLanes), a(r.size()),
      b(r.size());
  block_angles(chain, q, 1, r.data(), a.data(), b.data());
  for (std::size_t i = 0; i < chain.base_slot.size(); ++i) {
    for (int k = 0; k < 3; ++k) out[chain.base_slot[i] * 3 + k] = placed.base_points[3 * i + k];
  }
  LaneFrame J;
  std::copy(placed.J0.begin(), placed.J0.end(), J.m);
  for (int k = 0; k < chain.joints; ++k) {
    const std::size_t slot = static_cast<std::size_t>(k) * kBlockLanes;
    float sr, cr;
    sincos_poly(r[slot], sr, cr);
    const float s = a[slot] * sr + b[slot] * cr, c = a[slot] * cr - b[slot] * sr;
    const LaneFrame M = rotate(J, s, c);
    for (std::uint32_t p = chain.point_first[static_cast<std::size_t>(k)];
         p < chain.point_first[static_cast<std::size_t>(k) + 1]; ++p) {
      place(M, &chain.point_v[3 * p], out + 3 * chain.point_slot[p]);
    }
    if (k + 1 < chain.joints) J = compose(M, chain.step[static_cast<std::size_t>(k)]);
  }
}

}  // namespace sphereguard::internal
