// SPDX-License-Identifier: MIT
#pragma once
#include <string>

#include "fling/mesh/tet_mesh.hpp"

namespace fling {

/// Reads a Gmsh mesh in ASCII format 2.x or 4.1 ($MeshFormat, $Nodes, $Elements; other sections are skipped).
/// Only 4-node tetrahedra (element type 4) are kept; points, lines, triangles and quads are ignored, other
/// volume elements (hexahedra, prisms, 10-node tetrahedra, …) are an error. Node tags may be sparse: the nodes
/// that some tet uses are renumbered 0…n−1 in ascending tag order, the rest are dropped. The result has passed
/// validate_tet_mesh (tets positively oriented, boundary built).
/// @param path  the .msh file
/// @throws InputError naming `path`, the section and line ("$Elements line 37") and the bad value, for a
///         malformed or binary file, a file without tetrahedra, or a zero-volume tetrahedron.
TetMesh read_msh(const std::string& path);

/// The same from the file's text; `path` names it in errors.
TetMesh read_msh_text(std::string text, const std::string& path);

}  // namespace fling
