#include "sphereguard/spherize/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sphereguard {

namespace {

using Vec2 = Eigen::Vector2d;

FeatureCoverage make_feature(std::string label, double covering, double off, double R, double r) {
  // A centre off its plane or line by `off` weakens the bound as if the sphere were `off` smaller.
  return {std::move(label), covering, off, guaranteed_clearance(R - off, r, covering)};
}

}  // namespace

void measure_rectangle(const SphereSet& spheres, const ExposedRect& rect,
                       const FaceLattice& lattice, std::span<const std::uint32_t> ids,
                       const std::string& label, SafetyCertificate& cert) {
  const double R = cert.env_radius, r = cert.robot_radius;
  const std::size_t n = lattice.points.size();

  // Face: in-plane coordinates of the stored centres, and how far they sit off the plane.
  std::vector<Vec2> local(n);
  double off_plane = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = spheres.center(ids[i]) - rect.origin;
    local[i] = Vec2(d.dot(rect.u), d.dot(rect.v));
    off_plane = std::max(off_plane, std::abs(d.dot(rect.normal)));
  }
  double covering = 0.0, area = 0.0;
  for (const auto& t : lattice.triangles) {
    const Vec2 &a = local[t[0]], &b = local[t[1]], &c = local[t[2]];
    covering = std::max(covering, triangle_covering_radius(a, b, c));
    // The tiling is checked on the exact lattice coordinates, the radius on the stored centres.
    const Vec2 &ea = lattice.points[t[0]], &eb = lattice.points[t[1]], &ec = lattice.points[t[2]];
    area += 0.5 * std::abs((eb - ea).x() * (ec - ea).y() - (eb - ea).y() * (ec - ea).x());
  }
  const double expected_area = rect.length_u * rect.length_v;
  if (std::abs(area - expected_area) > 1e-9 * expected_area) {
    throw std::logic_error("coverage: lattice triangles of " + label + " do not tile the face");
  }
  cert.faces.push_back(make_feature(label, covering, off_plane, R, r));

  // Edges: the centres on each side, their spacing along it and their offset from it.
  struct Side {
    Vec3 start, dir;
    double length;
    int coord;     // 0: a, 1: b
    double value;  // lattice coordinate that marks the side
  };
  const Vec3 o = rect.origin, u = rect.u, v = rect.v;
  const double lu = rect.length_u, lv = rect.length_v;
  const Side sides[4] = {{o, u, lu, 1, 0.0},
                         {o + lv * v, u, lu, 1, lv},
                         {o, v, lv, 0, 0.0},
                         {o + lu * u, v, lv, 0, lu}};
  std::vector<double> along;
  for (int k = 0; k < 4; ++k) {
    const Side& side = sides[k];
    along.clear();
    double off_line = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (lattice.points[i][side.coord] != side.value) continue;
      const Vec3 d = spheres.center(ids[i]) - side.start;
      const double t = d.dot(side.dir);
      along.push_back(t);
      off_line = std::max(off_line, (d - t * side.dir).norm());
    }
    std::sort(along.begin(), along.end());
    double edge_covering = side.length;  // no centre at all: the whole edge is uncovered
    if (!along.empty()) {
      edge_covering =
          std::max(std::max(along.front(), 0.0), std::max(side.length - along.back(), 0.0));
      for (std::size_t i = 1; i < along.size(); ++i) {
        edge_covering = std::max(edge_covering, 0.5 * (along[i] - along[i - 1]));
      }
    }
    cert.edges.push_back(
        make_feature(label + " edge " + std::to_string(k), edge_covering, off_line, R, r));
  }

  // Vertices: each corner must carry a centre.
  const Vec2 corners[4] = {{0.0, 0.0}, {lu, 0.0}, {0.0, lv}, {lu, lv}};
  for (int k = 0; k < 4; ++k) {
    double offset = std::numeric_limits<double>::infinity();
    const Vec3 corner = o + corners[k].x() * u + corners[k].y() * v;
    for (std::size_t i = 0; i < n; ++i) {
      if (lattice.points[i] == corners[k]) offset = (spheres.center(ids[i]) - corner).norm();
    }
    // A centre at the vertex gives |p - v| >= R + r - offset, so a clearance of R - offset.
    cert.vertices.push_back({label + " corner " + std::to_string(k), offset, 0.0, R - offset});
  }
}

}  // namespace sphereguard
