// SPDX-License-Identifier: MIT
#pragma once
/// Fixed-pattern sparse assembly of ∇²W (n×n, plus the whole diagonal so inertia and shifts fit), of its
/// directional derivative along a vector (same pattern), and of ∂(∇W)/∂a (n × #anchors·3). The patterns and the slot of every term entry are computed once per system
/// (the model); assembling then writes values straight into the matrices' value arrays, no triplets.
#include <vector>

#include "fling/physics/mechanical_system.hpp"

namespace fling {

class SystemPattern {
 public:
  explicit SystemPattern(const MechanicalSystem& system);

  /// ∇²W's structure (values zero); copy it to get a matrix `assemble_hessian` can fill.
  const SpMat& hessian_structure() const { return hessian_; }
  /// ∂(∇W)/∂a's structure (values zero).
  const SpMat& anchor_jacobian_structure() const { return anchor_jacobian_; }
  /// Value-array index of the diagonal entry (i, i) of the Hessian.
  const std::vector<int>& diagonal_slots() const { return diagonal_slots_; }

  /// Value-array index of each entry of the system's ViscousDamping::matrix_pattern (empty without one): the
  /// Hessian's structure holds D's stencil, so D, the step Jacobian and the lag blocks share one pattern.
  const std::vector<int>& viscous_slots() const { return viscous_slots_; }
  /// Value-array index of each entry of the system's StrainRateDamping::hessian_pattern (empty without one).
  const std::vector<int>& strain_rate_slots() const { return strain_rate_slots_; }

  const std::vector<int>& hessian_slots(size_t term) const { return hessian_slots_[term]; }
  const std::vector<int>& anchor_slots(size_t term) const { return anchor_slots_[term]; }
  size_t max_term_entries() const { return max_entries_; }

 private:
  SpMat hessian_, anchor_jacobian_;
  std::vector<int> diagonal_slots_, viscous_slots_, strain_rate_slots_;
  std::vector<std::vector<int>> hessian_slots_, anchor_slots_;
  size_t max_entries_ = 0;
};

/// Reusable scratch for assembly (one per thread of work).
struct AssemblyScratch {
  std::vector<double> values;
};

/// H ← ∇²W(x, a). H must have `pattern.hessian_structure()`'s structure.
void assemble_hessian(const MechanicalSystem& system, const SystemPattern& pattern, const VecX& x, const VecX& anchors,
                      HessianMode mode, SpMat& H, AssemblyScratch& scratch);

/// T ← d/dε ∇²W(x + εv, a) at ε = 0 (EnergyTerm::hessian_directional_values summed over the terms), in the
/// Hessian's fixed pattern (the diagonal-only slots stay zero: the inertia does not depend on x). With v = λ,
/// T = ∂²(λᵀ∇W)/∂x². T must have `pattern.hessian_structure()`'s structure. @param v #nodes·3
void assemble_hessian_directional(const MechanicalSystem& system, const SystemPattern& pattern, const VecX& x,
                                  const VecX& anchors, const VecX& v, SpMat& T, AssemblyScratch& scratch);

/// A ← ∂(∇W)/∂a at (x, a). A must have `pattern.anchor_jacobian_structure()`'s structure.
void assemble_anchor_jacobian(const MechanicalSystem& system, const SystemPattern& pattern, const VecX& x,
                              const VecX& anchors, SpMat& A, AssemblyScratch& scratch);

}  // namespace fling
