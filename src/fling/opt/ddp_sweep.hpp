// SPDX-License-Identifier: MIT
#pragma once
/// The pieces of iLQR/DDP's iteration (ddp_solver.hpp) that a sweep over the stages is made of: the augmented
/// state of a trajectory, each stage's cost derivatives, the transitions, and the per-step backward pass
/// (Eqs. 19, 22) and forward pass (Eq. 32). Spline controls have their own sweeps on the same pieces
/// (spline/knot_sweep.hpp).
#include <Eigen/Cholesky>
#include <vector>

#include "fling/core/serial_products.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/problem.hpp"
#include "fling/opt/stage_layout.hpp"
#include "fling/opt/stage_transition.hpp"

namespace fling {

/// z_i of a trajectory (Eq. 28): x_i … x_{i−p+1}, u_{i−1} … u_{i−q} (earlier than 0: the fixed start).
VecX stage_state(const StageLayout& layout, const Trajectory& traj, const MatX& U, const VecX& u_initial,
                 const VecX& u_before, int i);

/// Gradient and Hessian of stage i's cost over w = (z_i, u_i).
void stage_cost_derivatives(const Problem& problem, const StageLayout& layout, const TrajectoryRef& t, int i, VecX& g,
                            MatX& H);
/// The same with the Hessian as its few entries (row, column in w; both triangles), not a zeroed dense
/// (#z + n_c)-square matrix.
void stage_cost_entries(const Problem& problem, const StageLayout& layout, const TrajectoryRef& t, int i, VecX& g,
                        Triplets& H);

/// A sweep's result: per stage the step k_i and the gains K_i (with spline controls, empty at the stages
/// that choose no knot).
struct BackwardPass {
  std::vector<VecX> k;
  std::vector<MatX> K;
  double dV1 = 0, dV2 = 0;  ///< expected change: α dV1 + α² dV2
};

/// Every buffer of the Riccati sweep, sized once per solve (the sweep's matrices are #z square, #z = 626 on
/// the rod: reallocating them per stage cost more in page faults than the products themselves).
struct SweepWorkspace {
  VecX g, Vz, Qz, Qu, Fz_t_v, Fu_t_v;
  Triplets cost_entries;
  MatX H, Vzz, Qzz, Quu, Quz, Quu_reg, QuuK, KtQuz;
  MatX KW_left, KW_right;  ///< [Kᵀ Wᵀ] and [W; K] of V's update (backward_pass)
  RiccatiProducts products;
  CurvatureWorkspace curvature;
  Eigen::LLT<MatX> llt;
};

/// A := (A + Aᵀ)/2 in place, tile by tile (one pass; a sweep keeps V exactly symmetric with it against the
/// round-off drift of its products, where a transposed copy cost two strided passes over #z² per stage).
void symmetrize(MatX& A);

/// f_z, f_u of every stage (Eq. 30), independent of λ and of V: computed once per linearization, the stages
/// in parallel (each step has its own factor) when they are big enough to pay for waking the threads.
std::vector<StageTransition> all_stage_transitions(const Problem& problem, Trajectory& traj,
                                                   const TrajectoryLinearization& lin);

/// Eqs. 19 and 22 (with DDP's tensor terms when `second_order`). False when some Q_uu + λI is not positive
/// definite (the sweep stops there).
bool backward_pass(const Problem& problem, const StageLayout& layout, Trajectory& traj, const MatX& U,
                   const std::vector<StageTransition>& transitions, double lambda, bool second_order,
                   SweepWorkspace& w, BackwardPass& out);

/// The forward pass of Eq. 32: ū_i = u_i + α k_i + K_i (z̄_i − z_i), each step simulated with ū_i, without
/// step data (keep_step_data gives an accepted candidate its own; the scratch of the steps comes from
/// `recycled` and goes back there). Returns false when a step fails (the candidate is rejected).
bool forward_pass(const Problem& problem, const StageLayout& layout, const Trajectory& traj, const MatX& U,
                  const BackwardPass& bp, double alpha, Trajectory& new_traj, MatX& new_U,
                  std::vector<StepData>* recycled = nullptr);

/// A forward pass's empty trajectory: the nominal's start (x_0 and the history before it), room for n steps.
void start_forward_pass(const Trajectory& nominal, int num_steps, Trajectory& new_traj);

/// One step of a forward pass: x_{i+1} from the history in new_traj and the control new_U.row(i), started as
/// rollout() starts it (so unchanged controls reproduce the nominal trajectory bit for bit), solved in
/// `scratch`. False when the step fails (new_traj.failed_step set).
bool forward_step(const Problem& problem, int i, const MatX& new_U, RobotPointsData& points, VecX& previous_anchors,
                  Trajectory& new_traj, StepData& scratch);

}  // namespace fling
