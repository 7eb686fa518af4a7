#pragma once
// Joint trajectories in CSV (docs/formats.md): the input of `sphereguard check`. The bridge job's
// own trajectory.csv is one.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard {

/// Configurations in file order (rad); a row whose joint cells are all empty is missing (nullopt),
/// as a failed waypoint of trajectory.csv is.
struct JointTrajectory {
  std::vector<std::optional<Eigen::VectorXd>> configurations;
  std::vector<int> lines;  ///< the file line of each configuration (1-based)
  bool degrees = false;    ///< the file gave q<k>_deg columns (converted to rad here)
};

/// Parses CSV text: a header row naming the joint columns q1..q<dof> (rad) or q1_deg..q<dof>_deg
/// (deg), or by the robot's `joint_names` (empty, or one a joint: "shoulder_pan_joint" rad,
/// "shoulder_pan_joint_deg" deg), in any order, one unit for all; other columns (waypoint, time)
/// are ignored. Then one configuration a row. InputError "<source>:<line>: ..." for a bad header,
/// a wrong cell count (naming the separator a row seems to use instead of commas: "expected 6
/// comma-separated joint values, found ';'-separated fields"), a number that does not parse or is
/// not finite, a row with some joint cells empty, or no rows. `max_abs_rad` (empty, or one bound
/// per joint, rad) refuses a radian cell |q_k| above the bound with a hint: "column q3 holds 57.3:
/// degrees? use q3_deg" (plausible_radians gives the bounds).
JointTrajectory parse_trajectory_csv(const std::string& text, const std::string& source, int dof,
                                     const std::vector<double>& max_abs_rad = {},
                                     const std::vector<std::string>& joint_names = {});

/// Reads and parses a trajectory file (InputError naming the file as for parse_trajectory_csv).
JointTrajectory load_trajectory_csv(const std::filesystem::path& path, int dof,
                                    const std::vector<double>& max_abs_rad = {},
                                    const std::vector<std::string>& joint_names = {});

/// The model's joint names in joint order ("" for an unnamed joint): the joint_names of
/// parse_trajectory_csv.
std::vector<std::string> joint_name_list(const RobotModel& model);

/// Per joint, the largest |q| (rad) a radian column can plausibly hold: one turn beyond the larger
/// of |min| and |max| (values past the limits are then still reported as outside them, larger ones
/// are degrees by mistake).
std::vector<double> plausible_radians(const RobotModel& model);

}  // namespace sphereguard
