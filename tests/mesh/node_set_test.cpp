// SPDX-License-Identifier: MIT
#include "fling/mesh/node_set.hpp"

#include <gtest/gtest.h>

#include "fling/mesh/box_mesh.hpp"
#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;

/// The paper's rod: 17×2×2 nodes over 1.6 × 0.1 × 0.1 m, node i + 17·(j + 2k) at x = 0.1·i.
TetMesh rod() { return box_mesh(17, 2, 2, Vec3(1.6, 0.1, 0.1)); }

std::vector<int> cross_section(int i) { return {i, i + 17, i + 34, i + 51}; }

TEST(NodeSet, IndexListIsSortedAndUnique) {
  const std::vector<int> nodes = select_nodes(rod(), NodeIndexList{{5, 3, 5, 67, 0}}, {}, "targets[0]/nodes");
  EXPECT_EQ(nodes, (std::vector<int>{0, 3, 5, 67}));
}

TEST(NodeSet, BoxTakesNodesOnItsFaces) {
  const TetMesh mesh = rod();
  const NodeBox end_face{Vec3(0, 0, 0), Vec3(0, 0.1, 0.1)};  // zero thickness: only the faces' tolerance holds it
  EXPECT_EQ(select_nodes(mesh, end_face, {}, "attachments[0]/nodes"), cross_section(0));
  const NodeBox far_end{Vec3(1.55, -1, -1), Vec3(2, 1, 1)};
  EXPECT_EQ(select_nodes(mesh, far_end, {}, "attachments[1]/nodes"), cross_section(16));
}

TEST(NodeSet, BoxToleranceAbsorbsRoundOffButNotTheNextLayer) {
  TetMesh mesh = rod();
  for (int i : cross_section(3)) mesh.rest(i, 0) = 0.3 * (1 + 1e-13);  // just outside x = 0.3
  const NodeBox plane{Vec3(0.3, 0, 0), Vec3(0.3, 0.1, 0.1)};
  EXPECT_EQ(select_nodes(mesh, plane, {}, "targets[0]/nodes"), cross_section(3));
  const NodeBox slab{Vec3(0.25, 0, 0), Vec3(0.35, 0.1, 0.1)};
  EXPECT_EQ(select_nodes(mesh, slab, {}, "targets[0]/nodes"), cross_section(3));  // x = 0.2 and 0.4 stay out
}

TEST(NodeSet, NamedSetResolves) {
  const NamedNodeSets named{{"tip", {67, 16, 50, 33}}, {"base", cross_section(0)}};
  EXPECT_EQ(select_nodes(rod(), NodeSetName{"tip"}, named, "targets[0]/nodes"), (std::vector<int>{16, 33, 50, 67}));
}

TEST(NodeSet, CentroidOfEndFace) {
  const TetMesh mesh = rod();
  const Vec3 c = centroid(mesh, cross_section(16));
  EXPECT_TRUE(c.isApprox(Vec3(1.6, 0.05, 0.05), 1e-14)) << c.transpose();
}

TEST(NodeSet, RejectsIndexOutOfRange) {
  for (int bad : {68, -1}) {
    const auto e = testing::input_error_of([&] {
      select_nodes(rod(), NodeIndexList{{0, bad}}, {}, "attachments[0]/nodes");
    });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "attachments[0]/nodes");
    EXPECT_EQ(e->value(), std::to_string(bad));
    EXPECT_TRUE(contains(e->what(), "out of range [0, 68)"));
    EXPECT_TRUE(contains(e->what(), "entry 1"));
  }
}

TEST(NodeSet, RejectsUnknownSetNameListingKnownOnes) {
  const NamedNodeSets named{{"tip", {16}}, {"base", {0}}};
  const auto e = testing::input_error_of([&] { select_nodes(rod(), NodeSetName{"tpi"}, named, "targets[2]/nodes"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "targets[2]/nodes");
  EXPECT_EQ(e->value(), "tpi");
  EXPECT_TRUE(contains(e->what(), "known sets: base, tip"));
  const auto none = testing::input_error_of([&] { select_nodes(rod(), NodeSetName{"tip"}, {}, "targets[2]/nodes"); });
  ASSERT_TRUE(none);
  EXPECT_TRUE(contains(none->what(), "no node sets are defined"));
}

TEST(NodeSet, RejectsOutOfRangeIndexInNamedSet) {
  const NamedNodeSets named{{"tip", {16, 100}}};
  const auto e = testing::input_error_of([&] { select_nodes(rod(), NodeSetName{"tip"}, named, "targets[0]/nodes"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->value(), "100");
  EXPECT_TRUE(contains(e->what(), "node set 'tip'"));
}

TEST(NodeSet, RejectsEmptySelections) {
  const TetMesh mesh = rod();
  const auto box = testing::input_error_of([&] {
    select_nodes(mesh, NodeBox{Vec3(2, 0, 0), Vec3(3, 0.1, 0.1)}, {}, "attachments[0]/nodes");
  });
  ASSERT_TRUE(box);
  EXPECT_EQ(box->field(), "attachments[0]/nodes");
  EXPECT_TRUE(contains(box->what(), "selects no nodes"));
  EXPECT_TRUE(contains(box->what(), "min [2, 0, 0], max [3, 0.1, 0.1]"));
  EXPECT_TRUE(contains(box->what(), "the mesh spans min [0, 0, 0], max [1.6, 0.1, 0.1]"));

  const auto list = testing::input_error_of([&] { select_nodes(mesh, NodeIndexList{}, {}, "targets[0]/nodes"); });
  ASSERT_TRUE(list);
  EXPECT_TRUE(contains(list->what(), "selects no nodes"));

  const auto set = testing::input_error_of([&] {
    select_nodes(mesh, NodeSetName{"empty"}, {{"empty", {}}}, "targets[0]/nodes");
  });
  ASSERT_TRUE(set);
  EXPECT_TRUE(contains(set->what(), "selects no nodes"));
}

TEST(NodeSet, RejectsInvertedBox) {
  const auto e = testing::input_error_of([&] {
    select_nodes(rod(), NodeBox{Vec3(1, 0, 0), Vec3(0, 0.1, 0.1)}, {}, "attachments[0]/nodes");
  });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "min must not exceed max"));
}

TEST(NodeSet, ErrorCanBeLocatedInAFile) {
  const auto e = testing::input_error_of([&] { select_nodes(rod(), NodeIndexList{{99}}, {}, "attachments[0]/nodes"); });
  ASSERT_TRUE(e);
  const InputError located = e->located("scenes/rod.json");
  EXPECT_TRUE(contains(located.what(), "scenes/rod.json: attachments[0]/nodes = 99"));
}

}  // namespace
}  // namespace fling
