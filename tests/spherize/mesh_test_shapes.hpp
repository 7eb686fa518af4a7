#pragma once
// Meshes for the spherize tests: the default I-beam from scripts/make_example_mesh.py (read back
// through the STL reader), a subdivided flat square, a finely tessellated sphere and a wedge.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/io/mesh_file.hpp"

namespace sphereguard::testing {

/// The default beam written by the generator script into the temp folder, read with assimp.
inline TriangleMesh example_ibeam_mesh() {
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("sphereguard_ibeam_" + std::to_string(::getpid()) + ".stl");
  const std::string command =
      "/usr/bin/python3 " SPHEREGUARD_SOURCE_DIR "/scripts/make_example_mesh.py " + out.string();
  if (std::system(command.c_str()) != 0) throw std::runtime_error("generator failed: " + command);
  TriangleMesh mesh = read_mesh_file(out);
  std::filesystem::remove(out);
  return mesh;
}

/// The default bridge with one or both beams replaced by the generated mesh, placed like them.
inline Structure bridge_with_mesh_beams(bool both) {
  const Structure primitive = default_bridge_structure();
  const TriangleMesh beam = example_ibeam_mesh();
  Structure out;
  for (const Box& box : primitive.boxes) {
    const bool right = box.name.rfind("beam_right", 0) == 0;
    const bool left = box.name.rfind("beam_left", 0) == 0;
    if (right || (both && left)) continue;
    out.boxes.push_back(box);
  }
  for (const double y : {-0.70, 0.70}) {
    if (y < 0.0 && !both) continue;
    MeshSolid solid{y < 0.0 ? "beam_left_mesh" : "beam_right_mesh", beam};
    transform_mesh(solid.mesh, Mat3::Identity(), Vec3(0.0, y, 0.50), 1.0);
    out.meshes.push_back(std::move(solid));
  }
  return out;
}

/// A flat square [0, size]^2 in z = 0 split into n x n cells of two triangles each, facing +z.
inline TriangleMesh subdivided_square(double size, int n) {
  TriangleMesh mesh;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) mesh.vertices.emplace_back(size * i / n, size * j / n, 0.0);
  }
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return mesh;
}

/// A UV sphere of `radius` around `centre` with `rings` latitude bands and `2 rings` longitudes,
/// facing outward.
inline TriangleMesh uv_sphere(const Vec3& centre, double radius, int rings) {
  TriangleMesh mesh;
  const int sectors = 2 * rings;
  mesh.vertices.push_back(centre + Vec3(0, 0, radius));
  for (int j = 1; j < rings; ++j) {
    const double theta = M_PI * j / rings;
    for (int i = 0; i < sectors; ++i) {
      const double phi = 2.0 * M_PI * i / sectors;
      mesh.vertices.push_back(centre + radius * Vec3(std::sin(theta) * std::cos(phi),
                                                     std::sin(theta) * std::sin(phi),
                                                     std::cos(theta)));
    }
  }
  mesh.vertices.push_back(centre + Vec3(0, 0, -radius));
  const auto bottom = static_cast<std::uint32_t>(mesh.vertices.size() - 1);
  auto ring = [&](int j, int i) {
    return static_cast<std::uint32_t>(1 + (j - 1) * sectors + (i % sectors));
  };
  for (int i = 0; i < sectors; ++i) mesh.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
  for (int j = 1; j + 1 < rings; ++j) {
    for (int i = 0; i < sectors; ++i) {
      mesh.triangles.push_back({ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)});
      mesh.triangles.push_back({ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)});
    }
  }
  for (int i = 0; i < sectors; ++i)
    mesh.triangles.push_back({ring(rings - 1, i), bottom, ring(rings - 1, i + 1)});
  return mesh;
}

/// A closed triangular prism: a wedge of apex angle `apex` (rad) between two legs of `leg` (m) from
/// the apex edge (along z, centred at the origin), `length` (m) long, facing outward.
inline TriangleMesh wedge_mesh(double apex, double leg, double length) {
  TriangleMesh m;
  const double h = 0.5 * length;
  const Vec3 a(0, 0, 0), b(leg, 0, 0), c(leg * std::cos(apex), leg * std::sin(apex), 0);
  for (const double z : {-h, h}) {
    for (const Vec3& p : {a, b, c}) m.vertices.push_back(p + Vec3(0, 0, z));
  }
  // 0 1 2 bottom (z = -h, facing -z), 3 4 5 top; sides a-b, b-c, c-a.
  m.triangles = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3},
                 {1, 2, 5}, {1, 5, 4}, {2, 0, 3}, {2, 3, 5}};
  return m;
}

}  // namespace sphereguard::testing
