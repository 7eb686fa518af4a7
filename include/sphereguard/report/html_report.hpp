#pragma once
// The reports: the bridge job's and a planned motion's, each one self-contained HTML page (3D view
// of the structure's boxes, meshes and scanned clouds, environment spheres, virtual surface, robot,
// path and planned motions; the paper's Fig. 8 plots for the job; summary and verdict) that opens
// offline from disk, and the two Fig. 8 plots as SVG files for slides and papers.
#include <cstddef>
#include <filesystem>
#include <string>

#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/job/plan_job.hpp"

namespace sphereguard {

/// How the report is made.
struct ReportOptions {
  /// Embed the virtual surface (the boundary of the union of the environment spheres).
  bool include_surface = true;
  /// Grid spacing (m) of virtual_surface_mesh for the page; 0 = 0.6 R. Finite and >= 0; keep it
  /// below R, or spheres fall between the samples.
  double surface_resolution = 0.0;
  /// The mesh is then lightened for the view: its vertices are merged per sphere and per cube-map
  /// cell of their direction from its centre, at most 6 surface_cells^2 vertices a sphere (about
  /// 40 triangles a sphere at 2, 0.9 MB of page per 1000 spheres). 0 embeds the mesh as
  /// extracted (about 300 triangles a sphere at 0.5 R); >= 0.
  int surface_cells = 2;
  /// Structure-mesh triangles embedded, all meshes together (about 24 bytes of page a triangle):
  /// each mesh in scene order is embedded whole while it fits in what is left, else left out with
  /// a note (never decimated).
  std::size_t mesh_triangles = 200000;
  /// Scanned-cloud points embedded, all clouds together (16 bytes of page a point): each cloud
  /// keeps every k-th point (the first, the (k+1)-th, ...), with the smallest common k that fits;
  /// none when not even one point a cloud fits.
  std::size_t cloud_points = 200000;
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

/// Stages report.html, joints.svg and distances.svg in `set` (with add_bridge_outputs: one set).
void add_bridge_report(const BridgeRun& run, OutputSet& set, const ReportOptions& options = {});

/// The page of one planned motion (`sphereguard plan`): the same 3D view, the motion's nozzle-tip
/// path and a slider over its configurations, the plan's summary and verdict.
std::string plan_report_html(const PlanRun& run, const ReportOptions& options = {});

/// Stages report.html (plan_report_html) in `set`.
void add_plan_report(const PlanRun& run, OutputSet& set, const ReportOptions& options = {});

}  // namespace sphereguard
