// URDF mesh references resolved to files and loaded as link collision meshes.
#include "sphereguard/io/link_meshes.hpp"

#include <cstdlib>
#include <system_error>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/mesh_file.hpp"

namespace sphereguard {

namespace {

bool is_file(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

std::string join(const std::vector<std::filesystem::path>& tried) {
  std::string out;
  for (const auto& p : tried) out += (out.empty() ? "" : ", ") + p.string();
  return out;
}

}  // namespace

std::filesystem::path resolve_mesh_uri(const std::string& uri,
                                       const std::filesystem::path& urdf_file,
                                       const std::string& what) {
  const std::filesystem::path dir = urdf_file.parent_path();
  std::vector<std::filesystem::path> tried;
  auto found = [&](const std::filesystem::path& p) {
    tried.push_back(p);
    return is_file(p);
  };
  const std::string package = "package://", file = "file://";
  if (uri.compare(0, package.size(), package) == 0) {
    const std::string rest = uri.substr(package.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
      throw InputError(what + ": mesh '" + uri + "': expected package://PACKAGE/PATH");
    }
    const std::string name = rest.substr(0, slash);
    const std::filesystem::path inside = rest.substr(slash + 1);
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      const std::string paths = env;
      for (std::size_t start = 0; start <= paths.size();) {
        const std::size_t end = std::min(paths.find(':', start), paths.size());
        if (end > start) {
          const std::filesystem::path p =
              std::filesystem::path(paths.substr(start, end - start)) / name / inside;
          if (found(p)) return p;
        }
        start = end + 1;
      }
    }
    std::error_code error;
    const std::filesystem::path start = std::filesystem::absolute(dir.empty() ? "." : dir, error);
    for (std::filesystem::path a = start; !a.empty(); a = a.parent_path()) {
      if (a.filename() == name && found(a / inside)) return a / inside;
      if (found(a / name / inside)) return a / name / inside;
      if (a == a.parent_path()) break;
    }
    throw InputError(what + ": mesh '" + uri + "' not found; tried " + join(tried) +
                     " (set ROS_PACKAGE_PATH to the directory holding package '" + name + "')");
  }
  std::filesystem::path p;
  if (uri.compare(0, file.size(), file) == 0) {
    p = uri.substr(file.size());
  } else if (uri.find("://") != std::string::npos) {
    throw InputError(what + ": mesh '" + uri +
                     "': expected package://, file:// or a path relative to the URDF");
  } else {
    p = std::filesystem::path(uri).is_absolute() ? std::filesystem::path(uri) : dir / uri;
  }
  if (!found(p)) throw InputError(what + ": mesh '" + uri + "' not found (" + p.string() + ")");
  return p;
}

void load_link_meshes(std::vector<LinkGeometry>& geometry, const std::filesystem::path& urdf_file) {
  for (LinkGeometry& g : geometry) {
    if (g.link < 0 || g.shape != LinkGeometry::Shape::kMesh || g.mesh) continue;
    const std::string what = urdf_file.string() + (g.line > 0 ? ":" + std::to_string(g.line) : "") +
                             ": collision '" + g.name + "' of link '" + g.link_name + "'";
    const std::filesystem::path file = resolve_mesh_uri(g.mesh_filename, urdf_file, what);
    TriangleMesh mesh;
    try {
      mesh = read_mesh_file(file);
    } catch (const InputError& e) {
      throw InputError(what + ": " + e.what());
    }
    for (Vec3& v : mesh.vertices) v = v.cwiseProduct(g.mesh_scale);
    require_world_mesh(mesh, what + ": mesh " + file.string() + " (after its scale)");
    g.mesh =
        std::make_shared<const MeshDistance>(std::move(mesh), what + ": mesh " + file.string());
  }
}

}  // namespace sphereguard
