// SPDX-License-Identifier: MIT
#pragma once
/// One implicit time step as a model (fixed: system, scheme, h, options, sparsity pattern and its symbolic
/// analysis) and its data (everything a step changes, allocated once and reused from step to step).
/// The model is the single source of truth for the step residual
///   g(x_{i+1}; x_i … x_{i+1−k}, a) = M ẍ_{i+1} + ∇W(x_{i+1}, a)
/// and its blocks: ∂g/∂x_{i+1} = (c₀/h²) M + ∇²W, ∂g/∂x_{i+1−j} = (c_j/h²) M, ∂g/∂a = ∂(∇W)/∂a.
/// With viscous material damping D (physics/viscous_damping.hpp) g gains D ẋ_{i+1} = D Σ_j (b_j/h) x_{i+1−j}:
/// ∂g/∂x_{i+1} += (b₀/h) D and the lag blocks become B_j = (c_j/h²) M + (b_j/h) D, sparse in the Hessian's
/// pattern instead of diagonal. g stays linear in the lagged states. Every consumer of the lag blocks goes
/// through `add_lag_block_times` / `lag_block`.
/// With rotation-free damping (physics/strain_rate_damping.hpp) g gains ∇Ψ(x_{i+1}; L), L = Σ_{j≥1} (b_j/h)
/// E(x_{i+1−j}): ∂g/∂x_{i+1} += ∇²Ψ, and the lag blocks gain a part that depends on the step's states, so
/// they are no longer constant: `add_lag_block_times` then needs them (`states`).
#include <memory>
#include <span>
#include <vector>

#include "fling/physics/assembly.hpp"
#include "fling/physics/mechanical_system.hpp"
#include "fling/sim/bdf.hpp"
#include "fling/sim/linear_solver.hpp"
#include "fling/sim/newton_options.hpp"

namespace fling {

class StepModel {
 public:
  /// @param time_step h, s (> 0)
  StepModel(MechanicalSystem system, BdfScheme scheme, double time_step, NewtonOptions options = {});

  const MechanicalSystem& system() const { return system_; }
  const BdfScheme& scheme() const { return scheme_; }
  double time_step() const { return h_; }
  const NewtonOptions& options() const { return options_; }
  const SystemPattern& pattern() const { return *pattern_; }
  const VecX& mass_diagonal() const { return mass_; }
  /// (c_l/h²)·M, the diagonal of ∂g/∂x_{i+1−l} for l = 1…k; l = 0 is the inertia part of ∂g/∂x_{i+1}.
  const VecX& lag_mass(int l) const { return lag_mass_[static_cast<size_t>(l)]; }
  /// M/h²: c_l times it is lag_mass(l), so one solve with it serves every lag (the stage transitions).
  const VecX& mass_over_h2() const { return mass_over_h2_; }
  /// True when the system has viscous damping D with η > 0.
  bool has_viscosity() const { return has_viscosity_; }
  /// D = η Σ_t V_t G_t G_tᵀ ⊗ I₃ in pattern().hessian_structure() (all zeros without viscosity), N·s/m.
  const SpMat& viscous_matrix() const { return viscous_; }
  /// b_l/h, the weight of D in ∂g/∂x_{i+1−l} (l = 0…k; 0 beyond the velocity stencil or without viscosity), 1/s.
  double viscous_weight(int l) const { return viscous_weight_[static_cast<size_t>(l)]; }
  /// True when the system has the rotation-free strain-rate damping (the lag blocks depend on the states).
  bool has_strain_rate_damping() const { return system_.strain_rate_damping != nullptr; }
  /// Throws InputError naming /object/material/strain_rate_viscosity when the system has strain-rate damping:
  /// for the consumers that assume constant lag blocks (`who` names them).
  void require_constant_lag_blocks(std::string_view who) const;
  /// b_l/h, the weight of x_{i+1−l} in the scheme's backward difference (l = 0…k; 0 beyond its stencil), 1/s.
  double rate_weight(int l) const { return rate_weight_[static_cast<size_t>(l)]; }
  /// The lagged part L = Σ_{l≥1} (b_l/h) E(x_{i+1−l}) of the strain rate, with states[l] = x_{i+1−l}
  /// (states[0] unused); empty without strain-rate damping.
  void strain_rate_lag(std::span<const VecX* const> states, TetStrains& lag) const;
  /// out += scale · B_l · in (`transpose`: B_lᵀ · in), B_l = ∂g/∂x_{i+1−l} = (c_l/h²) M + (b_l/h) D (l = 1…k)
  /// plus, with strain-rate damping, ∂∇Ψ/∂x_{i+1−l}, for the step whose states are states[0] = x_{i+1},
  /// states[l] = x_{i+1−l}. @param in #x × m
  void add_lag_block_times(std::span<const VecX* const> states, int l, const MatX& in, double scale, MatX& out,
                           bool transpose) const;
  void add_lag_block_times(std::span<const VecX* const> states, int l, const VecX& in, double scale, VecX& out,
                           bool transpose) const;
  /// With strain-rate damping, the second derivatives of λᵀg that the damping adds (the exact Hessian's
  /// tensor terms): T += ∂²(λᵀ∇Ψ)/∂x_{i+1}², and per lag l = 1…k cross[l−1] = ∂²(λᵀ∇Ψ)/∂x_{i+1}∂x_{i+1−l}
  /// (rows x_{i+1}) and own[l−1] = ∂²(λᵀ∇Ψ)/∂x_{i+1−l}², all in pattern().hessian_structure() (cross and own are
  /// overwritten, resized to k). Without it, nothing (g is linear in the lags: no such terms).
  void add_strain_rate_tensor_terms(std::span<const VecX* const> states, const VecX& lambda, SpMat& T,
                                    std::vector<SpMat>& cross, std::vector<SpMat>& own, AssemblyScratch& scratch) const;
  /// B_l as a matrix of pattern().hessian_structure() (overwrites its values). Without strain-rate damping.
  void lag_block(int l, SpMat& matrix) const;
  /// B_l of the step whose states are `states` (states[0] = x_{i+1}), any damping; not symmetric with
  /// strain-rate damping.
  void lag_block(std::span<const VecX* const> states, int l, SpMat& matrix) const;
  /// g = Σ_{l=0..k} (c_l/h²) M x_{i+1−l} + (b_l/h) D x_{i+1−l} + ∇W(x_{i+1}, a), with states[l] = x_{i+1−l}
  /// (k + 1 of them).
  void residual(std::span<const VecX* const> states, const VecX& anchors, VecX& g) const;
  /// ∂g/∂x_{i+1} = (c₀/h²) M + (b₀/h) D + ∇²Ψ + ∇²W(x, a), the exact (never projected) matrix, into `matrix`
  /// of pattern().hessian_structure(); states[0] = x_{i+1}, states[l] = x_{i+1−l} (the lags matter to ∇²Ψ).
  void step_jacobian(std::span<const VecX* const> states, const VecX& anchors, SpMat& matrix,
                     AssemblyScratch& scratch) const;
  /// f_ref of NewtonOptions::tolerance, N.
  double force_scale() const { return force_scale_; }
  /// The backend the automatic choice resolved to.
  std::string_view linear_solver_name() const { return symbolic_->name(); }
  /// A fresh factorization object sharing the model's symbolic analysis.
  std::unique_ptr<SpdFactorization> new_factorization() const { return symbolic_->clone_symbolic(); }

 private:
  MechanicalSystem system_;
  BdfScheme scheme_;
  double h_;
  NewtonOptions options_;
  VecX mass_;
  std::vector<VecX> lag_mass_;
  VecX mass_over_h2_;
  double force_scale_;
  /// The constant part alone (no strain-rate damping).
  void add_lag_block_times(int l, const MatX& in, double scale, MatX& out) const;
  void add_lag_block_times(int l, const VecX& in, double scale, VecX& out) const;

  bool has_viscosity_ = false;
  SpMat viscous_;
  std::vector<double> viscous_weight_;
  std::vector<double> rate_weight_;
  std::shared_ptr<const SystemPattern> pattern_;
  std::shared_ptr<const SpdFactorization> symbolic_;
};

/// What one step changes. Construct once per model; `solve_step` reuses every buffer.
struct StepData {
  explicit StepData(const StepModel& model);

  const StepModel* model;  ///< whose pattern and symbolic analysis the buffers and `factor` belong to

  VecX x;      ///< x_{i+1}: the solution on return (the best iterate when not converged)
  VecX g;      ///< g at x
  SpMat dg_dx;  ///< ∂g/∂x_{i+1} as last assembled
  std::unique_ptr<SpdFactorization> factor;  ///< factorization of dg_dx (when factor_valid)
  bool factor_valid = false;
  /// True when `factor` is the exact (unprojected, unshifted) ∂g/∂x_{i+1} at the returned x.
  bool factor_exact_at_x = false;

  int iterations = 0;
  int line_search_halvings = 0;  ///< summed over iterations
  int factorizations = 0;        ///< numeric factorizations spent (shifted retries and the one at the solution too)
  double residual_norm = 0.0;    ///< ‖g(x)‖₂, N
  StepStatus status = StepStatus::converged;

  // Scratch, reused.
  VecX target, viscous_target, direction, trial, trial_g;
  TetStrains strain_rate_lag;
  AssemblyScratch scratch;
};

/// The inertial target y and weight w of a step: the inertia term of U is (w/2)(x − y)ᵀM(x − y), i.e.
/// w = c₀/h² and y = −(Σ_{j≥1} c_j x_{i+1−j}) / c₀. history[0] = x_i, history[1] = x_{i−1}, …
void inertial_target(const BdfScheme& scheme, std::span<const VecX* const> history, VecX& y);

/// The target z of the viscous term (b₀/2h)(x − z)ᵀD(x − z): z = −(Σ_{j≥1} b_j x_{i+1−j}) / b₀.
void viscous_target(const BdfScheme& scheme, std::span<const VecX* const> history, VecX& z);

/// Solves one implicit step: x_{i+1} = argmin U(x) by Newton's method with a backtracking (Armijo) line
/// search that never accepts an inverted element, from `guess` or, if null, the constant-velocity
/// extrapolation 2x_i − x_{i−1} (falling back to x_i if that inverts an element). Where the way there is
/// not convex, the minimum is chosen by two half steps (NewtonOptions::branch_selection_depth), whose
/// anchors move linearly from `previous_anchors` (those of step i − 1, at t_i; null: `anchors` throughout).
/// With `factor_at_solution`, on convergence data.factor holds the factorization of the exact ∂g/∂x_{i+1}
/// at data.x — what the implicit-function-theorem derivatives need. data.iterations counts every Newton
/// iteration spent, the half steps' too.
StepStatus solve_step(const StepModel& model, std::span<const VecX* const> history, const VecX& anchors,
                      StepData& data, bool factor_at_solution = false, const VecX* guess = nullptr,
                      const VecX* previous_anchors = nullptr);

/// What solve_step with `factor_at_solution` leaves in data, for a step that was solved without it: x, g(x)
/// and the factorization of the exact ∂g/∂x_{i+1} at x = `x`, the step's converged solution (from the same
/// history and anchors) — bit for bit the same. Returns unstable_solution (as solve_step would have) when
/// that matrix is not positive definite. data's counters count this factorization alone.
StepStatus factor_step_solution(const StepModel& model, std::span<const VecX* const> history, const VecX& anchors,
                                const VecX& x, StepData& data);

/// Static equilibrium ∇W(x, a) = 0 (no inertia) from `guess`: proximal (heavily damped implicit) steps with a
/// shrinking mass-weighted damping, then Newton on W; fails (not converged) when W has no minimum, e.g. a
/// free body under gravity. data.iterations counts every Newton iteration.
StepStatus solve_static_equilibrium(const StepModel& model, const VecX& guess, const VecX& anchors, StepData& data);

}  // namespace fling
