#pragma once
// Environment spheres from scanned point clouds: de-duplication at a merge radius, the measured
// covering radius, the stated sampling gap and noise, and incremental chunks (docs/safety.md s.8).
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/core/types.hpp"
#include "sphereguard/spherize/certificate.hpp"

namespace sphereguard {

/// k of the noise bound delta = k * sigma: the radius inflation (docs/safety.md s.8).
inline constexpr double kNoiseSigmas = 3.0;

/// Parameters of the spheres of one cloud (metres).
struct CloudSpherizeOptions {
  double env_radius = 0.02;     ///< R before the noise inflation (m)
  double robot_radius = 0.044;  ///< r, the smallest robot sphere (m)
  double safety = 0.006;        ///< Ds (m)
  double noise = 0.0;           ///< sigma of the scanner (m); the sphere radius is R + k sigma
  double sampling_gap = 0.0;    ///< eps (m); 0 = estimate from each chunk (the largest is kept)
  double merge_radius = 0.0;    ///< T (m); 0 = the largest that proves Ds, less `margin`
  double margin = 1e-3;         ///< relative reduction of the automatic T
};

/// The automatic merge radius T = (R - Ds - eps - rounding)(1 - margin) (m). When the data cannot
/// prove Ds (T would be <= 0) it returns (R - Ds) / 4: the set is then certified unsafe.
double cloud_merge_radius(const CloudSpherizeOptions& options, double sampling_gap,
                          double rounding);

/// Upper bound on the float rounding of stored points whose |coordinates| are <= max_abs (m).
double float_rounding_bound(double max_abs);

/// The sampling-gap estimate eps (m): the 99th percentile of the nearest-neighbour distances of up
/// to 4096 evenly strided points (exact, against all points). +inf for fewer than 2 points.
double estimate_sampling_gap(std::span<const Eigen::Vector3f> points);

/// Greedy de-duplication into sphere centres, chunk by chunk: a point within the merge radius of
/// an existing centre is covered by it, otherwise it becomes a centre. Adding chunks one after
/// another gives exactly the set of adding them at once. Expected O(points) time.
class CloudSpherizer {
 public:
  /// InputError for bad options (non-finite, negative, R <= Ds).
  explicit CloudSpherizer(const CloudSpherizeOptions& options);
  ~CloudSpherizer();
  CloudSpherizer(CloudSpherizer&&) noexcept;
  CloudSpherizer& operator=(CloudSpherizer&&) noexcept;

  /// Adds a chunk of points in W (m). An automatic T is fixed at the first chunk, from the gap
  /// then known and a rounding allowance for coordinates up to 1 km (or the first chunk's
  /// largest); with an estimated gap each chunk is measured and the largest estimate is kept.
  void add(std::span<const Eigen::Vector3f> points_W);

  /// Sphere centres in W (m), in the order they were made.
  const std::vector<Eigen::Vector3f>& centres() const noexcept;
  /// Sphere radius R + k sigma (m).
  double sphere_radius() const noexcept;
  std::size_t points() const noexcept;
  /// The coverage of what was added so far (clearance filled; the CAD fields left at zero).
  CloudCoverage coverage(const std::string& label) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The points of one cloud that lie farther than its tolerance outside the CAD boxes: drawn
/// nowhere (a refurbishment the drawings miss), so they add spheres.
struct ScanAdditions {
  std::string cloud;                      ///< the cloud's name
  Vec3 origin_W = Vec3::Zero();           ///< the cloud's frame C in W (m): p_W = origin_W + p_C
  std::vector<Eigen::Vector3f> points_C;  ///< the points in the cloud frame C (m)
  std::vector<float> distance_to_cad;     ///< exact distance to the union of the boxes (m)
};

/// CSV "cloud,x,y,z,distance_to_cad" of the additions, one point a row (m, W).
std::string scan_additions_csv(const std::vector<ScanAdditions>& additions);

/// One line per cloud for the terminal: how many points are off the CAD, how far, and where (m).
std::string scan_additions_summary(const std::vector<ScanAdditions>& additions);

}  // namespace sphereguard
