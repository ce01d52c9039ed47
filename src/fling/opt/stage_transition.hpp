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
#include <optional>
#include <vector>

#include "fling/opt/linearization.hpp"
#include "fling/opt/stage_layout.hpp"
#include "fling/physics/assembly.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {

struct StageTransition {
  MatX P;   ///< (∂g_i/∂x_{i+1})⁻¹ M / h²
  MatX Q;   ///< (∂g_i/∂x_{i+1})⁻¹ D, empty without viscous damping
  MatX Xu;  ///< −(∂g_i/∂x_{i+1})⁻¹ ∂g_i/∂u_i
  /// With strain-rate damping the lag blocks depend on the step's states, so no lags share a block: per lag
  /// l = 1…k, Y[l−1] = (∂g_i/∂x_{i+1})⁻¹ B_l^{(i)} (F_z's x_{i+1} rows are −Y_l); P and Q are then empty.
  std::vector<MatX> Y;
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
/// from the blocks, never forming V F_z: F_z is the x_{i+1} block row A = [−(c_l P + w_l Q)]_l plus a shift S,
/// so F_zᵀVF_z = AᵀV_xxA + AᵀV_{x,S} + V_{S,x}A + V_{S,S}: one #z_{i+1} × #x × #x product (V_{:,x}P) and one #x³
/// (PᵀV_xxP); the rest are copies of V's blocks. Reads V on and below its diagonal only. Buffers are reused
/// between calls.
/// The strict upper triangle of the square A := the transpose of its lower one, tile by tile.
void mirror_lower(MatX& A);

/// One block of z_i as F_z sees it: read by x_{i+1}'s row through lag `lag` ≥ 1 (0: not read), and shifted to
/// offset `shift` of z_{i+1} (−1: dropped).
struct TransitionBlock {
  int offset, size, lag, shift;
};

struct RiccatiProducts {
  MatX FzVFz;  ///< F_zᵀ V F_z: only its blocks on and below the block diagonal (the sweep mirrors them)
  MatX VFu;    ///< V F_u, #z_{i+1} × n_c (with T: V's x–x block as V_xx + T)
  MatX FuVFz;  ///< F_uᵀ V F_z, n_c × #z
  MatX FuVFu;  ///< F_uᵀ V F_u
  MatX VP, PtVP, VQ, PtVQ, QtVQ, XutVP, XutVQ, Wxx;  ///< scratch
  std::vector<MatX> VY, XutVY, YtVY;  ///< scratch with strain-rate damping (YtVY[(l−1)·k + m−1] = Y_lᵀVY_m)
  std::vector<TransitionBlock> blocks;         ///< z_i's blocks, scratch
};
/// With T (DDP's ∂²(μᵀg)/∂x_{i+1}², transition_curvature_pieces), V's x–x block is taken as V_xx + T: the
/// products then hold Gᵀ T G of the curvature, and add_control_curvature adds the rest of it.
void riccati_products(const Problem& problem, const StageLayout& layout, int i, const StageTransition& t,
                      const MatX& V, RiccatiProducts& out, const SpMat* T = nullptr);

/// The second-order term of DDP for implicit dynamics (Eq. 19, in parentheses): vᵀ ∂²x_{i+1}/∂w², with
/// w = (z_i, u_i), for v = V'_x (the x_{i+1} part of the next value gradient). By the implicit function
/// theorem, with λ = −(∂g_i/∂x_{i+1})⁻¹ v and G = ∂(x_{i+1}, u_i)/∂w = [F_z, F_u (x rows); 0, I]:
///   vᵀ x_ww = Gᵀ [∂²(λᵀg)/∂x², ∂²(λᵀg)/∂x∂u; ·ᵀ, ∂²(λᵀg)/∂u²] G
/// (g is linear in the lagged states, except with strain-rate damping, whose ∂²(λᵀg)/∂x∂x_lag and
/// ∂²(λᵀg)/∂x_lag² join the Hessian in the middle). (#z_i + n_c) square.
MatX implicit_transition_curvature(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                                   const MatX& U, int i, const StageTransition& t, const VecX& v);
/// Every buffer of the curvature's evaluation, made at its first use and reused by the stages after it (the
/// robot's kinematic data, the control derivatives', T's pattern copy and the #x-square products were built
/// per stage before).
struct CurvatureWorkspace {
  const StepModel* model = nullptr;  ///< the model the buffers were made for
  std::optional<RobotPointsData> points;
  std::optional<ControlDerivativesData> control;
  SpMat T;
  AssemblyScratch scratch;
  VecX lambda;
  MatX At, PtT, TXu, PtTP, xu, Xut_d2g_xu, u2, QtT, PtTQ, QtTQ, Qt_xu, uz;
  std::vector<SpMat> cross, own;  ///< strain-rate damping's lag second derivatives (StepModel::add_strain_rate_tensor_terms)
  MatX YtT, YtC, CtY;             ///< scratch with strain-rate damping
};

/// The curvature's pieces at stage i for v: μ = −A_i⁻¹v, w.T = T(μ), and w.control's d2g_xu, d2g_uu.
void transition_curvature_pieces(const Problem& problem, Trajectory& traj, const MatX& U, int i, const VecX& v,
                                 CurvatureWorkspace& w);
/// The curvature but its Gᵀ T G part (which riccati_products(…, &w.T) took over), from the pieces: the d2g_xu
/// and d2g_uu terms into Q_uz (n_c × #z) and Q_uu, and with strain-rate damping its lag terms into Q_zz (on and
/// below the block diagonal only, as riccati_products fills it) and Q_uz.
void add_control_curvature(const Problem& problem, const StageLayout& layout, int i, const StageTransition& t,
                           CurvatureWorkspace& w, Eigen::Ref<MatX> zz, Eigen::Ref<MatX> uz, Eigen::Ref<MatX> uu);

/// H += implicit_transition_curvature(…), without the (#z + n_c)-square temporary; H stays exactly symmetric.
void add_implicit_transition_curvature(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                                       const MatX& U, int i, const StageTransition& t, const VecX& v, MatX& H,
                                       CurvatureWorkspace& w);
/// The same, block by block into Q_zz (#z square, exactly symmetric), Q_uz (n_c × #z) and Q_uu.
void add_implicit_transition_curvature(const Problem& problem, const StageLayout& layout, Trajectory& traj,
                                       const MatX& U, int i, const StageTransition& t, const VecX& v,
                                       Eigen::Ref<MatX> zz, Eigen::Ref<MatX> uz, Eigen::Ref<MatX> uu,
                                       CurvatureWorkspace& w);

}  // namespace fling
