// SPDX-License-Identifier: MIT
#pragma once
/// The joint tree of URDF text checked before urdfdom builds its model: urdfdom links each joint's parent and
/// child without checking that they form a tree, and its links own their children (shared pointers), so a
/// joint cycle leaks its whole model (and would make a walk of the tree revisit links). Internal to robot/.
#include <string>

namespace fling::detail {

/// Throws InputError(file, "joint 'j' …", link, …) for a joint whose child link already has a parent joint,
/// is the joint's own parent, or closes a cycle of joints. Text that does not parse as XML, or lacks the
/// elements, is left to urdfdom (which reports it). Requires check_xml_nesting first (TinyXML recurses).
void check_urdf_tree(const std::string& xml, const std::string& file);

}  // namespace fling::detail
