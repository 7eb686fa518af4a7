#pragma once
// SafetyCertificate: what was proven for a sphere set, measured on the set itself
// (docs/safety.md section 5).
#include <cstddef>
#include <string>
#include <vector>

#include "sphereguard/spherize/spacing.hpp"

namespace sphereguard {

/// Coverage measured for one surface feature (a face piece, an edge or a vertex).
struct FeatureCoverage {
  std::string label;             ///< e.g. "beam_left/web +y face #0 edge 2".
  double covering_radius = 0.0;  ///< Largest distance from the feature to its nearest centre (m).
  double off_surface = 0.0;  ///< Largest distance of the feature's centres from its plane/line (m).
  double clearance = 0.0;    ///< Guaranteed clearance over this feature for radius >= r (m).
  /// How much of the clearance the mesh file's float rounding took (m; 0 for boxes and exact
  /// files): clearance is the measured bound less this.
  double file_rounding = 0.0;
};

/// What was assumed and measured for the spheres of one scanned point cloud (docs/safety.md s.8).
/// Lengths in metres. A surface point q is covered through the chain q -> sample (sampling_gap) ->
/// measured point (noise_bound + rounding) -> centre (covering_radius, or the CAD via cad_offset).
struct CloudCoverage {
  std::string label;          ///< "cloud <name>"
  std::string source;         ///< the cloud's file ("" when not from a file)
  std::size_t points = 0;     ///< points used
  std::size_t centres = 0;    ///< spheres made from the points off the CAD
  std::size_t near_cad = 0;   ///< points left to the CAD (inside it or within cad_tolerance)
  double noise_sigma = 0.0;   ///< sigma stated for the scanner
  double noise_bound = 0.0;   ///< delta = k sigma (k = kNoiseSigmas); the radius inflation
  double rounding = 0.0;      ///< bound on the float rounding of the stored points
  double sampling_gap = 0.0;  ///< eps, assumed: surface-to-sample distance
  bool sampling_gap_estimated = false;  ///< eps came from the data (99th-percentile NN distance)
  double merge_radius = 0.0;            ///< T: a point within T of a centre makes no new centre
  double covering_radius = 0.0;         ///< rho_c, measured: largest point-to-its-centre distance
  double cad_tolerance = 0.0;           ///< points within this outside the CAD are the CAD's
  double cad_offset = 0.0;              ///< measured: largest outside distance of those points
  double clearance = 0.0;               ///< R_set - (eps + delta + rounding + rho_c), at least -r
  double cad_clearance = 0.0;           ///< CAD clearance - (eps + delta + rounding + cad_offset)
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
  bool safe = false;                  ///< guaranteed_clearance >= safety, and at least one sphere
  std::vector<CloudCoverage> clouds;  ///< scanned parts; their clearances count in the min
  std::vector<std::string> assumptions;  ///< what the proof takes on trust (clouds only)
  double cad_clearance = 0.0;  ///< min over the CAD features alone (m); filled by finalize
};

/// Fills the maxima, cad_clearance, the clouds' cad_clearance, guaranteed_clearance and safe from
/// the per-feature and per-cloud lists.
void finalize_certificate(SafetyCertificate& certificate);

/// Why the set is not certified, for a refusal: the weakest cloud (with its file) or feature and
/// the terms of its bound (mm); "" is never returned.
std::string unsafe_reason(const SafetyCertificate& certificate);

/// True when the set is unsafe only through mesh files' float rounding: every feature below Ds
/// would reach it without its file_rounding, and every cloud reaches it (no spacing can help;
/// the file's coordinates must be made local).
bool unsafe_by_file_rounding(const SafetyCertificate& certificate);

/// A short human-readable summary (several lines, metres and millimetres).
std::string certificate_summary(const SafetyCertificate& certificate);

}  // namespace sphereguard
