#include "sphereguard/spherize/certificate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace sphereguard {

void finalize_certificate(SafetyCertificate& c) {
  auto max_radius = [](const std::vector<FeatureCoverage>& list) {
    double m = 0.0;
    for (const auto& f : list) m = std::max(m, f.covering_radius);
    return m;
  };
  c.max_face_covering_radius = max_radius(c.faces);
  c.max_edge_covering_radius = max_radius(c.edges);
  c.max_vertex_offset = max_radius(c.vertices);
  double clearance = std::numeric_limits<double>::infinity();
  for (const auto* list : {&c.faces, &c.edges, &c.vertices}) {
    for (const auto& f : *list) clearance = std::min(clearance, f.clearance);
  }
  c.cad_clearance = std::isfinite(clearance) ? clearance : c.env_radius;
  // A scanned cloud: its own spheres' bound, and where its points lie on the CAD, the CAD's bound
  // less how far the real surface may stand off the CAD (docs/safety.md section 8).
  for (CloudCoverage& cloud : c.clouds) {
    if (cloud.centres > 0) clearance = std::min(clearance, cloud.clearance);
    if (cloud.near_cad > 0) {
      cloud.cad_clearance =
          std::max(-c.robot_radius, c.cad_clearance - cloud.sampling_gap - cloud.noise_bound -
                                        cloud.rounding - cloud.cad_offset);
      clearance = std::min(clearance, cloud.cad_clearance);
    }
  }
  // An empty structure has no surface to approach: report R (the vertex bound) rather than
  // infinity.
  c.guaranteed_clearance = std::isfinite(clearance) ? clearance : c.env_radius;
  // No sphere covers nothing: an empty set is never certified (nothing was protected).
  c.safe = c.sphere_count > 0 && c.guaranteed_clearance >= c.safety;
}

std::string unsafe_reason(const SafetyCertificate& c) {
  char text[512];
  if (c.sphere_count == 0) return "no environment spheres: nothing to protect";
  // The weakest cloud or CAD feature decides the guaranteed clearance.
  const CloudCoverage* cloud = nullptr;
  double worst = std::numeric_limits<double>::infinity();
  for (const CloudCoverage& k : c.clouds) {
    const double own = k.centres > 0 ? k.clearance : worst;
    const double cad = k.near_cad > 0 ? k.cad_clearance : worst;
    if (std::min(own, cad) < worst) {
      worst = std::min(own, cad);
      cloud = &k;
    }
  }
  const FeatureCoverage* feature = nullptr;
  for (const auto* list : {&c.faces, &c.edges, &c.vertices}) {
    for (const FeatureCoverage& f : *list) {
      if (f.clearance < worst) {
        worst = f.clearance;
        feature = &f;
        cloud = nullptr;
      }
    }
  }
  if (cloud != nullptr) {
    const std::string name =
        cloud->label + (cloud->source.empty() ? "" : " (" + cloud->source + ")");
    if (cloud->centres > 0 && cloud->clearance <= worst) {
      std::snprintf(text, sizeof text,
                    ": clearance %.2f mm < Ds %.2f mm: sampling gap %.2f mm + noise bound %.2f mm "
                    "+ float rounding %.2f mm + covering radius %.2f mm leave too little of the "
                    "sphere radius %.2f mm",
                    1e3 * cloud->clearance, 1e3 * c.safety, 1e3 * cloud->sampling_gap,
                    1e3 * cloud->noise_bound, 1e3 * cloud->rounding, 1e3 * cloud->covering_radius,
                    1e3 * c.env_radius);
    } else {
      std::snprintf(text, sizeof text,
                    ": clearance %.2f mm < Ds %.2f mm where it lies on the CAD: the CAD's %.2f mm "
                    "less sampling gap %.2f mm, noise bound %.2f mm, float rounding %.2f mm and "
                    "offset from the CAD %.2f mm",
                    1e3 * cloud->cad_clearance, 1e3 * c.safety, 1e3 * c.cad_clearance,
                    1e3 * cloud->sampling_gap, 1e3 * cloud->noise_bound, 1e3 * cloud->rounding,
                    1e3 * cloud->cad_offset);
    }
    return name + text;
  }
  if (feature != nullptr) {
    std::snprintf(text, sizeof text,
                  ": clearance %.2f mm < Ds %.2f mm (covering radius %.2f mm, centres up to "
                  "%.2f mm off the surface; the bound s is %.2f mm)",
                  1e3 * feature->clearance, 1e3 * c.safety, 1e3 * feature->covering_radius,
                  1e3 * feature->off_surface, 1e3 * c.bound_s);
    std::string reason = feature->label + text;
    if (unsafe_by_file_rounding(c)) {
      std::snprintf(text, sizeof text,
                    "; the mesh file's float rounding (%.3g mm) alone makes it unsafe, and no "
                    "spacing can make that up: text mesh coordinates are read as float, so write "
                    "the file about a local origin and place it with the scene's mesh position "
                    "(docs/formats.md), or store it as binary STL",
                    1e3 * feature->file_rounding);
      reason += text;
    }
    return reason;
  }
  std::snprintf(text, sizeof text, "guaranteed clearance %.2f mm < Ds %.2f mm",
                1e3 * c.guaranteed_clearance, 1e3 * c.safety);
  return text;
}

bool unsafe_by_file_rounding(const SafetyCertificate& c) {
  if (c.safe || c.sphere_count == 0) return false;
  for (const CloudCoverage& k : c.clouds) {
    if ((k.centres > 0 && k.clearance < c.safety) || (k.near_cad > 0 && k.cad_clearance < c.safety))
      return false;
  }
  bool rounding = false;
  for (const auto* list : {&c.faces, &c.edges, &c.vertices}) {
    for (const FeatureCoverage& f : *list) {
      if (f.clearance >= c.safety) continue;
      if (f.clearance + f.file_rounding < c.safety) return false;
      rounding = true;
    }
  }
  return rounding;
}

std::string certificate_summary(const SafetyCertificate& c) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer,
                "safety certificate (%s layout, nominal spacing %.4f m, s = %.5f m)\n"
                "  spheres            %zu (R = %.4f m), %zu face pieces, %zu edges, %zu vertices\n"
                "  covering radius    faces %.5f m, edges %.5f m, vertex offset %.2e m\n"
                "  guaranteed         %.2f mm for robot spheres of radius >= %.4f m\n"
                "  requested Ds       %.2f mm -> %s\n",
                layout_name(c.layout), c.spacing, c.bound_s, c.sphere_count, c.env_radius,
                c.faces.size(), c.edges.size(), c.vertices.size(), c.max_face_covering_radius,
                c.max_edge_covering_radius, c.max_vertex_offset, 1e3 * c.guaranteed_clearance,
                c.robot_radius, 1e3 * c.safety, c.safe ? "SAFE" : "UNSAFE");
  std::string text = buffer;
  for (const CloudCoverage& k : c.clouds) {
    std::snprintf(buffer, sizeof buffer,
                  "  %-18s %zu points -> %zu spheres, %zu points left to the CAD\n"
                  "  %-18s gap %.2f mm%s, noise bound %.2f mm, covering radius %.2f mm\n",
                  k.label.c_str(), k.points, k.centres, k.near_cad, "", 1e3 * k.sampling_gap,
                  k.sampling_gap_estimated ? " (estimated)" : " (stated)", 1e3 * k.noise_bound,
                  1e3 * k.covering_radius);
    text += buffer;
    if (k.centres > 0) {
      std::snprintf(buffer, sizeof buffer, "  %-18s %.2f mm over its spheres\n", "",
                    1e3 * k.clearance);
      text += buffer;
    }
    if (k.near_cad > 0) {
      std::snprintf(buffer, sizeof buffer,
                    "  %-18s %.2f mm where it lies on the CAD (offset up to %.2f mm)\n", "",
                    1e3 * k.cad_clearance, 1e3 * k.cad_offset);
      text += buffer;
    }
  }
  return text;
}

}  // namespace sphereguard
