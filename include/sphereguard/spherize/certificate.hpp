#pragma once
// SafetyCertificate: what was proven for a sphere set, measured on the set itself (DESIGN.md s.2).
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "sphereguard/spherize/spacing.hpp"

namespace sphereguard {

/// Coverage measured for one surface feature (a face piece, an edge or a vertex).
struct FeatureCoverage {
  std::string label;             ///< e.g. "beam_left/web +y face #0 edge 2".
  double covering_radius = 0.0;  ///< Largest distance from the feature to its nearest centre (m).
  double off_surface = 0.0;  ///< Largest distance of the feature's centres from its plane/line (m).
  double clearance = 0.0;    ///< Guaranteed clearance over this feature for radius >= r (m).
};

/// The proof's inputs and outcome: every robot sphere of radius >= robot_radius that touches no
/// environment sphere is at least `guaranteed_clearance` from the real surface.
struct SafetyCertificate {
  double env_radius = 0.0;    ///< R (m)
  double robot_radius = 0.0;  ///< r, the smallest robot sphere (m)
  double safety = 0.0;        ///< requested Ds (m)
  Layout layout = Layout::kHex;
  double spacing = 0.0;  ///< nominal face in-row spacing (m); fitted faces may use less
  double bound_s = 0.0;  ///< s of the spacing rule (m)
  std::size_t sphere_count = 0;
  std::vector<FeatureCoverage> faces, edges, vertices;
  double max_face_covering_radius = 0.0;  ///< m
  double max_edge_covering_radius = 0.0;  ///< m
  double max_vertex_offset = 0.0;         ///< m
  double guaranteed_clearance = 0.0;      ///< min over all features (m); -r when unbounded
  bool safe = false;                      ///< guaranteed_clearance >= safety
};

/// Fills the maxima, guaranteed_clearance and safe from the per-feature lists.
void finalize_certificate(SafetyCertificate& certificate);

/// JSON form written to certificate.json (metres; per-feature lists included).
nlohmann::json certificate_to_json(const SafetyCertificate& certificate);

/// A short human-readable summary (several lines, metres and millimetres).
std::string certificate_summary(const SafetyCertificate& certificate);

}  // namespace sphereguard
