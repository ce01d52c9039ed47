// SPDX-License-Identifier: MIT
#include "fling/physics/coupling_energy.hpp"

#include <algorithm>

#include "fling/core/error.hpp"

namespace fling {

CouplingEnergy::CouplingEnergy(std::vector<Coupling> couplings) : couplings_(std::move(couplings)) {
  for (const auto& c : couplings_)
    FLING_CHECK(c.weight > 0, "", "attachments/weight", std::to_string(c.weight), "must be positive");
}

double CouplingEnergy::value(const VecX& x, const VecX& a) const {
  double sum = 0.0;
  for (const auto& c : couplings_) sum += c.weight * (x.segment<3>(3 * c.node) - a.segment<3>(3 * c.anchor)).squaredNorm();
  return sum;
}

void CouplingEnergy::add_gradient(const VecX& x, const VecX& a, VecX& g) const {
  for (const auto& c : couplings_)
    g.segment<3>(3 * c.node) += 2.0 * c.weight * (x.segment<3>(3 * c.node) - a.segment<3>(3 * c.anchor));
}

void CouplingEnergy::hessian_pattern(std::vector<SparseEntry>& entries) const {
  for (const auto& c : couplings_)
    for (int d = 0; d < 3; ++d) entries.push_back({3 * c.node + d, 3 * c.node + d});
}

void CouplingEnergy::hessian_values(const VecX&, const VecX&, HessianMode, double* out) const {
  for (const auto& c : couplings_)
    for (int d = 0; d < 3; ++d) *out++ = 2.0 * c.weight;
}

void CouplingEnergy::hessian_directional_values(const VecX&, const VecX&, const VecX&, double* out) const {
  std::fill(out, out + 3 * couplings_.size(), 0.0);
}

void CouplingEnergy::anchor_jacobian_pattern(std::vector<SparseEntry>& entries) const {
  for (const auto& c : couplings_)
    for (int d = 0; d < 3; ++d) entries.push_back({3 * c.node + d, 3 * c.anchor + d});
}

void CouplingEnergy::anchor_jacobian_values(const VecX&, const VecX&, double* out) const {
  for (const auto& c : couplings_)
    for (int d = 0; d < 3; ++d) *out++ = -2.0 * c.weight;
}

}  // namespace fling
