// SPDX-License-Identifier: MIT
#pragma once
/// Motion-capture markers fixed on the robot (on the gripper or the flange, as labs put them): their
/// robot-frame path follows from the joint encoders by forward kinematics, which is what registers the mocap
/// frame to the robot's base and its clock to the robot's (estimator/clock_sync.hpp).
#include <string>
#include <vector>

#include "fling/robot/robot_points.hpp"

namespace fling {

struct RobotMarker {
  std::string name;
  RobotPoint point;  ///< the link and the marker's position in the link's frame (m)
};

/// Reads `name,link,x,y,z` rows (a header line of exactly these names first). InputError naming the file and
/// the line: an unknown link, a non-number, a repeated name.
std::vector<RobotMarker> read_robot_markers_csv(const std::string& path, const RobotModel& model);

}  // namespace fling
