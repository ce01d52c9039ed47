// SPDX-License-Identifier: MIT
#include "fling/mesh/read_mesh.hpp"

#include <filesystem>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/mesh/msh_reader.hpp"
#include "fling/mesh/tetgen_reader.hpp"

namespace fling {

TetMesh read_mesh(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string problem = input_file_problem(path);
  FLING_CHECK(problem.empty(), path, "", "", "mesh file ", problem);
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".msh") return read_msh(path);
  if (ext == ".node" || ext == ".ele") return read_tetgen(path);
  throw InputError(path, "", ext.empty() ? "(no extension)" : ext,
                   "unknown mesh file extension; expected .msh (Gmsh) or .node/.ele (TetGen)");
}

}  // namespace fling
