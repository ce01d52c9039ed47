// SPDX-License-Identifier: MIT
#include "fling/physics/viscous_damping.hpp"

#include <cmath>

#include "fling/core/error.hpp"
#include "fling/physics/neo_hookean.hpp"

namespace fling {

ViscousDamping::ViscousDamping(const TetMesh& mesh, double viscosity, int node_offset) : eta_(viscosity) {
  FLING_CHECK(viscosity >= 0 && std::isfinite(viscosity), "", "material/viscosity", std::to_string(viscosity),
              "must be a finite number >= 0 (Pa·s)");
  tets_.resize(mesh.num_tets());
  blocks_.resize(mesh.num_tets());
  for (int t = 0; t < mesh.num_tets(); ++t) {
    Vec3 c[4];
    for (int k = 0; k < 4; ++k) {
      tets_[t][k] = mesh.tets(t, k) + node_offset;
      c[k] = mesh.rest.row(mesh.tets(t, k)).transpose();
    }
    const TetRest rest = make_tet_rest(c[0], c[1], c[2], c[3]);
    blocks_[t] = (eta_ * rest.volume) * (rest.shape_gradients * rest.shape_gradients.transpose());
  }
}

void ViscousDamping::matrix_pattern(std::vector<SparseEntry>& entries) const {
  entries.reserve(entries.size() + 144 * tets_.size());
  for (const auto& tet : tets_)
    for (int b = 0; b < 4; ++b)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) entries.push_back({3 * tet[a] + i, 3 * tet[b] + j});
}

void ViscousDamping::matrix_values(double* out) const {
  for (size_t t = 0; t < tets_.size(); ++t)
    for (int b = 0; b < 4; ++b)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) *out++ = i == j ? blocks_[t](a, b) : 0.0;
}

void ViscousDamping::add_product(const VecX& v, VecX& out) const {
  for (size_t t = 0; t < tets_.size(); ++t) {
    Eigen::Matrix<double, 3, 4> V;
    for (int k = 0; k < 4; ++k) V.col(k) = v.segment<3>(3 * tets_[t][k]);
    const Eigen::Matrix<double, 3, 4> f = V * blocks_[t];  // blocks_ is symmetric
    for (int k = 0; k < 4; ++k) out.segment<3>(3 * tets_[t][k]) += f.col(k);
  }
}

double ViscousDamping::dissipation(const VecX& v) const {
  VecX Dv = VecX::Zero(v.size());
  add_product(v, Dv);
  return 0.5 * v.dot(Dv);
}

}  // namespace fling
