#pragma once
// The page of `sphereguard simulate`: the verdict, the summary, and the control log as plots over
// time (clearances with Ds, the tip's deviation from the plan; paused and stopped spans shaded),
// one self-contained HTML page (docs/control.md, "Simulation").
#include <string>

#include "sphereguard/job/simulate_job.hpp"

namespace sphereguard {

/// The clearances over time (m): to the environment spheres, to the intruders, with lines at 0
/// and Ds; paused and stopped spans shaded. Standalone SVG.
std::string simulation_clearance_svg(const SimulationResult& result, double safety);

/// The nozzle tip's deviation from the planned tip (mm) and |q_ref - q| (deg) over time.
std::string simulation_deviation_svg(const SimulationResult& result);

/// The whole page (no scripts, no network).
std::string simulation_report_html(const SimulationResult& result, const BridgeRun& run,
                                   const std::string& intruder_source);

}  // namespace sphereguard
