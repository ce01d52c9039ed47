// SPDX-License-Identifier: MIT
#pragma once
/// The robots and links every kinematics test runs over (a factory, as for the energy terms): registering a
/// case here is all it takes to get its derivatives checked.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "fling/robot/robot_model.hpp"
#include "fling/robot/robot_points.hpp"

namespace fling::testing {

/// Paths of the robots shipped with fling and of the test robots.
std::string yumi_urdf();
std::string planar3_urdf();
std::string mixed_urdf();  ///< tests/robot/data/mixed.urdf: prismatic, continuous, fixed, mimic

/// The YuMi's arm joints in physical order (joint_1, 2, 7, 3, 4, 5, 6), side "l" or "r".
std::vector<std::string> yumi_arm_joints(const std::string& side);

/// The YuMi with one arm (side "l" or "r") or both ("lr": left then right) controlled.
RobotModel yumi_with_controlled_arms(const std::string& sides);

/// One kinematic map to test: K(l, u) of `link` in `model`.
struct KinematicsCase {
  std::string name;  ///< valid as a GoogleTest name
  std::shared_ptr<const RobotModel> model;
  std::string link;
};

inline void PrintTo(const KinematicsCase& c, std::ostream* os) { *os << c.name; }

std::vector<KinematicsCase> all_kinematics_cases();

/// A set of points carried by a robot (RobotPoints) to test, likewise a factory.
struct RobotPointsCase {
  std::string name;  ///< valid as a GoogleTest name
  std::shared_ptr<const RobotPoints> points;
};

inline void PrintTo(const RobotPointsCase& c, std::ostream* os) { *os << c.name; }

/// The YuMi's left arm (7 joints) carrying its TCP, points around it, a finger point, a point on an inner link
/// and one on the body (which does not move); planar3 carrying points on its tool and on link_2.
std::vector<RobotPointsCase> all_robot_points_cases();

/// A small cloud of 7 points (m): `centre` and centre ± `radius` along each axis of a tilted frame.
std::vector<Vec3> point_cloud(const Vec3& centre, double radius);

/// A random configuration inside the position limits of the controlled joints (continuous: [−π, π]),
/// shrunk by `margin` (fraction of the range) at both ends.
VecX random_configuration(const RobotModel& model, double margin = 0.02);

}  // namespace fling::testing
