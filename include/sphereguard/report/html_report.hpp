#pragma once
// The bridge job's report: one self-contained HTML page (3D view of the structure, environment
// spheres, virtual surface, robot and path; the paper's Fig. 8 plots; summary and verdict) that
// opens offline from disk, and the two Fig. 8 plots as SVG files for slides and papers.
#include <cstddef>
#include <filesystem>
#include <string>

#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard {

/// How the report is made.
struct ReportOptions {
  /// Grid spacing (m) of the virtual-surface mesh embedded in the page (a coarse view of the
  /// union of the environment spheres, not the exported surface): > 0 and finite.
  double surface_resolution = 0.01;
  /// The mesh is re-extracted 1.5 times coarser until it has at most this many triangles, so the
  /// page stays small for large structures. 0 leaves the virtual surface out of the page.
  std::size_t max_surface_triangles = 250'000;
};

/// The paper's Fig. 8 (top): joint angles q1..q6 (deg) against the waypoint, as a standalone SVG.
/// Failed waypoints leave gaps and are shaded.
std::string joints_svg(const BridgeRun& run);

/// The paper's Fig. 8 (bottom): distances d1..d7 (m) against the waypoint (d1..dk robot-sphere
/// clearances, then the flange and the nozzle tip as points), as a standalone SVG.
std::string distances_svg(const BridgeRun& run);

/// The whole page: the scene data, the viewer script and its style inlined; no network access.
/// Works for any run, failed waypoints included (the verdict then says UNSAFE). InputError for
/// bad options.
std::string bridge_report_html(const BridgeRun& run, const ReportOptions& options = {});

/// Writes dir/report.html, dir/joints.svg and dir/distances.svg, each atomically.
void write_bridge_report(const BridgeRun& run, const std::filesystem::path& dir,
                         const ReportOptions& options = {});

}  // namespace sphereguard
