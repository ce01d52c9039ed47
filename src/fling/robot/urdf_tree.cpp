// SPDX-License-Identifier: MIT
#include "fling/robot/urdf_tree.hpp"

#include <tinyxml.h>

#include <map>
#include <set>

#include "fling/core/error.hpp"

namespace fling::detail {
namespace {

std::string link_of(const TiXmlElement* joint, const char* end) {
  const TiXmlElement* e = joint->FirstChildElement(end);
  const char* name = e ? e->Attribute("link") : nullptr;
  return name ? name : "";
}

}  // namespace

void check_urdf_tree(const std::string& xml, const std::string& file) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (!robot) return;  // urdfdom says why
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  std::map<std::string, std::string> joint_of;   // child link -> its joint
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name_attribute = j->Attribute("name");
    const std::string name = name_attribute ? name_attribute : "";
    const std::string parent = link_of(j, "parent"), child = link_of(j, "child");
    if (parent.empty() || child.empty()) continue;  // urdfdom rejects it
    const std::string field = "joint '" + name + "'";
    FLING_CHECK(parent != child, file, field + " child", child, "a joint cannot connect a link to itself");
    const auto [it, first] = parent_of.emplace(child, parent);
    FLING_CHECK(first, file, field + " child", child, "the link already has a parent joint ('", joint_of[child],
                "'): a URDF must be a tree");
    joint_of[child] = name;
  }
  // Every link has at most one parent now; a cycle is a walk up the parents that comes back.
  std::set<std::string> cleared;  // links known to lead up to a root
  for (const auto& [start, unused] : parent_of) {
    std::set<std::string> path;
    std::string link = start;
    while (!cleared.count(link)) {
      FLING_CHECK(path.insert(link).second, file, "joint '" + joint_of[link] + "' child", link,
                  "the joints form a cycle through this link: a URDF must be a tree");
      const auto up = parent_of.find(link);
      if (up == parent_of.end()) break;
      link = up->second;
    }
    cleared.insert(path.begin(), path.end());
  }
}

}  // namespace fling::detail
