// SPDX-License-Identifier: MIT
#include "fling/robot/robot_model.hpp"

#include <cassert>
#include <cmath>

#include "fling/core/error.hpp"

namespace fling {
namespace {

// control_index from `controlled`: a mimic joint is driven by its master's entry.
void update_control_index(RobotModel& model) {
  model.control_index.assign(model.joints.size(), -1);
  for (int c = 0; c < model.num_controlled(); ++c) model.control_index[model.controlled[c]] = c;
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const int master = model.joints[j].mimic_of;
    if (master >= 0) model.control_index[j] = model.control_index[master];
  }
}

std::string joint_field(const std::string& name) { return "joint '" + name + "'"; }

}  // namespace

const char* to_string(JointType type) {
  switch (type) {
    case JointType::revolute: return "revolute";
    case JointType::continuous: return "continuous";
    case JointType::prismatic: return "prismatic";
    case JointType::fixed: return "fixed";
  }
  return "?";
}

RobotData::RobotData(const RobotModel& model)
    : link_frames(model.links.size(), Eigen::Isometry3d::Identity()),
      joint_axes(model.joints.size(), Vec3::Zero()),
      joint_origins(model.joints.size(), Vec3::Zero()),
      q(VecX::Zero(static_cast<Eigen::Index>(model.joints.size()))) {}

int link_id(const RobotModel& model, const std::string& name) {
  const auto it = model.link_index.find(name);
  FLING_CHECK(it != model.link_index.end(), model.source_file, "link", name, "no such link in the robot");
  return it->second;
}

int joint_id(const RobotModel& model, const std::string& name) {
  const auto it = model.joint_index.find(name);
  FLING_CHECK(it != model.joint_index.end(), model.source_file, "joint", name, "no such joint in the robot");
  return it->second;
}

void set_controlled_joints(RobotModel& model, const std::vector<std::string>& names) {
  std::vector<int> controlled;
  controlled.reserve(names.size());
  for (const std::string& name : names) {
    const int j = joint_id(model, name);
    const Joint& joint = model.joints[j];
    FLING_CHECK(joint.movable(), model.source_file, "controlled joint", name, "a fixed joint cannot be controlled");
    FLING_CHECK(joint.mimic_of < 0, model.source_file, "controlled joint", name, "is a mimic of '",
                model.joints[joint.mimic_of].name, "'; control that joint instead");
    for (int other : controlled)
      FLING_CHECK(other != j, model.source_file, "controlled joint", name, "listed twice");
    controlled.push_back(j);
  }
  model.controlled = std::move(controlled);
  update_control_index(model);
}

void set_fixed_position(RobotModel& model, const std::string& name, double value) {
  const int j = joint_id(model, name);
  const Joint& joint = model.joints[j];
  const std::string field = joint_field(name) + " fixed position";
  const std::string v = detail::concat(value);
  FLING_CHECK(joint.movable(), model.source_file, field, v, "the joint is of type fixed");
  FLING_CHECK(joint.mimic_of < 0, model.source_file, field, v, "the joint mimics '",
              model.joints[joint.mimic_of].name, "'; set that joint instead");
  FLING_CHECK(model.control_index[j] < 0, model.source_file, field, v, "the joint is controlled (part of u)");
  FLING_CHECK(std::isfinite(value), model.source_file, field, v, "must be finite");
  FLING_CHECK(!joint.has_position_limits || (value >= joint.lower && value <= joint.upper), model.source_file,
              field, v, "outside the joint's limits [", joint.lower, ", ", joint.upper, "]");
  model.fixed_positions[j] = value;
}

std::vector<std::string> controlled_names(const RobotModel& model) {
  std::vector<std::string> names;
  for (int j : model.controlled) names.push_back(model.joints[j].name);
  return names;
}

ControlLimits controlled_limits(const RobotModel& model) {
  const int n = model.num_controlled();
  ControlLimits limits{VecX(n), VecX(n), VecX(n)};
  for (int c = 0; c < n; ++c) {
    const Joint& joint = model.joints[model.controlled[c]];
    limits.lower[c] = joint.lower;
    limits.upper[c] = joint.upper;
    limits.velocity[c] = joint.velocity;
  }
  return limits;
}

VecX neutral_configuration(const RobotModel& model) {
  VecX u = VecX::Zero(model.num_controlled());
  for (int c = 0; c < model.num_controlled(); ++c) {
    const Joint& joint = model.joints[model.controlled[c]];
    if (joint.has_position_limits) u[c] = 0.5 * (joint.lower + joint.upper);
  }
  return u;
}

void finalize_tree(RobotModel& model) {
  const int num_links = static_cast<int>(model.links.size());
  model.link_index.clear();
  for (int l = 0; l < num_links; ++l) model.link_index[model.links[l]] = l;
  model.joint_index.clear();
  for (int j = 0; j < static_cast<int>(model.joints.size()); ++j) model.joint_index[model.joints[j].name] = j;

  model.parent_joint.assign(num_links, -1);
  model.support.assign(num_links, {});
  for (int j = 0; j < static_cast<int>(model.joints.size()); ++j) {
    const Joint& joint = model.joints[j];
    assert(joint.parent_link >= 0 && joint.child_link >= 0);
    assert(model.parent_joint[joint.child_link] < 0);  // a tree: one parent joint per link
    model.parent_joint[joint.child_link] = j;
    model.support[joint.child_link] = model.support[joint.parent_link];  // topological: parent is complete
    model.support[joint.child_link].push_back(j);
  }

  // Default control vector: every movable joint that is not a mimic, in topological order.
  model.controlled.clear();
  for (int j = 0; j < static_cast<int>(model.joints.size()); ++j)
    if (model.joints[j].movable() && model.joints[j].mimic_of < 0) model.controlled.push_back(j);
  model.fixed_positions = VecX::Zero(static_cast<Eigen::Index>(model.joints.size()));
  update_control_index(model);
}

}  // namespace fling
