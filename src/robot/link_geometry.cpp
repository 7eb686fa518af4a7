// Exact distances to and uniform samples of link collision shapes.
#include "sphereguard/robot/link_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

void require_loaded(const LinkGeometry& g, const char* what) {
  if (g.shape == LinkGeometry::Shape::kMesh && !g.mesh) {
    throw InputError(std::string(what) + ": collision '" + g.name + "' of link '" + g.link_name +
                     "' is a mesh (" + g.mesh_filename + ") that was not loaded");
  }
}

// A uniform point of the mesh's surface, or of its inside by rejection in its bounds (in G).
Vec3 sample_mesh(const MeshDistance& mesh, bool on_surface, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (!on_surface) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      Vec3 t;
      for (int k = 0; k < 3; ++k) t[k] = u(rng);  // in order: deterministic for a seed
      const Vec3 p = mesh.lower() + (mesh.upper() - mesh.lower()).cwiseProduct(t);
      if (mesh.contains(p)) return p;
    }
  }
  const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
  return mesh.surface_point(u1, u2, u3);
}

Vec3 unit_vector(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Vec3 v;
  do {
    for (int k = 0; k < 3; ++k) v[k] = normal(rng);  // in order: deterministic for a seed
  } while (v.norm() < 1e-9);
  return v.normalized();
}

// A uniform point of the box's surface (faces chosen by area) or volume, in G.
Vec3 sample_box(const Vec3& size, bool on_surface, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Vec3 p(u(rng) * size.x(), u(rng) * size.y(), u(rng) * size.z());
  if (!on_surface) return p;
  const double areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  std::discrete_distribution<int> face(
      {areas[0], areas[0], areas[1], areas[1], areas[2], areas[2]});
  const int f = face(rng);
  p[f / 2] = (f % 2 == 0 ? 0.5 : -0.5) * size[f / 2];
  return p;
}

Vec3 sample_cylinder(double radius, double length, bool on_surface, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double phi = 2.0 * std::numbers::pi * u(rng);
  double r = radius * std::sqrt(u(rng));
  double z = (u(rng) - 0.5) * length;
  if (on_surface) {
    const double side = 2.0 * std::numbers::pi * radius * length;
    const double caps = 2.0 * std::numbers::pi * radius * radius;
    if (u(rng) * (side + caps) < side) {
      r = radius;
    } else {
      z = (u(rng) < 0.5 ? -0.5 : 0.5) * length;
    }
  }
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

}  // namespace

const char* shape_name(LinkGeometry::Shape shape) {
  switch (shape) {
    case LinkGeometry::Shape::kSphere:
      return "sphere";
    case LinkGeometry::Shape::kBox:
      return "box";
    case LinkGeometry::Shape::kCylinder:
      return "cylinder";
    case LinkGeometry::Shape::kMesh:
      return "mesh";
  }
  return "unknown";
}

double distance_to_geometry(const LinkGeometry& g, const Vec3& p_L) {
  require_loaded(g, "distance_to_geometry");
  const Vec3 p = g.X_LG.inverse(Eigen::Isometry) * p_L;
  switch (g.shape) {
    case LinkGeometry::Shape::kSphere:
      return std::max(0.0, p.norm() - g.radius);
    case LinkGeometry::Shape::kBox:
      return (p.cwiseAbs() - 0.5 * g.size).cwiseMax(0.0).norm();
    case LinkGeometry::Shape::kCylinder: {
      const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - g.radius);
      const double axial = std::max(0.0, std::abs(p.z()) - 0.5 * g.length);
      return std::hypot(radial, axial);
    }
    case LinkGeometry::Shape::kMesh:
      return g.mesh->contains(p) ? 0.0 : g.mesh->distance(p);
  }
  return 0.0;
}

Vec3 sample_geometry(const LinkGeometry& g, bool on_surface, std::mt19937& rng) {
  require_loaded(g, "sample_geometry");
  Vec3 p_G = Vec3::Zero();
  switch (g.shape) {
    case LinkGeometry::Shape::kSphere: {
      const double r =
          on_surface ? g.radius
                     : g.radius * std::cbrt(std::uniform_real_distribution<double>(0, 1)(rng));
      p_G = r * unit_vector(rng);
      break;
    }
    case LinkGeometry::Shape::kBox:
      p_G = sample_box(g.size, on_surface, rng);
      break;
    case LinkGeometry::Shape::kCylinder:
      p_G = sample_cylinder(g.radius, g.length, on_surface, rng);
      break;
    case LinkGeometry::Shape::kMesh:
      p_G = sample_mesh(*g.mesh, on_surface, rng);
      break;
  }
  return g.X_LG * p_G;
}

}  // namespace sphereguard
