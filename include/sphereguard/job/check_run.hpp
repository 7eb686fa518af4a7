#pragma once
// A trajectory planned elsewhere and checked by `sphereguard check`, as a run the report draws
// (the bridge job's page: 3D view, plots, summary, scan regions).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/trajectory_check.hpp"

namespace sphereguard {

/// The checked trajectory as a BridgeRun: each configuration a waypoint whose target is the nozzle
/// tip there (m, W; normal against the nozzle axis), solved when present, within its limits and
/// collision-free (else its failure), with the distances d1..dk, flange and tip; each segment as
/// checked. `environment` is the certified set the check used (moved into the run); run.checked
/// holds the check's safe and verdict. Nothing is solved or planned.
BridgeRun checked_trajectory_run(const Scene& scene, const RobotSpheres& spheres,
                                 SphereModel sphere_model, SpherizeResult environment,
                                 const std::vector<std::optional<Eigen::VectorXd>>& configurations,
                                 const TrajectoryCheck& check);

/// Stages check.json (`check_json`, the check's result), env_spheres.csv and certificate.json, and
/// scan_additions.csv when the scene has clouds and CAD, in `set` (the report joins with
/// add_bridge_report).
void add_checked_outputs(const BridgeRun& run, const nlohmann::json& check_json, OutputSet& set);

}  // namespace sphereguard
