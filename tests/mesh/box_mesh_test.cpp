// SPDX-License-Identifier: MIT
#include "fling/mesh/box_mesh.hpp"

#include <gtest/gtest.h>

#include "support/mesh_checks.hpp"
#include "support/random.hpp"

namespace fling {
namespace {

using testing::boundary_area;
using testing::enclosed_volume;
using testing::face_sharing;
using testing::min_tet_volume;
using testing::total_volume;

/// Everything a box mesh must satisfy, for any grid and size.
void expect_valid_box(int nx, int ny, int nz, const Vec3& size, const Vec3& origin) {
  SCOPED_TRACE(::testing::Message() << nx << "x" << ny << "x" << nz << " box of size " << size.transpose());
  const TetMesh mesh = box_mesh(nx, ny, nz, size, origin);
  const int cells = (nx - 1) * (ny - 1) * (nz - 1);
  const double volume = size.prod();
  const double area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
  const double tol = 1e-12 * volume;
  EXPECT_EQ(mesh.num_nodes(), nx * ny * nz);
  EXPECT_EQ(mesh.num_tets(), 6 * cells);
  EXPECT_NEAR(total_volume(mesh), volume, tol);
  EXPECT_GT(min_tet_volume(mesh), 0.0);

  // Conforming: each triangle belongs to one tet (boundary) or two (interior), never more; the one-tet
  // triangles tile the box surface, two per grid square, and face outwards.
  const testing::FaceSharing sharing = face_sharing(mesh);
  EXPECT_EQ(sharing.other, 0);
  const int squares = (nx - 1) * (ny - 1) + (ny - 1) * (nz - 1) + (nz - 1) * (nx - 1);
  EXPECT_EQ(sharing.boundary, 4 * squares);
  EXPECT_EQ(mesh.boundary.rows(), sharing.boundary);
  EXPECT_EQ(4 * 6 * cells, sharing.boundary + 2 * sharing.interior);
  EXPECT_NEAR(boundary_area(mesh), area, 1e-12 * area);
  EXPECT_NEAR(enclosed_volume(mesh), volume, tol);

  const Vec3 lo = mesh.rest.colwise().minCoeff().transpose();
  const Vec3 hi = mesh.rest.colwise().maxCoeff().transpose();
  EXPECT_LT((lo - origin).norm(), 1e-12 * (1.0 + origin.norm())) << lo.transpose();
  EXPECT_LT((hi - origin - size).norm(), 1e-12 * (1.0 + origin.norm() + size.norm())) << hi.transpose();
}

TEST(BoxMesh, PaperRodHas68NodesAndIsConforming) {
  const Vec3 size(1.6, 0.1, 0.1);
  const TetMesh mesh = box_mesh(17, 2, 2, size);
  EXPECT_EQ(mesh.num_nodes(), 68);
  EXPECT_EQ(mesh.num_tets(), 96);
  EXPECT_EQ(mesh.boundary.rows(), 132);  // (16 + 16 + 1) squares per pair of opposite faces, 2 triangles each
  expect_valid_box(17, 2, 2, size, Vec3::Zero());
}

TEST(BoxMesh, NodeIndexFollowsGridCoordinates) {
  const TetMesh mesh = box_mesh(3, 4, 5, Vec3(2.0, 3.0, 4.0), Vec3(1.0, -1.0, 0.5));
  const int i = 2, j = 1, k = 3;
  const Vec3 expected(1.0 + 2.0 * i / 2, -1.0 + 3.0 * j / 3, 0.5 + 4.0 * k / 4);
  EXPECT_TRUE(mesh.rest.row(i + 3 * (j + 4 * k)).transpose().isApprox(expected, 1e-14));
}

TEST(BoxMesh, RandomGridsAndSizesAreValid) {
  for (int trial = 0; trial < 5; ++trial) {
    const int nx = 2 + trial % 3, ny = 2 + (trial + 1) % 3, nz = 2 + (trial + 2) % 3;
    const Vec3 size(testing::uniform(0.01, 3.0), testing::uniform(0.01, 3.0), testing::uniform(0.01, 3.0));
    const Vec3 origin = testing::uniform_vector(3, -5.0, 5.0);
    expect_valid_box(nx, ny, nz, size, origin);
  }
}

TEST(BoxMesh, LumpedMassesSumToDensityTimesVolume) {
  const Vec3 size(1.6, 0.1, 0.1);
  const TetMesh mesh = box_mesh(17, 2, 2, size);
  const double density = 1100.0;  // kg/m³
  const VecX m = lumped_node_masses(mesh, density);
  ASSERT_EQ(m.size(), 68);
  EXPECT_NEAR(m.sum(), density * size.prod(), 1e-12 * density * size.prod());
  EXPECT_GT(m.minCoeff(), 0.0);
}

TEST(BoxMesh, RejectsTooFewNodesAndNonPositiveSize) {
  const auto few = testing::input_error_of([] { box_mesh(1, 2, 2, Vec3(1, 1, 1)); });
  ASSERT_TRUE(few);
  EXPECT_EQ(few->field(), "mesh/nodes");
  EXPECT_TRUE(testing::contains(few->what(), "[1, 2, 2]"));
  const auto flat = testing::input_error_of([] { box_mesh(2, 2, 2, Vec3(1, 0, 1)); });
  ASSERT_TRUE(flat);
  EXPECT_EQ(flat->field(), "mesh/size");
}

}  // namespace
}  // namespace fling
