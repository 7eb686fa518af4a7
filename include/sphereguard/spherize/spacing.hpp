#pragma once
// The safety spacing rule of docs/safety.md section 1 (the paper's Eq. 1, corrected for 2-D
// layouts).

#include <string>

namespace sphereguard {

/// Face layouts for environment spheres.
enum class Layout { kHex, kSquare };

/// Parses "hex" or "square"; InputError otherwise.
Layout parse_layout(const char* text);
const char* layout_name(Layout layout);

/// The bound s and the largest safe spacings (m) for env radius R, smallest robot radius r, safety
/// Ds.
struct SpacingRule {
  double env_radius = 0.0;    ///< R (m)
  double robot_radius = 0.0;  ///< r, the smallest robot sphere (m)
  double safety = 0.0;        ///< Ds (m)
  double s = 0.0;       ///< sqrt((R + r)^2 - (r + Ds)^2): the largest allowed covering radius (m)
  double line = 0.0;    ///< 2 s: spacing along edges (the paper's Eq. 1)
  double square = 0.0;  ///< sqrt(2) s: square-grid spacing on faces
  double hex = 0.0;     ///< sqrt(3) s: hexagonal-lattice spacing on faces
};

/// Computes the rule; InputError unless R, r, Ds are each a sphere size (require_sphere_size) and
/// R > Ds.
SpacingRule spacing_rule(double env_radius, double robot_radius, double safety);

/// InputError "<what>: ..." unless value (R, r or Ds, m) is finite, > 0 and at most kMaxExtent
/// (10 km, core/world_range.hpp), whatever the unit check says: past it the rule's squares leave
/// double's range.
void require_sphere_size(double value, const std::string& what);

/// Largest plausible R, r and Ds (m): a larger value is most likely millimetres read as metres.
inline constexpr double kMaxPlausibleRadius = 1.0;

/// InputError "<what>: <value> m is implausible ...: did you mean <value / 1000> m? <how_to_allow>"
/// when value > kMaxPlausibleRadius; `how_to_allow` names the key or flag that accepts it.
void require_plausible_radius(double value, const std::string& what,
                              const std::string& how_to_allow);

/// Largest safe face spacing of a layout (m).
double layout_spacing(const SpacingRule& rule, Layout layout);

/// Guaranteed clearance sqrt((R + r)^2 - rho^2) - r of a robot sphere of radius r over a face with
/// covering radius rho (m); negative means the sphere can reach the surface untouched.
double guaranteed_clearance(double env_radius, double robot_radius, double covering_radius);

}  // namespace sphereguard
