// SPDX-License-Identifier: MIT
#include "fling/physics/assembly.hpp"

#include <algorithm>
#include <cassert>

namespace fling {
namespace {

/// Builds a compressed matrix holding the union of `blocks` (zeros), and for each block the value-array
/// index of each of its entries.
SpMat build_structure(int rows, int cols, const std::vector<std::vector<SparseEntry>>& blocks,
                      std::vector<std::vector<int>>& slots) {
  Triplets triplets;
  size_t total = 0;
  for (const auto& b : blocks) total += b.size();
  triplets.reserve(total);
  for (const auto& b : blocks)
    for (const auto& e : b) triplets.emplace_back(e.row, e.col, 0.0);
  SpMat m(rows, cols);
  m.setFromTriplets(triplets.begin(), triplets.end());
  m.makeCompressed();
  slots.resize(blocks.size());
  const int* outer = m.outerIndexPtr();
  const int* inner = m.innerIndexPtr();
  for (size_t k = 0; k < blocks.size(); ++k) {
    slots[k].resize(blocks[k].size());
    for (size_t e = 0; e < blocks[k].size(); ++e) {
      const auto [row, col] = blocks[k][e];
      const int* first = inner + outer[col];
      const int* last = inner + outer[col + 1];
      const int* it = std::lower_bound(first, last, row);
      assert(it != last && *it == row);
      slots[k][e] = static_cast<int>(it - inner);
    }
  }
  return m;
}

}  // namespace

SystemPattern::SystemPattern(const MechanicalSystem& system) {
  const int n = system.num_dofs();
  std::vector<std::vector<SparseEntry>> blocks(system.terms.size() + 3);
  for (size_t k = 0; k < system.terms.size(); ++k) system.terms[k]->hessian_pattern(blocks[k]);
  if (system.viscosity) system.viscosity->matrix_pattern(blocks[system.terms.size()]);
  if (system.strain_rate_damping) system.strain_rate_damping->hessian_pattern(blocks[system.terms.size() + 1]);
  for (int i = 0; i < n; ++i) blocks.back().push_back({i, i});
  hessian_ = build_structure(n, n, blocks, hessian_slots_);
  diagonal_slots_ = std::move(hessian_slots_.back());
  hessian_slots_.pop_back();
  strain_rate_slots_ = std::move(hessian_slots_.back());
  hessian_slots_.pop_back();
  viscous_slots_ = std::move(hessian_slots_.back());
  hessian_slots_.pop_back();

  std::vector<std::vector<SparseEntry>> anchor_blocks(system.terms.size());
  for (size_t k = 0; k < system.terms.size(); ++k) system.terms[k]->anchor_jacobian_pattern(anchor_blocks[k]);
  anchor_jacobian_ = build_structure(n, 3 * system.num_anchors, anchor_blocks, anchor_slots_);

  for (size_t k = 0; k < system.terms.size(); ++k)
    max_entries_ = std::max({max_entries_, hessian_slots_[k].size(), anchor_slots_[k].size()});
}

void assemble_hessian(const MechanicalSystem& system, const SystemPattern& pattern, const VecX& x, const VecX& anchors,
                      HessianMode mode, SpMat& H, AssemblyScratch& scratch) {
  assert(H.nonZeros() == pattern.hessian_structure().nonZeros());
  double* values = H.valuePtr();
  std::fill(values, values + H.nonZeros(), 0.0);
  scratch.values.resize(pattern.max_term_entries());
  for (size_t k = 0; k < system.terms.size(); ++k) {
    const std::vector<int>& slots = pattern.hessian_slots(k);
    if (slots.empty()) continue;
    system.terms[k]->hessian_values(x, anchors, mode, scratch.values.data());
    const double* v = scratch.values.data();
    for (size_t e = 0; e < slots.size(); ++e) values[slots[e]] += v[e];
  }
}

void assemble_hessian_directional(const MechanicalSystem& system, const SystemPattern& pattern, const VecX& x,
                                  const VecX& anchors, const VecX& v, SpMat& T, AssemblyScratch& scratch) {
  assert(T.nonZeros() == pattern.hessian_structure().nonZeros());
  assert(v.size() == x.size());
  double* values = T.valuePtr();
  std::fill(values, values + T.nonZeros(), 0.0);
  scratch.values.resize(pattern.max_term_entries());
  for (size_t k = 0; k < system.terms.size(); ++k) {
    const std::vector<int>& slots = pattern.hessian_slots(k);
    if (slots.empty()) continue;
    system.terms[k]->hessian_directional_values(x, anchors, v, scratch.values.data());
    const double* w = scratch.values.data();
    for (size_t e = 0; e < slots.size(); ++e) values[slots[e]] += w[e];
  }
}

void assemble_anchor_jacobian(const MechanicalSystem& system, const SystemPattern& pattern, const VecX& x,
                              const VecX& anchors, SpMat& A, AssemblyScratch& scratch) {
  assert(A.nonZeros() == pattern.anchor_jacobian_structure().nonZeros());
  double* values = A.valuePtr();
  std::fill(values, values + A.nonZeros(), 0.0);
  scratch.values.resize(pattern.max_term_entries());
  for (size_t k = 0; k < system.terms.size(); ++k) {
    const std::vector<int>& slots = pattern.anchor_slots(k);
    if (slots.empty()) continue;
    system.terms[k]->anchor_jacobian_values(x, anchors, scratch.values.data());
    const double* v = scratch.values.data();
    for (size_t e = 0; e < slots.size(); ++e) values[slots[e]] += v[e];
  }
}

}  // namespace fling
