#include "sphereguard/geometry/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_set>

#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard {

double mesh_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    area += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
  }
  return area;
}

double mesh_volume(const TriangleMesh& mesh) {
  // Sum of signed tetrahedra (origin, a, b, c); shifting the origin to the first vertex keeps
  // the terms small for meshes far from the world origin.
  if (mesh.vertices.empty()) return 0.0;
  const Vec3 o = mesh.vertices.front();
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o;
    const Vec3 b = mesh.vertices[t[1]] - o;
    const Vec3 c = mesh.vertices[t[2]] - o;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

std::pair<Vec3, Vec3> mesh_bounds(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return {Vec3::Zero(), Vec3::Zero()};
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const Vec3& p : mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

void validate_mesh(const TriangleMesh& mesh, const std::string& where) {
  if (mesh.triangles.empty())
    throw InputError(where + ": expected at least one triangle, got none");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InputError(where + ": vertex " + std::to_string(i) +
                       " has a non-finite coordinate (expected finite metres)");
    }
  }
  const std::size_t n = mesh.vertices.size();
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    if (t[0] >= n || t[1] >= n || t[2] >= n) {
      throw InputError(where + ": triangle " + std::to_string(i) +
                       " has a vertex index >= " + std::to_string(n) + " (the vertex count)");
    }
    const Vec3& a = mesh.vertices[t[0]];
    const double twice_area = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    if (!(twice_area > 0.0)) {
      throw InputError(where + ": triangle " + std::to_string(i) +
                       " has zero area (expected three distinct, non-collinear vertices)");
    }
  }
}

// Refuses a collapsed triangle that spans more than twice the file rounding (a needle the rounding
// made collinear, or a zero-area triangle of the file itself) unless its segment is an edge of the
// kept triangles, or two edges meeting at its middle vertex: only then is every point of it on the
// surface that the certificate covers. A smaller one lies within 2 file_rounding of its
// neighbours' vertices (docs/safety.md, "The file's surface").
void require_collapsed_covered(const TriangleMesh& mesh, const std::string& where) {
  if (mesh.collapsed.empty()) return;
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  std::unordered_set<std::uint64_t> edges;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) edges.insert(key(t[k], t[(k + 1) % 3]));
  }
  auto kept = [&](std::uint32_t a, std::uint32_t b) { return a == b || edges.count(key(a, b)); };
  for (const CollapsedTriangle& c : mesh.collapsed) {
    // The longest side's ends are the segment's ends; the third vertex lies between them.
    int far = 0;
    double longest = -1.0;
    for (int k = 0; k < 3; ++k) {
      const double l = (mesh.vertices[c.t[k]] - mesh.vertices[c.t[(k + 1) % 3]]).norm();
      if (l > longest) longest = l, far = k;
    }
    if (!(longest > 2.0 * mesh.file_rounding)) continue;
    const std::uint32_t p = c.t[far], q = c.t[(far + 1) % 3], m = c.t[(far + 2) % 3];
    if (kept(p, q) || (kept(p, m) && kept(m, q))) continue;
    char text[400];
    std::snprintf(text, sizeof text,
                  ": triangle %zu has no area as read (its vertices are collinear%s) but spans "
                  "%.6g m, and that line is no edge of the other triangles: its surface cannot be "
                  "covered; %s",
                  c.face, mesh.file_rounding > 0.0 ? " after the reader's float rounding" : "",
                  longest,
                  mesh.file_rounding > 0.0
                      ? "it is thinner than the reader's float rounding: remove the sliver, or "
                        "give its surface as wider triangles"
                      : "remove it, or give the surface it stands for as real triangles");
    throw InputError(where + text);
  }
}

void require_world_mesh(const TriangleMesh& mesh, const std::string& where) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    // The first vertex out of range is named; the bounds then check the mesh's size.
    if (!(mesh.vertices[i].allFinite() &&
          mesh.vertices[i].cwiseAbs().maxCoeff() <= kMaxWorldCoordinate))
      require_world_point(mesh.vertices[i], where + ": vertex " + std::to_string(i));
  }
  const auto [lo, hi] = mesh_bounds(mesh);
  require_world_bounds(lo, hi, where + ": mesh");
}

void transform_mesh(TriangleMesh& mesh, const Mat3& rotation, const Vec3& translation,
                    double scale) {
  require_positive(scale, "mesh scale");
  if (!rotation.allFinite() || !translation.allFinite() ||
      (rotation.transpose() * rotation - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      rotation.determinant() < 0.0) {
    throw InputError(
        "mesh pose: expected a finite rotation (orthonormal, determinant +1) and a "
        "finite position");
  }
  for (Vec3& p : mesh.vertices) p = rotation * (scale * p) + translation;
  mesh.file_rounding *= scale;
}

}  // namespace sphereguard
