// The mesh certificate's pieces: the chord bound (chord_bound.hpp) against dense sampling of the
// true pointwise bound, its quadratic convergence at a lattice hole, and the triangle split
// (piece_split.hpp) tiling its piece, slivers included.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/core/types.hpp"
#include "spherize/chord_bound.hpp"
#include "spherize/mesh_coverage.hpp"
#include "spherize/piece_split.hpp"

namespace sphereguard::internal {
namespace {

constexpr double kR = 0.02, kr = 0.044;
const double kOuter2 = (kR + kr) * (kR + kr);

// The face bound of centre e at point q of the plane with normal n, unclamped (m).
double face_bound(const Vec3& e, const Vec3& q, const Vec3& n) {
  const Vec3 d = e - q;
  const double z = std::abs(n.dot(d));
  const double d2 = std::max(d.squaredNorm() - z * z, 0.0);
  return kOuter2 > d2 ? std::sqrt(kOuter2 - d2) - z - kr : -kr;
}

struct Piece {
  Vec3 p[3];
};

// The chord bound over the centres best at each corner, as the certificate's search takes it.
double chord_of_best(const Piece& t, const std::vector<Vec3>& centres, const Vec3& n) {
  double f[3][3] = {}, best[3] = {-1e9, -1e9, -1e9};
  int id[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < centres.size(); ++i) {
    double g[3];
    bool concave = true;
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = centres[i] - t.p[k];
      const double z = std::abs(n.dot(d));
      concave = concave && d.squaredNorm() - z * z < kOuter2;
      g[k] = face_bound(centres[i], t.p[k], n);
    }
    if (!concave) continue;
    for (int k = 0; k < 3; ++k) {
      if (g[k] > best[k]) {
        best[k] = g[k];
        id[k] = static_cast<int>(i);
        for (int l = 0; l < 3; ++l) f[k][l] = g[l];
      }
    }
  }
  double fn[3][3] = {};
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    if (id[k] < 0 || (k > 0 && id[k] == id[0]) || (k > 1 && id[k] == id[1])) continue;
    for (int l = 0; l < 3; ++l) fn[count][l] = f[k][l];
    ++count;
  }
  double w[3];
  return count > 0 ? chord_game_bound<3>(fn, count, w) : -kr;
}

// The per-centre bound at the corners' maxima of D^2 and Z, the best over the centres.
double corner_max_bound(const Piece& t, const std::vector<Vec3>& centres, const Vec3& n) {
  double best = -kr;
  for (const Vec3& e : centres) {
    double d2 = 0.0, z = 0.0;
    for (const Vec3& q : t.p) {
      const Vec3 d = e - q;
      const double zz = std::abs(n.dot(d));
      z = std::max(z, zz);
      d2 = std::max(d2, d.squaredNorm() - zz * zz);
    }
    const double h2 = kOuter2 - d2;
    best = std::max(best, h2 > 0.0 ? std::max(std::sqrt(h2) - z, 0.0) - kr : -kr);
  }
  return best;
}

// A random piece of a random plane: sizes 10^lo to 10^(lo + span) m, about `spread` m from
// the origin; `count` centres about `across` (m, in the plane) and `off` (m, along n) around it.
struct RandomPiece {
  Vec3 n;
  Piece t;
  std::vector<Vec3> centres;
};
RandomPiece random_piece(std::mt19937& rng, double lo, double span, double spread, int count,
                         double across, double off) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomPiece out;
  out.n = Vec3(g(rng), g(rng), g(rng)).normalized();
  const Vec3 a = out.n.unitOrthogonal(), b = out.n.cross(a);
  const double size = std::pow(10.0, lo + span * u(rng));
  const Vec3 origin(spread * g(rng), spread * g(rng), spread * g(rng));
  for (Vec3& p : out.t.p) p = origin + size * (g(rng) * a + g(rng) * b);
  for (int k = 0; k < count; ++k) {
    out.centres.push_back(origin + across * (g(rng) * a + g(rng) * b) + off * g(rng) * out.n);
  }
  return out;
}

// Min over a barycentric grid of the piece of the max over centres of the true bound.
double sampled_minimum(const Piece& t, const std::vector<Vec3>& centres, const Vec3& n, int m) {
  double lowest = 1e9;
  for (int i = 0; i <= m; ++i) {
    for (int j = 0; i + j <= m; ++j) {
      const Vec3 q =
          t.p[0] + (double(i) / m) * (t.p[1] - t.p[0]) + (double(j) / m) * (t.p[2] - t.p[0]);
      double best = -kr;
      for (const Vec3& e : centres) best = std::max(best, std::max(face_bound(e, q, n), -kr));
      lowest = std::min(lowest, best);
    }
  }
  return lowest;
}

TEST(MeshPieces, ChordBoundNeverExceedsTheSampledMinimum) {
  // Random pieces of a random plane, random centres in and off it: the bound must lie below
  // every sample of the true pointwise bound. Negative control: the best corner value (a sample,
  // not a bound) lies above the interior's minimum in many trials, so the check can fail.
  std::mt19937 rng(41);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int above = 0, tight = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    // 1 mm to 0.1 m pieces, up to 12 centres.
    const RandomPiece rp =
        random_piece(rng, -3.0, 2.0, 100.0, 1 + static_cast<int>(u(rng) * 12), 0.05, 0.005);
    const Vec3& n = rp.n;
    const Piece& t = rp.t;
    const std::vector<Vec3>& centres = rp.centres;
    const double bound = chord_of_best(t, centres, n);
    const double sampled = sampled_minimum(t, centres, n, 40);
    ASSERT_LE(bound, sampled + 1e-12) << trial;
    if (sampled - bound < 1e-4) ++tight;
    double corner_best = -kr;
    for (const Vec3& q : t.p) {
      double best = -kr;
      for (const Vec3& e : centres) best = std::max(best, face_bound(e, q, n));
      corner_best = std::max(corner_best, best);
    }
    if (corner_best > sampled + 1e-9) ++above;
  }
  EXPECT_GT(above, trials / 4);  // the negative control fails the check often
  EXPECT_GT(tight, trials / 4);
}

TEST(MeshPieces, ChordBoundConvergesQuadraticallyAtALatticeHole) {
  // A hex lattice hole: three centres at the corners of an equilateral triangle of side s, the
  // hole at its centroid, equally far (s / sqrt 3) from all three. A piece of size h around the
  // hole: the chord bound's gap to the hole's value falls 4 times for each halving of h; the
  // bound at the corners' maxima (one centre at a time) only 2 times.
  const Vec3 n = Vec3::UnitZ();
  const double s = 0.069;
  const std::vector<Vec3> centres = {Vec3(0, 0, 0), Vec3(s, 0, 0),
                                     Vec3(0.5 * s, 0.5 * std::sqrt(3.0) * s, 0)};
  const Vec3 hole = (centres[0] + centres[1] + centres[2]) / 3.0;
  const double exact = face_bound(centres[0], hole, n);
  double chord_gap = 0.0, corner_gap = 0.0;
  for (int level = 0; level < 6; ++level) {
    const double h = 0.01 * std::pow(0.5, level);
    Piece t;  // a triangle around the hole, turned against the lattice
    for (int k = 0; k < 3; ++k) {
      const double angle = 0.3 + 2.0 * M_PI * k / 3.0;
      t.p[k] = hole + h * Vec3(std::cos(angle), std::sin(angle), 0.0);
    }
    const double chord = exact - chord_of_best(t, centres, n);
    const double corner = exact - corner_max_bound(t, centres, n);
    ASSERT_GE(chord, -1e-15);
    if (level > 0) {
      EXPECT_LT(chord / chord_gap, 0.3) << h;
      EXPECT_GT(corner / corner_gap, 0.4) << h;
    }
    chord_gap = chord, corner_gap = corner;
  }
  std::cout << "[pieces] gap at a lattice hole, piece of 0.3 mm: chord " << chord_gap
            << " m, corners' maxima " << corner_gap << " m\n";
  EXPECT_LT(chord_gap, 2e-6);
  EXPECT_GT(corner_gap, 100 * chord_gap);
}

TEST(MeshPieces, TriangleMeasureNeverExceedsTheSampledMinimum) {
  // measure_triangle's proven bound (both bounds, the search, the parts) against a dense sample of
  // the true pointwise bound max(sqrt((R + r)^2 - D^2) - Z, 0) - r, with centres far off the
  // plane and partly out of reach, where the chord of clamped values or of a centre out of reach
  // at some corner would not be a bound.
  std::mt19937 rng(47);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BoundParams params;
  params.env_radius = kR;
  params.robot_radius = kr;
  params.target = -1.0;
  params.stop_at_failure = false;
  int near = 0;
  const int trials = 300;
  for (int trial = 0; trial < trials; ++trial) {
    // 1 cm to 0.2 m pieces, up to 8 centres, every other trial far off the plane.
    const RandomPiece rp = random_piece(rng, -2.0, 1.3, 10.0, 1 + static_cast<int>(u(rng) * 8),
                                        0.06, trial % 2 ? 0.05 : 0.005);
    const Vec3& n = rp.n;
    const Piece& t = rp.t;
    const std::vector<Vec3>& centres = rp.centres;
    double entry = 1e9, all = 1e9;
    const FeatureResult r =
        measure_triangle(t.p[0], t.p[1], t.p[2], n, centres, params, SampledMinima{entry, all});
    double sampled = 1e9;
    const int m = 60;
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; i + j <= m; ++j) {
        const Vec3 q =
            t.p[0] + (double(i) / m) * (t.p[1] - t.p[0]) + (double(j) / m) * (t.p[2] - t.p[0]);
        double best = -kr;
        for (const Vec3& e : centres) best = std::max(best, face_bound(e, q, n));
        sampled = std::min(sampled, best);
      }
    }
    ASSERT_LE(r.clearance, sampled + 1e-12) << trial;
    near += sampled - r.clearance < 1e-4;
  }
  EXPECT_GT(near, trials / 2);  // and it is a close bound, not -r everywhere
  // A gap: three centres 62.5 mm above the corners of a 4 cm triangle each reach only their own
  // corner (1.5 mm of clearance there), none the middle (-r). The chord of the clamped corner
  // values would prove 0.5 mm - r over the whole piece; the unclamped chord proves nothing.
  const Vec3 n = Vec3::UnitZ();
  Piece t{{Vec3(0, 0, 0), Vec3(0.04, 0, 0), Vec3(0, 0.04, 0)}};
  std::vector<Vec3> above;
  for (const Vec3& p : t.p) above.push_back(p + 0.0625 * n);
  double entry = 1e9, all = 1e9;
  const FeatureResult r =
      measure_triangle(t.p[0], t.p[1], t.p[2], n, above, params, SampledMinima{entry, all});
  const Vec3 middle = (t.p[0] + t.p[1] + t.p[2]) / 3.0;
  double at_middle = -kr;
  for (const Vec3& e : above) at_middle = std::max(at_middle, face_bound(e, middle, n));
  EXPECT_EQ(at_middle, -kr);  // no centre reaches the middle: the true bound there is -r
  EXPECT_LE(r.clearance, -kr);
}

TEST(MeshPieces, EdgeLineBoundKeepsACentreJustOffTheLine) {
  // An edge's line bound takes Z = the centre's distance from the edge line. Computed as
  // sqrt(|d|^2 - along^2) it cancels: a centre 1e-8 m off the line got Z = 0 and the bound 1e-8 m
  // more than the exact value (found by an audit; R + r = 1.05 m, two centres beyond the ends).
  const double R = 0.25, r = 0.8, outer = R + r, L = 1.5;
  BoundParams params;
  params.env_radius = R;
  params.robot_radius = r;
  params.target = 1.0;
  params.stop_at_failure = false;
  const Vec3 a(0.01, 0.02, 0.03), t = Vec3(0.3, -0.5, 0.8).normalized(), b = a + L * t;
  const Vec3 perp = t.cross(Vec3::UnitX()).normalized();
  for (const double off : {1e-8, 1.7e-8, 1e-7}) {
    const std::vector<Vec3> centres = {a - 0.05 * t + off * perp, b + 0.05 * t + off * perp};
    double entry = 1e300, all = 1e300;
    const FeatureResult result =
        measure_edge(a, b, NormalCap{}, centres, params, SampledMinima{entry, all});
    // The line bound's exact minimum, at the middle: 0.8 m along from both centres.
    const long double along = 0.5L * (L + 0.1L);
    const long double exact = sqrtl((long double)outer * outer - along * along) - off - r;
    EXPECT_LE((long double)result.clearance, exact + 1e-15L) << off;
    EXPECT_GT((long double)result.clearance, exact - 1e-7L) << off;  // and close to it
  }
}

double area(const Piece& t) {
  return 0.5 * (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]).norm();
}

// Barycentric coordinates of q (in the plane of t).
Vec3 barycentric(const Piece& t, const Vec3& q) {
  const Vec3 n = (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]);
  const double twice = n.squaredNorm();
  const double l1 = (q - t.p[0]).cross(t.p[2] - t.p[0]).dot(n) / twice;
  const double l2 = (t.p[1] - t.p[0]).cross(q - t.p[0]).dot(n) / twice;
  return Vec3(1.0 - l1 - l2, l1, l2);
}

double longest_edge(const Piece& t) {
  return std::max({(t.p[1] - t.p[0]).norm(), (t.p[2] - t.p[1]).norm(), (t.p[0] - t.p[2]).norm()});
}

TEST(MeshPieces, SplitChildrenTileTheirPieceSliversIncluded) {
  std::mt19937 rng(43);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 b = a.unitOrthogonal();
    const double length = std::pow(10.0, 2.0 * u(rng));                        // 1 to 100 m
    const double width = length * std::pow(10.0, -4.0 * u(rng));               // aspect up to 1e4
    const double apex = trial % 3 == 0 ? 0.0 : trial % 3 == 1 ? 1.0 : u(rng);  // right or not
    Piece t;
    t.p[0] = Vec3(g(rng), g(rng), g(rng));
    t.p[1] = t.p[0] + length * a;
    t.p[2] = t.p[0] + apex * length * a + width * b;
    std::vector<Piece> children;
    split_triangle(t.p, [&](const Vec3(&c)[3]) { children.push_back({{c[0], c[1], c[2]}}); });
    ASSERT_GE(children.size(), 2u);
    double total = 0.0;
    for (const Piece& c : children) {
      total += area(c);
      for (const Vec3& p : c.p) {
        EXPECT_GE(barycentric(t, p).minCoeff(), -1e-9) << trial;
      }
    }
    EXPECT_NEAR(total, area(t), 1e-9 * area(t)) << trial;
    // Random points of the piece lie in a child (children inside the piece with the same total
    // area tile it; this checks it directly).
    for (int k = 0; k < 50; ++k) {
      double x = u(rng), y = u(rng);
      if (x + y > 1.0) x = 1.0 - x, y = 1.0 - y;
      const Vec3 q = t.p[0] + x * (t.p[1] - t.p[0]) + y * (t.p[2] - t.p[0]);
      bool found = false;
      for (const Piece& c : children) found = found || barycentric(c, q).minCoeff() >= -1e-9;
      EXPECT_TRUE(found) << trial;
    }
  }
}

TEST(MeshPieces, SliversReachTheSpacingInFewerPiecesThanBisection) {
  // Half of a 100 m x 0.3 m face, split until every piece is at most 10 cm long. Longest-edge
  // bisection alone keeps slivers; cutting them across takes fewer pieces (and the certificate
  // of a 100 m box mesh 4 times less time: docs/benchmarks.md, "Meshes").
  Piece root{{Vec3(0, 0, 0), Vec3(100, 0, 0), Vec3(100, 0.3, 0)}};
  auto count = [&](auto&& split) {
    std::vector<Piece> stack{root};
    long leaves = 0;
    while (!stack.empty()) {
      const Piece t = stack.back();
      stack.pop_back();
      if (longest_edge(t) <= 0.1) {
        ++leaves;
        continue;
      }
      split(t, stack);
    }
    return leaves;
  };
  const long split = count([](const Piece& t, std::vector<Piece>& out) {
    split_triangle(t.p, [&](const Vec3(&c)[3]) { out.push_back({{c[0], c[1], c[2]}}); });
  });
  const long bisection = count([](const Piece& t, std::vector<Piece>& out) {
    int k = 0;
    for (int e = 1; e < 3; ++e) {
      if ((t.p[(e + 1) % 3] - t.p[e]).squaredNorm() > (t.p[(k + 1) % 3] - t.p[k]).squaredNorm())
        k = e;
    }
    const Vec3 m = 0.5 * (t.p[k] + t.p[(k + 1) % 3]);
    out.push_back({{t.p[k], m, t.p[(k + 2) % 3]}});
    out.push_back({{m, t.p[(k + 1) % 3], t.p[(k + 2) % 3]}});
  });
  std::cout << "[pieces] 100 m x 0.3 m sliver to 10 cm: split " << split << ", bisection "
            << bisection << "\n";
  EXPECT_LT(split, bisection * 3 / 4);
}

}  // namespace
}  // namespace sphereguard::internal
