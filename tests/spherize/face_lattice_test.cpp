// Face lattices and the exact triangle covering radius, checked against brute-force sampling.
#include "sphereguard/spherize/face_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/spacing.hpp"

namespace sphereguard {
namespace {

using Vec2 = Eigen::Vector2d;

// Brute-force loops use plain doubles: they stay fast in Debug + sanitizer builds.
inline double dist2(double x, double y, const Vec2& p) {
  return (x - p.x()) * (x - p.x()) + (y - p.y()) * (y - p.y());
}

// Max over a barycentric grid (n subdivisions, edges included) plus random points of the distance
// to the nearest vertex: a lower bound of the covering radius that converges to it.
double sampled_triangle_radius(const Vec2& a, const Vec2& b, const Vec2& c, int n,
                               std::mt19937& rng) {
  const double ux = b.x() - a.x(), uy = b.y() - a.y(), vx = c.x() - a.x(), vy = c.y() - a.y();
  double best = 0.0;
  auto sample = [&](double u, double v) {
    const double x = a.x() + u * ux + v * vx, y = a.y() + u * uy + v * vy;
    best = std::max(best, std::min({dist2(x, y, a), dist2(x, y, b), dist2(x, y, c)}));
  };
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) sample(double(i) / n, double(j) / n);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 10000; ++k) {
    double u = unit(rng), v = unit(rng);
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
    sample(u, v);
  }
  return std::sqrt(best);
}

double longest_edge(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
}

void expect_matches_sampling(const Vec2& a, const Vec2& b, const Vec2& c, std::mt19937& rng,
                             const char* kind) {
  constexpr int n = 300;
  const double exact = triangle_covering_radius(a, b, c);
  const double sampled = sampled_triangle_radius(a, b, c, n, rng);
  // The nearest-vertex distance is 1-Lipschitz: a grid of step L/n is within L/n of the maximum.
  const double tolerance = 1.5 * longest_edge(a, b, c) / n;
  EXPECT_GE(exact, sampled - 1e-12)
      << kind << " triangle " << a.transpose() << " | " << b.transpose() << " | " << c.transpose();
  EXPECT_LE(exact - sampled, tolerance)
      << kind << " triangle " << a.transpose() << " | " << b.transpose() << " | " << c.transpose();
  // The result does not depend on the vertex order.
  EXPECT_NEAR(triangle_covering_radius(c, a, b), exact, 1e-12);
  EXPECT_NEAR(triangle_covering_radius(b, a, c), exact, 1e-12);
}

TEST(TriangleCoveringRadius, KnownValues) {
  // Equilateral: circumradius a / sqrt(3).
  EXPECT_NEAR(triangle_covering_radius({0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}),
              1 / std::sqrt(3.0), 1e-12);
  // Right triangle: half the hypotenuse (the circumcentre is its midpoint).
  EXPECT_NEAR(triangle_covering_radius({0, 0}, {3, 0}, {0, 4}), 2.5, 1e-12);
  // Obtuse (0,0) (2,0) (1,0.2): the circumcentre lies outside; the farthest point is where the
  // bisector of a short side meets the long side, at distance |side| / 2 / cos(base angle).
  const double side = std::hypot(1.0, 0.2);
  EXPECT_NEAR(triangle_covering_radius({0, 0}, {2, 0}, {1, 0.2}), side * side / 2.0, 1e-12);
  // Degenerate (collinear) triangle: half the longest gap.
  EXPECT_NEAR(triangle_covering_radius({0, 0}, {1, 0}, {3, 0}), 1.0, 1e-12);
}

TEST(TriangleCoveringRadius, MatchesBruteForceOnRandomTriangles) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), angle(0.0, 2 * M_PI);
  std::uniform_real_distribution<double> scale(0.01, 2.0);
  int acute = 0, obtuse = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Vec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng)), c(coord(rng), coord(rng));
    const double angle_a = std::acos((b - a).normalized().dot((c - a).normalized()));
    const double angle_b = std::acos((a - b).normalized().dot((c - b).normalized()));
    const double max_angle = std::max({angle_a, angle_b, M_PI - angle_a - angle_b});
    (max_angle > M_PI / 2 ? obtuse : acute)++;
    expect_matches_sampling(a, b, c, rng, "random");
  }
  EXPECT_GT(acute, 5);
  EXPECT_GT(obtuse, 5);
  for (int trial = 0; trial < 20; ++trial) {
    // Right triangles with random legs and orientation.
    const double lx = scale(rng), ly = scale(rng), t = angle(rng);
    const Vec2 o(coord(rng), coord(rng));
    const Vec2 ex(std::cos(t), std::sin(t)), ey(-std::sin(t), std::cos(t));
    expect_matches_sampling(o, o + lx * ex, o + ly * ey, rng, "right");
    EXPECT_NEAR(triangle_covering_radius(o, o + lx * ex, o + ly * ey), std::hypot(lx, ly) / 2.0,
                1e-9);
    // Thin triangles: a long base and an apex barely above it, apex anywhere along the base.
    const double base = scale(rng), height = base * 1e-3 * (1 + trial);
    const double along = coord(rng) * 0.6 * base;
    expect_matches_sampling(o, o + base * ex, o + (0.5 * base + along) * ex + height * ey, rng,
                            "thin");
    // Thin acute: a needle (short base, long height).
    expect_matches_sampling(o, o + 0.01 * base * ex, o + 0.005 * base * ex + base * ey, rng,
                            "needle");
  }
}

// ---------------------------------------------------------------------------------------------

double triangle_area(const FaceLattice& lattice, const std::array<std::uint32_t, 3>& t) {
  const Vec2 &a = lattice.points[t[0]], &b = lattice.points[t[1]], &c = lattice.points[t[2]];
  return 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

bool in_triangle(double x, double y, const Vec2& a, const Vec2& b, const Vec2& c, double tol) {
  auto cross = [](double px, double py, double qx, double qy) { return px * qy - py * qx; };
  const double area = cross(b.x() - a.x(), b.y() - a.y(), c.x() - a.x(), c.y() - a.y());
  const double w0 = cross(b.x() - x, b.y() - y, c.x() - x, c.y() - y) / area;
  const double w1 = cross(c.x() - x, c.y() - y, a.x() - x, a.y() - y) / area;
  const double w2 = 1.0 - w0 - w1;
  return w0 >= -tol && w1 >= -tol && w2 >= -tol;
}

// Points on one side of the rectangle, sorted along it.
std::vector<double> side_points(const FaceLattice& lattice, int coord, double value) {
  std::vector<double> out;
  for (const Vec2& p : lattice.points) {
    if (p[coord] == value) out.push_back(p[1 - coord]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Structural checks: points in the closed rectangle, triangles over those points that tile it,
// corners present, each side carries centres from end to end with gaps <= max_gap.
void expect_closed_tiling(const FaceLattice& lattice, double lu, double lv, double max_gap,
                          std::mt19937& rng) {
  ASSERT_FALSE(lattice.points.empty());
  ASSERT_FALSE(lattice.triangles.empty());
  for (const Vec2& p : lattice.points) {
    ASSERT_GE(p.x(), 0.0);
    ASSERT_LE(p.x(), lu);
    ASSERT_GE(p.y(), 0.0);
    ASSERT_LE(p.y(), lv);
  }
  std::vector<int> used(lattice.points.size(), 0);
  double area = 0.0;
  for (const auto& t : lattice.triangles) {
    for (const std::uint32_t i : t) {
      ASSERT_LT(i, lattice.points.size());
      used[i] = 1;
    }
    const double a = triangle_area(lattice, t);
    EXPECT_GT(a, 0.0) << "degenerate triangle";
    area += a;
  }
  EXPECT_NEAR(area, lu * lv, 1e-9 * lu * lv);
  for (std::size_t i = 0; i < used.size(); ++i) EXPECT_TRUE(used[i]) << "point " << i << " unused";
  for (const Vec2& corner : {Vec2(0, 0), Vec2(lu, 0), Vec2(0, lv), Vec2(lu, lv)}) {
    EXPECT_NE(std::find(lattice.points.begin(), lattice.points.end(), corner), lattice.points.end())
        << "corner " << corner.transpose() << " missing";
  }
  struct Side {
    int coord;
    double value, length;
  };
  for (const Side& side : {Side{1, 0.0, lu}, Side{1, lv, lu}, Side{0, 0.0, lv}, Side{0, lu, lv}}) {
    const std::vector<double> along = side_points(lattice, side.coord, side.value);
    ASSERT_GE(along.size(), 2u);
    EXPECT_EQ(along.front(), 0.0);
    EXPECT_EQ(along.back(), side.length);
    for (std::size_t i = 1; i < along.size(); ++i) {
      EXPECT_LE(along[i] - along[i - 1], max_gap * (1 + 1e-12)) << "gap on a side";
    }
  }
  // Area sum + every sample inside some triangle = a tiling (overlaps would exceed the area).
  std::uniform_real_distribution<double> ua(0.0, lu), ub(0.0, lv);
  for (int k = 0; k < 300; ++k) {
    const double x = ua(rng), y = ub(rng);
    bool inside = false;
    for (const auto& t : lattice.triangles) {
      if (in_triangle(x, y, lattice.points[t[0]], lattice.points[t[1]], lattice.points[t[2]],
                      1e-9)) {
        inside = true;
        break;
      }
    }
    ASSERT_TRUE(inside) << "sample (" << x << ", " << y << ") in no triangle";
  }
}

// Brute-force covering radius of the point set over the closed rectangle: the largest distance from
// a dense set of samples (grid with the boundary, plus random points) to the nearest lattice point.
// A bucket grid of cell `cell` answers nearest queries exactly up to distance `cell`; beyond that
// the result is reported as infinity (which fails every test that calls this).
double sampled_covering_radius(const FaceLattice& lattice, double lu, double lv, double cell,
                               int mu, int mv, std::mt19937& rng) {
  const int nu = std::max(1, int(std::ceil(lu / cell))),
            nv = std::max(1, int(std::ceil(lv / cell)));
  std::vector<std::vector<std::uint32_t>> buckets(static_cast<std::size_t>(nu) * nv);
  auto bucket_of = [&](const Vec2& p, int& iu, int& iv) {
    iu = std::clamp(int(p.x() / cell), 0, nu - 1);
    iv = std::clamp(int(p.y() / cell), 0, nv - 1);
  };
  for (std::uint32_t i = 0; i < lattice.points.size(); ++i) {
    int iu, iv;
    bucket_of(lattice.points[i], iu, iv);
    buckets[static_cast<std::size_t>(iv) * nu + iu].push_back(i);
  }
  auto nearest = [&](const Vec2& x) {
    int iu, iv;
    bucket_of(x, iu, iv);
    double best = std::numeric_limits<double>::infinity();
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const int bu = iu + du, bv = iv + dv;
        if (bu < 0 || bv < 0 || bu >= nu || bv >= nv) continue;
        for (const std::uint32_t i : buckets[static_cast<std::size_t>(bv) * nu + bu]) {
          best = std::min(best, dist2(x.x(), x.y(), lattice.points[i]));
        }
      }
    }
    best = std::sqrt(best);
    return best <= cell ? best : std::numeric_limits<double>::infinity();
  };
  double worst = 0.0;
  for (int i = 0; i <= mu; ++i) {
    for (int j = 0; j <= mv; ++j) worst = std::max(worst, nearest(Vec2(lu * i / mu, lv * j / mv)));
  }
  std::uniform_real_distribution<double> ua(0.0, lu), ub(0.0, lv);
  for (int k = 0; k < mu * mv / 2; ++k) {
    worst = std::max(worst, nearest(Vec2(ua(rng), ub(rng))));
  }
  return worst;
}

double exact_lattice_radius(const FaceLattice& lattice) {
  double radius = 0.0;
  for (const auto& t : lattice.triangles) {
    radius = std::max(radius, triangle_covering_radius(lattice.points[t[0]], lattice.points[t[1]],
                                                       lattice.points[t[2]]));
  }
  return radius;
}

TEST(MakeFaceLattice, SquareGridFitsExactly) {
  // 2.0 x 2.4 at 0.08: 25 x 30 cells, 26 x 31 points, each cell's centre 0.08 / sqrt(2) away.
  const FaceLattice lattice = make_face_lattice(2.0, 2.4, Layout::kSquare, 0.08);
  EXPECT_EQ(lattice.points.size(), 26u * 31u);
  EXPECT_EQ(lattice.triangles.size(), 2u * 25u * 30u);
  EXPECT_NEAR(exact_lattice_radius(lattice), 0.08 / std::sqrt(2.0), 1e-12);
  std::mt19937 rng(1);
  expect_closed_tiling(lattice, 2.0, 2.4, 0.08, rng);
}

TEST(MakeFaceLattice, SpacingIsRoundedDown) {
  // 0.30 at 0.08 -> 4 steps of 0.075 (never more than the requested spacing).
  const FaceLattice lattice = make_face_lattice(0.30, 0.30, Layout::kSquare, 0.08);
  EXPECT_EQ(lattice.points.size(), 25u);
  const std::vector<double> along = side_points(lattice, 1, 0.0);
  ASSERT_EQ(along.size(), 5u);
  EXPECT_NEAR(along[1] - along[0], 0.075, 1e-15);
}

TEST(MakeFaceLattice, ClosedTilingForManySizes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> size(0.005, 1.5), unit(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    // Spacing log-uniform in [max(L / 30, 0.005), 0.3]: up to 30 steps along the longer side.
    const double lu = size(rng), lv = size(rng);
    const double lo = std::log(std::max(std::max(lu, lv) / 30.0, 0.005)), hi = std::log(0.3);
    const double d = std::exp(lo + unit(rng) * (hi - lo));
    for (const Layout layout : {Layout::kHex, Layout::kSquare}) {
      SCOPED_TRACE(::testing::Message()
                   << layout_name(layout) << " " << lu << " x " << lv << " at " << d);
      const FaceLattice lattice = make_face_lattice(lu, lv, layout, d);
      // Hex rows keep their end points, so u-sides have gaps <= d and v-sides <= row height.
      expect_closed_tiling(lattice, lu, lv, d, rng);
      // Covering radius of a lattice at spacing d: at most d / sqrt(3) (hex) or d / sqrt(2)
      // (square), plus the half-step end cells of shifted hex rows.
      const double radius = exact_lattice_radius(lattice);
      const double bound = layout == Layout::kHex ? d / std::sqrt(3.0) : d / std::sqrt(2.0);
      EXPECT_LE(radius, bound * (1 + 1e-9));
    }
  }
}

TEST(MakeFaceLattice, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_face_lattice(0.0, 1.0, Layout::kHex, 0.05), InputError);
  EXPECT_THROW(make_face_lattice(1.0, -1.0, Layout::kHex, 0.05), InputError);
  EXPECT_THROW(make_face_lattice(1.0, 1.0, Layout::kSquare, 0.0), InputError);
  EXPECT_THROW(make_face_lattice(1.0, 1.0, Layout::kSquare, nan), InputError);
  EXPECT_THROW(fit_face_lattice(nan, 1.0, Layout::kHex, 0.04), InputError);
  EXPECT_THROW(fit_face_lattice(1.0, 1.0, Layout::kHex, -0.04), InputError);
  EXPECT_THROW(fit_face_lattice(1.0, 1.0, Layout::kHex, std::numeric_limits<double>::infinity()),
               InputError);
}

struct FitCase {
  double lu, lv, rho;
};

void expect_fit_covers(const FitCase& c, Layout layout, std::mt19937& rng) {
  SCOPED_TRACE(::testing::Message()
               << layout_name(layout) << " " << c.lu << " x " << c.lv << " rho " << c.rho);
  const FaceLattice lattice = fit_face_lattice(c.lu, c.lv, layout, c.rho);
  expect_closed_tiling(lattice, c.lu, c.lv, 2.0 * c.rho, rng);
  // Brute force on the point set alone (not the triangles): dense samples, step <= rho / 8 (the
  // grid is capped at 400 x 400 for the 2.0 x 2.4 m face: step rho / 6 there).
  const int mu = std::clamp(int(std::ceil(8.0 * c.lu / c.rho)), 20, 400);
  const int mv = std::clamp(int(std::ceil(8.0 * c.lv / c.rho)), 20, 400);
  const double sampled = sampled_covering_radius(lattice, c.lu, c.lv, c.rho, mu, mv, rng);
  EXPECT_LE(sampled, c.rho * (1 + 1e-12));
  // The exact (triangle) radius agrees with the samples from above, within the sample step.
  const double exact = exact_lattice_radius(lattice);
  EXPECT_LE(exact, c.rho * (1 + 1e-12));
  EXPECT_GE(exact, sampled - 1e-12);
}

TEST(FitFaceLattice, CoversEveryRectangleWithinTheTarget) {
  std::mt19937 rng(2024);
  const double s = spacing_rule(0.02, 0.044, 0.006).s * (1 - 1e-3);
  std::vector<FitCase> cases = {
      {0.012, 2.0, s},     {2.0, 0.012, s},   {0.02, 0.30, s},     {0.30, 0.02, s},
      {2.0, 0.56, s},      {0.56, 2.0, s},    {2.0, 2.4, s},       {0.001, 0.003, s},
      {0.0005, 0.0005, s}, {0.079, 0.079, s}, {0.0799, 0.0801, s}, {0.2, 2.4, s},
      {0.144, 2.0, s},     {1.0, 1.0, s},     {0.05, 0.05, 0.001}, {0.3, 0.02, 0.002}};
  std::uniform_real_distribution<double> log_size(std::log(0.002), std::log(1.2));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    const double lu = std::exp(log_size(rng)), lv = std::exp(log_size(rng));
    // rho log-uniform in [max(L / 50, 0.002), 0.2]: up to 50 cells along the longer side.
    const double lo = std::log(std::max(std::max(lu, lv) / 50.0, 0.002)), hi = std::log(0.2);
    cases.push_back({lu, lv, std::exp(lo + unit(rng) * (hi - lo))});
  }
  for (const FitCase& c : cases) {
    expect_fit_covers(c, Layout::kHex, rng);
    expect_fit_covers(c, Layout::kSquare, rng);
  }
}

TEST(FitFaceLattice, ThinFaceIsASingleRowPairWithinTarget) {
  // A 0.012 x 2.0 web edge face: one strip, both long sides carry centres <= 2 s apart.
  const double s = spacing_rule(0.02, 0.044, 0.006).s * (1 - 1e-3);
  for (const Layout layout : {Layout::kHex, Layout::kSquare}) {
    const FaceLattice lattice = fit_face_lattice(0.012, 2.0, layout, s);
    EXPECT_LE(exact_lattice_radius(lattice), s);
    // A line of points 2 s apart covers a strip of width w at radius sqrt(s^2 + (w/2)^2) > s, so
    // both sides are needed, and not many more points than two such lines.
    const std::size_t line = static_cast<std::size_t>(std::ceil(2.0 / (2.0 * s))) + 1;
    EXPECT_GE(lattice.points.size(), 2 * line);
    EXPECT_LE(lattice.points.size(), 3 * line);
  }
}

TEST(FitFaceLattice, HexUsesFewerPointsThanSquareOnLargeFaces) {
  const double s = spacing_rule(0.02, 0.044, 0.006).s * (1 - 1e-3);
  for (const auto& [lu, lv] :
       {std::pair{1.0, 1.0}, std::pair{2.0, 2.4}, std::pair{2.0, 0.56}, std::pair{0.5, 3.0}}) {
    const std::size_t hex = fit_face_lattice(lu, lv, Layout::kHex, s).points.size();
    const std::size_t square = fit_face_lattice(lu, lv, Layout::kSquare, s).points.size();
    EXPECT_LT(hex, square) << lu << " x " << lv;
    // Far from the boundary the densities are 2 / (3 sqrt(3) s^2) and 1 / (2 s^2): ratio 0.77.
    if (lu * lv >= 4.0) {
      EXPECT_LT(double(hex) / double(square), 0.85) << lu << " x " << lv;
    }
  }
}

TEST(FitFaceLattice, NoMorePointsThanTheNominalLattice) {
  // The fit tries every column count, so it never needs more points than the lattice laid at the
  // layout's nominal spacing (which also meets the target).
  const SpacingRule rule = spacing_rule(0.02, 0.044, 0.006);
  const double s = rule.s * (1 - 1e-3);
  for (const auto& [lu, lv] : {std::pair{1.0, 1.0}, std::pair{2.0, 2.4}, std::pair{0.3, 2.0}}) {
    for (const Layout layout : {Layout::kHex, Layout::kSquare}) {
      const FaceLattice nominal =
          make_face_lattice(lu, lv, layout, layout_spacing(rule, layout) * (1 - 1e-3));
      ASSERT_LE(exact_lattice_radius(nominal), s * (1 + 1e-9));
      EXPECT_LE(fit_face_lattice(lu, lv, layout, s).points.size(), nominal.points.size())
          << layout_name(layout) << " " << lu << " x " << lv;
    }
  }
}

}  // namespace
}  // namespace sphereguard
