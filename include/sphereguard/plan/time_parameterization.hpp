#pragma once
// Time stamps for a joint path (docs/planning.md, "Time parameterisation"): each straight segment
// is run rest to rest with one trapezoidal (or triangular) speed profile shared by all joints, the
// fastest such profile that keeps every joint within its velocity and acceleration limits. The
// motion stays on the straight segments, so the certificates of the path still hold.
#include <vector>

#include <Eigen/Core>

namespace sphereguard {

/// Per-joint limits, one entry per joint.
struct JointDynamicsLimits {
  Eigen::VectorXd velocity;      ///< largest |dq_j / dt| (rad/s), > 0
  Eigen::VectorXd acceleration;  ///< largest |d^2 q_j / dt^2| (rad/s^2), > 0
};

/// The smallest joint velocity (rad/s) and acceleration (rad/s^2) a limit may give: 0.01 deg/s and
/// 0.01 deg/s^2. Below them a motion's time stamps run past what a trajectory's clock holds.
inline constexpr double kMinJointVelocityLimit = 0.01 * 3.14159265358979323846 / 180.0;
inline constexpr double kMinJointAccelerationLimit = kMinJointVelocityLimit;

/// InputError unless both vectors have `joints` entries, each finite and at least its kMin*Limit
/// (the message names the vector and the entry).
void validate_dynamics_limits(const JointDynamicsLimits& limits, int joints);

/// Limits for the Denso VM-6083 (joints 1..6). No manufacturer figure for this arm's joint speeds
/// or accelerations was found, so these are a documented conservative default, not a datasheet
/// (docs/planning.md): velocity 1.0 rad/s (57 deg/s) for J1-J3 and 2.0 rad/s for J4-J6,
/// acceleration 2.0 rad/s^2 for J1-J3 and 4.0 rad/s^2 for J4-J6.
JointDynamicsLimits denso_vm6083_dynamics_limits();

/// The same conservative default for an arm with `joints` joints (1..): the Denso's J1-J3 figures
/// for the first three joints, its J4-J6 figures for the rest. InputError for joints < 1.
JointDynamicsLimits conservative_dynamics_limits(int joints);

/// A path with time stamps.
struct TimedPath {
  std::vector<Eigen::VectorXd> waypoints;  ///< rad, as given
  std::vector<double> t_s;                 ///< time of each waypoint (s), t_s[0] = 0, increasing
  /// Per segment: the fraction of its duration spent accelerating (and as much decelerating), in
  /// (0, 0.5]; 0.5 is a triangular profile. The profile's shape, so that the path can be resampled
  /// after its t_s are scaled.
  std::vector<double> ramp_fraction;

  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back(); }
};

/// Time stamps for `waypoints` (rad; at least one, all of one size, finite): on segment k the
/// configuration is q_k + s(t) (q_{k+1} - q_k), s rising from 0 to 1 with the fastest
/// trapezoidal profile whose joint velocities |s'| |dq_j| and accelerations |s''| |dq_j| stay
/// within the limits. At rest at every waypoint (rest to rest per segment: simple and safe, not
/// time-optimal over the whole path). A segment that moves no joint takes 0 s. InputError for bad
/// waypoints or limits.
TimedPath time_parameterize(const std::vector<Eigen::VectorXd>& waypoints,
                            const JointDynamicsLimits& limits);

/// The state of a timed path at one time.
struct PathState {
  double t_s = 0.0;
  Eigen::VectorXd q;    ///< rad
  Eigen::VectorXd qd;   ///< rad/s
  Eigen::VectorXd qdd;  ///< rad/s^2 (the profile's piecewise-constant acceleration)
};

/// The path's state at t_s (clamped to [0, duration]), from its waypoints, t_s and ramp fractions.
PathState sample_timed_path(const TimedPath& path, double t_s);

/// States at t = 0, dt, 2 dt, ... and at the end (dt > 0 and finite, else InputError).
std::vector<PathState> sample_timed_path_every(const TimedPath& path, double dt_s);

}  // namespace sphereguard
