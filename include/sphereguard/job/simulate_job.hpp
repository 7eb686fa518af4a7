#pragma once
// The robot executing a planned bridge run under the reactive controller while intruders (a
// sphere or a box: a hose, a bracket found late) move into its way: a log at the control rate
// and a verdict (docs/control.md, "Simulation"). W frame; metres, radians, seconds.
#include <optional>
#include <string>
#include <vector>

#include "sphereguard/control/intruder.hpp"
#include "sphereguard/control/velocity_controller.hpp"
#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard {

/// How the run is simulated.
struct SimulateOptions {
  double rate_hz = 1000.0;       ///< control rate (1/s)
  ControllerOptions controller;  ///< env_margin, safety (Ds + margin), gains
  /// The reference (the planned trajectory's clock) pauses while |q_ref - q| exceeds this (rad)
  /// and resumes below `resume_rad`: the arm waits instead of being dragged past an obstacle.
  double pause_rad = 0.05;
  double resume_rad = 0.01;
  double stop_after_s = 2.0;  ///< paused this long: stopped, blocked (re-planning needed)
  double start_s = 0.0;       ///< simulate the planned trajectory from this time ...
  double end_s = -1.0;        ///< ... to this one (negative: its end), then hold for settle_s
  double settle_s = 0.5;
  bool avoid = true;  ///< false: the controller is not told about the intruders (a control run)
};

/// One logged control step.
struct SimulationSample {
  double t_s = 0.0;            ///< simulation time
  double ref_t_s = 0.0;        ///< the planned trajectory's time being tracked
  Eigen::VectorXd q;           ///< rad
  double env_clearance = 0.0;  ///< smallest robot-sphere clearance to the environment spheres (m)
  double intruder_clearance = 0.0;  ///< smallest exact robot-sphere clearance to an intruder (m)
  double joint_error = 0.0;         ///< |q_ref - q| (rad)
  double tip_deviation = 0.0;       ///< nozzle tip from the planned tip (m)
  int dampers = 0;
  const char* state = "tracking";  ///< tracking, deviating, paused, stopped
  bool infeasible = false;
};

/// What happened when `replan` took over a stopped run (simulate_with_replan).
struct SimulationHandover {
  double at_s = 0.0;                    ///< simulation time at which the continuation starts (s)
  std::vector<std::string> added;       ///< the intruders added to the scene where they stood
  std::size_t added_spheres = 0;        ///< environment spheres the change added
  std::vector<int> resolved_waypoints;  ///< waypoints replan solved again (1-based)
  int rejoin_waypoint = 0;  ///< the replanned trajectory is rejoined at this waypoint (0 = home)
  double replan_ms = 0.0;   ///< replan_bridge_run
  double join_ms = 0.0;     ///< planning the motion from the stop to the rejoin point
  bool succeeded = false;   ///< replanned SAFE, joined by a certified motion, and continued
  std::string message;      ///< what was done, or why it was not
};

/// What happened, and the verdict.
struct SimulationResult {
  std::vector<SimulationSample> samples;
  double min_env_clearance = 0.0;       ///< m; >= 0: >= Ds from the structure
  double min_intruder_clearance = 0.0;  ///< m (exact); +infinity without intruders
  double max_tip_deviation = 0.0;       ///< m
  bool completed = false;               ///< the planned trajectory was executed to its end
  bool stopped = false;                 ///< blocked: paused for stop_after_s
  double stopped_at_s = -1.0;
  int infeasible_steps = 0;
  /// [start, end] (s) of the spans where the tip was more than 5 mm off the plan.
  std::vector<std::pair<double, double>> deviations;
  std::string verdict;
  /// Set by simulate_with_replan when the run stopped before intruders that no longer move.
  std::optional<SimulationHandover> handover;
};

/// The highest control rate simulated (1/s): a step every 0.1 ms, past any arm's servo loop.
inline constexpr double kMaxSimulateRateHz = 1e4;

/// InputError naming the field (and its `sphereguard simulate` option) unless rate_hz is within
/// 1 .. kMaxSimulateRateHz, pause_rad > resume_rad > 0, stop_after_s > 0 and settle_s >= 0 are
/// finite, start_s >= 0 is finite, and end_s is negative (the trajectory's end) or finite and above
/// start_s. simulate_bridge_run also refuses a start_s at or past the trajectory's end.
void validate_simulate_options(const SimulateOptions& options);

/// Simulates a SAFE bridge run (InputError otherwise: only a certified trajectory is executed)
/// with the intruders.
SimulationResult simulate_bridge_run(const BridgeRun& run, const std::vector<Intruder>& intruders,
                                     const SimulateOptions& options);

/// The verdict line of a simulation of `run`: SAFE / STOPPED / UNSAFE (reactive, not certified),
/// with the closest approaches and the deviations.
std::string simulation_verdict(const SimulationResult& result, const BridgeRun& run);

/// simulate_bridge_run; when the arm stops before intruders that no longer move, `replan` takes
/// over: those intruders join the scene where they stand (a box as it is, a sphere as the cube
/// around it), the run is replanned in it (replan_bridge_run: certified in the updated scene), a
/// motion from where the arm stopped to the replanned run's next cleaning waypoint is planned
/// (plan_motion, certified), and that continuation is simulated with the same intruders, its log
/// appended from the stop on. result.handover says what was done; without a SAFE replan and a
/// planned join the result is the stopped run's, with handover's message saying why.
SimulationResult simulate_with_replan(const BridgeRun& run, const std::vector<Intruder>& intruders,
                                      const SimulateOptions& options);

/// simulation.csv: t_s, ref_t_s, q1_deg..qN_deg, env_clearance_m, intruder_clearance_m,
/// joint_error_rad, tip_deviation_m, dampers, state (one row per control step).
std::string simulation_csv(const SimulationResult& result);

/// simulation.json: the summary (minima, completion, stop, deviations, verdict).
std::string simulation_summary_json(const SimulationResult& result, const SimulateOptions& options);

}  // namespace sphereguard
