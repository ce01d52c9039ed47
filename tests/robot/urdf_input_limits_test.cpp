// SPDX-License-Identifier: MIT
// URDF input that used to crash (issue #24): elements nested ~100k deep (TinyXML recurses per level), joint
// cycles and joints off the tree (an unordered_map::at escaped as an internal error), and text that is not
// UTF-8 (TinyXML read past the end of a truncated sequence: fuzz_urdf under ASan,
// fuzz/corpus/urdf/crash_truncated_utf8.urdf).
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

TEST(UrdfInputLimits, TextThatIsNotUtf8IsNamedBeforeTinyXmlReadsPastItsEnd) {
  // The fuzzer's case: a lead byte of a two-byte sequence as the file's last byte, after a comment.
  const std::string tree = robot(link("base") + link("a") + joint("j", "base", "a"));
  const auto truncated = input_error_of([&] { load_urdf_string(tree + "\n<!-- end -->\xDA", "t.urdf"); });
  ASSERT_TRUE(truncated);
  EXPECT_TRUE(contains(truncated->what(), "t.urdf: line 2 = 0xDA: not valid UTF-8 at byte "));
  // Inside a name, a continuation byte alone, an overlong '/', a surrogate, beyond U+10FFFF, a three-byte
  // sequence cut by the end of the text.
  for (const std::string bad : {"\xC3", "\x80", "\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x82"}) {
    const auto e = input_error_of([&] { load_urdf_string(robot(link("b" + bad + "x")), "bad.urdf"); });
    ASSERT_TRUE(e) << bad.size();
    EXPECT_TRUE(contains(e->what(), "bad.urdf: line 1 = 0x")) << e->what();
    EXPECT_TRUE(contains(e->what(), "not valid UTF-8")) << e->what();
  }
  // Well-formed UTF-8 of every length still loads: names, a comment, a byte-order mark.
  const std::string names = "\xEF\xBB\xBF<!-- caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80 -->" +
                            robot(link("b\xC3\xA4se") + link("\xE2\x82\xAC") +
                                  joint("j", "b\xC3\xA4se", "\xE2\x82\xAC"));
  EXPECT_EQ(load_urdf_string(names, "ok.urdf").num_controlled(), 1);
}

}  // namespace
}  // namespace fling
