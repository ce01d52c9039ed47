// SPDX-License-Identifier: MIT
#pragma once
#include "fling/mesh/tet_mesh.hpp"

namespace fling {

/// A box of nx × ny × nz nodes (each ≥ 2) spanning [origin, origin + size], each hex cell split into six
/// tets around its main diagonal (Kuhn/Freudenthal split). Every cell is split the same way, so the faces
/// shared by neighbouring cells are cut along the same diagonal and the mesh is conforming.
/// Node index = i + nx·(j + ny·k) for grid coordinates (i, j, k). 17×2×2 = 68 nodes is the paper's rod.
TetMesh box_mesh(int nx, int ny, int nz, const Vec3& size, const Vec3& origin = Vec3::Zero());

}  // namespace fling
