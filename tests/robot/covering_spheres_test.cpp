// covering_spheres: the union of the spheres contains every capsule. Checked by sampling (>=
// 100,000 random points inside the capsules, each must lie in some sphere of its link), by the
// worst point between two neighbouring centres, in W after forward_kinematics, and for bad input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {
namespace {

// A uniform random point inside a capsule (rejection sampling in its bounding box), link frame.
Vec3 sample_in_capsule(const LinkCapsule& c, std::mt19937& rng) {
  const Vec3 lo = c.a_L.cwiseMin(c.b_L).array() - c.radius;
  const Vec3 hi = c.a_L.cwiseMax(c.b_L).array() + c.radius;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 ab = c.b_L - c.a_L;
  for (;;) {
    const Vec3 p = lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    const double t =
        ab.squaredNorm() > 0.0 ? std::clamp((p - c.a_L).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    if ((p - (c.a_L + t * ab)).norm() <= c.radius) return p;
  }
}

// Largest (|p - c| - rho) over the spheres of `link`, minimised: <= 0 when p is covered.
double uncovered_by(const RobotSpheres& spheres, int link, const Vec3& p_L) {
  double best = std::numeric_limits<double>::infinity();
  for (const RobotSphere& s : spheres.spheres) {
    if (s.link == link) best = std::min(best, (p_L - s.center_L).norm() - s.radius);
  }
  return best;
}

void expect_sampled_coverage(const std::vector<LinkCapsule>& capsules, const RobotSpheres& spheres,
                             int points_per_capsule, unsigned seed) {
  std::mt19937 rng(seed);
  for (const LinkCapsule& c : capsules) {
    double worst = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < points_per_capsule; ++i) {
      const Vec3 p = sample_in_capsule(c, rng);
      worst = std::max(worst, uncovered_by(spheres, c.link, p));
    }
    EXPECT_LE(worst, 1e-12) << c.name;
  }
}

TEST(CoveringSpheres, DensoCapsulesAreCoveredBySampling) {
  const RobotModel denso = denso_vm6083();
  const std::vector<LinkCapsule> capsules = denso_link_capsules();
  const RobotSpheres spheres = covering_spheres(denso, capsules);
  EXPECT_NO_THROW(validate_robot_spheres(spheres, denso));
  EXPECT_EQ(spheres.spheres.size(), 33u);  // docs/robot.md
  EXPECT_DOUBLE_EQ(spheres.min_radius(), 0.03);
  // 7 capsules x 15,000 = 105,000 points.
  expect_sampled_coverage(capsules, spheres, 15000, 1);
}

TEST(CoveringSpheres, TightMarginAndMinRadiusStillCover) {
  const RobotModel denso = denso_vm6083();
  const std::vector<LinkCapsule> capsules = denso_link_capsules();
  const RobotSpheres tight = covering_spheres(denso, capsules, {.margin = 0.002});
  const RobotSpheres loose = covering_spheres(denso, capsules, {.margin = 0.01});
  EXPECT_GT(tight.spheres.size(), loose.spheres.size());
  expect_sampled_coverage(capsules, tight, 15000, 2);
  const RobotSpheres floor =
      covering_spheres(denso, capsules, {.margin = 0.005, .min_radius = 0.044});
  EXPECT_EQ(floor.min_radius(), 0.044);  // the nozzle's 0.02 + 0.005 is raised to 0.044
  expect_sampled_coverage(capsules, floor, 15000, 3);
}

TEST(CoveringSpheres, SpacingRuleAndWorstPoint) {
  const RobotModel denso = denso_vm6083();
  const std::vector<LinkCapsule> capsules = denso_link_capsules();
  const CoveringOptions options{.margin = 0.01};
  const RobotSpheres spheres = covering_spheres(denso, capsules, options);
  std::size_t next = 0;
  for (const LinkCapsule& c : capsules) {
    SCOPED_TRACE(c.name);
    const double rho = c.radius + options.margin;
    const double h_max = 2.0 * std::sqrt(rho * rho - c.radius * c.radius);
    const double length = (c.b_L - c.a_L).norm();
    const std::size_t count = static_cast<std::size_t>(std::ceil(length / h_max)) + 1;
    ASSERT_LE(next + count, spheres.spheres.size());
    // Ends on the segment's ends, equal spacing <= h_max, all of radius rho on the capsule's link.
    EXPECT_LE((spheres.spheres[next].center_L - c.a_L).norm(), 1e-15);
    EXPECT_LE((spheres.spheres[next + count - 1].center_L - c.b_L).norm(), 1e-15);
    for (std::size_t k = 0; k < count; ++k) {
      const RobotSphere& s = spheres.spheres[next + k];
      EXPECT_EQ(s.name, c.name + "_" + std::to_string(k));
      EXPECT_EQ(s.link, c.link);
      EXPECT_DOUBLE_EQ(s.radius, rho);
      if (k + 1 < count) {
        const RobotSphere& t = spheres.spheres[next + k + 1];
        const double h = (t.center_L - s.center_L).norm();
        EXPECT_LE(h, h_max * (1 + 1e-12));
        // The worst point between two centres: on the capsule surface, half-way between them.
        Vec3 perp = (c.b_L - c.a_L).unitOrthogonal();
        const Vec3 worst = 0.5 * (s.center_L + t.center_L) + c.radius * perp;
        EXPECT_LE((worst - s.center_L).norm(), rho * (1 + 1e-12));
      }
    }
    next += count;
  }
  EXPECT_EQ(next, spheres.spheres.size());
}

TEST(CoveringSpheres, CoveredInTheWorldAtRandomPoses) {
  const RobotModel denso = denso_vm6083();
  const std::vector<LinkCapsule> capsules = denso_link_capsules();
  const RobotSpheres spheres = covering_spheres(denso, capsules);
  KinematicsData data = make_kinematics_data(denso);
  std::vector<Vec3> p_W;
  std::mt19937 rng(5);
  for (int sample = 0; sample < 20; ++sample) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = std::uniform_real_distribution<double>(denso.joints[j].min, denso.joints[j].max)(rng);
    }
    forward_kinematics(denso, q, data);
    sphere_centres(spheres, data, p_W);
    for (const LinkCapsule& c : capsules) {
      for (int i = 0; i < 50; ++i) {
        const Vec3 x_W = data.X_WL[c.link] * sample_in_capsule(c, rng);
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < p_W.size(); ++k) {
          best = std::min(best, (x_W - p_W[k]).norm() - spheres.spheres[k].radius);
        }
        ASSERT_LE(best, 1e-12) << c.name;
      }
    }
  }
}

TEST(CoveringSpheres, DegenerateAndExactMultipleSegments) {
  const RobotModel denso = denso_vm6083();
  // A zero-length capsule is a ball: one sphere at its centre.
  const RobotSpheres ball =
      covering_spheres(denso, {{"ball", 2, Vec3(0.1, 0, 0), Vec3(0.1, 0, 0), 0.05}});
  ASSERT_EQ(ball.spheres.size(), 1u);
  EXPECT_EQ(ball.spheres[0].radius, 0.05 + 0.01);
  // margin 0.03 on rc 0.04: rho 0.07, h_max = 2 sqrt(0.0049 - 0.0016) = 2 sqrt(0.0033); a segment
  // of exactly 3 h_max needs 4 spheres, not 5.
  const double h_max = 2.0 * std::sqrt(0.07 * 0.07 - 0.04 * 0.04);
  const RobotSpheres three = covering_spheres(
      denso, {{"seg", 3, Vec3::Zero(), Vec3(0, 0, 3 * h_max), 0.04}}, {.margin = 0.03});
  EXPECT_EQ(three.spheres.size(), 4u);
  EXPECT_TRUE(covering_spheres(denso, {}).spheres.empty());
}

TEST(CoveringSpheres, BadInput) {
  const RobotModel denso = denso_vm6083();
  const LinkCapsule good{"c", 3, Vec3::Zero(), Vec3(0, 0, 0.3), 0.05};
  auto with = [&](auto change) {
    LinkCapsule c = good;
    change(c);
    return std::vector<LinkCapsule>{c};
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(covering_spheres(denso, with([](LinkCapsule& c) { c.link = 7; })), InputError);
  EXPECT_THROW(covering_spheres(denso, with([](LinkCapsule& c) { c.link = -1; })), InputError);
  EXPECT_THROW(covering_spheres(denso, with([&](LinkCapsule& c) { c.a_L.x() = nan; })), InputError);
  EXPECT_THROW(covering_spheres(denso, with([&](LinkCapsule& c) { c.b_L.z() = nan; })), InputError);
  EXPECT_THROW(covering_spheres(denso, with([](LinkCapsule& c) { c.radius = 0.0; })), InputError);
  EXPECT_THROW(covering_spheres(denso, {good}, {.margin = 0.0}), InputError);
  EXPECT_THROW(covering_spheres(denso, {good}, {.margin = nan}), InputError);
  EXPECT_THROW(covering_spheres(denso, {good}, {.margin = 0.01, .min_radius = -1.0}), InputError);
  EXPECT_THROW(covering_spheres(denso, {good}, {.margin = 1e-300}), InputError);  // too many
}

}  // namespace
}  // namespace sphereguard
