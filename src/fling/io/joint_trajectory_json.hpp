// SPDX-License-Identifier: MIT
#pragma once
/// A joint trajectory as JSON in the shape of ROS 2's trajectory_msgs/msg/JointTrajectory, for sending a
/// solved plan to a real robot (e.g. through a ros2_control joint_trajectory_controller):
///   { "header": {"stamp": {"sec", "nanosec"}, "frame_id"}, "joint_names": [...],
///     "points": [ {"positions": [...], "velocities": [...], "accelerations": [...],
///                  "time_from_start": {"sec", "nanosec"}}, ... ] }
/// Velocities and accelerations are finite differences of the positions: central inside, the first sample
/// at rest (plans start from rest), the last one-sided — so a controller's cubic/quintic interpolation
/// passes through the knots with the plan's own rates.
#include <nlohmann/json.hpp>
#include <string>

#include "fling/io/csv.hpp"

namespace fling {

/// Requires uniformly spaced times (as every fling plan has); throws InputError otherwise.
nlohmann::json ros_joint_trajectory(const JointTrajectory& trajectory, const std::string& frame_id = "");

void write_ros_joint_trajectory_json(const std::string& path, const JointTrajectory& trajectory,
                                     const std::string& frame_id = "");

/// The same with the velocities and accelerations given (#samples × #joints; e.g. a spline's exact ones,
/// opt/spline/spline_export.hpp); times need not be uniform.
nlohmann::json ros_joint_trajectory(const JointTrajectory& trajectory, const MatX& velocities, const MatX& accelerations,
                                    const std::string& frame_id = "");
void write_ros_joint_trajectory_json(const std::string& path, const JointTrajectory& trajectory, const MatX& velocities,
                                     const MatX& accelerations, const std::string& frame_id = "");

}  // namespace fling
