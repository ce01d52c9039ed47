// SPDX-License-Identifier: MIT
#pragma once
#include <string>

#include "fling/mesh/tet_mesh.hpp"

namespace fling {

/// Reads a tetrahedral mesh file, choosing the reader by extension: `.msh` → read_msh (Gmsh ASCII 2.2/4.1),
/// `.node` or `.ele` → read_tetgen. Extensions are case-sensitive.
/// @throws InputError naming `path` when the file does not exist or its extension is unknown, and whatever the
///         chosen reader throws.
TetMesh read_mesh(const std::string& path);

}  // namespace fling
