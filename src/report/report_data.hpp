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
#include "sphereguard/job/plan_job.hpp"
#include "sphereguard/job/replan_job.hpp"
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

/// What every report draws: the structure, its certified environment spheres and the robot.
struct ReportWorld {
  const Scene& scene;
  const RobotSpheres& spheres;
  const SphereIndex& environment;
  const SafetyCertificate& certificate;
};

/// A planned motion the report draws: the labels of its ends and its plan.
struct ReportMotion {
  std::string from, to;
  const MotionPlan* plan = nullptr;
};

/// The scene part of the viewer's data: format, boxes, meshes, clouds, env_spheres, surface, robot.
nlohmann::json world_data(const ReportWorld& world, const ReportOptions& options);

/// The viewer's `motion` (one frame per row: kind, waypoint, t_s, planned, and for rows other
/// than waypoints q_deg and pose) and `planned` (per motion: from, to, status, solved, message,
/// configurations, colour index, tip_path: the nozzle tip along the joint-space segments, sampled
/// every 2 deg of the largest joint motion).
void add_motion_data(const ReportWorld& world, const std::vector<MotionRow>& rows,
                     const std::vector<ReportMotion>& motions, nlohmann::json& data);

/// The nozzle tip (W, m) along an executed motion: one polyline per run of rows with a
/// configuration (a row without one, a failed waypoint, ends a polyline), sampled as the planned
/// motions' tip_path along the straight joint-space motions between the rows.
nlohmann::json motion_tip_paths(const ReportWorld& world, const std::vector<MotionRow>& rows);

/// Labels of the distance columns: "d1 shoulder", ..., then the flange and nozzle-tip points.
std::vector<std::string> distance_labels(const BridgeRun& run);

/// The views' distance columns (clearance_groups): [{label, link (-1 for none), columns (0-based
/// indices in a waypoint's d)}].
nlohmann::json distance_groups(const BridgeRun& run);

/// Everything the viewer shows (format 1, described in viewer/README.md).
nlohmann::json viewer_data(const BridgeRun& run, const ReportOptions& options);

/// The bridge page's data for the updated run of a replan, with `replan`: `changes`
/// (replan_json), `added_u32` (the added spheres: indices into env_spheres' centres, base64),
/// `old_tip_paths` and `new_tip_paths` (motion_tip_paths of the old and the updated run's
/// executed motions).
nlohmann::json replan_viewer_data(const ReplanResult& result, const ReportOptions& options);

/// The same for a planned motion on its own (no cleaning path: no waypoints, no segments).
nlohmann::json plan_viewer_data(const PlanRun& run, const ReportOptions& options);

}  // namespace sphereguard::internal
