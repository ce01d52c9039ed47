// SPDX-License-Identifier: MIT
#pragma once
/// iLQR/DDP's sweeps when the decision variables are a control spline's knots (docs/derivatives.md, "DDP with
/// knots spanning several steps"). The stages stay the simulation's steps; the augmented state grows by the
/// window of the four control points the last step read,
///   z_i = (z^s_i, W_i),  W_i = (P_{c−3}, …, P_c),  c the newest control point read before step i,
/// with z^s_i the per-step augmented state of Eq. 28. Step i reads u_i = Σ_r w_r G_r, G = (P_{c'−3} … P_{c'})
/// its own window: the same as W_i inside a knot interval (the step chooses nothing), or W_i shifted by one
/// with the interval's new knot P_{c+1} as the stage's control v_i (the only stages where Q_vv is minimized).
/// With ω = (W_i, v_i), u_i = N ω and W_{i+1} = G = E ω:
///   Q_ωs = Nᵀ(ℓ_us + F_uᵀV_ss F_z) + Eᵀ V_Ws F_z
///   Q_ωω = Nᵀ(ℓ_uu + F_uᵀV_ss F_u)N + Nᵀ F_uᵀ V_sW E + Eᵀ V_Ws F_u N + Eᵀ V_WW E + S_ωω
/// (S: the spline terms' Hessian entries, each assigned to the stage that chooses the newer of its two
/// knots; they span at most four knots, all in that stage's ω). The per-step pieces (riccati_products, the
/// tensor terms of implicit_transition_curvature) are reused unchanged.
#include <Eigen/Core>
#include <vector>

#include "fling/opt/ddp_sweep.hpp"

namespace fling {

/// What step i reads of the spline: u_i = Σ_r w[r] P_{first + r}, and whether P_{first + 3} is new (first
/// read by this step: the stage's control).
struct KnotStage {
  int first = 0;
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  bool new_knot = false;
  int newest() const { return first + 3; }  ///< the newest control point read (a free knot: newest() − 3)
};

/// The stages of `num_steps` steps of size h on the spline (every free knot is new at exactly one step).
/// InputError when the knots are closer than h (some step would choose two knots).
std::vector<KnotStage> knot_stages(const ControlSpline& spline, double time_step, int num_steps);

/// The spline terms' gradient and Hessian at the knots, cut into the stages that choose a knot: per stage,
/// over ω = (W, v) (5 n_c; empty at stages that choose none).
struct KnotStageCosts {
  std::vector<VecX> gradient;
  std::vector<MatX> hessian;
};
KnotStageCosts knot_stage_costs(const Problem& problem, const std::vector<KnotStage>& stages, const MatX& K);

/// The backward pass on knots (Eqs. 19, 22 in the augmented state above; DDP's tensor terms when
/// `second_order`). k_i, K_i (n_c × (#z^s + 4 n_c)) at the stages that choose a knot, empty elsewhere. False
/// when some Q_vv + λI is not positive definite.
bool knot_backward_pass(const Problem& problem, const StageLayout& layout, const std::vector<KnotStage>& stages,
                        Trajectory& traj, const MatX& U, const MatX& K, const std::vector<StageTransition>& transitions,
                        double lambda, bool second_order, SweepWorkspace& w, BackwardPass& out);

/// The forward pass on knots: at a stage that chooses knot P_{c+1}, v̄ = v + α k_i + K_i (z̄_i − z_i), then
/// every step simulated with ū_i = Σ_r w_r P̄_{first + r}. new_K: the knots, new_U: their per-step controls.
bool knot_forward_pass(const Problem& problem, const StageLayout& layout, const std::vector<KnotStage>& stages,
                       const Trajectory& traj, const MatX& U, const MatX& K, const BackwardPass& bp, double alpha,
                       Trajectory& new_traj, MatX& new_U, MatX& new_K, std::vector<StepData>* recycled = nullptr);

}  // namespace fling
