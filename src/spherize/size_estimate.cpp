#include "spherize/size_estimate.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard::internal {

namespace {

// "mesh 'name' (file)" for messages.
std::string mesh_label(const MeshSolid& solid) {
  return "mesh '" + solid.name + "'" + (solid.source.empty() ? "" : " (" + solid.source + ")");
}

// One item's share of the estimate.
struct ItemEstimate {
  std::string name;
  double area = 0.0, spheres = 0.0;
};

// A box: each face's closed lattice separately (no credit for centres its edges share), at most
// (Lu / (0.8 spacing) + 2) (Lv / (0.8 spacing) + 2) points, which bounds a face fitted to a
// spacing down to 0.8 of the nominal one.
ItemEstimate box_estimate(const Box& box, double spacing) {
  ItemEstimate e{"box '" + box.name + "'"};
  const Vec3 side = 2.0 * box.half_extents;
  for (int k = 0; k < 3; ++k) {
    const double lu = side[(k + 1) % 3], lv = side[(k + 2) % 3];
    e.area += 2.0 * lu * lv;
    e.spheres += 2.0 * (lu / (0.8 * spacing) + 2.0) * (lv / (0.8 * spacing) + 2.0);
  }
  return e;
}

// A mesh: its faces by area, its edges at `spacing` and every vertex (an estimate: coplanar
// triangles share their lattice, so it is usually high).
ItemEstimate mesh_estimate(const MeshSolid& solid, double spacing) {
  ItemEstimate e{mesh_label(solid)};
  double perimeters = 0.0;
  const auto& v = solid.mesh.vertices;
  for (const auto& t : solid.mesh.triangles) {
    const Vec3 ab = v[t[1]] - v[t[0]], ac = v[t[2]] - v[t[0]];
    e.area += 0.5 * ab.cross(ac).norm();
    perimeters += ab.norm() + ac.norm() + (v[t[2]] - v[t[1]]).norm();
  }
  // Each edge is shared by two triangles in a closed mesh; an open one overcounts, which is safe.
  e.spheres = e.area / (0.64 * spacing * spacing) + 0.5 * perimeters / (0.8 * spacing) +
              static_cast<double>(v.size());
  return e;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

void check_structure_size(const Structure& structure, double spacing, double max_spheres) {
  if (structure.boxes.empty() && structure.meshes.empty() && structure.clouds.empty()) {
    throw InputError(
        "the structure is empty (no boxes, plates, I-beams, meshes or clouds): nothing to protect, "
        "so nothing is certified");
  }
  require_positive(spacing, "spacing");
  require_positive(max_spheres, "max_spheres");
  // The coordinate rule first, so that no estimate below sees an infinite or absurd value.
  for (const Box& box : structure.boxes) validate_box(box);
  for (const MeshSolid& solid : structure.meshes) {
    validate_mesh(solid.mesh, mesh_label(solid));
    require_world_mesh(solid.mesh, mesh_label(solid));
    require_collapsed_covered(solid.mesh, mesh_label(solid));
  }
  for (const PointCloudSolid& cloud : structure.clouds) {
    const std::string where =
        "cloud '" + cloud.name + "'" + (cloud.source.empty() ? "" : " (" + cloud.source + ")");
    if (cloud.points.empty()) continue;  // refused later, with the cloud's other checks
    Vec3 lo = Vec3::Constant(kMaxWorldCoordinate), hi = -lo;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const Vec3 p = cloud.origin_W + cloud.points[i].cast<double>();  // in W
      if (!(p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxWorldCoordinate))
        require_world_point(p, where + ": point " + std::to_string(i));
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    require_world_bounds(lo, hi, where);
  }

  double total = 0.0, area = 0.0;
  ItemEstimate largest;
  auto count = [&](const ItemEstimate& e) {
    total += e.spheres;
    area += e.area;
    if (e.spheres > largest.spheres) largest = e;
  };
  for (const Box& box : structure.boxes) count(box_estimate(box, spacing));
  for (const MeshSolid& solid : structure.meshes) count(mesh_estimate(solid, spacing));
  // A cloud makes at most one sphere a point.
  for (const PointCloudSolid& cloud : structure.clouds) {
    count({"cloud '" + cloud.name + "'", 0.0, static_cast<double>(cloud.points.size())});
  }
  if (!(total > max_spheres)) return;
  std::string message = "the structure needs about " + number(total) + " spheres (estimated for " +
                        number(area) + " m^2 of surface at spacing " + number(spacing) +
                        " m), more than the limit of " + number(max_spheres) +
                        "; the largest part is " + largest.name + ": " + number(largest.spheres) +
                        " spheres";
  if (largest.area > 0.0) message += " for " + number(largest.area) + " m^2";
  // Millimetres read as metres make areas a million times too large: hinted only for a part
  // larger than 100 m x 100 m (a tiny spacing is the other cause, and the message states it).
  if (largest.area > 1e4) {
    message += ": in millimetres? " + number(largest.area) +
               " mm^2 = " + number(largest.area * 1e-6) +
               " m^2 (use scale: 0.001 or --mesh-scale 0.001)";
  }
  message +=
      ". A larger structure: split it, use a larger env radius, or raise the limit "
      "(env_spheres.max_spheres or --max-spheres)";
  throw InputError(message);
}

}  // namespace sphereguard::internal
