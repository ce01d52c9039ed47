// SPDX-License-Identifier: MIT
#pragma once
/// Coupling of nodes to moving anchor points, the paper's Eq. 3: E = Σ_j w_j ‖x_j − a_j‖².
/// The anchors a_j are, in a robot scene, K(l_j, u): points fixed in a gripper frame.
#include <vector>

#include "fling/physics/energy_term.hpp"

namespace fling {

struct Coupling {
  int node;       ///< system node index
  int anchor;     ///< anchor point index
  double weight;  ///< w, N/m (the spring constant is 2w)
};

class CouplingEnergy final : public EnergyTerm {
 public:
  explicit CouplingEnergy(std::vector<Coupling> couplings);

  std::string_view name() const override { return "coupling"; }
  double value(const VecX& x, const VecX& anchors) const override;
  void add_gradient(const VecX& x, const VecX& anchors, VecX& g) const override;
  void hessian_pattern(std::vector<SparseEntry>& entries) const override;
  void hessian_values(const VecX& x, const VecX& anchors, HessianMode mode, double* out) const override;
  /// Quadratic: the Hessian is constant, so this writes zeros.
  void hessian_directional_values(const VecX& x, const VecX& anchors, const VecX& v, double* out) const override;
  void anchor_jacobian_pattern(std::vector<SparseEntry>& entries) const override;
  void anchor_jacobian_values(const VecX& x, const VecX& anchors, double* out) const override;
  /// ∇ₓE is linear in (x, a), so both contractions of its third derivative vanish: adds nothing.
  void add_anchor_second_contractions(const VecX&, const VecX&, const VecX&, MatX&, MatX&) const override {}

  const std::vector<Coupling>& couplings() const { return couplings_; }

 private:
  std::vector<Coupling> couplings_;
};

}  // namespace fling
