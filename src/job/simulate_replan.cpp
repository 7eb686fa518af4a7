#include <algorithm>
#include <chrono>
#include <cstdio>

#include "sphereguard/job/replan_job.hpp"
#include "sphereguard/job/simulate_job.hpp"
#include "sphereguard/plan/motion_planner.hpp"

namespace sphereguard {

namespace {

double replan_elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

// The intruder as the same obstacle on a clock that starts `offset` seconds later.
Intruder shifted(Intruder in, double offset) {
  in.appears_s -= offset;
  for (double& t : in.t_s) t -= offset;
  return in;
}

// The intruders present at t that do not move from t on, as boxes where they stand (a sphere as
// the cube around it).
std::vector<Box> static_intruders(const std::vector<Intruder>& intruders, double t,
                                  std::vector<std::string>& names) {
  std::vector<Box> out;
  for (const Intruder& in : intruders) {
    if (t < in.appears_s || t < in.t_s.back()) continue;  // absent, or still on its way
    const Vec3 centre = intruder_state(in, t).first;
    out.push_back(in.is_box ? Box{in.name, centre, in.half_extents, in.rotation}
                            : Box{in.name, centre, Vec3::Constant(in.radius), Mat3::Identity()});
    names.push_back(in.name);
  }
  return out;
}

// The first cleaning waypoint (1-based) of run.motion after the reference time tau, 0 for none.
int next_waypoint(const BridgeRun& run, double tau) {
  for (const MotionRow& row : run.motion) {
    if (row.waypoint > 0 && row.q && row.t_s > tau) return row.waypoint;
  }
  return 0;
}

// The index in run.motion of waypoint w's row (w = 0: the last home row).
std::size_t row_of(const BridgeRun& run, int w) {
  for (std::size_t i = 0; i < run.motion.size(); ++i) {
    if (w > 0 && run.motion[i].waypoint == w) return i;
  }
  return run.motion.size() - 1;
}

// Appends `rest` (a simulation that started `offset` seconds later) to `r`.
void append(SimulationResult& r, const SimulationResult& rest, double offset) {
  for (SimulationSample s : rest.samples) {
    s.t_s += offset;
    r.samples.push_back(std::move(s));
  }
  r.min_env_clearance = std::min(r.min_env_clearance, rest.min_env_clearance);
  r.min_intruder_clearance = std::min(r.min_intruder_clearance, rest.min_intruder_clearance);
  r.max_tip_deviation = std::max(r.max_tip_deviation, rest.max_tip_deviation);
  r.infeasible_steps += rest.infeasible_steps;
  for (const auto& [from, to] : rest.deviations)
    r.deviations.emplace_back(from + offset, to + offset);
  r.completed = rest.completed;
  r.stopped = rest.stopped;
  r.stopped_at_s = rest.stopped ? rest.stopped_at_s + offset : -1.0;
}

}  // namespace

SimulationResult simulate_with_replan(const BridgeRun& run, const std::vector<Intruder>& intruders,
                                      const SimulateOptions& options) {
  SimulationResult r = simulate_bridge_run(run, intruders, options);
  if (!r.stopped || r.samples.empty()) return r;
  SimulationHandover h;
  const SimulationSample& last = r.samples.back();
  h.at_s = last.t_s + 1.0 / options.rate_hz;
  Scene updated = run.scene;
  for (const Box& box : static_intruders(intruders, r.stopped_at_s, h.added)) {
    updated.structure.boxes.push_back(box);
  }
  auto finish = [&](std::string message) {
    h.message = std::move(message);
    r.handover = h;
    return r;
  };
  if (h.added.empty()) return finish("no intruder stands still: nothing to replan around");
  auto start = std::chrono::steady_clock::now();
  const ReplanResult replanned = replan_bridge_run(run, updated, {});
  h.replan_ms = replan_elapsed_ms(start);
  h.added_spheres = replanned.changes.added.size();
  h.resolved_waypoints = replanned.changes.resolved_waypoints;
  if (!bridge_safe(replanned.run)) {
    return finish("replan found no SAFE run around it: " + bridge_verdict(replanned.run));
  }
  h.rejoin_waypoint = next_waypoint(run, last.ref_t_s);
  const std::size_t rejoin = row_of(replanned.run, h.rejoin_waypoint);
  start = std::chrono::steady_clock::now();
  PlanOptions plan;
  plan.time_limit_ms = 1000.0;
  const MotionPlan join = plan_motion(bridge_pose_problem(replanned.run), last.q,
                                      *replanned.run.motion[rejoin].q, plan);
  h.join_ms = replan_elapsed_ms(start);
  if (!join.solved()) {
    return finish("no certified motion from where the arm stopped to " +
                  planned_end_label(h.rejoin_waypoint) + ": " + join.message);
  }
  // The continuation: the joining motion, then the replanned run from the rejoin point on.
  BridgeRun rest = replanned.run;
  rest.motion.clear();
  for (const Eigen::VectorXd& q : join.waypoints) rest.motion.push_back({q, "planned", 0});
  rest.motion.pop_back();  // the rejoin row itself follows
  for (std::size_t i = rejoin; i < replanned.run.motion.size(); ++i) {
    rest.motion.push_back(replanned.run.motion[i]);
  }
  std::vector<Intruder> later;
  for (const Intruder& in : intruders) later.push_back(shifted(in, h.at_s));
  SimulateOptions o = options;
  o.start_s = 0.0;
  o.end_s = -1.0;
  const SimulationResult continued = simulate_bridge_run(rest, later, o);
  append(r, continued, h.at_s);
  h.succeeded = true;
  char text[300];
  std::snprintf(text, sizeof text,
                "replan took over at %.2f s: %zu intruder(s) added to the scene (%zu spheres), "
                "%zu waypoint(s) solved again, a certified motion of %zu segment(s) to %s",
                h.at_s, h.added.size(), h.added_spheres, h.resolved_waypoints.size(),
                join.segments.size(), planned_end_label(h.rejoin_waypoint).c_str());
  h.message = text;
  r.handover = h;
  r.verdict = simulation_verdict(r, run) + "; " + h.message;
  return r;
}

}  // namespace sphereguard
