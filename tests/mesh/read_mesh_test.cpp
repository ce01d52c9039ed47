// SPDX-License-Identifier: MIT
#include "fling/mesh/read_mesh.hpp"

#include <gtest/gtest.h>

#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::TempDir;

// One tet with corners at the origin and the three unit points; volume 1/6.
const std::string kMsh =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
    "$EndNodes\n$Elements\n1\n1 4 0 1 2 3 4\n$EndElements\n";
const std::string kNode = "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
const std::string kEle = "1 4 0\n0 0 1 2 3\n";

TEST(MeshRead, DispatchesOnExtension) {
  const TempDir dir;
  const std::string msh = dir.write("tet.msh", kMsh);
  dir.write("tet.node", kNode);
  dir.write("tet.ele", kEle);
  for (const std::string& path : {msh, dir.path("tet.node"), dir.path("tet.ele")}) {
    SCOPED_TRACE(path);
    const TetMesh mesh = read_mesh(path);
    EXPECT_EQ(mesh.num_nodes(), 4);
    EXPECT_EQ(mesh.num_tets(), 1);
    EXPECT_NEAR(testing::total_volume(mesh), 1.0 / 6.0, 1e-15);
    EXPECT_EQ(mesh.boundary.rows(), 4);
  }
}

TEST(MeshRead, RejectsMissingFile) {
  const TempDir dir;
  const std::string path = dir.path("nothing.msh");
  const auto e = testing::input_error_of([&] { read_mesh(path); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), path);
  EXPECT_TRUE(contains(e->what(), "mesh file not found"));
}

TEST(MeshRead, RejectsUnknownExtension) {
  const TempDir dir;
  const std::string path = dir.write("tet.obj", "v 0 0 0\n");
  const auto e = testing::input_error_of([&] { read_mesh(path); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), path);
  EXPECT_EQ(e->value(), ".obj");
  EXPECT_TRUE(contains(e->what(), "unknown mesh file extension"));
}

TEST(MeshRead, RejectsFileWithoutExtensionAndDirectory) {
  const TempDir dir;
  const std::string bare = dir.write("tet", kMsh);
  const auto e = testing::input_error_of([&] { read_mesh(bare); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->value(), "(no extension)");
  const auto d = testing::input_error_of([&] { read_mesh(dir.path("")); });
  ASSERT_TRUE(d);
  EXPECT_TRUE(contains(d->what(), "is a directory"));
}

TEST(MeshRead, PassesReaderErrorsThrough) {
  const TempDir dir;
  const std::string path = dir.write("tet.msh", "$MeshFormat\n2.2 1 8\n$EndMeshFormat\n");
  const auto e = testing::input_error_of([&] { read_mesh(path); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), path);
  EXPECT_TRUE(contains(e->what(), "binary .msh is not supported"));
}

}  // namespace
}  // namespace fling
