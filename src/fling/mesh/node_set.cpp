// SPDX-License-Identifier: MIT
#include "fling/mesh/node_set.hpp"

#include <algorithm>
#include <cassert>

#include "fling/core/error.hpp"

namespace fling {
namespace {

using detail::concat;

std::string corners(const Vec3& lo, const Vec3& hi) {
  return concat("min [", lo.x(), ", ", lo.y(), ", ", lo.z(), "], max [", hi.x(), ", ", hi.y(), ", ", hi.z(), "]");
}

/// Sorted, unique, in range; `what` says where the list came from for the messages.
std::vector<int> checked(std::vector<int> nodes, const TetMesh& mesh, const std::string& where,
                         const std::string& what) {
  const int n = mesh.num_nodes();
  for (size_t k = 0; k < nodes.size(); ++k)
    FLING_CHECK(nodes[k] >= 0 && nodes[k] < n, "", where, std::to_string(nodes[k]), "node index (entry ", k, " of ",
                what, ") is out of range [0, ", n, ")");
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

std::vector<int> select(const TetMesh& mesh, const NodeIndexList& list, const NamedNodeSets&,
                        const std::string& where) {
  FLING_CHECK(!list.indices.empty(), "", where, "[]", "selects no nodes (the index list is empty)");
  return checked(list.indices, mesh, where, "the index list");
}

std::vector<int> select(const TetMesh& mesh, const NodeBox& box, const NamedNodeSets&, const std::string& where) {
  FLING_CHECK((box.min.array() <= box.max.array()).all(), "", where, corners(box.min, box.max),
              "box min must not exceed max on any axis");
  double extent = 0.0;
  if (mesh.num_nodes() > 0) extent = (mesh.rest.colwise().maxCoeff() - mesh.rest.colwise().minCoeff()).maxCoeff();
  const double tol = kNodeBoxTolerance * extent;
  const Vec3 lo = box.min.array() - tol;
  const Vec3 hi = box.max.array() + tol;
  std::vector<int> nodes;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Vec3 x = mesh.rest.row(i).transpose();
    if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all()) nodes.push_back(i);
  }
  if (nodes.empty()) {
    std::string bounds;
    if (mesh.num_nodes() > 0) {
      const Vec3 mesh_lo = mesh.rest.colwise().minCoeff().transpose();
      const Vec3 mesh_hi = mesh.rest.colwise().maxCoeff().transpose();
      bounds = concat(" (the mesh spans ", corners(mesh_lo, mesh_hi), ")");
    }
    throw InputError("", where, corners(box.min, box.max), concat("box selects no nodes", bounds));
  }
  return nodes;
}

std::vector<int> select(const TetMesh& mesh, const NodeSetName& ref, const NamedNodeSets& named,
                        const std::string& where) {
  const auto it = named.find(ref.name);
  if (it == named.end()) {
    std::string known;
    for (const auto& [name, nodes] : named) known += (known.empty() ? "" : ", ") + name;
    throw InputError("", where, ref.name,
                     known.empty() ? "unknown node set (no node sets are defined)"
                                   : concat("unknown node set; known sets: ", known));
  }
  FLING_CHECK(!it->second.empty(), "", where, ref.name, "node set selects no nodes (it is empty)");
  return checked(it->second, mesh, where, concat("node set '", ref.name, "'"));
}

}  // namespace

std::vector<int> select_nodes(const TetMesh& mesh, const NodeSelector& sel, const NamedNodeSets& named,
                              const std::string& where) {
  return std::visit([&](const auto& s) { return select(mesh, s, named, where); }, sel);
}

Vec3 centroid(const TetMesh& mesh, const std::vector<int>& nodes) {
  assert(!nodes.empty());
  Vec3 sum = Vec3::Zero();
  for (int i : nodes) {
    assert(i >= 0 && i < mesh.num_nodes());
    sum += mesh.rest.row(i).transpose();
  }
  return sum / static_cast<double>(nodes.size());
}

}  // namespace fling
