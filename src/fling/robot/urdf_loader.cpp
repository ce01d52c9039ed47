// SPDX-License-Identifier: MIT
// The only file that includes urdfdom: URDF text → RobotModel.
#include "fling/robot/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <mutex>
#include <unordered_map>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/robot/urdf_tree.hpp"
#include "fling/robot/xml_encoding.hpp"
#include "fling/robot/xml_nesting.hpp"

namespace fling {
namespace {

// urdfdom reports why a file does not parse only through console_bridge. While parsing, collect those
// messages (instead of printing them) so the InputError can carry the reason. console_bridge's handler is
// global, hence the mutex.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, std::string& diagnostics) {
  std::lock_guard<std::mutex> lock(parse_mutex());
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.messages += std::string(handler.messages.empty() ? "" : "; ") + e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  diagnostics = handler.messages;
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  T.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

Joint convert_joint(const urdf::Joint& src, const std::string& file) {
  const std::string field = "joint '" + src.name + "'";
  Joint joint;
  joint.name = src.name;
  switch (src.type) {
    case urdf::Joint::REVOLUTE: joint.type = JointType::revolute; break;
    case urdf::Joint::CONTINUOUS: joint.type = JointType::continuous; break;
    case urdf::Joint::PRISMATIC: joint.type = JointType::prismatic; break;
    case urdf::Joint::FIXED: joint.type = JointType::fixed; break;
    case urdf::Joint::FLOATING:
      throw InputError(file, field, "floating", "floating joints are not supported (fix the base or drop the joint)");
    case urdf::Joint::PLANAR: throw InputError(file, field, "planar", "planar joints are not supported");
    default: throw InputError(file, field, "unknown", "joint type is not supported");
  }
  joint.origin = to_isometry(src.parent_to_joint_origin_transform);
  FLING_CHECK(joint.origin.matrix().allFinite(), file, field + " origin", "", "the origin must be finite");
  if (joint.movable()) {
    const Vec3 axis(src.axis.x, src.axis.y, src.axis.z);
    FLING_CHECK(axis.allFinite() && axis.norm() > 1e-12, file, field + " axis", detail::concat(axis.transpose()),
                "the axis must be a nonzero vector");
    joint.axis = axis.normalized();
  }
  const bool limited = joint.type == JointType::revolute || joint.type == JointType::prismatic;
  if (limited) {
    // urdfdom itself rejects these without <limit>; kept so that the message names the joint in any case.
    FLING_CHECK(src.limits != nullptr, file, field, to_string(joint.type), "a ", to_string(joint.type),
                " joint needs <limit lower=… upper=… velocity=…>");
    FLING_CHECK(src.limits->lower <= src.limits->upper, file, field + " limit",
                detail::concat("[", src.limits->lower, ", ", src.limits->upper, "]"), "lower exceeds upper");
    joint.has_position_limits = true;
    joint.lower = src.limits->lower;
    joint.upper = src.limits->upper;
  }
  if (joint.movable() && src.limits && src.limits->velocity > 0.0) joint.velocity = src.limits->velocity;
  return joint;
}

}  // namespace

RobotModel load_urdf_string(const std::string& xml, const std::string& file) {
  detail::check_xml_utf8(xml, file);     // before TinyXML reads past the end of a truncated UTF-8 sequence
  detail::check_xml_nesting(xml, file);  // before TinyXML's unbounded recursion
  detail::check_urdf_tree(xml, file);    // before urdfdom links a cycle into a model it then leaks
  std::string diagnostics;
  const urdf::ModelInterfaceSharedPtr urdf = parse(xml, diagnostics);
  if (!urdf) throw InputError(file, "", "", "not a valid URDF" + (diagnostics.empty() ? "" : " (" + diagnostics + ")"));
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  FLING_CHECK(root != nullptr, file, "", "", "the URDF has no root link");

  RobotModel model;
  model.name = urdf->getName();
  model.source_file = file;

  // Depth-first pre-order from the root: every joint right after its parent link, so links and joints come
  // out topological and each branch (e.g. each arm) contiguous.
  model.links.push_back(root->name);
  std::unordered_map<std::string, int> index{{root->name, 0}};
  std::vector<urdf::JointConstSharedPtr> stack(root->child_joints.rbegin(), root->child_joints.rend());
  std::unordered_map<std::string, std::string> reached_by;  // link -> the joint it was reached through
  while (!stack.empty()) {
    const urdf::Joint& src = *stack.back();
    stack.pop_back();
    const std::string field = "joint '" + src.name + "'";
    // urdfdom builds the tree from each joint's parent and child without checking that it is one: a link that
    // is the child of two joints, or a cycle, would make this walk revisit links (or never end).
    const auto parent = index.find(src.parent_link_name);
    FLING_CHECK(parent != index.end(), file, field + " parent", src.parent_link_name,
                "the parent link is not reached from the root link '", root->name, "'");
    FLING_CHECK(src.child_link_name != root->name, file, field + " child", src.child_link_name,
                "the joints form a cycle: this joint leads back to the root link");
    const auto [seen, first] = reached_by.emplace(src.child_link_name, src.name);
    FLING_CHECK(first, file, field + " child", src.child_link_name, "link reached twice (also through joint '",
                seen->second, "'): the joints form a cycle or the link has two parents; a URDF must be a tree");
    const urdf::LinkConstSharedPtr child = urdf->getLink(src.child_link_name);
    FLING_CHECK(child != nullptr, file, field + " child", src.child_link_name, "no such link");
    Joint joint = convert_joint(src, file);
    joint.parent_link = parent->second;
    joint.child_link = static_cast<int>(model.links.size());
    model.links.push_back(src.child_link_name);
    index[src.child_link_name] = joint.child_link;
    model.joints.push_back(std::move(joint));
    stack.insert(stack.end(), child->child_joints.rbegin(), child->child_joints.rend());
  }
  finalize_tree(model);

  // urdfdom accepts joints that hang off no link of the tree (e.g. a cycle of links besides the root's tree).
  for (const auto& [name, src] : urdf->joints_)
    FLING_CHECK(model.joint_index.count(name) > 0, file, "joint '" + name + "'", src->parent_link_name,
                "not reached from the root link '", root->name, "': its links form a cycle or are disconnected");

  // Mimics are resolved once every joint has its index.
  for (const auto& [name, src] : urdf->joints_) {
    if (!src->mimic) continue;
    Joint& joint = model.joints[model.joint_index.at(name)];
    const std::string field = "joint '" + name + "' mimic";
    const auto master = model.joint_index.find(src->mimic->joint_name);
    FLING_CHECK(master != model.joint_index.end(), file, field, src->mimic->joint_name, "no such joint");
    const Joint& m = model.joints[master->second];
    FLING_CHECK(joint.movable() && m.movable(), file, field, m.name, "mimic joints must be movable");
    FLING_CHECK(master->second != model.joint_index.at(name), file, field, m.name, "a joint cannot mimic itself");
    FLING_CHECK(std::isfinite(src->mimic->multiplier) && std::isfinite(src->mimic->offset), file, field, m.name,
                "multiplier and offset must be finite");
    joint.mimic_of = master->second;
    joint.mimic_multiplier = src->mimic->multiplier;
    joint.mimic_offset = src->mimic->offset;
  }
  for (const Joint& joint : model.joints)
    FLING_CHECK(joint.mimic_of < 0 || model.joints[joint.mimic_of].mimic_of < 0, file,
                "joint '" + joint.name + "' mimic", model.joints[joint.mimic_of].name,
                "mimics a joint that is itself a mimic (chains are not supported)");
  finalize_tree(model);  // default control vector without the mimic joints
  return model;
}

RobotModel load_urdf(const std::string& path) {
  return load_urdf_string(read_input_file(path, "URDF file", kMaxTextInputBytes), path);
}

}  // namespace fling
