#include "sphereguard/job/simulate_job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <nlohmann/json.hpp>

#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {

namespace {

// A value for messages ("1e+12", "nan").
std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

constexpr double kDeviationM = 0.005;  // a tip this far off the plan counts as deviating (m)

// What the controller sees of an intruder: the sphere itself, or the certified covering of the
// box (offsets from its centre, W axes), whose spheres keep env_margin like the environment's.
struct IntruderModel {
  const Intruder* intruder;
  std::vector<Vec3> offsets;  // box: covering sphere centres - box centre (m)
  double covering_radius = 0.0;
};

IntruderModel model_of(const Intruder& in, const BridgeRun& run) {
  IntruderModel m{&in, {}, 0.0};
  if (!in.is_box) return m;
  Structure box;
  box.boxes.push_back({in.name, Vec3::Zero(), in.half_extents, in.rotation});
  SpherizeOptions o;
  o.env_radius = run.certificate.env_radius;
  o.robot_radius = run.certificate.robot_radius;
  o.safety = run.certificate.safety;
  const SpherizeResult covering = spherize(box, o);
  if (!covering.certificate.safe) {
    throw InputError("intruder '" + in.name + "': its covering is not certified safe");
  }
  for (std::size_t i = 0; i < covering.spheres.size(); ++i) {
    m.offsets.push_back(covering.spheres.center(i));
  }
  m.covering_radius = o.env_radius;
  return m;
}

void add_movers(const IntruderModel& m, double t, const ControllerOptions& c,
                std::vector<MovingSphere>& out) {
  if (t < m.intruder->appears_s) return;
  const auto [centre, velocity] = intruder_state(*m.intruder, t);
  if (!m.intruder->is_box) {
    out.push_back({centre, m.intruder->radius, velocity, -1.0});
    return;
  }
  for (const Vec3& o : m.offsets)
    out.push_back({centre + o, m.covering_radius, velocity, c.env_margin});
}

// The exact smallest clearance of the robot spheres (centres W, radii) to the present intruders.
double intruder_clearance(const std::vector<IntruderModel>& models, double t,
                          const std::vector<Vec3>& centres, const RobotSpheres& spheres) {
  double d = std::numeric_limits<double>::infinity();
  for (const IntruderModel& m : models) {
    const Intruder& in = *m.intruder;
    if (t < in.appears_s) continue;
    const Vec3 centre = intruder_state(in, t).first;
    const Box box{in.name, centre, in.half_extents, in.rotation};
    for (std::size_t i = 0; i < centres.size(); ++i) {
      const double r = spheres.spheres[i].radius;
      d = std::min(d, in.is_box ? signed_distance(box, centres[i]) - r
                                : (centres[i] - centre).norm() - r - in.radius);
    }
  }
  return d;
}

Vec3 tip_at(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data) {
  forward_kinematics(model, q, data);
  return data.X_WT.translation();
}

}  // namespace

std::string simulation_verdict(const SimulationResult& r, const BridgeRun& run) {
  char text[400];
  const double ds = run.certificate.safety;
  const bool none = std::isinf(r.min_intruder_clearance);
  const bool env_ok = r.min_env_clearance >= 0.0,
             intruder_ok = none || r.min_intruder_clearance >= ds;
  char intruder[120];
  if (none) {
    std::snprintf(intruder, sizeof intruder, "no intruder present");
  } else {
    std::snprintf(intruder, sizeof intruder, "closest to an intruder %.1f mm (%s Ds %.1f mm)",
                  1e3 * r.min_intruder_clearance, intruder_ok ? ">=" : "<", 1e3 * ds);
  }
  std::snprintf(text, sizeof text,
                "%s (reactive, not certified): %s; closest to the structure's spheres %.1f mm "
                "(%s), %s; %zu deviation(s) from the plan",
                !env_ok || !intruder_ok ? "UNSAFE"
                : r.stopped             ? "STOPPED"
                                        : "SAFE",
                r.stopped     ? "blocked, stopped before the end: re-planning needed"
                : r.completed ? "the planned trajectory was completed"
                              : "not completed",
                1e3 * r.min_env_clearance, env_ok ? ">= 0: >= Ds from the structure" : "< 0",
                intruder, r.deviations.size());
  return text;
}

void validate_simulate_options(const SimulateOptions& o) {
  auto refuse = [](const char* field, const char* expected, double got) {
    throw InputError(std::string("simulate: ") + field + ": expected " + expected + ", got " +
                     number(got));
  };
  if (!(o.rate_hz >= 1.0 && o.rate_hz <= kMaxSimulateRateHz)) {
    refuse("rate_hz (--rate-hz)", "a control rate of 1 to 10000 per second", o.rate_hz);
  }
  if (!(o.resume_rad > 0.0) || !std::isfinite(o.resume_rad)) {
    refuse("resume_rad", "a finite number > 0 (rad)", o.resume_rad);
  }
  if (!(o.pause_rad > o.resume_rad) || !std::isfinite(o.pause_rad)) {
    refuse("pause_rad (--pause-rad)", "a finite number above resume_rad (rad)", o.pause_rad);
  }
  if (!(o.stop_after_s > 0.0) || !std::isfinite(o.stop_after_s)) {
    refuse("stop_after_s (--stop-after-s)", "a finite number > 0 (s)", o.stop_after_s);
  }
  if (!(o.settle_s >= 0.0) || !std::isfinite(o.settle_s)) {
    refuse("settle_s", "a finite number >= 0 (s)", o.settle_s);
  }
  if (!(o.start_s >= 0.0) || !std::isfinite(o.start_s)) {
    refuse("start_s (--from-s)", "a finite time >= 0 (s)", o.start_s);
  }
  if (std::isnan(o.end_s) || (o.end_s >= 0.0 && !(o.end_s > o.start_s && std::isfinite(o.end_s)))) {
    refuse("end_s (--to-s)", "a finite time after start_s (s), or negative for the end", o.end_s);
  }
}

SimulationResult simulate_bridge_run(const BridgeRun& run, const std::vector<Intruder>& intruders,
                                     const SimulateOptions& options) {
  if (!bridge_safe(run)) {
    throw InputError("simulate: the bridge run is not SAFE (" + bridge_verdict(run) +
                     "): only a certified trajectory is executed");
  }
  validate_simulate_options(options);
  std::vector<IntruderModel> models;
  for (const Intruder& in : intruders) {
    validate_intruder(in);
    models.push_back(model_of(in, run));
  }
  std::vector<Eigen::VectorXd> present;
  for (const MotionRow& row : run.motion) present.push_back(*row.q);  // a SAFE run has them all
  const TimedPath timed = time_parameterize(present, run.limits);
  const double end =
      options.end_s < 0.0 ? timed.duration_s() : std::min(options.end_s, timed.duration_s());
  if (options.start_s >= end) {
    throw InputError("simulate: start_s (--from-s) " + number(options.start_s) +
                     " s is at or past the end of the simulated trajectory, " + number(end) + " s");
  }
  const PoseProblem problem = bridge_pose_problem(run);
  PoseWorkspace ws = make_pose_workspace(problem);
  KinematicsData tip_data = make_kinematics_data(run.scene.robot.model);
  const double dt = 1.0 / options.rate_hz;

  SimulationResult r;
  r.min_env_clearance = std::numeric_limits<double>::infinity();
  r.min_intruder_clearance = std::numeric_limits<double>::infinity();
  double tau = std::clamp(options.start_s, 0.0, end);
  Eigen::VectorXd q = sample_timed_path(timed, tau).q;
  bool paused = false;
  double paused_since = 0.0, finish_at = -1.0, deviation_start = -1.0;
  std::vector<MovingSphere> movers;
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;  // no drift from summing dt
    PathState ref = sample_timed_path(timed, tau);
    if (paused || r.stopped || tau >= end) ref.qd.setZero();
    movers.clear();
    if (options.avoid) {
      for (const IntruderModel& m : models) add_movers(m, t, options.controller, movers);
    }
    const ControlStep step =
        control_step_to_reference(problem, ref, q, movers, run.limits, options.controller, ws);
    SimulationSample s;
    s.t_s = t;
    s.ref_t_s = tau;
    s.q = q;
    s.env_clearance = step.env_clearance;
    s.intruder_clearance = intruder_clearance(models, t, ws.centres, run.spheres);
    s.joint_error = (ref.q - q).norm();
    s.tip_deviation = (tip_at(run.scene.robot.model, q, tip_data) -
                       tip_at(run.scene.robot.model, ref.q, tip_data))
                          .norm();
    s.dampers = step.dampers;
    s.infeasible = step.infeasible;
    s.state = r.stopped                       ? "stopped"
              : paused                        ? "paused"
              : s.tip_deviation > kDeviationM ? "deviating"
                                              : "tracking";
    r.min_env_clearance = std::min(r.min_env_clearance, s.env_clearance);
    r.min_intruder_clearance = std::min(r.min_intruder_clearance, s.intruder_clearance);
    r.max_tip_deviation = std::max(r.max_tip_deviation, s.tip_deviation);
    r.infeasible_steps += step.infeasible;
    if (s.tip_deviation > kDeviationM && deviation_start < 0.0) deviation_start = t;
    if (s.tip_deviation <= kDeviationM && deviation_start >= 0.0) {
      r.deviations.emplace_back(deviation_start, t);
      deviation_start = -1.0;
    }
    r.samples.push_back(std::move(s));
    if (finish_at >= 0.0 && t >= finish_at) break;

    q += dt * step.qdot;
    const double error = (ref.q - q).norm();
    if (!r.stopped && !paused && error > options.pause_rad) paused = true, paused_since = t;
    if (paused && error < options.resume_rad) paused = false;
    if (paused && !r.stopped && t - paused_since >= options.stop_after_s) {
      r.stopped = true, r.stopped_at_s = t, finish_at = t + options.settle_s;
    }
    if (!paused && !r.stopped && tau < end) tau = std::min(tau + dt, end);
    if (tau >= end && finish_at < 0.0) finish_at = t + options.settle_s;
  }
  if (deviation_start >= 0.0) r.deviations.emplace_back(deviation_start, r.samples.back().t_s);
  r.completed = !r.stopped && tau >= end;
  r.verdict = simulation_verdict(r, run);
  return r;
}

std::string simulation_csv(const SimulationResult& result) {
  const std::size_t dof = result.samples.empty() ? 0 : result.samples.front().q.size();
  std::string out = "t_s,ref_t_s";
  for (std::size_t j = 1; j <= dof; ++j) out += ",q" + std::to_string(j) + "_deg";
  out += ",env_clearance_m,intruder_clearance_m,joint_error_rad,tip_deviation_m,dampers,state\n";
  char cell[64];
  for (const SimulationSample& s : result.samples) {
    std::snprintf(cell, sizeof cell, "%.4f,%.4f", s.t_s, s.ref_t_s);
    out += cell;
    for (Eigen::Index j = 0; j < s.q.size(); ++j) {
      std::snprintf(cell, sizeof cell, ",%.5f", s.q[j] * 180.0 / std::numbers::pi);
      out += cell;
    }
    std::snprintf(cell, sizeof cell, ",%.6f,", s.env_clearance);
    out += cell;
    if (!std::isinf(s.intruder_clearance)) {
      std::snprintf(cell, sizeof cell, "%.6f", s.intruder_clearance);
      out += cell;
    }
    std::snprintf(cell, sizeof cell, ",%.6f,%.6f,%d,", s.joint_error, s.tip_deviation, s.dampers);
    out += cell;
    out += std::string(s.state) + "\n";
  }
  return out;
}

std::string simulation_summary_json(const SimulationResult& r, const SimulateOptions& o) {
  nlohmann::json deviations = nlohmann::json::array();
  for (const auto& [a, b] : r.deviations) deviations.push_back({{"from_s", a}, {"to_s", b}});
  const auto finite_or_null = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json handover = nullptr;
  if (r.handover) {
    const SimulationHandover& h = *r.handover;
    handover = {{"at_s", h.at_s},
                {"added", h.added},
                {"added_spheres", h.added_spheres},
                {"resolved_waypoints", h.resolved_waypoints},
                {"rejoin_waypoint", h.rejoin_waypoint == 0 ? nlohmann::json(nullptr)
                                                           : nlohmann::json(h.rejoin_waypoint)},
                {"replan_ms", h.replan_ms},
                {"join_ms", h.join_ms},
                {"succeeded", h.succeeded},
                {"message", h.message}};
  }
  const nlohmann::json s = {
      {"rate_hz", o.rate_hz},
      {"steps", r.samples.size()},
      {"duration_s", r.samples.empty() ? 0.0 : r.samples.back().t_s},
      {"completed", r.completed},
      {"stopped", r.stopped},
      {"stopped_at_s", r.stopped ? nlohmann::json(r.stopped_at_s) : nlohmann::json(nullptr)},
      {"min_env_clearance_m", finite_or_null(r.min_env_clearance)},
      {"min_intruder_clearance_m", finite_or_null(r.min_intruder_clearance)},
      {"max_tip_deviation_m", r.max_tip_deviation},
      {"infeasible_steps", r.infeasible_steps},
      {"deviations", deviations},
      {"certified", false},
      {"handover", handover},
      {"verdict", r.verdict}};
  return s.dump(2) + "\n";
}

}  // namespace sphereguard
