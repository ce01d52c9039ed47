// SPDX-License-Identifier: MIT
#include "fling/mesh/msh_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::line_of;
using testing::replaced;
using testing::TempDir;

// A 2 m cube: corner c = x + 2y + 4z sits at 2·(x, y, z) and has node tag c + 1. Five tets: the four corner
// tets at c = 0, 3, 5, 6 and the central one. Tets 4 and 6 of the file are inverted (the reader reorients them);
// a point and a line element are there to be ignored.
const std::string kCube22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
1
3 1 "body"
$EndPhysicalNames
$Nodes
8
1 0 0 0
2 2 0 0
3 0 2 0
4 2 2 0
5 0 0 2
6 2 0 2
7 0 2 2
8 2 2 2
$EndNodes
$Elements
7
1 15 2 0 1 1
2 1 2 0 1 1 2
3 4 2 1 1 1 2 3 5
4 4 2 1 1 4 2 3 8
5 4 2 1 1 6 2 5 8
6 4 2 1 1 7 3 5 8
7 4 2 1 1 2 3 5 8
$EndElements
)";

// The same cube in format 4.1 with sparse, unordered node tags (corner 0…7 → 30 4 17 1000 8 55 2 61), a node
// (tag 500) that only a point element uses, a parametric block, lines and triangles, and a $NodeData section.
const std::string kCube41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
1 1 1 1
1 9 9 9 0
1 0 0 0 2 0 0 0 0
1 0 0 0 2 2 0 0 0
1 0 0 0 2 2 2 0 0
$EndEntities
$Nodes
3 9 2 1000
0 1 0 1
500
9 9 9
2 1 1 3
30
4
17
0 0 0 0 0
2 0 0 1 0
0 2 0 0 1
3 1 0 5
1000
8
55
2
61
2 2 0
0 0 2
2 0 2
0 2 2
2 2 2
$EndNodes
$Elements
4 10 1 300
0 1 15 1
1 500
1 1 1 2
2 30 4
3 4 1000
2 1 2 2
4 30 4 17
5 4 1000 17
3 1 4 5
100 30 4 17 8
101 1000 4 17 61
205 55 4 8 61
206 2 17 8 61
300 4 17 8 61
$EndElements
$NodeData
1
"temperature"
1
0.0
3
0
1
1
500 20.0
$EndNodeData
)";

void expect_cube(const TetMesh& mesh) {
  EXPECT_EQ(mesh.num_nodes(), 8);
  EXPECT_EQ(mesh.num_tets(), 5);
  EXPECT_NEAR(testing::total_volume(mesh), 8.0, 1e-12);
  EXPECT_GT(testing::min_tet_volume(mesh), 0.0);
  EXPECT_EQ(mesh.boundary.rows(), 12);
  EXPECT_NEAR(testing::boundary_area(mesh), 24.0, 1e-12);
  EXPECT_NEAR(testing::enclosed_volume(mesh), 8.0, 1e-12);
  EXPECT_EQ(testing::face_sharing(mesh).other, 0);
}

/// Reading `text` as a .msh must fail with an error that names the file and `field`, and says `part`.
std::optional<InputError> expect_error(const std::string& text, const std::string& field, const std::string& part) {
  const TempDir dir;
  const std::string path = dir.write("bad.msh", text);
  auto e = testing::input_error_of([&] { read_msh(path); });
  if (e) {
    EXPECT_EQ(e->file(), path);
    EXPECT_EQ(e->field(), field) << e->what();
    EXPECT_TRUE(contains(e->what(), path));
    EXPECT_TRUE(contains(e->what(), part));
  }
  return e;
}

std::string at(const std::string& section, const std::string& text, const std::string& needle) {
  return section + " line " + std::to_string(line_of(text, needle));
}

/// "<section> line N" for the last line of `text`, where a truncated file ends.
std::string at_last_line(const std::string& section, const std::string& text) {
  return section + " line " + std::to_string(std::count(text.begin(), text.end(), '\n'));
}

TEST(MeshMsh, ReadsCubeInFormat22) {
  const TempDir dir;
  const TetMesh mesh = read_msh(dir.write("cube.msh", kCube22));
  expect_cube(mesh);
  EXPECT_TRUE(mesh.rest.row(7).isApprox(Eigen::RowVector3d(2, 2, 2)));  // tag 8
}

TEST(MeshMsh, ReadsCubeInFormat41WithSparseTagsAndMixedElements) {
  const TempDir dir;
  const TetMesh mesh = read_msh(dir.write("cube.msh", kCube41));
  expect_cube(mesh);  // node 500 (only in a point element) is dropped
  // Ascending tag order: tag 2 (corner 6) first, tag 1000 (corner 3) last.
  EXPECT_TRUE(mesh.rest.row(0).isApprox(Eigen::RowVector3d(0, 2, 2)));
  EXPECT_TRUE(mesh.rest.row(1).isApprox(Eigen::RowVector3d(2, 0, 0)));  // tag 4
  EXPECT_TRUE(mesh.rest.row(7).isApprox(Eigen::RowVector3d(2, 2, 0)));
  EXPECT_LT(mesh.rest.maxCoeff(), 3.0);
}

TEST(MeshMsh, DropsNodesNoTetUses) {
  const std::string text = replaced(kCube22, "8\n1 0 0 0", "9\n1 0 0 0\n99 5 5 5");
  const TempDir dir;
  const TetMesh mesh = read_msh(dir.write("cube.msh", text));
  EXPECT_EQ(mesh.num_nodes(), 8);
  EXPECT_LT(mesh.rest.maxCoeff(), 3.0);
}

TEST(MeshMsh, AcceptsWindowsLineEndings) {
  std::string text;
  for (char c : kCube41) text += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const TempDir dir;
  expect_cube(read_msh(dir.write("cube.msh", text)));
}

TEST(MeshMsh, RejectsBinaryFile) {
  const std::string binary = "$MeshFormat\n4.1 1 8\n" + std::string("\x01\x00\x00\x00", 4) +
                             "\n$EndMeshFormat\n$Nodes\n" + std::string("\x02\x00\xff\x7f\x00", 5);
  expect_error(binary, "$MeshFormat line 2", "binary .msh is not supported; re-export as ASCII");
}

TEST(MeshMsh, RejectsTruncatedFile) {
  const std::string text = kCube22.substr(0, kCube22.find("5 4 2 1 1"));
  expect_error(text, at_last_line("$Elements", text), "file ends inside $Elements");
}

TEST(MeshMsh, RejectsTruncatedNodeBlockInFormat41) {
  const std::string text = kCube41.substr(0, kCube41.find("0 0 2\n2 0 2"));
  expect_error(text, at_last_line("$Nodes", text), "file ends inside $Nodes");
}

TEST(MeshMsh, RejectsBadNumber) {
  const std::string text = replaced(kCube22, "6 2 0 2", "6 2 0 2,5");
  const auto e = expect_error(text, at("$Nodes", text, "6 2 0 2,5"), "expected a coordinate");
  if (e) {
    EXPECT_EQ(e->value(), "2,5");
  }
}

TEST(MeshMsh, RejectsBadElementTypeToken) {
  const std::string text = replaced(kCube22, "5 4 2 1 1", "5 four 2 1 1");
  expect_error(text, at("$Elements", text, "5 four"), "expected an element type");
}

TEST(MeshMsh, RejectsMissingNodesSection) {
  const std::string text = kCube22.substr(0, kCube22.find("$Nodes")) + kCube22.substr(kCube22.find("$Elements"));
  expect_error(text, "$Nodes", "missing section");
}

TEST(MeshMsh, RejectsMissingElementsSection) {
  const std::string text = kCube22.substr(0, kCube22.find("$Elements"));
  expect_error(text, "$Elements", "missing section");
}

TEST(MeshMsh, RejectsFileThatIsNotMsh) {
  expect_error("solid cube\n  facet normal 0 0 1\n", "line 1", "expected $MeshFormat first");
  expect_error("", "$MeshFormat", "missing section");
}

TEST(MeshMsh, RejectsUndefinedNodeTag) {
  const std::string text = replaced(kCube22, "4 4 2 1 1 4 2 3 8", "4 4 2 1 1 4 2 3 99");
  const auto e = expect_error(text, at("$Elements", text, "4 2 3 99"), "node tag is not defined in $Nodes");
  if (e) {
    EXPECT_EQ(e->value(), "99");
  }
}

TEST(MeshMsh, RejectsUndefinedNodeTagInFormat41) {
  const std::string text = replaced(kCube41, "205 55 4 8 61", "205 55 4 8 60");
  expect_error(text, at("$Elements", text, "205 55"), "node tag is not defined");
}

TEST(MeshMsh, RejectsZeroVolumeTet) {
  // Nodes 1 2 3 4 all lie in the plane z = 0.
  const std::string text =
      replaced(replaced(kCube22, "$Elements\n7", "$Elements\n8"), "$EndElements", "8 4 2 1 1 1 2 3 4\n$EndElements");
  expect_error(text, at("$Elements", text, "8 4 2 1 1 1 2 3 4"), "zero volume");
}

TEST(MeshMsh, RejectsDuplicateNodeTag) {
  const std::string text = replaced(kCube22, "7 0 2 2", "5 0 2 2");
  expect_error(text, at("$Nodes", text, "5 0 2 2"), "duplicate node tag");
}

TEST(MeshMsh, RejectsWrongNodeCountOfTet) {
  const std::string text = replaced(kCube22, "6 4 2 1 1 7 3 5 8", "6 4 2 1 1 7 3 5");
  expect_error(text, at("$Elements", text, "6 4 2 1 1 7 3 5"), "needs 4 node tags");
}

TEST(MeshMsh, RejectsSectionEndingEarly) {
  const std::string text = replaced(kCube22, "$Nodes\n8", "$Nodes\n9");
  expect_error(text, at("$Nodes", text, "$EndNodes"), "section ends early");
}

TEST(MeshMsh, RejectsNodeCountMismatchInFormat41) {
  const std::string text = replaced(kCube41, "3 9 2 1000", "3 10 2 1000");
  expect_error(text, at("$Nodes", text, "3 10 2 1000"), "differs from the 9 nodes");
}

TEST(MeshMsh, RejectsFileWithoutTets) {
  const std::string text =
      kCube22.substr(0, kCube22.find("$Elements")) + "$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n";
  expect_error(text, "$Elements", "no 4-node tetrahedra");
}

TEST(MeshMsh, RejectsTenNodeTets) {
  const std::string text = replaced(kCube41, "3 1 4 5", "3 1 11 5");
  const auto e = expect_error(text, at("$Elements", text, "3 1 11 5"), "10-node tetrahedron");
  if (e) {
    EXPECT_EQ(e->value(), "11");
  }
}

TEST(MeshMsh, RejectsOtherVolumeElements) {
  const std::string text = replaced(kCube22, "2 1 2 0 1 1 2", "2 5 2 0 1 1 2 3 4 5 6 7 8");
  expect_error(text, at("$Elements", text, "2 5 2 0"), "8-node hexahedron");
}

TEST(MeshMsh, RejectsUnsupportedVersion) {
  const auto e =
      expect_error(replaced(kCube41, "4.1 0 8", "4.0 0 8"), "$MeshFormat line 2", "unsupported .msh version");
  if (e) {
    EXPECT_EQ(e->value(), "4.0");
  }
}

TEST(MeshMsh, RejectsMissingFile) {
  const TempDir dir;
  const std::string path = dir.path("absent.msh");
  const auto e = testing::input_error_of([&] { read_msh(path); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), path);
  EXPECT_TRUE(contains(e->what(), "cannot open file"));
}

}  // namespace
}  // namespace fling
