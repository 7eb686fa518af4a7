// Scan regions: the off-CAD points of a cloud grouped by single linkage, against a brute-force
// O(n^2) grouping; and the mixed example's regions against the brute-force distance of each scan
// point to the CAD solids (every box, every mesh triangle).
#include "sphereguard/spherize/scan_regions.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {
namespace {

// (points, lo, hi, max deviation) of a region, comparable across orders.
using RegionKey = std::tuple<std::size_t, double, double, double, double, double, double, double>;

RegionKey key_of(const ScanRegion& r) {
  return {r.points,   r.lo_W.x(), r.lo_W.y(), r.lo_W.z(),
          r.hi_W.x(), r.hi_W.y(), r.hi_W.z(), r.max_deviation};
}

// Brute force: breadth-first search over all pairs at distance <= link (double).
std::vector<RegionKey> brute_regions(const ScanAdditions& a, double link) {
  const std::size_t n = a.points_C.size();
  std::vector<int> label(n, -1);
  std::vector<RegionKey> out;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (label[seed] >= 0) continue;
    std::vector<std::size_t> queue{seed};
    label[seed] = static_cast<int>(out.size());
    ScanRegion r{a.cloud, 0, Vec3::Constant(1e300), Vec3::Constant(-1e300), 0.0, Vec3::Zero()};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t i = queue[q];
      const Vec3 p = a.origin_W + a.points_C[i].cast<double>();
      ++r.points;
      r.lo_W = r.lo_W.cwiseMin(p);
      r.hi_W = r.hi_W.cwiseMax(p);
      r.max_deviation = std::max<double>(r.max_deviation, a.distance_to_cad[i]);
      for (std::size_t j = 0; j < n; ++j) {
        const double d = (a.points_C[i].cast<double>() - a.points_C[j].cast<double>()).norm();
        if (label[j] < 0 && d <= link) {
          label[j] = label[seed];
          queue.push_back(j);
        }
      }
    }
    out.push_back(key_of(r));
  }
  return out;
}

TEST(ScanRegions, RandomBlobsMatchBruteForceSingleLinkage) {
  std::mt19937 rng(2484);
  for (int trial = 0; trial < 20; ++trial) {
    ScanAdditions a{"scan", Vec3(10.0, -3.0, 0.5), {}, {}};
    std::uniform_real_distribution<float> where(-1.0f, 1.0f), spread(0.0f, 0.06f);
    std::normal_distribution<float> jitter(0.0f, 1.0f);
    const int blobs = 1 + trial % 5;
    for (int b = 0; b < blobs; ++b) {
      const Eigen::Vector3f centre(where(rng), where(rng), where(rng));
      const float sigma = spread(rng);
      for (int i = 0; i < 40; ++i) {
        a.points_C.push_back(centre +
                             sigma * Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng)));
        a.distance_to_cad.push_back(0.002f + std::abs(jitter(rng)) * 0.05f);
      }
    }
    const double link = 0.02 + 0.01 * (trial % 4);
    std::vector<RegionKey> got;
    for (const ScanRegion& r : scan_regions({a}, link)) {
      EXPECT_EQ(r.cloud, "scan");
      got.push_back(key_of(r));
    }
    std::vector<RegionKey> expected = brute_regions(a, link);
    std::sort(got.begin(), got.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(got, expected) << "trial " << trial;
  }
}

TEST(ScanRegions, OrderAndBadInput) {
  ScanAdditions a{"a", Vec3::Zero(), {}, {}};
  // Two points 30 mm apart and one alone 1 m away, 80 mm off.
  a.points_C = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.03f, 0, 0), Eigen::Vector3f(1, 0, 0)};
  a.distance_to_cad = {0.01f, 0.02f, 0.08f};
  const std::vector<ScanRegion> r = scan_regions({a});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].points, 2u);  // the larger region first
  EXPECT_NEAR(r[0].max_deviation, 0.02, 1e-7);
  EXPECT_NEAR(r[0].farthest_W.x(), 0.03, 1e-7);
  EXPECT_EQ(r[1].points, 1u);
  EXPECT_EQ(scan_regions({a}, 0.02).size(), 3u);  // the link is the rule: 30 mm > 20 mm
  EXPECT_NE(scan_regions_summary(r).find("scan region 2 (cloud 'a'): 1 points up to 80.0 mm"),
            std::string::npos)
      << scan_regions_summary(r);
  EXPECT_TRUE(scan_regions({ScanAdditions{"empty", Vec3::Zero(), {}, {}}}).empty());
  EXPECT_THROW(scan_regions({a}, 0.0), InputError);
  a.distance_to_cad.pop_back();
  EXPECT_THROW(scan_regions({a}), InputError);
}

// Distance from p to triangle abc (closest point by the region tests of Ericson, 5.1.5).
double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * vb * denom + ac * vc * denom)).norm();
}

// Distance from p (outside every solid) to the CAD: every box and every mesh triangle.
double brute_cad_distance(const Structure& s, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& box : s.boxes) {
    const Vec3 local = box.rotation.transpose() * (p - box.center);
    best = std::min(best, (local.cwiseAbs() - box.half_extents).cwiseMax(0.0).norm());
  }
  for (const MeshSolid& m : s.meshes) {
    for (const auto& t : m.mesh.triangles) {
      best = std::min(best, triangle_distance(p, m.mesh.vertices[t[0]], m.mesh.vertices[t[1]],
                                              m.mesh.vertices[t[2]]));
    }
  }
  return best;
}

TEST(ScanRegions, MixedExampleRegionsAgainstBruteForceDistanceToTheCad) {
  const Scene scene = load_scene_file(SPHEREGUARD_SOURCE_DIR "/scenes/mixed_example.yaml");
  const SpherizeResult result = spherize(scene.structure, spherize_options(scene.env));
  std::size_t additions = 0;
  double farthest = 0.0;
  ASSERT_EQ(result.scan_additions.size(), 2u);
  for (const ScanAdditions& a : result.scan_additions) {
    EXPECT_EQ(a.points_C.size(), 2484u) << a.cloud;  // issue 17: 2484 points up to 145 mm
    additions += a.points_C.size();
    for (std::size_t i = 0; i < a.points_C.size(); ++i) {
      const double d =
          brute_cad_distance(scene.structure, a.origin_W + a.points_C[i].cast<double>());
      EXPECT_NEAR(a.distance_to_cad[i], d, 1e-5) << a.cloud << " point " << i;
      farthest = std::max(farthest, d);
    }
  }
  EXPECT_NEAR(farthest, 0.145, 0.001);
  const std::vector<ScanRegion> regions = scan_regions(result.scan_additions);
  ASSERT_EQ(regions.size(), 2u);  // one stiffener, seen by both scanners
  for (const ScanRegion& r : regions) {
    EXPECT_EQ(r.points, 2484u);
    EXPECT_NEAR(r.hi_W.z() - r.lo_W.z(), 0.55, 0.01) << r.cloud;  // it spans the web's height
  }
  std::size_t points = 0;
  double largest = 0.0;
  for (const ScanRegion& r : regions) {
    points += r.points;
    largest = std::max(largest, r.max_deviation);
    EXPECT_TRUE((r.lo_W.array() <= r.hi_W.array()).all());
    EXPECT_TRUE((r.farthest_W.array() >= r.lo_W.array() - 1e-9).all());
    EXPECT_TRUE((r.farthest_W.array() <= r.hi_W.array() + 1e-9).all());
  }
  EXPECT_EQ(points, additions);  // every off-CAD point in exactly one region
  EXPECT_NEAR(largest, farthest, 1e-5);
  // The regions of each cloud, as the brute-force grouping finds them.
  for (const ScanAdditions& a : result.scan_additions) {
    std::vector<RegionKey> got, expected = brute_regions(a, kDefaultScanRegionLink);
    for (const ScanRegion& r : regions) {
      if (r.cloud == a.cloud) got.push_back(key_of(r));
    }
    std::sort(got.begin(), got.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(got, expected) << a.cloud;
  }
}

}  // namespace
}  // namespace sphereguard
