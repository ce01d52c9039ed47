// SPDX-License-Identifier: MIT
#pragma once
/// The stagewise view of a problem for DDP (Section IV-B): the augmented state of Eq. 28,
///   z_i = (x_i, x_{i−1}, …, x_{i−p+1}, u_{i−1}, …, u_{i−q}),
/// with p and q derived from the integrator's history and the objective terms' stencils (not hard-coded to
/// BDF2), and the assignment of every objective term to the stage i at which all it reads is in (z_i, u_i).
#include <vector>

#include "fling/opt/problem.hpp"

namespace fling {

struct StageLayout {
  int num_dofs = 0;      ///< #x
  int num_controls = 0;  ///< n_c
  int state_blocks = 1;  ///< p: states in z
  int control_blocks = 0;  ///< q: previous controls in z
  std::vector<std::vector<int>> stage_terms;  ///< per stage i = 0…n: indices into problem.terms

  int size() const { return state_blocks * num_dofs + control_blocks * num_controls; }  ///< #z
  /// Offset in z of x_{i−l} (l = 0…p−1) and of u_{i−1−m} (m = 0…q−1).
  int state_offset(int lag) const { return lag * num_dofs; }
  int control_offset(int lag) const { return state_blocks * num_dofs + lag * num_controls; }
};

StageLayout make_stage_layout(const Problem& problem);

/// A term's stencil variables mapped into stage i's (z_i, u_i): for each stacked stencil variable block,
/// its offset in the stage vector w = (z_i, u_i) of size #z + n_c.
std::vector<int> stage_offsets(const StageLayout& layout, const Stencil& stencil, int stage);

struct TrajectoryLinearization;

/// F_z = ∂z_{i+1}/∂z_i and F_u = ∂z_{i+1}/∂u_i at step i (Eq. 30 with the shifts of Eq. 28): the x_{i+1}
/// rows are −(∂g_i/∂x_{i+1})⁻¹ [B_1 … B_k] and −(∂g_i/∂x_{i+1})⁻¹ ∂g_i/∂u_i, from the step's kept factor
/// (two multi right-hand-side solves, no refactorization); the other rows shift z. Fz: #z × #z, Fu: #z × n_c.
void stage_transition(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                      const TrajectoryLinearization& lin, int i, MatX& Fz, MatX& Fu);

/// The products of the Riccati sweep, F_zᵀ V F_z, F_uᵀ V F_z, F_uᵀ V F_u (V symmetric, #z square), computed
/// from F's structure instead of dense products: F_z is a shift plus one dense block row that is
/// −(c_l/h²) A⁻¹M for every lag l, F_u is −A⁻¹∂g/∂u on top plus an identity. About 6× fewer flops than
/// dense at the rod's size (#z = 626). Fz, Fu as from stage_transition.
struct RiccatiProducts {
  MatX VFz;    ///< V F_z, #z × #z
  MatX VFu;    ///< V F_u, #z × n_c
  MatX FzVFz;  ///< F_zᵀ V F_z
  MatX FuVFz;  ///< F_uᵀ V F_z, n_c × #z
  MatX FuVFu;  ///< F_uᵀ V F_u
};
void riccati_products(const Problem& problem, const StageLayout& layout, const MatX& Fz, const MatX& Fu,
                      const MatX& V, RiccatiProducts& out);

/// The second-order term of DDP for implicit dynamics (Eq. 19, in parentheses): vᵀ ∂²x_{i+1}/∂w², with
/// w = (z_i, u_i), for v = V'_x (the x_{i+1} part of the next value gradient). By the implicit function
/// theorem, with λ = −(∂g_i/∂x_{i+1})⁻¹ v and G = ∂(x_{i+1}, u_i)/∂w = [F_z, F_u (x rows); 0, I]:
///   vᵀ x_ww = Gᵀ [∂²(λᵀg)/∂x², ∂²(λᵀg)/∂x∂u; ·ᵀ, ∂²(λᵀg)/∂u²] G
/// (g is linear in the lagged states). (#z + n_c) square. Requires stage_transition's Fz, Fu at step i.
MatX implicit_transition_curvature(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                                   const MatX& U, int i, const MatX& Fz, const MatX& Fu, const VecX& v);

}  // namespace fling
