#include "report/surface_simplify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sphereguard/core/error.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard::internal {

namespace {

// Cube-map cell of a direction: face (0..5) then a cells x cells grid on it.
std::uint32_t direction_cell(const Vec3& d, int cells) {
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(d[k]) > std::abs(d[axis])) axis = k;
  }
  const double m = std::abs(d[axis]);
  if (m <= 0.0) return 0;
  const int face = 2 * axis + (d[axis] < 0 ? 1 : 0);
  auto bin = [&](double t) {  // t in [-1, 1]
    return std::clamp(static_cast<int>((t / m + 1.0) * 0.5 * cells), 0, cells - 1);
  };
  const int u = bin(d[(axis + 1) % 3]), v = bin(d[(axis + 2) % 3]);
  return static_cast<std::uint32_t>((face * cells + u) * cells + v);
}

}  // namespace

TriangleMesh cluster_on_spheres(const TriangleMesh& mesh, const SphereIndex& environment,
                                int cells_per_edge) {
  if (cells_per_edge < 1) {
    throw InputError("cluster_on_spheres: cells_per_edge must be >= 1, got " +
                     std::to_string(cells_per_edge));
  }
  const SphereSet& spheres = environment.spheres();
  if (mesh.empty() || spheres.empty()) return mesh;
  const std::uint32_t cells = 6u * static_cast<std::uint32_t>(cells_per_edge * cells_per_edge);
  const double radius = spheres.radius();
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  // Cluster of every vertex: (nearest sphere, direction cell), numbered in order of appearance.
  std::vector<std::uint32_t> cluster_of_key(spheres.size() * cells, kNone);
  std::vector<std::uint32_t> cluster(mesh.vertices.size());
  std::vector<Vec3> sum;
  std::vector<std::uint32_t> sphere_of_cluster;
  DistanceRequest request;
  request.cutoff = 4.0 * radius;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    const SurfaceDistance nearest = surface_distance(environment, p, request);
    if (nearest.witness < 0) {  // not on the virtual surface: keep the vertex as it is
      cluster[i] = static_cast<std::uint32_t>(sum.size());
      sum.push_back(p);
      sphere_of_cluster.push_back(kNone);
      continue;
    }
    const auto j = static_cast<std::uint32_t>(nearest.witness);
    const std::size_t key =
        static_cast<std::size_t>(j) * cells + direction_cell(p - spheres.center(j), cells_per_edge);
    if (cluster_of_key[key] == kNone) {
      cluster_of_key[key] = static_cast<std::uint32_t>(sum.size());
      sum.push_back(Vec3::Zero());
      sphere_of_cluster.push_back(j);
    }
    cluster[i] = cluster_of_key[key];
    sum[cluster[i]] += p;
  }

  // Merged vertices: the mean direction, on the sphere.
  std::vector<std::uint32_t> count(sum.size(), 0);
  for (std::uint32_t c : cluster) ++count[c];
  TriangleMesh out;
  out.vertices.resize(sum.size());
  for (std::size_t c = 0; c < sum.size(); ++c) {
    if (sphere_of_cluster[c] == kNone) {
      out.vertices[c] = sum[c];
      continue;
    }
    const Vec3 centre = spheres.center(sphere_of_cluster[c]);
    const Vec3 d = sum[c] / static_cast<double>(count[c]) - centre;
    out.vertices[c] = d.norm() > 0.0 ? Vec3(centre + radius * d.normalized()) : centre;
  }

  // Triangles: drop collapsed ones and repeats (same corners in the same cyclic order).
  std::vector<std::array<std::uint32_t, 3>> triangles;
  triangles.reserve(mesh.triangles.size() / 4);
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> m{cluster[t[0]], cluster[t[1]], cluster[t[2]]};
    if (m[0] == m[1] || m[1] == m[2] || m[0] == m[2]) continue;
    std::rotate(m.begin(), std::min_element(m.begin(), m.end()), m.end());
    triangles.push_back(m);
  }
  std::sort(triangles.begin(), triangles.end());
  triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
  out.triangles = std::move(triangles);
  return out;
}

}  // namespace sphereguard::internal
