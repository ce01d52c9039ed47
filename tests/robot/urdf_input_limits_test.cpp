// SPDX-License-Identifier: MIT
// URDF input that used to crash (issue #24): elements nested ~100k deep (TinyXML recurses per level), joint
// cycles and joints off the tree (an unordered_map::at escaped as an internal error).
#include <gtest/gtest.h>

#include "fling/robot/urdf_loader.hpp"
#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::input_error_of;

std::string robot(const std::string& body) { return "<robot name=\"r\">" + body + "</robot>"; }
std::string link(const std::string& name) { return "<link name=\"" + name + "\"/>"; }
std::string joint(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"continuous\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/></joint>";
}

TEST(UrdfInputLimits, Nested100kDeepIsAnErrorNotAStackOverflow) {
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  for (int i = 0; i < 100000; ++i) deep += "</a>";
  const auto e = input_error_of([&] { load_urdf_string(robot(link("base") + "\n" + deep), "deep.urdf"); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "deep.urdf: line 2: XML elements nested more than 100 levels deep"));
  // Comments, CDATA and attribute values with '<', '>' or '/>' do not count.
  const std::string tricky = "<!-- <a><b><c> --><![CDATA[<x><y>]]>" + link("base") +
                             "<link name=\"a&gt;/\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual></link>" +
                             joint("j", "base", "a&gt;/");
  EXPECT_EQ(load_urdf_string(robot(tricky), "ok.urdf").num_controlled(), 1);
}

TEST(UrdfInputLimits, JointCycleIsNamed) {
  const auto e = input_error_of([] {
    load_urdf_string(robot(link("base") + link("a") + link("b") + joint("j0", "base", "a") + joint("j1", "a", "b") +
                           joint("j2", "b", "a")),
                     "cycle.urdf");
  });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "cycle.urdf: joint '"));
  EXPECT_TRUE(contains(e->what(), "a URDF must be a tree"));
}

TEST(UrdfInputLimits, CycleBesideTheTreeIsNamedNotAnInternalError) {
  const auto e = input_error_of([] {
    load_urdf_string(robot(link("base") + link("a") + link("b") + link("c") + joint("j0", "base", "a") +
                           joint("j1", "b", "c") + joint("j2", "c", "b")),
                     "island.urdf");
  });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "island.urdf: joint '"));
  EXPECT_TRUE(contains(e->what(), "the joints form a cycle through this link"));
  // Only a cycle, no root at all.
  const auto ring = input_error_of([] {
    load_urdf_string(robot(link("a") + link("b") + joint("j1", "a", "b") + joint("j2", "b", "a")), "ring.urdf");
  });
  ASSERT_TRUE(ring);
  EXPECT_TRUE(contains(ring->what(), "the joints form a cycle"));
  const auto self = input_error_of([] { load_urdf_string(robot(link("a") + joint("j", "a", "a")), "self.urdf"); });
  ASSERT_TRUE(self);
  EXPECT_TRUE(contains(self->what(), "self.urdf: joint 'j' child = a: a joint cannot connect a link to itself"));
}

}  // namespace
}  // namespace fling
