#pragma once
// Where the scans found more than the CAD: the off-CAD points of each cloud (ScanAdditions)
// grouped into connected regions, for the report and summary.json (docs/formats.md).
#include <cstddef>
#include <string>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/spherize/cloud_spherize.hpp"

namespace sphereguard {

/// Off-CAD points closer than this (m) belong to one region by default.
inline constexpr double kDefaultScanRegionLink = 0.05;

/// One region where a scan deviates from the CAD by more than its cloud's cad_tolerance.
struct ScanRegion {
  std::string cloud;               ///< the cloud's name
  std::size_t points = 0;          ///< its off-CAD points
  Vec3 lo_W = Vec3::Zero();        ///< axis-aligned bounds of its points (m, W)
  Vec3 hi_W = Vec3::Zero();        ///< (m, W)
  double max_deviation = 0.0;      ///< largest distance of its points to the CAD (m)
  Vec3 farthest_W = Vec3::Zero();  ///< the point at max_deviation (m, W)
};

/// The regions of every cloud's off-CAD points: two points at most `link` (m, > 0) apart are in
/// one region (single linkage, found on a grid of cells at least `link` wide). Per cloud in
/// scene order, its regions by point count (largest first), ties by max_deviation.
std::vector<ScanRegion> scan_regions(const std::vector<ScanAdditions>& additions,
                                     double link = kDefaultScanRegionLink);

/// One line a region for the terminal: "scan region 1 (cloud 'a'): 1200 points up to 145.0 mm off
/// the CAD, 0.300 x 0.100 x 0.050 m at x [..] y [..] z [..] m"; "" without regions.
std::string scan_regions_summary(const std::vector<ScanRegion>& regions);

}  // namespace sphereguard
