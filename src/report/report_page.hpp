#pragma once
// The layout of the viewer pages (report.html of bridge, check, plan and replan) and the bridge
// page's parts, for the pages built on it (the replan's).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard::internal {

/// A layer toggle under the view: its id (the viewer's layer name, #sg-toggle-ID) and label.
struct PageToggle {
  std::string id, label;
  bool on = true;  ///< checked when the page opens
};

/// The parts of a report page that differ between reports; page_html lays them out.
struct PageParts {
  std::string source;                    ///< the scene file
  std::string robot;                     ///< the robot's name
  std::string what;                      ///< after the robot in the header line, "88 waypoints"
  std::string verdict;                   ///< one line
  bool safe = false;                     ///< colours the verdict
  std::string summary;                   ///< the summary table (HTML)
  std::string before_summary;            ///< the side panel's first section (HTML), "" for none
  std::vector<PageToggle> toggles;       ///< toggles after every page's own, for layers of its own
  std::string plots;                     ///< the plots section's figures (HTML), "" for none
  const nlohmann::json* data = nullptr;  ///< the viewer's data, with `motion` (the frames)
};

/// The page: header and verdict, the 3D view with its controls (a slider over the data's frames),
/// the summary, the current frame's table, the plots, the data and the viewer.
std::string page_html(const PageParts& parts);

/// The bridge page of `run` for its viewer data `data` (viewer_data, or more): header, verdict,
/// summary and the Fig. 8 plots; `parts.data` points to `data`.
PageParts bridge_page_parts(const BridgeRun& run, const nlohmann::json& data);

/// Stages joints.svg and distances.svg (joints_svg, distances_svg, with the XML prolog) in `set`.
void add_plot_files(const BridgeRun& run, OutputSet& set);

}  // namespace sphereguard::internal
