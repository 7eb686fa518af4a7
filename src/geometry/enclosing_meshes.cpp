#include "sphereguard/geometry/enclosing_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

void require_positive(double value, const char* what) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(std::string("enclosing mesh: ") + what +
                     " must be a positive number (m), got " + std::to_string(value));
  }
}

// A ring of `sides` vertices at z, circumscribing a circle of `radius` (its edges touch it).
void add_ring(TriangleMesh& mesh, double radius, int sides, double z) {
  const double step = 2.0 * std::numbers::pi / sides;
  const double out = radius / std::cos(step / 2.0);
  for (int i = 0; i < sides; ++i) {
    mesh.vertices.emplace_back(out * std::cos(i * step), out * std::sin(i * step), z);
  }
}

// The fan that closes a ring starting at vertex `first` around vertex `centre`; `up`: facing +z.
void add_fan(TriangleMesh& mesh, std::uint32_t centre, std::uint32_t first, int sides, bool up) {
  for (int i = 0; i < sides; ++i) {
    const std::uint32_t a = first + i, b = first + (i + 1) % sides;
    mesh.triangles.push_back(up ? std::array{centre, a, b} : std::array{centre, b, a});
  }
}

// The icosahedron with unit vertices, triangles facing outward.
TriangleMesh unit_icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  for (const auto& [x, y, z] : std::initializer_list<std::array<double, 3>>{{-1, t, 0},
                                                                            {1, t, 0},
                                                                            {-1, -t, 0},
                                                                            {1, -t, 0},
                                                                            {0, -1, t},
                                                                            {0, 1, t},
                                                                            {0, -1, -t},
                                                                            {0, 1, -t},
                                                                            {t, 0, -1},
                                                                            {t, 0, 1},
                                                                            {-t, 0, -1},
                                                                            {-t, 0, 1}}) {
    m.vertices.push_back(Vec3(x, y, z).normalized());
  }
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  return m;
}

// Splits every triangle into four, the new vertices pushed onto the unit sphere.
TriangleMesh subdivide(const TriangleMesh& in) {
  TriangleMesh out{in.vertices, {}};
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
  const auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    const auto [it, added] = middle.try_emplace(key, std::uint32_t(out.vertices.size()));
    if (added) out.vertices.push_back((in.vertices[a] + in.vertices[b]).normalized());
    return it->second;
  };
  for (const auto& [a, b, c] : in.triangles) {
    const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.triangles.insert(out.triangles.end(),
                         {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
  }
  return out;
}

// The smallest distance from the origin to a face plane of a mesh with unit vertices.
double min_face_distance(const TriangleMesh& m) {
  double d = 1.0;
  for (const auto& [a, b, c] : m.triangles) {
    const Vec3 n =
        (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]).normalized();
    d = std::min(d, std::abs(n.dot(m.vertices[a])));
  }
  return d;
}

// The side of a prism (taper 0) or pyramid (taper 1) of `sides` faces around a circle of
// `radius`, from z = -length / 2 to +length / 2, in rows about as tall as a face is wide: the
// triangles stay well shaped, so that measuring the covering of each stays cheap. The bottom ring
// starts at the mesh's first new vertex; a pyramid ends in one tip vertex (the last).
void add_side(TriangleMesh& mesh, double radius, double length, int sides, double taper) {
  const double chord =
      2.0 * radius / std::cos(std::numbers::pi / sides) * std::sin(std::numbers::pi / sides);
  // At most 2^20 quads, so that a huge shape stays a bounded mesh (thin triangles then).
  const double max_rows = static_cast<double>((1 << 20) / sides);
  const int rows = static_cast<int>(std::clamp(std::ceil(length / chord), 1.0, max_rows));
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  const int rings = taper > 0.0 ? rows : rows + 1;  // a pyramid's last ring is its tip
  for (int k = 0; k < rings; ++k) {
    add_ring(mesh, radius * (1.0 - taper * k / rows), sides, -length / 2.0 + length * k / rows);
  }
  for (int k = 0; k + 1 < rings; ++k) {
    const std::uint32_t lo = first + k * sides, hi = lo + sides;
    for (int i = 0; i < sides; ++i) {
      const std::uint32_t j = (i + 1) % sides;
      mesh.triangles.push_back({lo + i, lo + j, hi + j});
      mesh.triangles.push_back({lo + i, hi + j, hi + i});
    }
  }
  if (taper > 0.0) {
    const auto tip = static_cast<std::uint32_t>(mesh.vertices.size());
    mesh.vertices.emplace_back(0.0, 0.0, length / 2.0);
    add_fan(mesh, tip, first + (rings - 1) * sides, sides, true);
  }
}

}  // namespace

int enclosing_polygon_sides(double radius, double tolerance) {
  require_positive(radius, "radius");
  require_positive(tolerance, "tolerance");
  int sides = 8;
  while (sides < 1024 && radius * (1.0 / std::cos(std::numbers::pi / sides) - 1.0) > tolerance) {
    sides *= 2;
  }
  return sides;
}

TriangleMesh enclosing_cylinder(double radius, double length, double tolerance) {
  require_positive(length, "length");
  const int n = enclosing_polygon_sides(radius, tolerance);
  TriangleMesh mesh;
  add_side(mesh, radius, length, n, 0.0);  // bottom ring first, top ring last
  const auto top = static_cast<std::uint32_t>(mesh.vertices.size() - n);
  mesh.vertices.emplace_back(0.0, 0.0, -length / 2.0);
  mesh.vertices.emplace_back(0.0, 0.0, length / 2.0);
  add_fan(mesh, top + n, 0, n, false);
  add_fan(mesh, top + n + 1, top, n, true);
  return mesh;
}

TriangleMesh enclosing_cone(double radius, double length, double tolerance) {
  require_positive(length, "length");
  const int n = enclosing_polygon_sides(radius, tolerance);
  TriangleMesh mesh;
  add_side(mesh, radius, length, n, 1.0);
  const auto centre = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, -length / 2.0);
  add_fan(mesh, centre, 0, n, false);
  return mesh;
}

TriangleMesh enclosing_sphere(double radius, double tolerance) {
  require_positive(radius, "radius");
  require_positive(tolerance, "tolerance");
  TriangleMesh unit = unit_icosahedron();
  for (int level = 0; level < 5 && radius * (1.0 / min_face_distance(unit) - 1.0) > tolerance;
       ++level) {
    unit = subdivide(unit);
  }
  const double scale = radius / min_face_distance(unit);
  for (Vec3& v : unit.vertices) v *= scale;
  return unit;
}

}  // namespace sphereguard
