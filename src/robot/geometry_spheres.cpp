// Robot spheres from link collision geometry: sphere elements, generated coverings, named links.
#include "sphereguard/robot/geometry_spheres.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// A grid of equal cells over a box of half extents `half`: cells per axis and their half extents.
struct CellGrid {
  Eigen::Vector3i cells;
  Vec3 h;
};

// The coarsest grid (cell side shrinking by 10 % a step from the cube side whose circumscribed
// sphere reaches `margin` past a face) whose cells' spheres reach at most margin beyond the box:
// a sphere of radius |h| about a cell reaches |h| - min(h) beyond it (the farthest point of the
// sphere from the cell lies along the cell's thinnest axis).
CellGrid cell_grid(const Vec3& half, double margin, int max_cells, const std::string& what) {
  double side = 2.0 * margin / (std::sqrt(3.0) - 1.0);
  for (;;) {
    CellGrid grid;
    double count = 1.0;
    for (int k = 0; k < 3; ++k) {
      const double n = std::max(1.0, std::ceil(2.0 * half[k] / side - 1e-12));
      count *= n;
      if (!(count <= max_cells)) {
        throw InputError(what + ": covering it within margin " + std::to_string(margin) +
                         " m needs more than " + std::to_string(max_cells) +
                         " spheres; use a larger margin");
      }
      grid.cells[k] = static_cast<int>(n);
      grid.h[k] = half[k] / n;
    }
    if (grid.h.norm() - grid.h.minCoeff() <= margin) return grid;
    side *= 0.9;
  }
}

std::string geometry_label(const LinkGeometry& g) {
  return "collision '" + g.name + "' (" + shape_name(g.shape) + ") of link '" + g.link_name + "'";
}

// Spheres about the cells of `grid` over the box of half extents `half` centred on `mid` (in G)
// for which keep(cell centre, cell half extents) holds, appended to out in link coordinates.
template <typename Keep>
void add_cells(const LinkGeometry& g, const Vec3& mid, const Vec3& half, const CellGrid& grid,
               Keep keep, RobotSpheres& out) {
  // The 1e-12 relative slack keeps the cell corners inside despite rounding.
  const double radius = grid.h.norm() * (1.0 + 1e-12);
  int k = 0;
  for (int i = 0; i < grid.cells.x(); ++i) {
    for (int j = 0; j < grid.cells.y(); ++j) {
      for (int l = 0; l < grid.cells.z(); ++l) {
        const Vec3 c_G =
            mid - half +
            Vec3((2 * i + 1) * grid.h.x(), (2 * j + 1) * grid.h.y(), (2 * l + 1) * grid.h.z());
        if (!keep(c_G, grid.h)) continue;
        out.spheres.push_back({g.name + "_" + std::to_string(k++), g.link, g.X_LG * c_G, radius});
      }
    }
  }
}

}  // namespace

RobotSphere sphere_on_named_link(const LinkFrames& frames, const std::string& name,
                                 const std::string& link_name, const Vec3& center_A, double radius,
                                 const std::string& what) {
  const LinkAttachment* a = frames.find(link_name);
  if (!a) {
    throw InputError(
        what + ": link '" + link_name +
        "' is not a link fixed to the robot's chain; expected one of: " + frames.list());
  }
  for (int k = 0; k < 3; ++k)
    require_finite(center_A[k], what + " center[" + std::to_string(k) + "]");
  require_positive(radius, what + " radius");
  return {name, a->link, a->X_LA * center_A, radius};
}

RobotSpheres collision_sphere_elements(const std::vector<LinkGeometry>& geometry,
                                       std::vector<std::string>& warnings) {
  RobotSpheres out;
  std::map<std::string, int> off_chain, not_spheres;
  for (const LinkGeometry& g : geometry) {
    if (g.link < 0) {
      ++off_chain[g.link_name];
    } else if (g.shape != LinkGeometry::Shape::kSphere) {
      ++not_spheres[g.link_name];
    } else {
      out.spheres.push_back({g.name, g.link, g.X_LG.translation(), g.radius});
    }
  }
  for (const auto& [link, count] : off_chain) {
    warnings.push_back("link '" + link + "' is not fixed to the base..tip chain: its " +
                       std::to_string(count) + " collision element(s) are ignored");
  }
  for (const auto& [link, count] : not_spheres) {
    warnings.push_back("link '" + link + "': " + std::to_string(count) +
                       " collision element(s) that are not spheres are ignored (spheres: urdf "
                       "takes only <sphere> elements)");
  }
  return out;
}

RobotSpheres generate_geometry_spheres(const std::vector<LinkGeometry>& geometry,
                                       const GenerateOptions& options,
                                       std::vector<std::string>& warnings) {
  require_positive(options.margin, "generate spheres: margin");
  RobotSpheres out;
  std::map<std::string, int> off_chain;
  for (const LinkGeometry& g : geometry) {
    if (g.link < 0) {
      ++off_chain[g.link_name];
      continue;
    }
    const std::string what =
        (g.line > 0 ? "line " + std::to_string(g.line) + ": " : "") + geometry_label(g);
    switch (g.shape) {
      case LinkGeometry::Shape::kSphere:  // itself, with the cells' rounding slack
        out.spheres.push_back({g.name, g.link, g.X_LG.translation(), g.radius * (1.0 + 1e-12)});
        break;
      case LinkGeometry::Shape::kBox: {
        const Vec3 half = 0.5 * g.size;
        const CellGrid grid =
            cell_grid(half, options.margin, options.max_spheres_per_geometry, what);
        add_cells(
            g, Vec3::Zero(), half, grid, [](const Vec3&, const Vec3&) { return true; }, out);
        break;
      }
      case LinkGeometry::Shape::kCylinder: {
        const Vec3 half(g.radius, g.radius, 0.5 * g.length);
        const CellGrid grid =
            cell_grid(half, options.margin, options.max_spheres_per_geometry, what);
        const double r = g.radius;
        add_cells(
            g, Vec3::Zero(), half, grid,
            [r](const Vec3& c, const Vec3& h) {
              // The cell's square cross-section meets the disc of radius r.
              const double dx = std::max(0.0, std::abs(c.x()) - h.x());
              const double dy = std::max(0.0, std::abs(c.y()) - h.y());
              return dx * dx + dy * dy <= r * r;
            },
            out);
        break;
      }
      case LinkGeometry::Shape::kMesh: {
        if (!g.mesh) {
          throw InputError(what + ": mesh '" + g.mesh_filename +
                           "' was not loaded (load_link_meshes reads it)");
        }
        const MeshDistance& mesh = *g.mesh;
        const Vec3 mid = 0.5 * (mesh.lower() + mesh.upper());
        const Vec3 half = 0.5 * (mesh.upper() - mesh.lower());
        const CellGrid grid =
            cell_grid(half, options.margin, options.max_spheres_per_geometry, what);
        add_cells(
            g, mid, half, grid,
            [&mesh](const Vec3& c, const Vec3& h) {
              // The cell meets the surface (then its circumscribed sphere does), or lies inside.
              const double reach = h.norm() * (1.0 + 1e-9);
              return mesh.distance(c, 2.0 * reach) <= reach || mesh.contains(c);
            },
            out);
        break;
      }
    }
  }
  for (const auto& [link, count] : off_chain) {
    warnings.push_back("link '" + link + "' is not fixed to the base..tip chain: its " +
                       std::to_string(count) + " collision element(s) get no spheres");
  }
  return out;
}

CoverageReport check_geometry_coverage(const RobotSpheres& spheres,
                                       const std::vector<LinkGeometry>& geometry,
                                       int samples_per_geometry, unsigned seed) {
  CoverageReport report;
  std::mt19937 rng(seed);
  auto primitive = [](const LinkGeometry& g) {
    return g.link >= 0 && (g.shape != LinkGeometry::Shape::kMesh || g.mesh != nullptr);
  };
  for (const LinkGeometry& g : geometry) {
    if (!primitive(g)) continue;
    int covered = 0;
    double worst = 0.0;
    for (int s = 0; s < samples_per_geometry; ++s) {
      const Vec3 p = sample_geometry(g, s % 2 == 1, rng);
      double best = -std::numeric_limits<double>::infinity();  // max over spheres of r - |p - c|
      for (const RobotSphere& sphere : spheres.spheres) {
        if (sphere.link == g.link)
          best = std::max(best, sphere.radius - (p - sphere.center_L).norm());
      }
      if (best >= 0.0) {
        ++covered;
      } else {
        worst = std::max(worst, -best);
      }
    }
    report.samples += samples_per_geometry;
    report.covered += covered;
    report.worst_uncovered = std::max(report.worst_uncovered, worst);
    char line[256];
    std::snprintf(line, sizeof line, "%s: %.2f %% of %d samples covered, worst gap %.4f m",
                  geometry_label(g).c_str(),
                  samples_per_geometry > 0 ? 100.0 * covered / samples_per_geometry : 100.0,
                  samples_per_geometry, worst);
    report.lines.push_back(line);
  }
  report.fraction = report.samples > 0 ? static_cast<double>(report.covered) / report.samples : 1.0;
  // How far the spheres bulge: surface points of each sphere against its link's geometry.
  for (const RobotSphere& sphere : spheres.spheres) {
    bool any = false;
    for (const LinkGeometry& g : geometry) any = any || (primitive(g) && g.link == sphere.link);
    if (!any) continue;
    std::normal_distribution<double> normal;
    for (int s = 0; s < 64; ++s) {
      Vec3 direction;
      for (int k = 0; k < 3; ++k) direction[k] = normal(rng);  // in order: deterministic
      const Vec3 p = sphere.center_L + sphere.radius * direction.normalized();
      double nearest = std::numeric_limits<double>::infinity();
      for (const LinkGeometry& g : geometry) {
        if (primitive(g) && g.link == sphere.link) {
          nearest = std::min(nearest, distance_to_geometry(g, p));
        }
      }
      report.max_reach = std::max(report.max_reach, nearest);
    }
  }
  return report;
}

}  // namespace sphereguard
