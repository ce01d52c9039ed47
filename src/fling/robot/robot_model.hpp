// SPDX-License-Identifier: MIT
#pragma once
/// A robot's kinematic tree (RobotModel, fixed after set-up) and the per-configuration results of forward
/// kinematics (RobotData, allocated once per model and reused), in the manner of Pinocchio's Model/Data.
/// The control vector u of the paper's K(l, u) (Eq. 3) is the list of *controlled* joints; every other
/// movable joint sits at a fixed value.
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

/// The joint types fling supports. URDF floating and planar joints are rejected by the loader.
enum class JointType { revolute, continuous, prismatic, fixed };

/// "revolute", "continuous", "prismatic" or "fixed".
const char* to_string(JointType type);

/// One joint of the tree. Its child link frame is origin · motion(q), with motion(q) a rotation by q (rad)
/// about `axis` (revolute, continuous) or a translation by q (m) along `axis` (prismatic).
struct Joint {
  std::string name;
  JointType type = JointType::fixed;
  int parent_link = -1;  ///< index into RobotModel::links
  int child_link = -1;   ///< index into RobotModel::links
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< parent link frame → joint frame (URDF xyz/rpy)
  Vec3 axis = Vec3::UnitX();  ///< unit vector in the joint frame
  bool has_position_limits = false;  ///< true for revolute and prismatic joints
  double lower = -std::numeric_limits<double>::infinity();  ///< rad or m
  double upper = std::numeric_limits<double>::infinity();   ///< rad or m
  double velocity = std::numeric_limits<double>::infinity();  ///< rad/s or m/s (URDF velocity limit)
  int mimic_of = -1;        ///< joint index this joint copies (URDF <mimic>), or -1
  double mimic_multiplier = 1.0;  ///< q = multiplier · q[mimic_of] + offset
  double mimic_offset = 0.0;

  bool movable() const { return type != JointType::fixed; }
};

/// The kinematic tree. Links and joints are stored in topological order: a joint's parent link comes before
/// its child link, so one forward sweep over `joints` computes every frame. Set it up with `load_urdf`,
/// `set_controlled_joints` and `set_fixed_position`; afterwards treat it as const.
struct RobotModel {
  std::string name;         ///< URDF robot name
  std::string source_file;  ///< file it was loaded from (for error messages)

  std::vector<std::string> links;  ///< link names; links[0] is the root
  std::vector<Joint> joints;       ///< topological order
  std::unordered_map<std::string, int> link_index;
  std::unordered_map<std::string, int> joint_index;
  std::vector<int> parent_joint;  ///< per link: the joint whose child it is, -1 for the root
  std::vector<std::vector<int>> support;  ///< per link: the joints from the root to it, root first

  std::vector<int> controlled;    ///< joint indices forming u, in the order of u (n_c entries)
  std::vector<int> control_index;  ///< per joint: the entry of u that drives it (mimics: their master's), or -1
  VecX fixed_positions;           ///< per joint: value of a movable joint that is not driven by u (rad or m)

  int num_controlled() const { return static_cast<int>(controlled.size()); }
};

/// Per-configuration results of forward_kinematics. Requires forward_kinematics before use.
struct RobotData {
  RobotData() = default;
  explicit RobotData(const RobotModel& model);

  std::vector<Eigen::Isometry3d> link_frames;  ///< per link: world ← link transform (m)
  std::vector<Vec3> joint_axes;     ///< per joint: unit axis in world coordinates
  std::vector<Vec3> joint_origins;  ///< per joint: joint-frame origin in world coordinates (m)
  VecX q;                           ///< per joint: its position (rad or m; 0 for fixed joints)
};

/// Position bounds and velocity limits of the controlled joints, in the order of u (each n_c).
/// Continuous joints have ±infinity bounds; a missing velocity limit is +infinity.
struct ControlLimits {
  VecX lower;
  VecX upper;
  VecX velocity;
};

/// The index of a link or joint by name; throws InputError naming the model's file and the name.
int link_id(const RobotModel& model, const std::string& name);
int joint_id(const RobotModel& model, const std::string& name);

/// Makes the named joints the control vector u, in the given order. Each must exist, be movable, not be a
/// mimic joint and appear once; otherwise throws InputError naming the file and the joint. Joints not named
/// keep their fixed positions.
void set_controlled_joints(RobotModel& model, const std::vector<std::string>& names);

/// Sets the value (rad or m) of a movable joint that is not controlled. Throws InputError if the joint does
/// not exist, is fixed, controlled or a mimic, or if the value is outside its position limits.
void set_fixed_position(RobotModel& model, const std::string& joint, double value);

/// Names of the controlled joints, in the order of u.
std::vector<std::string> controlled_names(const RobotModel& model);

/// Bounds of the controlled joints (see ControlLimits).
ControlLimits controlled_limits(const RobotModel& model);

/// The middle of each controlled joint's position range (0 for continuous joints), n_c.
VecX neutral_configuration(const RobotModel& model);

/// Recomputes `support` and `parent_joint` from the joints; used by loaders once the joints are in place.
void finalize_tree(RobotModel& model);

}  // namespace fling
