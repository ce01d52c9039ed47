// SPDX-License-Identifier: MIT
#include "fling/physics/viscous_damping.hpp"

#include <cmath>

#include "fling/core/error.hpp"

namespace fling {

ViscousDamping::ViscousDamping(const TetMesh& mesh, double viscosity, int node_offset)
    : tets_(mesh, node_offset), eta_(viscosity) {
  FLING_CHECK(viscosity >= 0 && std::isfinite(viscosity), "", "material/viscosity", std::to_string(viscosity),
              "must be a finite number >= 0 (Pa·s)");
  blocks_.resize(static_cast<size_t>(tets_.size()));
  for (int t = 0; t < tets_.size(); ++t) {
    const TetRest& rest = tets_.rest[static_cast<size_t>(t)];
    blocks_[static_cast<size_t>(t)] = (eta_ * rest.volume) * (rest.shape_gradients * rest.shape_gradients.transpose());
  }
}

void ViscousDamping::matrix_pattern(std::vector<SparseEntry>& entries) const { tets_.append_block_pattern(entries); }

void ViscousDamping::matrix_values(double* out) const {
  for (size_t t = 0; t < blocks_.size(); ++t)
    for (int b = 0; b < 4; ++b)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) *out++ = i == j ? blocks_[t](a, b) : 0.0;
}

void ViscousDamping::add_product(const VecX& v, VecX& out) const {
  for (int t = 0; t < tets_.size(); ++t)  // blocks_ is symmetric
    tets_.scatter(t, tets_.corners(v, t) * blocks_[static_cast<size_t>(t)], 1.0, out);
}

double ViscousDamping::dissipation(const VecX& v) const {
  VecX Dv = VecX::Zero(v.size());
  add_product(v, Dv);
  return 0.5 * v.dot(Dv);
}

}  // namespace fling
