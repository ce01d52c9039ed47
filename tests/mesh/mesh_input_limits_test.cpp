// SPDX-License-Identifier: MIT
// Mesh input that used to allocate without bound, overflow or pass silently (issue #24): header counts checked
// before they size anything, a tet listed twice, sliver tets.
#include <gtest/gtest.h>

#include <cmath>

#include "fling/mesh/box_mesh.hpp"
#include "fling/mesh/msh_reader.hpp"
#include "fling/mesh/tetgen_reader.hpp"
#include "support/mesh_checks.hpp"
#include "support/timing.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::input_error_of;
using testing::replaced;
using testing::cpu_seconds;
using testing::time_bound;

// The unit corner tet and a fifth point: tets (0 1 2 3) and (1 2 3 4).
std::string node_file(const std::string& header, const std::string& fifth = "4 1 1 1") {
  return header + "\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n" + fifth + "\n";
}
const std::string kEle = "2 4 0\n0 0 1 2 3\n1 1 2 3 4\n";

const std::string kMsh22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
5
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 1 1
$EndNodes
$Elements
2
1 4 2 0 1 1 2 3 4
2 4 2 0 1 2 3 4 5
$EndElements
)";

TEST(MeshInputLimits, TetgenHeaderOf1e9PointsIsASizeErrorBeforeAllocating) {
  const double start = cpu_seconds();
  const auto e = input_error_of([] { read_tetgen_text(node_file("1000000000 3 0 0"), kEle, "m.node", "m.ele"); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "m.node: header line 1 = 1000000000: the number of points is 1000000000, more than"));
  // Within the int range but more than the file holds: also at once, not a reservation of 100 MB.
  const auto short_file = input_error_of([] { read_tetgen_text(node_file("4000000 3 0 0"), kEle, "m.node", "m.ele"); });
  ASSERT_TRUE(short_file);
  EXPECT_TRUE(contains(short_file->what(), "more points than the file's"));
  const auto tets = input_error_of([] { read_tetgen_text(node_file("5 3 0 0"), "1000000000 4 0\n", "m.node", "m.ele"); });
  ASSERT_TRUE(tets);
  EXPECT_TRUE(contains(tets->what(), "m.ele: header line 1 = 1000000000: the number of tetrahedra is 1000000000"));
  EXPECT_LT(cpu_seconds() - start, time_bound(1.0));
  EXPECT_EQ(read_tetgen_text(node_file("5 3 0 0"), kEle, "m.node", "m.ele").num_tets(), 2);
}

TEST(MeshInputLimits, GmshHeaderCountsAreChecked) {
  const auto nodes = input_error_of([] { read_msh_text(replaced(kMsh22, "$Nodes\n5\n", "$Nodes\n1000000000\n"), "m.msh"); });
  ASSERT_TRUE(nodes);
  EXPECT_TRUE(contains(nodes->what(), "m.msh: $Nodes line 5 = 1000000000: the number of nodes is 1000000000"));
  const auto elements = input_error_of([] { read_msh_text(replaced(kMsh22, "$Elements\n2\n", "$Elements\n99999\n"), "m.msh"); });
  ASSERT_TRUE(elements);
  EXPECT_TRUE(contains(elements->what(), "the number of elements is more than the file's"));
  // A tag count of 2^63 − 1 used to overflow 3 + num_tags (undefined behaviour) before the size check.
  const auto tags = input_error_of(
      [] { read_msh_text(replaced(kMsh22, "1 4 2 0 1", "1 4 9223372036854775807 0 1"), "m.msh"); });
  ASSERT_TRUE(tags);
  EXPECT_TRUE(contains(tags->what(), "fewer than the 9223372036854775807 tags it declares"));
}

TEST(MeshInputLimits, TetListedTwiceIsNamedWithBothLines) {
  const std::string twice = replaced(replaced(kMsh22, "$Elements\n2\n", "$Elements\n3\n"), "$EndElements",
                                     "3 4 2 0 1 4 3 2 1\n$EndElements");  // tet 1 again, other order
  const auto e = input_error_of([&] { read_msh_text(twice, "m.msh"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "$Elements line 16");
  EXPECT_TRUE(contains(e->what(), "tetrahedron listed twice (the same 4 nodes as $Elements line 14)"));
  const auto tetgen = input_error_of(
      [] { read_tetgen_text(node_file("5 3 0 0"), "3 4 0\n0 0 1 2 3\n1 1 2 3 4\n2 3 2 1 0\n", "m.node", "m.ele"); });
  ASSERT_TRUE(tetgen);
  EXPECT_TRUE(contains(tetgen->what(), "m.ele: tetrahedra line 4 = [0, 1, 2, 3]: tetrahedron listed twice (the same "
                                       "4 nodes as tetrahedra line 2)"));
}

TEST(MeshInputLimits, SliverTetIsRejectedPoorTetIsAccepted) {
  // Point 4 lies 1.2e-7 off the plane of the face (1 2 3): the tet (1 2 3 4) is flat to 1e-7 of its size, far
  // above the old floor of 1e-14 of the mesh's extent cubed.
  const auto e = input_error_of([] {
    read_tetgen_text(node_file("5 3 0 0", "4 0.3333333 0.3333333 0.3333336"), kEle, "m.node", "m.ele");
  });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "tetrahedra line 3");
  EXPECT_TRUE(contains(e->what(), "tetrahedron is degenerate (a sliver"));
  // A poor but usable tet (quality ~1e-3) is accepted; fling check reports it.
  TetMesh poor = read_tetgen_text(node_file("5 3 0 0", "4 0.3333 0.3333 0.3343"), kEle, "m.node", "m.ele");
  int worst = -1;
  const double q = worst_tet_quality(poor, &worst);
  EXPECT_EQ(worst, 1);
  EXPECT_GT(q, kMinTetQuality);
  EXPECT_LT(q, kPoorTetQuality);
}

TEST(MeshInputLimits, TetQualityIsOneForTheRegularTet) {
  TetMesh m;
  m.rest.resize(4, 3);
  m.rest << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  EXPECT_NEAR(tet_quality(m.rest, m.tets, 0), 1.0, 1e-12);
  // The box meshes' Kuhn tets: quality 1/(√3·…) well above the thresholds.
  EXPECT_GT(worst_tet_quality(box_mesh(4, 3, 3, Vec3(0.5, 0.03, 0.03))), kPoorTetQuality);
}

}  // namespace
}  // namespace fling
