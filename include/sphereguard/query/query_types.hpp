#pragma once
// Request/Result structs of the sphere queries (Coal's style): all lengths in metres, world frame.
#include <cstdint>
#include <vector>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// A query body: a robot sphere (radius > 0) or a point (radius 0); centre in W (m).
struct QuerySphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

/// Distance query settings.
struct DistanceRequest {
  /// Clearances are exact below this value (m); larger ones are reported as "at least cutoff".
  double cutoff = 1.0;
};

/// Clearance of one query body: |c - e| - r - R to its nearest environment sphere e (m).
struct SphereClearance {
  double clearance = 0.0;     ///< m; negative: overlapping; == cutoff when beyond_cutoff
  std::int64_t witness = -1;  ///< index of the nearest environment sphere (index order), -1 if none
  bool beyond_cutoff = true;  ///< no environment sphere within the cutoff
};

/// Per-body clearances and the overall minimum.
struct DistanceResult {
  std::vector<SphereClearance> bodies;
  double min_clearance = 0.0;  ///< min over bodies (m); cutoff when all are beyond it
  int min_body = -1;           ///< body with the minimum, -1 when there are no bodies
};

/// Collision query settings.
struct CollideRequest {
  /// Extra clearance demanded on top of contact (m): collide when clearance < padding.
  double padding = 0.0;
  /// Extra allowance (m): clearances below padding + this also count as contact, so the answer
  /// errs on the safe side; collide adds the index's own float rounding bound on top
  /// (SphereIndex::rounding_allowance). Exactly touching spheres collide.
  double contact_tolerance = 1e-6;
};

/// Signed distance to the virtual surface (boundary of the union of environment spheres).
struct SurfaceDistance {
  double distance = 0.0;         ///< min_j |x - e_j| - R (m); exact outside the union
  Vec3 gradient = Vec3::Zero();  ///< unit vector from the nearest centre to x; zero at a centre
  std::int64_t witness = -1;     ///< nearest environment sphere, -1 beyond the cutoff
  bool beyond_cutoff = true;
};

/// Settings of batch queries over many configurations.
struct BatchOptions {
  int threads = 0;  ///< worker threads; 0 = all cores, > 0 that many (InputError when < 0)
};

}  // namespace sphereguard
