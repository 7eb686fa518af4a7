#pragma once
// The bridge job's summary on the terminal (environment, robot, waypoints, segments, clearances,
// pose errors, failures, scan regions, verdict).
#include <nlohmann/json.hpp>

#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard::cli {

/// Prints run's summary (summary = bridge_summary(run)) under "sphereguard <command>: <scene>".
void print_bridge_summary(const BridgeRun& run, const nlohmann::json& summary, const char* command);

}  // namespace sphereguard::cli
