// Cloud spheres: greedy de-duplication and covering radius against brute force, the sampling-gap
// estimate against brute-force nearest neighbours, chunks, the CAD merge, and an honest
// certificate (a sparse cloud is unsafe; probes never get closer than the guarantee).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "geometry/mesh_shapes.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/mesh_distance.hpp"
#include "sphereguard/spherize/cloud_spherize.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace {

using namespace sphereguard;
using Points = std::vector<Eigen::Vector3f>;

double dist(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return (a.cast<double>() - b.cast<double>()).norm();
}

// Points on the plane z = 0 over [0, size]^2 on a square grid of spacing h, each moved by a random
// offset of length <= noise_bound (a bounded-noise scanner), shuffled or in raster order.
Points noisy_grid(double size, double h, double noise_bound, unsigned seed, bool shuffle) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Points out;
  const int n = static_cast<int>(std::floor(size / h + 1e-9));
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      Eigen::Vector3d d(g(rng), g(rng), g(rng));
      d *= noise_bound * std::cbrt(u(rng)) / d.norm();  // uniform in the ball
      out.push_back((Eigen::Vector3d(i * h, j * h, 0.0) + d).cast<float>());
    }
  }
  if (shuffle) std::shuffle(out.begin(), out.end(), rng);
  return out;
}

Points random_cube(std::size_t n, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, static_cast<float>(extent));
  Points out;
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(u(rng), u(rng), u(rng));
  return out;
}

// The greedy rule by brute force: a point becomes a centre iff no earlier centre is within T.
Points brute_greedy(const Points& points, double T) {
  Points centres;
  for (const Eigen::Vector3f& p : points) {
    bool covered = false;
    for (const Eigen::Vector3f& c : centres) covered = covered || dist(p, c) <= T;
    if (!covered) centres.push_back(p);
  }
  return centres;
}

double brute_covering(const Points& points, const Points& centres) {
  double worst = 0.0;
  for (const Eigen::Vector3f& p : points) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3f& c : centres) best = std::min(best, dist(p, c));
    worst = std::max(worst, best);
  }
  return worst;
}

CloudSpherizeOptions explicit_options(double T, double gap = 0.001) {
  CloudSpherizeOptions o;
  o.merge_radius = T;
  o.sampling_gap = gap;
  return o;
}

TEST(CloudSpherizer, CentresAreTheGreedySetAndCoverWithinT) {
  struct Case {
    Points points;
    double T;
  };
  Points duplicated = random_cube(800, 0.2, 3);
  duplicated.insert(duplicated.end(), duplicated.begin(), duplicated.end());  // exact duplicates
  const std::vector<Case> cases = {
      {noisy_grid(0.3, 0.004, 0.0015, 1, false), 0.009},
      {noisy_grid(0.3, 0.004, 0.0015, 2, true), 0.009},
      {random_cube(3000, 0.3, 4), 0.02},
      {random_cube(3000, 0.3, 5), 0.005},  // sparse: most points are their own centre
      {duplicated, 0.015},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(k);
    const Case& c = cases[k];
    CloudSpherizer s(explicit_options(c.T));
    s.add(c.points);
    const Points reference = brute_greedy(c.points, c.T);
    ASSERT_EQ(s.centres().size(), reference.size());
    for (std::size_t i = 0; i < reference.size(); ++i) EXPECT_EQ(s.centres()[i], reference[i]);
    const CloudCoverage cov = s.coverage("t");
    const double exact = brute_covering(c.points, reference);
    EXPECT_GE(cov.covering_radius, exact);  // an upper bound of the true covering radius ...
    EXPECT_LE(cov.covering_radius, c.T);    // ... and never above the merge radius
    EXPECT_EQ(cov.points, c.points.size());
  }
}

TEST(CloudSpherizer, CoveringRadiusIsExactWhenEachPointHasOneCentreInReach) {
  // Centres 1 m apart on a line, other points within 0.1 m of one of them: the centre that
  // covers a point is its nearest, so the reported radius is the brute-force one exactly.
  Points points;
  for (int i = 0; i < 5; ++i) points.emplace_back(static_cast<float>(i), 0.0f, 0.0f);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  for (int i = 0; i < 200; ++i)
    points.emplace_back(static_cast<float>(i % 5) + u(rng), u(rng), u(rng));
  CloudSpherizer s(explicit_options(0.2));
  s.add(points);
  ASSERT_EQ(s.centres().size(), 5u);
  EXPECT_DOUBLE_EQ(s.coverage("t").covering_radius, brute_covering(points, s.centres()));
}

TEST(CloudSpherizer, ChunksGiveTheSameSetAsOneCall) {
  const Points points = noisy_grid(0.5, 0.003, 0.001, 11, true);
  CloudSpherizer whole(explicit_options(0.0, 0.003));  // automatic T from the stated gap
  whole.add(points);
  CloudSpherizer chunked(explicit_options(0.0, 0.003));
  const std::size_t cuts[] = {0, 1, 17, 5000, 5001, 12000, points.size()};
  for (std::size_t k = 0; k + 1 < std::size(cuts); ++k) {
    chunked.add(std::span(points).subspan(cuts[k], cuts[k + 1] - cuts[k]));
  }
  ASSERT_EQ(whole.centres(), chunked.centres());
  const CloudCoverage a = whole.coverage("a"), b = chunked.coverage("b");
  EXPECT_EQ(a.covering_radius, b.covering_radius);
  EXPECT_EQ(a.merge_radius, b.merge_radius);
  EXPECT_EQ(a.points, b.points);
  EXPECT_GT(a.merge_radius, 0.01);
}

TEST(CloudSpherizer, AutomaticMergeRadiusProvesDs) {
  CloudSpherizeOptions o;
  o.noise = 0.0005;
  o.sampling_gap = 0.003;
  const double rounding = float_rounding_bound(1.0);
  const double T = cloud_merge_radius(o, o.sampling_gap, rounding);
  EXPECT_NEAR(T, (0.02 - 0.006 - 0.003 - rounding) * (1 - 1e-3), 1e-15);
  // With T as the covering radius the chain leaves exactly Ds less the margin.
  EXPECT_GE(0.02 - (0.003 + rounding + T), 0.006);
  // A gap wider than R - Ds cannot prove Ds: a small T, and the certificate will say so.
  EXPECT_NEAR(cloud_merge_radius(o, 0.02, rounding), 0.014 / 4, 1e-15);
  EXPECT_THROW(CloudSpherizer({0.01, 0.044, 0.02}), InputError);  // R <= Ds
  CloudSpherizeOptions bad;
  bad.noise = -1;
  EXPECT_THROW(CloudSpherizer{bad}, InputError);
}

TEST(SamplingGap, MatchesBruteForceNearestNeighbours) {
  for (const std::size_t n : {2u, 37u, 3000u, 9000u}) {
    SCOPED_TRACE(n);
    Points points = random_cube(n, 1.0, static_cast<unsigned>(n));
    if (n > 100) {  // some exact duplicates: they are not neighbours
      for (std::size_t i = 0; i < 50; ++i) points[n - 1 - i] = points[i];
    }
    const std::size_t q_count = std::min<std::size_t>(n, 4096);
    std::vector<double> nn;
    for (std::size_t q = 0; q < q_count; ++q) {
      const Eigen::Vector3f& p = points[q * n / q_count];
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3f& o : points) {
        const double d = dist(p, o);
        if (d > 0.0) best = std::min(best, d);
      }
      nn.push_back(best);
    }
    std::sort(nn.begin(), nn.end());
    const double expected = nn[static_cast<std::size_t>(std::ceil(0.99 * q_count)) - 1];
    EXPECT_DOUBLE_EQ(estimate_sampling_gap(points), expected);
  }
  // A square grid of spacing h: every nearest neighbour is h away.
  const Points grid = noisy_grid(0.4, 0.005, 0.0, 1, true);
  EXPECT_NEAR(estimate_sampling_gap(grid), 0.005, 1e-7);
  EXPECT_TRUE(std::isinf(estimate_sampling_gap(Points(3, Eigen::Vector3f(1, 2, 3)))));
  EXPECT_TRUE(std::isinf(estimate_sampling_gap(Points(1, Eigen::Vector3f(1, 2, 3)))));
}

Structure cloud_structure(Points points, double noise, double gap = 0.0) {
  Structure s;
  PointCloudSolid cloud;
  cloud.name = "scan";
  cloud.points = std::move(points);
  cloud.noise = noise;
  cloud.sampling_gap = gap;
  s.clouds.push_back(std::move(cloud));
  return s;
}

TEST(CloudCertificate, SparseCloudIsUnsafeDenseCloudIsSafe) {
  const SpherizeOptions options;  // R 0.02, r 0.044, Ds 0.006
  const SpherizeResult sparse =
      spherize(cloud_structure(noisy_grid(1.0, 0.1, 0.0, 1, false), 0.0), options);
  ASSERT_EQ(sparse.certificate.clouds.size(), 1u);
  EXPECT_NEAR(sparse.certificate.clouds[0].sampling_gap, 0.1, 1e-6);  // estimated
  EXPECT_FALSE(sparse.certificate.safe);
  EXPECT_LT(sparse.certificate.guaranteed_clearance, 0.0);

  const double sigma = 0.0005;
  const SpherizeResult dense =
      spherize(cloud_structure(noisy_grid(0.6, 0.003, 3 * sigma, 2, false), sigma), options);
  const SafetyCertificate& c = dense.certificate;
  ASSERT_EQ(c.clouds.size(), 1u);
  const CloudCoverage& k = c.clouds[0];
  EXPECT_TRUE(k.sampling_gap_estimated);
  EXPECT_GT(k.sampling_gap, 0.0);
  EXPECT_LT(k.sampling_gap, 0.006);
  EXPECT_DOUBLE_EQ(dense.spheres.radius(), 0.02 + 3 * sigma);
  EXPECT_DOUBLE_EQ(k.clearance, dense.spheres.radius() - (k.sampling_gap + k.noise_bound +
                                                          k.rounding + k.covering_radius));
  EXPECT_TRUE(c.safe) << certificate_summary(c);
  EXPECT_GE(c.guaranteed_clearance, 0.006);
  EXPECT_EQ(c.sphere_count, dense.spheres.size());
  EXPECT_EQ(k.centres, dense.spheres.size());
  EXPECT_TRUE(dense.scan_additions.empty());  // no CAD: nothing to compare with
  EXPECT_FALSE(c.assumptions.empty());

  // A merge radius chosen too wide is reported, not hidden: the measured radius makes it unsafe.
  CloudSpherizeOptions wide;
  wide.merge_radius = 0.03;
  wide.sampling_gap = 0.003;
  CloudSpherizer s(wide);
  s.add(noisy_grid(0.6, 0.003, 0.0, 3, false));
  EXPECT_GT(s.coverage("w").covering_radius, 0.02);
  EXPECT_LT(s.coverage("w").clearance, 0.006);
}

// First contact of a probe sphere (radius r) moving from p along unit d with any sphere of the set;
// +inf when it touches none.
double first_contact(const SphereSet& set, double r, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& d) {
  const double reach = set.radius() + r;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < set.size(); ++j) {
    const Eigen::Vector3d m = set.center(j) - p;
    const double b = m.dot(d), c = m.squaredNorm() - reach * reach;
    const double disc = b * b - c;
    if (disc < 0.0) continue;
    const double t = b - std::sqrt(disc);
    if (t >= 0.0) best = std::min(best, t);
  }
  return best;
}

TEST(CloudCertificate, ProbesNeverComeCloserThanTheGuarantee) {
  // The real surface is the plane z = 0 over [0, 0.5]^2, sampled on a 4 mm grid (so sampling_gap
  // = 4 mm / sqrt(2) holds exactly) and measured with noise of length <= 3 sigma.
  const double sigma = 0.0005, h = 0.004;
  const SpherizeOptions options;
  const SpherizeResult result = spherize(
      cloud_structure(noisy_grid(0.5, h, 3 * sigma, 5, true), sigma, h / std::sqrt(2.0)), options);
  ASSERT_TRUE(result.certificate.safe) << certificate_summary(result.certificate);
  const double guaranteed = result.certificate.guaranteed_clearance;
  const double r = options.robot_radius;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.15, 0.35), tilt(0.0, 1.0), turn(0.0, 2 * M_PI);
  double worst = std::numeric_limits<double>::infinity();
  for (int probe = 0; probe < 400; ++probe) {
    // Aim at a surface point well inside the patch, from up to 57 deg off the normal.
    const Eigen::Vector3d target(u(rng), u(rng), 0.0);
    const double a = tilt(rng), b = turn(rng);
    const Eigen::Vector3d d =
        -Eigen::Vector3d(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a));
    const Eigen::Vector3d start = target - 0.2 * d;
    const double t = first_contact(result.spheres, r, start, d);
    ASSERT_TRUE(std::isfinite(t)) << "probe " << probe << " reached the surface untouched";
    const Eigen::Vector3d at = start + t * d;
    // Clearance to the patch: the distance to its nearest point, less r.
    const Eigen::Vector3d foot(std::clamp(at.x(), 0.0, 0.5), std::clamp(at.y(), 0.0, 0.5), 0.0);
    worst = std::min(worst, (at - foot).norm() - r);
  }
  EXPECT_GE(worst, guaranteed);
  EXPECT_GE(worst, options.safety);
}

TEST(CloudMerge, AdditionsAreExactlyThePointsOffTheCad) {
  // CAD: a web plate x in [-0.5, 0.5], y in [0.694, 0.706], z in [0.5, 1.1]. Scan: its -y face
  // with noise, a stiffener sticking out of it that the CAD lacks, and points inside the plate.
  Structure s;
  Box web;
  web.name = "web";
  web.center = Vec3(0.0, 0.70, 0.80);
  web.half_extents = Vec3(0.5, 0.006, 0.30);
  s.boxes.push_back(web);
  const double sigma = 0.0003;
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0.0, sigma);
  Points points;
  for (double x = -0.2; x <= 0.2; x += 0.004) {
    for (double z = 0.55; z <= 1.05; z += 0.004) {
      points.push_back(Eigen::Vector3f(x + noise(rng), 0.694 + noise(rng), z + noise(rng)));
    }
  }
  for (double dy = 0.004; dy <= 0.1; dy += 0.004) {  // the stiffener face at x = 0.1
    for (double z = 0.55; z <= 1.05; z += 0.004) points.emplace_back(0.1f, 0.694f - dy, z);
  }
  points.emplace_back(0.0f, 0.70f, 0.8f);    // inside the CAD solid
  points.emplace_back(0.0f, 0.6955f, 0.8f);  // inside, near the face
  points.emplace_back(0.0f, 0.60f, 0.8f);    // far off: an addition
  Structure with_cloud = s;
  PointCloudSolid cloud;
  cloud.name = "scan";
  cloud.points = points;
  cloud.noise = sigma;
  cloud.cad_tolerance = 0.002;
  with_cloud.clouds.push_back(cloud);
  const SpherizeResult merged = spherize(with_cloud, SpherizeOptions{});

  // Brute-force reference: exact signed distance to the (only) box.
  Points expected;
  std::vector<double> expected_d;
  double offset = 0.0;
  for (const Eigen::Vector3f& p : points) {
    const double d = std::max(0.0, signed_distance(web, p.cast<double>()));
    if (d > 0.002) {
      expected.push_back(p);
      expected_d.push_back(d);
    } else {
      offset = std::max(offset, d);
    }
  }
  ASSERT_EQ(merged.scan_additions.size(), 1u);
  const ScanAdditions& add = merged.scan_additions[0];
  EXPECT_EQ(add.cloud, "scan");
  ASSERT_EQ(add.points_C, expected);  // the cloud frame is W here (origin 0)
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(add.distance_to_cad[i], expected_d[i], 1e-7);
  }
  EXPECT_GT(expected.size(), 24u * 100u);  // the stiffener is there
  const SafetyCertificate& c = merged.certificate;
  ASSERT_EQ(c.clouds.size(), 1u);
  EXPECT_EQ(c.clouds[0].near_cad, points.size() - expected.size());
  EXPECT_DOUBLE_EQ(c.clouds[0].cad_offset, offset);
  // One set: the CAD spheres and the cloud's, all of radius R + 3 sigma.
  const SpherizeResult cad_alone = spherize(s, SpherizeOptions{});
  EXPECT_DOUBLE_EQ(merged.spheres.radius(), 0.02 + 3 * sigma);
  EXPECT_EQ(merged.spheres.size(), c.sphere_count);
  EXPECT_GT(merged.spheres.size(), cad_alone.spheres.size() + c.clouds[0].centres - 1);
  // The CAD part was spaced for the scan's offset: where the scan lies on the CAD it still proves
  // Ds after subtracting eps + delta + rounding + offset.
  const CloudCoverage& k = c.clouds[0];
  EXPECT_DOUBLE_EQ(k.cad_clearance,
                   c.cad_clearance - (k.sampling_gap + k.noise_bound + k.rounding + k.cad_offset));
  EXPECT_TRUE(c.safe) << certificate_summary(c);
  EXPECT_GE(k.cad_clearance, 0.006);
  EXPECT_GE(k.clearance, 0.006);
  EXPECT_LE(c.guaranteed_clearance, std::min(k.cad_clearance, k.clearance));
  // The CSV lists every addition.
  const std::string csv = scan_additions_csv(merged.scan_additions);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            expected.size() + 1);
}

TEST(CloudMerge, AMeshIsCadTooWithSurfaceDistances) {
  // The web plate of the test above as a triangle mesh; the scan: its -y face, a stiffener the
  // CAD lacks, and two points inside the plate.
  Structure s;
  s.meshes.push_back(
      {"web", sphereguard::testing::box_mesh(Vec3(0.0, 0.70, 0.80), Vec3(0.5, 0.006, 0.30))});
  Points points;
  for (double x = -0.2; x <= 0.2; x += 0.004) {
    for (double z = 0.55; z <= 1.05; z += 0.004) points.emplace_back(x, 0.694f, z);
  }
  for (double dy = 0.004; dy <= 0.1; dy += 0.004) {
    for (double z = 0.55; z <= 1.05; z += 0.004) points.emplace_back(0.1f, 0.694f - dy, z);
  }
  points.emplace_back(0.0f, 0.70f, 0.8f);    // inside, 6 mm from the surface: off the CAD
  points.emplace_back(0.0f, 0.6955f, 0.8f);  // inside, 1.5 mm from the surface: near
  PointCloudSolid cloud;
  cloud.name = "scan";
  cloud.points = points;
  cloud.noise = 0.0003;
  cloud.cad_tolerance = 0.002;
  Structure with_cloud = s;
  with_cloud.clouds.push_back(cloud);
  const SpherizeResult merged = spherize(with_cloud, SpherizeOptions{});
  // Brute force: the distance to the nearest of the 12 triangles.
  const TriangleMesh& m = s.meshes[0].mesh;
  Points expected;
  std::vector<double> expected_d;
  for (const Eigen::Vector3f& p : points) {
    const Vec3 q = p.cast<double>();
    double d = INFINITY;
    for (const auto& t : m.triangles) {
      d = std::min(d, (q - closest_point_on_triangle(q, m.vertices[t[0]], m.vertices[t[1]],
                                                     m.vertices[t[2]]))
                          .norm());
    }
    if (d > 0.002) {
      expected.push_back(p);
      expected_d.push_back(d);
    }
  }
  ASSERT_EQ(merged.scan_additions.size(), 1u);
  const ScanAdditions& add = merged.scan_additions[0];
  ASSERT_EQ(add.points_C, expected);  // the cloud frame is W here (origin 0)
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(add.distance_to_cad[i], expected_d[i], 1e-7);
  }
  EXPECT_GT(expected.size(), 24u * 100u);  // the stiffener
  EXPECT_NE(std::find(expected.begin(), expected.end(), points[points.size() - 2]),
            expected.end());  // the deep inside point
  EXPECT_EQ(merged.certificate.clouds[0].near_cad, points.size() - expected.size());
  EXPECT_TRUE(merged.certificate.safe) << certificate_summary(merged.certificate);
}

}  // namespace
