// SPDX-License-Identifier: MIT
#pragma once
/// Node selection for gripper attachments, targets and the like: by index, by box, or by a named set.
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "fling/core/types.hpp"
#include "fling/mesh/tet_mesh.hpp"

namespace fling {

/// Nodes given by their 0-based index into TetMesh::rest (order and repeats don't matter).
struct NodeIndexList {
  std::vector<int> indices;
};

/// Nodes inside the axis-aligned box [min, max], faces included. The faces are widened by
/// kNodeBoxTolerance × the mesh's largest extent, so nodes exactly on a face are taken despite round-off.
struct NodeBox {
  Vec3 min = Vec3::Zero();  ///< lower corner, m
  Vec3 max = Vec3::Zero();  ///< upper corner, m; each coordinate ≥ min's
};

/// The nodes of a set defined by name (see NamedNodeSets).
struct NodeSetName {
  std::string name;
};

/// One way of choosing nodes.
using NodeSelector = std::variant<NodeIndexList, NodeBox, NodeSetName>;

/// Named node sets: name → node indices (e.g. the scene's "node_sets", each resolved by select_nodes).
using NamedNodeSets = std::map<std::string, std::vector<int>>;

/// Relative slack of NodeBox faces (times the mesh's largest bounding-box extent).
inline constexpr double kNodeBoxTolerance = 1e-8;

/// The nodes `sel` chooses on `mesh`, sorted ascending, without repeats.
/// @param named  the sets a NodeSetName may refer to
/// @param where  the field to name in errors, e.g. "attachments[0]/nodes"
/// @throws InputError (no file; field `where`; use InputError::located to add one) when an index is out of
///         range, a set name is unknown (the message lists the known ones), a box is inverted, or the selection
///         is empty ("selects no nodes").
std::vector<int> select_nodes(const TetMesh& mesh, const NodeSelector& sel, const NamedNodeSets& named,
                              const std::string& where);

/// Mean rest position of `nodes`, m. Requires a non-empty list of valid indices (as select_nodes returns).
Vec3 centroid(const TetMesh& mesh, const std::vector<int>& nodes);

}  // namespace fling
