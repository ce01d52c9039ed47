// SPDX-License-Identifier: MIT
#include "support/systems.hpp"

#include <algorithm>
#include <memory>

#include "fling/physics/coupling_energy.hpp"
#include "fling/physics/elastic_energy.hpp"
#include "fling/physics/gravity_energy.hpp"

namespace fling::testing {

VecX flatten(const MatX3& rows) {
  VecX x(rows.size());
  for (int i = 0; i < rows.rows(); ++i) x.segment<3>(3 * i) = rows.row(i).transpose();
  return x;
}

MechanicalSystem elastic_body(const TetMesh& mesh, const ElasticBodySpec& spec) {
  MechanicalSystem s;
  s.node_mass = lumped_node_masses(mesh, spec.density);
  s.terms.push_back(std::make_shared<ElasticEnergy>(mesh, spec.mu, spec.kappa));
  if (spec.gravity.norm() > 0) s.terms.push_back(std::make_shared<GravityEnergy>(s.node_mass, spec.gravity));
  if (!spec.clamped.empty()) {
    std::vector<Coupling> c;
    for (size_t j = 0; j < spec.clamped.size(); ++j) c.push_back({spec.clamped[j], static_cast<int>(j), spec.clamp_weight});
    s.terms.push_back(std::make_shared<CouplingEnergy>(c));
    s.num_anchors = static_cast<int>(spec.clamped.size());
  }
  return s;
}

VecX rest_anchors(const TetMesh& mesh, const ElasticBodySpec& spec) {
  VecX a(3 * spec.clamped.size());
  for (size_t j = 0; j < spec.clamped.size(); ++j) a.segment<3>(3 * j) = mesh.rest.row(spec.clamped[j]).transpose();
  return a;
}

std::vector<int> nodes_at_min_x(const TetMesh& mesh) {
  const double x_min = mesh.rest.col(0).minCoeff();
  const double extent = mesh.rest.col(0).maxCoeff() - x_min;
  std::vector<int> nodes;
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (mesh.rest(i, 0) <= x_min + 1e-9 * extent) nodes.push_back(i);
  return nodes;
}

double largest_state_difference(const std::vector<VecX>& a, const std::vector<VecX>& b) {
  double largest = 0;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k)
    largest = std::max(largest, (a[k] - b[k]).lpNorm<Eigen::Infinity>());
  return largest;
}

}  // namespace fling::testing
