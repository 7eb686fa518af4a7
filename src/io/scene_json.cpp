#include "sphereguard/io/scene_json.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace sphereguard {

nlohmann::json structure_to_json(const Structure& structure) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const Box& box : structure.boxes) {
    nlohmann::json rotation = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) {
      rotation.push_back({box.rotation(i, 0), box.rotation(i, 1), box.rotation(i, 2)});
    }
    boxes.push_back(
        {{"name", box.name},
         {"center", {box.center.x(), box.center.y(), box.center.z()}},
         {"half_extents", {box.half_extents.x(), box.half_extents.y(), box.half_extents.z()}},
         {"rotation", rotation}});
  }
  nlohmann::json meshes = nlohmann::json::array();
  for (const MeshSolid& solid : structure.meshes) {
    // A summary only: the triangles themselves can number millions.
    const auto [lo, hi] = mesh_bounds(solid.mesh);
    meshes.push_back({{"name", solid.name},
                      {"vertex_count", solid.mesh.vertices.size()},
                      {"triangle_count", solid.mesh.triangles.size()},
                      {"bounds_min", {lo.x(), lo.y(), lo.z()}},
                      {"bounds_max", {hi.x(), hi.y(), hi.z()}}});
  }
  nlohmann::json out = {{"boxes", boxes}};
  if (!meshes.empty()) out["meshes"] = meshes;
  return out;
}

nlohmann::json scene_to_json(const Structure& structure, const SphereSet& spheres,
                             const SafetyCertificate& certificate) {
  return {{"units", "metres, world frame, z up"},
          {"structure", structure_to_json(structure)},
          {"env_spheres",
           {{"radius", spheres.radius()},
            {"safety_distance", certificate.safety},
            {"robot_radius", certificate.robot_radius},
            {"count", spheres.size()},
            {"index_origin", {spheres.origin().x(), spheres.origin().y(), spheres.origin().z()}},
            {"guaranteed_clearance", certificate.guaranteed_clearance},
            {"safe", certificate.safe}}}};
}

std::string spheres_to_csv(const SphereSet& spheres) {
  std::string out = "x,y,z,r\n";
  out.reserve(out.size() + spheres.size() * 80);
  char line[128];
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    // World centres to 17 significant digits: parsing them gives back center(i) bit for bit.
    const Vec3 c = spheres.center(i);
    const int n = std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", c.x(), c.y(), c.z(),
                                spheres.radius());
    out.append(line, static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace sphereguard
