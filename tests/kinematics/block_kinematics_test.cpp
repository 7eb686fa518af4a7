// Block forward kinematics (8 configurations in float lanes) against the double forward_kinematics
// on random DH and URDF-style chains of 1-8 joints with random points on every link: the SIMD
// kernel, its scalar reference and the error bound; the sin/cos of the angle reduction; and a
// perturbed model as the negative control.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "kinematics/block_kinematics.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "support/random_robot.hpp"

namespace sphereguard {
namespace {

using internal::kBlockLanes;

// Random points on the links of `model` (link 0 included), offsets up to 0.3 m.
struct LinkPoints {
  std::vector<int> links;
  std::vector<Vec3> points_L;
};

LinkPoints random_points(std::mt19937& rng, const RobotModel& model, int count) {
  const RobotSpheres spheres = testing::random_spheres(rng, model, count);
  LinkPoints out;
  for (const RobotSphere& s : spheres.spheres) {
    out.links.push_back(s.link);
    out.points_L.push_back(s.center_L);
  }
  return out;
}

// The points of configuration q in W by the double kinematics.
std::vector<Vec3> double_points(const RobotModel& model, const LinkPoints& points,
                                const double* q) {
  KinematicsData data = make_kinematics_data(model);
  forward_kinematics(model, Eigen::Map<const Eigen::VectorXd>(q, model.num_joints()), data);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < points.links.size(); ++i) {
    out.push_back(data.X_WL[static_cast<std::size_t>(points.links[i])] * points.points_L[i]);
  }
  return out;
}

// The SIMD kernel's points of `count` configurations (rows of q) in W: [config][point].
std::vector<std::vector<Vec3>> kernel_points(const internal::BlockChain& chain,
                                             const internal::PlacedChain& placed, const double* q,
                                             std::size_t count) {
  const std::size_t n = static_cast<std::size_t>(chain.joints);
  std::vector<float> r(n * kBlockLanes), a(r.size()), b(r.size());
  std::vector<float> out(chain.slots * 3 * kBlockLanes);
  internal::block_angles(chain, q, count, r.data(), a.data(), b.data());
  internal::kernels().block_points(chain, placed, r.data(), a.data(), b.data(), out.data());
  std::vector<std::vector<Vec3>> points(count);
  for (std::size_t lane = 0; lane < count; ++lane) {
    for (std::size_t i = 0; i < chain.slots; ++i) {
      Vec3 p;
      for (std::size_t k = 0; k < 3; ++k) p[k] = out[(i * 3 + k) * kBlockLanes + lane];
      points[lane].push_back(placed.origin_W + p);
    }
  }
  return points;
}

TEST(BlockKinematics, SinCosOfTheReducedAngleIsWithinItsBound) {
  std::mt19937 rng(1);
  RobotModel model = testing::random_robot(rng, 1, true, Vec3::Zero());
  model.joints[0].offset = 0.0;
  const internal::BlockChain chain = internal::make_block_chain(model, {}, {});
  std::uniform_real_distribution<double> theta(-40.0, 40.0);
  double worst = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    double q[kBlockLanes];
    for (double& v : q) v = trial < 4 ? trial * std::numbers::pi / 4 : theta(rng);
    float r[kBlockLanes], a[kBlockLanes], b[kBlockLanes];
    internal::block_angles(chain, q, kBlockLanes, r, a, b);
    for (int l = 0; l < kBlockLanes; ++l) {
      ASSERT_LE(std::abs(r[l]), std::numbers::pi / 4 + 1e-6);
      float sr, cr;
      internal::sincos_poly(r[l], sr, cr);
      const double s = a[l] * sr + b[l] * cr, c = a[l] * cr - b[l] * sr;
      worst = std::max({worst, std::abs(s - std::sin(q[l])), std::abs(c - std::cos(q[l]))});
    }
  }
  EXPECT_LE(worst, 4.0 * 0x1p-24);  // kSinCosError of the error bound
  EXPECT_GT(worst, 0.0);            // floats, not doubles: the check can fail
}

// Random chains, DH and URDF, 1..8 joints, 0..40 points, bases up to 2 km from W: every point of
// the kernel and of the scalar reference within 1e-5 m of the double kinematics and within its
// own error bound; the kernel within 1e-6 m of its reference.
TEST(BlockKinematics, MatchesDoubleKinematicsOnRandomChains) {
  std::mt19937 rng(2);
  double worst = 0.0, worst_ratio = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const int joints = 1 + trial % 8;
    const bool dh = trial % 2 == 0;
    const double far = trial % 5 == 0 ? 2000.0 : 2.0;
    std::uniform_real_distribution<double> base(-far, far);
    const RobotModel model =
        testing::random_robot(rng, joints, dh, Vec3(base(rng), base(rng), base(rng)));
    const LinkPoints points = random_points(rng, model, trial % 41);
    const internal::BlockChain chain =
        internal::make_block_chain(model, points.links, points.points_L);
    // Output frame at joint 1 (as batch_sphere_centres places it) or near it.
    const internal::PlacedChain placed =
        internal::place_chain(chain, chain.X_WJ0.translation() + Vec3(0.3, -0.2, 0.1));
    const std::size_t count = 1 + static_cast<std::size_t>(trial) % kBlockLanes;
    const std::vector<double> q = testing::random_rows(rng, joints, count, 7.0);
    const auto simd = kernel_points(chain, placed, q.data(), count);
    for (std::size_t c = 0; c < count; ++c) {
      const double* qc = q.data() + c * static_cast<std::size_t>(joints);
      const std::vector<Vec3> expected = double_points(model, points, qc);
      std::vector<float> reference(chain.slots * 3);
      internal::points_reference(chain, placed, qc, reference.data());
      for (std::size_t i = 0; i < chain.slots; ++i) {
        const Vec3 ref =
            placed.origin_W + Vec3(reference[3 * i], reference[3 * i + 1], reference[3 * i + 2]);
        const double error = (simd[c][i] - expected[i]).norm();
        const double ref_error = (ref - expected[i]).norm();
        ASSERT_LE(error, 1e-5) << "trial " << trial << " point " << i;
        ASSERT_LE(ref_error, 1e-5) << "trial " << trial << " point " << i;
        ASSERT_LE(error, placed.error_bound[i]) << "trial " << trial << " point " << i;
        ASSERT_LE(ref_error, placed.error_bound[i]) << "trial " << trial << " point " << i;
        ASSERT_LE((simd[c][i] - ref).norm(), 1e-6);
        worst = std::max(worst, error);
        worst_ratio = std::max(worst_ratio, error / placed.error_bound[i]);
      }
    }
  }
  EXPECT_GT(worst, 0.0);  // float arithmetic: some error is there to see
  std::printf("block kinematics: worst error %.3g m, worst error / bound %.3g\n", worst,
              worst_ratio);
}

TEST(BlockKinematics, LanesPastTheCountRepeatTheLastConfiguration) {
  std::mt19937 rng(3);
  const RobotModel model = testing::random_robot(rng, 6, false, Vec3::Zero());
  const LinkPoints points = random_points(rng, model, 5);
  const internal::BlockChain chain =
      internal::make_block_chain(model, points.links, points.points_L);
  const internal::PlacedChain placed = internal::place_chain(chain, Vec3::Zero());
  const std::vector<double> q = testing::random_rows(rng, 6, 3, 3.0);
  const auto three = kernel_points(chain, placed, q.data(), 3);
  std::vector<double> padded = q;
  for (int lane = 3; lane < kBlockLanes; ++lane) padded.insert(padded.end(), q.end() - 6, q.end());
  const auto eight = kernel_points(chain, placed, padded.data(), kBlockLanes);
  for (std::size_t c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < chain.slots; ++i) EXPECT_EQ(three[c][i], eight[c][i]);
  }
}

// Negative control: a chain built from a model with one DH length 1 mm off disagrees with the
// double kinematics of the true model by far more than 1e-5 m at some configuration.
TEST(BlockKinematics, PerturbedModelDisagrees) {
  std::mt19937 rng(4);
  const RobotModel model = denso_vm6083();
  RobotModel perturbed = model;
  std::vector<DhJoint> rows = denso_vm6083_dh();
  rows[2].a += 1e-3;
  perturbed.joints[2] = dh_joint(rows[2], "j3");
  const LinkPoints points = random_points(rng, model, 12);
  const internal::BlockChain chain =
      internal::make_block_chain(perturbed, points.links, points.points_L);
  const internal::PlacedChain placed = internal::place_chain(chain, Vec3::Zero());
  const std::vector<double> q = testing::random_rows(rng, 6, kBlockLanes, 3.0);
  const auto simd = kernel_points(chain, placed, q.data(), kBlockLanes);
  double worst = 0.0;
  for (std::size_t c = 0; c < kBlockLanes; ++c) {
    const std::vector<Vec3> expected = double_points(model, points, q.data() + 6 * c);
    for (std::size_t i = 0; i < chain.slots; ++i)
      worst = std::max(worst, (simd[c][i] - expected[i]).norm());
  }
  EXPECT_GT(worst, 1e-4);
}

// axis_distances of every available instruction set against the same expression in double on
// the same float inputs: within its stated 12 float epsilons of |u - o| |p - o|; and the distance
// it measures is the point's distance from the axis (a point moved along the axis keeps it, one
// moved across it does not).
TEST(BlockKinematics, AxisDistancesAreWithinTheirBound) {
  std::mt19937 rng(515);
  std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f), offset(-1.5f, 1.5f);
  constexpr std::size_t kJoints = 7;
  int checked = 0;
  for (internal::Isa isa : internal::kAllIsas) {
    const internal::Kernels* k = internal::kernels_for(isa);
    if (k == nullptr) continue;
    for (int trial = 0; trial < 200; ++trial) {
      // Far from the origin on some trials: the coordinates' size must not enter the bound.
      const float far = trial % 4 == 0 ? 50.0f : 0.0f;
      alignas(32) float point[3 * kBlockLanes], axes[kJoints * 6 * kBlockLanes];
      alignas(32) float out[kJoints * kBlockLanes];
      for (std::size_t c = 0; c < 3 * kBlockLanes; ++c) point[c] = far + coordinate(rng);
      for (std::size_t j = 0; j < kJoints; ++j) {
        for (std::size_t l = 0; l < kBlockLanes; ++l) {
          const Vec3 dir = Vec3(offset(rng), offset(rng), offset(rng)).normalized();
          for (std::size_t c = 0; c < 3; ++c) {
            const float o = point[c * kBlockLanes + l] + offset(rng);
            axes[(j * 6 + c) * kBlockLanes + l] = o;
            axes[(j * 6 + 3 + c) * kBlockLanes + l] = o + static_cast<float>(dir[c]);
          }
        }
      }
      k->axis_distances(point, axes, kJoints, out);
      for (std::size_t j = 0; j < kJoints; ++j) {
        for (std::size_t l = 0; l < kBlockLanes; ++l) {
          Vec3 p, o, u;
          for (std::size_t c = 0; c < 3; ++c) {
            p[c] = point[c * kBlockLanes + l];
            o[c] = axes[(j * 6 + c) * kBlockLanes + l];
            u[c] = axes[(j * 6 + 3 + c) * kBlockLanes + l];
          }
          const double exact = (u - o).cross(p - o).norm();
          const double bound = 12.0 * 0x1p-24 * (u - o).norm() * (p - o).norm();
          ASSERT_LE(std::abs(out[j * kBlockLanes + l] - exact), bound)
              << internal::isa_name(isa) << " joint " << j << " lane " << l;
          ++checked;
        }
      }
    }
  }
  EXPECT_GE(checked, 200 * static_cast<int>(kJoints * kBlockLanes));
  // Along the axis the distance stays; across it, it grows by the move.
  alignas(32) float point[3 * kBlockLanes] = {}, moved[3 * kBlockLanes] = {},
                              across[3 * kBlockLanes] = {};
  alignas(32) float axes[6 * kBlockLanes] = {};
  alignas(32) float d0[kBlockLanes], d1[kBlockLanes], d2[kBlockLanes];
  for (std::size_t l = 0; l < kBlockLanes; ++l) {
    point[l] = 0.25f;  // x = 0.25 m from the z axis through 0
    moved[l] = 0.25f;  // the same, 2 m up the axis
    moved[2 * kBlockLanes + l] = 2.0f;
    across[l] = 0.75f;                       // 0.5 m farther out
    axes[(3 + 2) * kBlockLanes + l] = 1.0f;  // u = o + z
  }
  internal::kernels().axis_distances(point, axes, 1, d0);
  internal::kernels().axis_distances(moved, axes, 1, d1);
  internal::kernels().axis_distances(across, axes, 1, d2);
  for (std::size_t l = 0; l < kBlockLanes; ++l) {
    EXPECT_FLOAT_EQ(d0[l], 0.25f);
    EXPECT_FLOAT_EQ(d1[l], 0.25f);
    EXPECT_FLOAT_EQ(d2[l], 0.75f);
  }
}

}  // namespace
}  // namespace sphereguard
