#pragma once
// Rigorous clearance bounds of a sphere set over the faces, edges and vertices of a triangle mesh
// (docs/safety.md, "Meshes"): per piece of a feature and per centre, the bound's inputs are convex
// in the point, so their maxima over a triangle or segment sit at its corners; a branch-and-bound
// over sub-pieces gives a lower bound on the feature's clearance within `tolerance` of the exact
// minimum of the bound, or a point where it falls below the target.
#include <cstdint>
#include <optional>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "spherize/mesh_regions.hpp"

namespace sphereguard::internal {

/// Centres in a uniform grid (double copies of the stored float centres), growing as centres are
/// added; lookups return the centres in an axis-aligned box.
class CentreGrid {
 public:
  /// Grid over [lo, hi] (m) with cells of at least `cell` (m); points outside clamp to the border.
  CentreGrid(const Vec3& lo, const Vec3& hi, double cell);
  void insert(const Vec3& p);
  /// Appends the centres within `radius` of `p` to `out`.
  void gather(const Vec3& p, double radius, std::vector<Vec3>& out) const;
  std::size_t size() const noexcept { return points_.size(); }

 private:
  std::size_t cell_index(const Vec3& p) const;
  Vec3 lo_;
  double cell_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<Vec3> points_;
  std::vector<std::vector<std::uint32_t>> cells_;
};

/// Parameters of the bounds: R, r, the clearance to reach and the precision of the bound.
struct BoundParams {
  double env_radius = 0.02;     ///< R (m)
  double robot_radius = 0.044;  ///< r (m)
  double target = 0.0;          ///< clearance below which a point fails (m)
  double tolerance = 1e-7;      ///< pieces are accepted within this of the sampled minimum (m)
  double good_enough = 1e-3;    ///< pieces whose bound exceeds target by this are accepted (m)
  double near_worst = 1e-4;     ///< pieces this far above the smallest clearance sampled in any
                                ///< feature so far are accepted (m): entries far from the worst
                                ///< get a valid but less tight bound
  bool stop_at_failure = true;  ///< false: no failing points, only the proven bound
  /// Radius around a feature beyond which no centre can help (m).
  double reach() const;
};

/// Outcome for one feature: the proven clearance and, if some point fell below the target, the
/// worst such point (on the feature).
struct FeatureResult {
  double clearance = 0.0;  ///< proven lower bound (m)
  double covering = 0.0;   ///< in-plane / along-line distance of the worst piece's best centre (m)
  double off = 0.0;        ///< off-plane / off-line part of the same (m)
  std::optional<Vec3> failing;  ///< a point whose clearance bound is below target
  /// More such points of other pieces (a large face fails in many places at once): the caller
  /// adds centres at all of them in one round.
  std::vector<Vec3> more_failing;
};

/// Running minima of the clearance sampled at piece corners: in the feature's certificate entry
/// (pieces within tolerance of it are accepted) and in all features (see near_worst).
struct SampledMinima {
  double& entry;
  double& all;
};

/// Face (closed triangle a, b, c with unit normal n).
FeatureResult measure_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n,
                               const std::vector<Vec3>& centres, const BoundParams& params,
                               SampledMinima upper);

/// Edge (closed segment p0 p1) with the normal cap of its interior points.
FeatureResult measure_edge(const Vec3& p0, const Vec3& p1, const NormalCap& cap,
                           const std::vector<Vec3>& centres, const BoundParams& params,
                           SampledMinima upper);

/// Vertex: the centre-at-vertex rule and, where valid, the cap bound and the line bound.
FeatureResult measure_vertex(const Vec3& p, const NormalCap& cap, const VertexLine& line,
                             const std::vector<Vec3>& centres, const BoundParams& params,
                             SampledMinima upper);

}  // namespace sphereguard::internal
