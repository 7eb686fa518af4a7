#include "sphereguard/io/joint_trajectory_yaml.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// A YAML double-quoted scalar (names may hold any character).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number_list(const Eigen::VectorXd& values) {
  std::string out = "[";
  char cell[32];
  for (Eigen::Index j = 0; j < values.size(); ++j) {
    std::snprintf(cell, sizeof cell, "%s%.9g", j ? ", " : "", values[j]);
    out += cell;
  }
  return out + "]";
}

// builtin_interfaces/Duration: whole seconds and nanoseconds in [0, 1e9).
std::string duration(double t_s) {
  if (!(t_s >= 0.0 && t_s < 9e9)) {  // int64 nanoseconds hold 9.2e9 s
    throw InputError("joint_trajectory.yaml: time stamp " + std::to_string(t_s) +
                     " s: expected 0 to 9e9 s (a ROS Duration in nanoseconds)");
  }
  long long ns = std::llround(t_s * 1e9);
  char text[80];
  std::snprintf(text, sizeof text, "{sec: %lld, nanosec: %lld}", ns / 1000000000LL,
                ns % 1000000000LL);
  return text;
}

void check(const std::vector<std::string>& names, const std::vector<Eigen::VectorXd>& q,
           const std::vector<double>& t_s) {
  if (t_s.size() != q.size()) {
    throw std::invalid_argument("joint_trajectory_yaml: one time per configuration expected");
  }
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (q[k].size() != static_cast<Eigen::Index>(names.size()) || !q[k].allFinite()) {
      throw std::invalid_argument("joint_trajectory_yaml: configuration " + std::to_string(k + 1) +
                                  " needs one finite value per joint name");
    }
    if (!std::isfinite(t_s[k]) || t_s[k] < (k ? t_s[k - 1] : 0.0)) {
      throw std::invalid_argument(
          "joint_trajectory_yaml: times must be finite, from 0, and "
          "non-decreasing");
    }
  }
}

}  // namespace

std::string joint_trajectory_yaml(const std::vector<std::string>& joint_names,
                                  const std::vector<Eigen::VectorXd>& q_rad,
                                  const std::vector<double>& t_s, const std::string& frame_id) {
  check(joint_names, q_rad, t_s);
  std::string out = "# trajectory_msgs/msg/JointTrajectory (docs/formats.md): positions in rad\n";
  out += "header:\n  stamp: {sec: 0, nanosec: 0}\n  frame_id: " + quoted(frame_id) + "\n";
  out += "joint_names: [";
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    out += (j ? ", " : "") + quoted(joint_names[j]);
  }
  out += q_rad.empty() ? "]\npoints: []\n" : "]\npoints:\n";
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joint_names.size()));
  for (std::size_t k = 0; k < q_rad.size(); ++k) {
    out += "  - positions: " + number_list(q_rad[k]) + "\n";
    out += "    velocities: " + number_list(rest) + "\n";
    out += "    accelerations: []\n    effort: []\n";
    out += "    time_from_start: " + duration(t_s[k]) + "\n";
  }
  return out;
}

}  // namespace sphereguard
