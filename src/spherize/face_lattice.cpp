#include "sphereguard/spherize/face_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

using Vec2 = Eigen::Vector2d;

// Number of equal steps of at most `step` that span `length` (at least one).
int steps_for(double length, double step) {
  return std::max(1, static_cast<int>(std::ceil(length / step - 1e-12)));
}

// Triangulates the strip between two rows of point indices sorted by a, both spanning [0, Lu].
void zip_rows(const std::vector<Vec2>& points, const std::vector<std::uint32_t>& lower,
              const std::vector<std::uint32_t>& upper, FaceLattice& out) {
  std::size_t i = 0, j = 0;
  while (i + 1 < lower.size() || j + 1 < upper.size()) {
    // Advance the row whose next point makes the shorter new diagonal (a greedy Delaunay choice).
    bool advance_lower = j + 1 >= upper.size();
    if (i + 1 < lower.size() && j + 1 < upper.size()) {
      advance_lower = (points[lower[i + 1]] - points[upper[j]]).squaredNorm() <=
                      (points[upper[j + 1]] - points[lower[i]]).squaredNorm();
    }
    if (advance_lower) {
      out.triangles.push_back({lower[i], lower[i + 1], upper[j]});
      ++i;
    } else {
      out.triangles.push_back({lower[i], upper[j + 1], upper[j]});
      ++j;
    }
  }
}

double min_vertex_distance(const Vec2& x, const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min({(x - a).norm(), (x - b).norm(), (x - c).norm()});
}

// Closed lattice with `columns` steps along u and `rows` steps along v (rows even for hex).
FaceLattice build_lattice(double length_u, double length_v, bool hex, int columns, int rows) {
  const double a_step = length_u / columns;
  const double b_step = length_v / rows;

  FaceLattice out;
  std::vector<std::uint32_t> previous, current;
  for (int row = 0; row <= rows; ++row) {
    const double b = row == rows ? length_v : row * b_step;
    // Hex: odd interior rows are shifted by half a step; the boundary rows stay aligned so that the
    // rectangle's edges carry evenly spaced centres. Shifted rows keep their end points.
    const bool shifted = hex && (row % 2 == 1);
    current.clear();
    auto add = [&](double a) {
      current.push_back(static_cast<std::uint32_t>(out.points.size()));
      out.points.emplace_back(a, b);
    };
    if (shifted) {
      add(0.0);
      for (int k = 0; k < columns; ++k) add((k + 0.5) * a_step);
      add(length_u);
    } else {
      for (int k = 0; k <= columns; ++k) add(k == columns ? length_u : k * a_step);
    }
    if (row > 0) zip_rows(out.points, previous, current, out);
    previous.swap(current);
  }
  return out;
}

// Points of a hex (rows + 1 rows alternating columns + 1 and columns + 2) or square lattice.
std::size_t lattice_size(bool hex, int columns, int rows) {
  if (!hex) return static_cast<std::size_t>(columns + 1) * (rows + 1);
  return static_cast<std::size_t>(rows / 2 + 1) * (columns + 1) +
         static_cast<std::size_t>(rows / 2) * (columns + 2);
}

int even_rows(bool hex, int rows) {
  return hex && rows % 2 == 1 ? rows + 1 : rows;
}

}  // namespace

FaceLattice make_face_lattice(double length_u, double length_v, Layout layout, double spacing) {
  require_positive(length_u, "face length u");
  require_positive(length_v, "face length v");
  require_positive(spacing, "face spacing");
  const bool hex = layout == Layout::kHex;
  const int columns = steps_for(length_u, spacing);
  // An even row count keeps both boundary rows of a hex lattice aligned with the corners.
  const int rows =
      even_rows(hex, steps_for(length_v, hex ? spacing * std::sqrt(3.0) / 2.0 : spacing));
  return build_lattice(length_u, length_v, hex, columns, rows);
}

FaceLattice fit_face_lattice(double length_u, double length_v, Layout layout, double max_covering) {
  require_positive(length_u, "face length u");
  require_positive(length_v, "face length v");
  require_positive(max_covering, "face covering radius");
  const bool hex = layout == Layout::kHex;
  const double rho = max_covering;
  struct Choice {
    bool swap;
    int columns, rows;
    std::size_t size;
  } best{false, 0, 0, std::numeric_limits<std::size_t>::max()};
  for (const bool swap : {false, true}) {
    const double lu = swap ? length_v : length_u, lv = swap ? length_u : length_v;
    // In-row step a must stay below 2 rho; more columns allow taller rows, up to a point.
    const int first = static_cast<int>(std::floor(lu / (2.0 * rho))) + 1;
    for (int columns = first; columns <= first + 64; ++columns) {
      const double a = lu / columns;
      const double q = rho * rho - a * a / 4.0;
      if (q <= 0.0) continue;
      // Hex: interior triangles (base a, height h) have circumradius (a^2/4 + h^2) / (2h) <= rho;
      // boundary right triangles (legs a/2, h) need sqrt(a^2/4 + h^2) / 2 <= rho.
      // Square: cells a x h need sqrt(a^2 + h^2) / 2 <= rho.
      const double h_max =
          hex ? std::min(rho + std::sqrt(q), std::sqrt(4.0 * rho * rho - a * a / 4.0))
              : std::sqrt(4.0 * rho * rho - a * a);
      const int rows = even_rows(hex, steps_for(lv, h_max * (1.0 - 1e-12)));
      const std::size_t size = lattice_size(hex, columns, rows);
      if (size < best.size) best = {swap, columns, rows, size};
    }
  }
  if (!best.swap) return build_lattice(length_u, length_v, hex, best.columns, best.rows);
  FaceLattice out = build_lattice(length_v, length_u, hex, best.columns, best.rows);
  for (auto& p : out.points) p = Vec2(p.y(), p.x());
  return out;
}

double triangle_covering_radius(const Vec2& a, const Vec2& b, const Vec2& c) {
  // The farthest point from the vertex set lies on a Voronoi vertex inside the triangle (the
  // circumcentre) or where a bisector of two vertices crosses an edge; test all such candidates.
  // A triangle without an obtuse angle holds its circumcentre, the point farthest from all three
  // vertices: its covering radius is the circumradius |ab| |bc| |ca| / (4 area).
  const Vec2 ab = b - a, bc = c - b, ca = a - c;
  if (ab.dot(-ca) >= 0.0 && bc.dot(-ab) >= 0.0 && ca.dot(-bc) >= 0.0) {
    const double twice_area = std::abs(ab.x() * (-ca).y() - ab.y() * (-ca).x());
    if (twice_area > 0.0) {
      return std::sqrt(ab.squaredNorm() * bc.squaredNorm() * ca.squaredNorm()) / (2.0 * twice_area);
    }
  }
  const Vec2 vertices[3] = {a, b, c};
  double best = 0.0;
  const double area2 = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (std::abs(area2) > 0.0) {
    const double d = 2.0 * area2;
    const Vec2 ac = c - a;
    const Vec2 offset((ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm()) / d,
                      (ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / d);
    const Vec2 centre = a + offset;
    // Barycentric test for the circumcentre lying in the closed triangle.
    auto cross = [](const Vec2& p, const Vec2& q) { return p.x() * q.y() - p.y() * q.x(); };
    const double w0 = cross(b - centre, c - centre) / area2;
    const double w1 = cross(c - centre, a - centre) / area2;
    const double w2 = 1.0 - w0 - w1;
    if (w0 >= -1e-12 && w1 >= -1e-12 && w2 >= -1e-12) {
      best = std::max(best, min_vertex_distance(centre, a, b, c));
    }
  }
  for (int p = 0; p < 3; ++p) {
    for (int q = p + 1; q < 3; ++q) {
      const Vec2 mid = 0.5 * (vertices[p] + vertices[q]);
      const Vec2 dir = vertices[q] - vertices[p];  // bisector: (x - mid) . dir = 0
      for (int e = 0; e < 3; ++e) {
        const Vec2& s0 = vertices[e];
        const Vec2& s1 = vertices[(e + 1) % 3];
        const double denom = (s1 - s0).dot(dir);
        if (denom == 0.0) continue;
        const double t = (mid - s0).dot(dir) / denom;
        if (t < 0.0 || t > 1.0) continue;
        best = std::max(best, min_vertex_distance(s0 + t * (s1 - s0), a, b, c));
      }
    }
  }
  return best;
}

}  // namespace sphereguard
