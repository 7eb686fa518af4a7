#pragma once
// The data the report's viewer reads: the run as JSON, with the bulk arrays (environment sphere
// centres, virtual-surface mesh, structure meshes, scanned clouds) as base64 little-endian
// float32 / uint32, and the robot's joint frames and sphere centres per waypoint precomputed here,
// so the viewer needs no kinematics.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/report/html_report.hpp"

namespace sphereguard::internal {

/// Standard base64 (RFC 4648, with padding) of `bytes` bytes.
std::string base64_encode(const void* data, std::size_t bytes);

/// Little-endian float32 values, base64.
std::string base64_float32(const std::vector<float>& values);

/// Little-endian uint32 values, base64.
std::string base64_uint32(const std::vector<std::uint32_t>& values);

/// The common stride k of the clouds' subsampling (every k-th point of each cloud, from its
/// first): 1 when all points fit in `budget`, else the smallest k with sum ceil(n_i / k) <=
/// budget; 0 (draw none) when budget is less than the number of non-empty clouds.
std::size_t cloud_stride(const std::vector<PointCloudSolid>& clouds, std::size_t budget);

/// Labels of the distance columns: "d1 shoulder", ..., then the flange and nozzle-tip points.
std::vector<std::string> distance_labels(const BridgeRun& run);

/// Everything the viewer shows (format 1, described in viewer/README.md).
nlohmann::json viewer_data(const BridgeRun& run, const ReportOptions& options);

}  // namespace sphereguard::internal
