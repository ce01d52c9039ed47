// SPDX-License-Identifier: MIT
#pragma once
/// The transition z_{i+1} = f(z_i, u_i) of the augmented state (Eq. 28) to first and second order, by the
/// implicit function theorem (Eq. 30). F_z = ∂z_{i+1}/∂z_i and F_u = ∂z_{i+1}/∂u_i are a shift of z plus
/// one dense block row (the x_{i+1} rows); since every lag's ∂g/∂x_{i+1−l} = (c_l/h²)M + (b_l/h)D, all lags
/// share one dense block (two with viscous damping D), so a stage's transition is two (three) dense blocks:
///   P   = (∂g_i/∂x_{i+1})⁻¹ M / h²       (#x × #x; the x_{i+1} rows of F_z are −c_l P − (b_l/h) Q, l = 1…k)
///   Q   = (∂g_i/∂x_{i+1})⁻¹ D            (#x × #x; empty without viscous damping)
///   X_u = −(∂g_i/∂x_{i+1})⁻¹ ∂g_i/∂u_i   (#x × n_c; the x_{i+1} rows of F_u)
/// from the step's kept factor by multi right-hand-side solves (no refactorization). The Riccati sweep
/// works on these blocks and never forms F_z.
#include "fling/opt/linearization.hpp"
#include "fling/opt/stage_layout.hpp"

namespace fling {

struct StageTransition {
  MatX P;   ///< (∂g_i/∂x_{i+1})⁻¹ M / h²
  MatX Q;   ///< (∂g_i/∂x_{i+1})⁻¹ D, empty without viscous damping
  MatX Xu;  ///< −(∂g_i/∂x_{i+1})⁻¹ ∂g_i/∂u_i
};

/// Stage i's blocks. Independent across stages (each step has its own factor): callers may run stages in
/// parallel.
void stage_transition_blocks(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin, int i,
                             StageTransition& out);

/// F_z (#z_{i+1} × #z_i) and F_u (#z_{i+1} × n_c) as dense matrices, for tests and inspection.
void stage_transition(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                      const TrajectoryLinearization& lin, int i, MatX& Fz, MatX& Fu);

/// F_zᵀ v and F_uᵀ v (v of size #z_{i+1}) of stage i from the blocks.
void transition_transpose_times(const Problem& problem, const StageLayout& layout, int i, const StageTransition& t,
                                const VecX& v, VecX& Fz_t_v, VecX& Fu_t_v);

/// The products of stage i's Riccati sweep, F_zᵀ V F_z, F_uᵀ V F_z, F_uᵀ V F_u (V symmetric, #z_{i+1} square),
/// from the blocks: two #z × #x × #x products instead of dense #z³ ones. Buffers are reused between calls.
struct RiccatiProducts {
  MatX VFz;    ///< V F_z, #z_{i+1} × #z_i
  MatX VFu;    ///< V F_u, #z_{i+1} × n_c
  MatX FzVFz;  ///< F_zᵀ V F_z
  MatX FuVFz;  ///< F_uᵀ V F_z, n_c × #z
  MatX FuVFu;  ///< F_uᵀ V F_u
  MatX VP, PtVFz, VQ, QtVFz;  ///< scratch
};
void riccati_products(const Problem& problem, const StageLayout& layout, int i, const StageTransition& t,
                      const MatX& V, RiccatiProducts& out);

/// The second-order term of DDP for implicit dynamics (Eq. 19, in parentheses): vᵀ ∂²x_{i+1}/∂w², with
/// w = (z_i, u_i), for v = V'_x (the x_{i+1} part of the next value gradient). By the implicit function
/// theorem, with λ = −(∂g_i/∂x_{i+1})⁻¹ v and G = ∂(x_{i+1}, u_i)/∂w = [F_z, F_u (x rows); 0, I]:
///   vᵀ x_ww = Gᵀ [∂²(λᵀg)/∂x², ∂²(λᵀg)/∂x∂u; ·ᵀ, ∂²(λᵀg)/∂u²] G
/// (g is linear in the lagged states). (#z_i + n_c) square.
MatX implicit_transition_curvature(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                                   const MatX& U, int i, const StageTransition& t, const VecX& v);
/// H += implicit_transition_curvature(…), without the (#z + n_c)-square temporary; H stays exactly symmetric.
void add_implicit_transition_curvature(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                                       const MatX& U, int i, const StageTransition& t, const VecX& v, MatX& H);

}  // namespace fling
