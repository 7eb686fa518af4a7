#include "sphereguard/geometry/triangle_mesh.hpp"

#include <cmath>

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
