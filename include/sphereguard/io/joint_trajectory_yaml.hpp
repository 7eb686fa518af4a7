#pragma once
// Trajectories for the ROS world without ROS: YAML shaped like trajectory_msgs/msg/JointTrajectory
// (ROS 2 field names), which `ros2 topic pub` and rosbag tools take as a message (docs/formats.md,
// "joint_trajectory.yaml").
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sphereguard {

/// A trajectory_msgs/JointTrajectory as YAML: header (stamp zero, frame_id), joint_names, and one
/// point per configuration with positions (rad), velocities (zero: time_parameterize brings the
/// arm to rest at every configuration), empty accelerations and effort, and time_from_start
/// {sec, nanosec} from t_s (s). std::invalid_argument unless every configuration has one value per
/// joint name and t_s has one finite, non-decreasing time per configuration, from 0.
std::string joint_trajectory_yaml(const std::vector<std::string>& joint_names,
                                  const std::vector<Eigen::VectorXd>& q_rad,
                                  const std::vector<double>& t_s, const std::string& frame_id);

}  // namespace sphereguard
