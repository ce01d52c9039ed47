// SPDX-License-Identifier: MIT
#pragma once
#include <string>

#include "fling/mesh/tet_mesh.hpp"

namespace fling {

/// Reads a TetGen mesh: `base.node` (points) and `base.ele` (tetrahedra).
/// `#` starts a comment; point numbers start at 0 or 1 (taken from the first point of the .node file) and must be
/// consecutive; the attribute and boundary-marker columns that the headers declare are read and dropped. Only
/// 4-node tetrahedra are supported (10-node ones, from `tetgen -o2`, are an error). Points no tet uses are dropped
/// and the rest renumbered 0…n−1 in file order. The result has passed validate_tet_mesh.
/// @param path  `base.node`, `base.ele` or `base` (TetGen's own names such as `cube.1` are bases)
/// @throws InputError naming the .node or .ele file, the part and line ("tetrahedra line 7") and the bad value.
TetMesh read_tetgen(const std::string& path);

/// The same from the two files' texts; the paths name them in errors.
TetMesh read_tetgen_text(std::string node_text, std::string ele_text, const std::string& node_path,
                         const std::string& ele_path);

}  // namespace fling
