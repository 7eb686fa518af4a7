// Rest-to-rest synchronised trapezoidal profiles per segment (docs/planning.md).
#include "sphereguard/plan/time_parameterization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

void validate_entries(const Eigen::VectorXd& v, int joints, const std::string& name, double floor) {
  if (v.size() != joints) {
    throw InputError("joint dynamics limits: " + name + ": expected " + std::to_string(joints) +
                     " entries (one per joint), got " + std::to_string(v.size()));
  }
  for (int j = 0; j < joints; ++j) {
    const std::string what =
        "joint dynamics limits: " + name + " of joint " + std::to_string(j + 1);
    require_finite(v[j], what);
    if (!(v[j] >= floor * (1.0 - 1e-9))) {
      throw InputError(what + ": expected at least 0.01 deg per second (per second), got " +
                       std::to_string(v[j] * 180.0 / 3.14159265358979323846) + " deg");
    }
  }
}

// The profile s(tau) on [0, T] with ramp fraction f: accelerate for f T, cruise, decelerate for
// f T. Position, rate and second derivative of s at tau.
struct Profile {
  double s = 0.0, rate = 0.0, accel = 0.0;
};

Profile profile_at(double duration, double ramp_fraction, double tau) {
  if (duration <= 0.0) return {tau > 0.0 ? 1.0 : 0.0, 0.0, 0.0};
  const double ramp = ramp_fraction * duration;
  const double peak = 1.0 / (duration - ramp);  // area under the rate: peak (T - ramp) = 1
  const double accel = peak / ramp;
  tau = std::clamp(tau, 0.0, duration);
  if (tau < ramp) return {0.5 * accel * tau * tau, accel * tau, accel};
  const double left = duration - tau;
  if (left < ramp) return {1.0 - 0.5 * accel * left * left, accel * left, -accel};
  return {0.5 * accel * ramp * ramp + peak * (tau - ramp), peak, 0.0};
}

}  // namespace

void validate_dynamics_limits(const JointDynamicsLimits& limits, int joints) {
  validate_entries(limits.velocity, joints, "velocity (rad/s)", kMinJointVelocityLimit);
  validate_entries(limits.acceleration, joints, "acceleration (rad/s^2)",
                   kMinJointAccelerationLimit);
}

JointDynamicsLimits conservative_dynamics_limits(int joints) {
  if (joints < 1) {
    throw InputError("conservative_dynamics_limits: expected at least 1 joint, got " +
                     std::to_string(joints));
  }
  JointDynamicsLimits limits{Eigen::VectorXd(joints), Eigen::VectorXd(joints)};
  for (int j = 0; j < joints; ++j) {
    const bool arm = j < 3;  // the three main axes carry the arm; the rest are the wrist's
    limits.velocity[j] = arm ? 1.0 : 2.0;
    limits.acceleration[j] = arm ? 2.0 : 4.0;
  }
  return limits;
}

JointDynamicsLimits denso_vm6083_dynamics_limits() {
  return conservative_dynamics_limits(6);
}

TimedPath time_parameterize(const std::vector<Eigen::VectorXd>& waypoints,
                            const JointDynamicsLimits& limits) {
  if (waypoints.empty()) {
    throw InputError("time_parameterize: waypoints: expected at least one, got none");
  }
  const auto joints = static_cast<int>(waypoints[0].size());
  if (joints < 1)
    throw InputError("time_parameterize: waypoint 1: expected joint values, got none");
  validate_dynamics_limits(limits, joints);
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    const std::string what = "time_parameterize: waypoint " + std::to_string(k + 1);
    if (waypoints[k].size() != joints) {
      throw InputError(what + ": expected " + std::to_string(joints) + " joint values, got " +
                       std::to_string(waypoints[k].size()));
    }
    for (int j = 0; j < joints; ++j) {
      require_finite(waypoints[k][j], what + " joint " + std::to_string(j + 1));
    }
  }
  TimedPath out;
  out.waypoints = waypoints;
  out.t_s.push_back(0.0);
  for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
    // s' |dq_j| <= v_j and |s''| |dq_j| <= a_j for every joint: s' <= V, |s''| <= A.
    double V = std::numeric_limits<double>::infinity(), A = V;
    for (int j = 0; j < joints; ++j) {
      const double d = std::abs(waypoints[k + 1][j] - waypoints[k][j]);
      if (d == 0.0) continue;
      V = std::min(V, limits.velocity[j] / d);
      A = std::min(A, limits.acceleration[j] / d);
    }
    double duration = 0.0, fraction = 0.5;
    if (std::isfinite(A)) {
      if (V * V >= A) {
        duration = 2.0 / std::sqrt(A);  // triangular: the rate peaks at sqrt(A) <= V
      } else {
        const double ramp = V / A;  // trapezoidal: reach V, cruise, stop
        duration = 1.0 / V + ramp;
        fraction = ramp / duration;
      }
    }
    out.t_s.push_back(out.t_s.back() + duration);
    out.ramp_fraction.push_back(fraction);
  }
  return out;
}

PathState sample_timed_path(const TimedPath& path, double t_s) {
  if (path.waypoints.empty()) throw InputError("sample_timed_path: the path has no waypoints");
  if (path.t_s.size() != path.waypoints.size() ||
      path.ramp_fraction.size() + 1 != path.waypoints.size()) {
    throw InputError(
        "sample_timed_path: expected one t_s per waypoint and one ramp_fraction per "
        "segment");
  }
  require_finite(t_s, "sample_timed_path: t_s");
  PathState state;
  state.t_s = t_s;
  const Eigen::Index n = path.waypoints[0].size();
  if (path.waypoints.size() == 1) {
    state.q = path.waypoints[0];
    state.qd = state.qdd = Eigen::VectorXd::Zero(n);
    return state;
  }
  // The segment whose time interval holds t (the last one from its end on).
  const auto after = std::upper_bound(path.t_s.begin(), path.t_s.end(), t_s);
  std::size_t k =
      after == path.t_s.begin() ? 0 : static_cast<std::size_t>(after - path.t_s.begin()) - 1;
  k = std::min(k, path.ramp_fraction.size() - 1);
  const Eigen::VectorXd dq = path.waypoints[k + 1] - path.waypoints[k];
  const Profile p =
      profile_at(path.t_s[k + 1] - path.t_s[k], path.ramp_fraction[k], t_s - path.t_s[k]);
  state.q = path.waypoints[k] + p.s * dq;
  state.qd = p.rate * dq;
  state.qdd = p.accel * dq;
  return state;
}

std::vector<PathState> sample_timed_path_every(const TimedPath& path, double dt_s) {
  require_positive(dt_s, "sample_timed_path_every: dt_s");
  std::vector<PathState> out;
  const double end = path.duration_s();
  for (std::int64_t i = 0;; ++i) {
    const double t = static_cast<double>(i) * dt_s;
    if (t >= end) break;
    out.push_back(sample_timed_path(path, t));
  }
  out.push_back(sample_timed_path(path, end));
  return out;
}

}  // namespace sphereguard
