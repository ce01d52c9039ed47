// SPDX-License-Identifier: MIT
#pragma once
/// Reads a URDF file into a RobotModel (kinematics only: visuals, collisions and inertias are ignored).
#include <string>

#include "fling/robot/robot_model.hpp"

namespace fling {

/// Loads the kinematic tree of a URDF file. Supports revolute, continuous, prismatic and fixed joints, and
/// <mimic> on movable joints (the mimicked joint must itself be movable and not a mimic). The control vector
/// defaults to every movable non-mimic joint in topological order; change it with set_controlled_joints.
/// Throws InputError naming the file (and the joint or link) when the file is missing or does not parse,
/// or has floating or planar joints, a revolute or prismatic joint without limits, a zero axis, or a bad mimic.
RobotModel load_urdf(const std::string& path);

/// The same from URDF text; `source_name` stands for the file in error messages.
RobotModel load_urdf_string(const std::string& xml, const std::string& source_name = "<string>");

}  // namespace fling
