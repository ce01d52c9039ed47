// SPDX-License-Identifier: MIT
#pragma once
/// The sections of a Gmsh ASCII .msh file (format 2.x and 4.1), read into raw records whose node tags are not yet
/// resolved. Internal to mesh/ (used by msh_reader.cpp); not part of the public API.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "fling/core/types.hpp"
#include "fling/mesh/loader_support.hpp"

namespace fling::detail {

inline constexpr long long kMshTet4 = 4;  ///< Gmsh element type of the 4-node tetrahedron

/// One node as written: tag, position, and the line it was on.
struct MshNode {
  long long tag;
  Vec3 x;
  int line;
};

/// One 4-node tetrahedron as written: its node tags and the line it was on.
struct MshTet {
  std::array<long long, 4> tags;
  int line;
};

/// Everything read from the file, before node tags are resolved.
struct MshContent {
  int major = 0;  ///< 2 or 4 once $MeshFormat is read
  bool has_nodes = false;
  bool has_elements = false;
  std::vector<MshNode> nodes;
  std::vector<MshTet> tets;
  std::map<long long, long long> ignored;  ///< element type → number of elements skipped
};

/// Each reads the body of its section, the header line having been consumed, through the $End line; the node and
/// element readers require $MeshFormat first (c.major set). Errors name the section and line ("$Nodes line 12").
void read_msh_format(LineReader& in, MshContent& c);
void read_msh_nodes(LineReader& in, MshContent& c);
void read_msh_elements(LineReader& in, MshContent& c);
/// Skips a section that a tet mesh does not need ($PhysicalNames, $Entities, $NodeData, …).
void skip_msh_section(LineReader& in, const std::string& name);

}  // namespace fling::detail
