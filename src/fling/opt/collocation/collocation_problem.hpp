// SPDX-License-Identifier: MIT
#pragma once
/// Direct collocation (the paper's Section VII comparison): the problem (7) with states and controls all
/// decision variables, min O(X, U) s.t. g(X, U) = 0, one block of constraints per step,
///   g_i(x_{i+1}; x_i, …, x_{i+1−k}, u_i) = M (Σ_j c_j x_{i+1−j}) / h² + ∇ₓW(x_{i+1}, a(u_i)),  i = 0…n−1,
/// where the fixed history (x_0, x_{−1}, …) enters the first k steps. Independent of any NLP solver: the
/// variable layout, the constraint values, the sparse Jacobian (a fixed pattern of triplets) and the
/// Gauss–Newton Hessian of the Lagrangian (the objective's curvature only), for an adapter to hand over.
///
/// Variables z = (X, U): x_k at (k−1)·#x (k = 1…n), u_i at n·#x + i·n_c (i = 0…n−1) — the stacking of
/// ObjectiveDerivatives. Constraint rows: g_i at i·#x.
///
/// With spline controls (Problem::spline) U = B K + F is substituted (docs/derivatives.md, "Control
/// splines"): z = (X, K), knot j at n·#x + j·n_c (j = 0…m−1), so ∂g_i/∂K = ∂g_i/∂u_i (B_i ⊗ I) (each step
/// touches the ≤ 4 knots of row i of B), the objective adds the spline terms, and the Hessian of the
/// Lagrangian in K is the congruence by B⊗I of the per-step blocks. The NLP then has m·n_c control
/// variables however small h is, and no extra constraints.
#include <optional>
#include <utility>
#include <vector>

#include "fling/opt/problem.hpp"
#include "fling/opt/spline/spline_samples.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {

/// Which Hessian of the Lagrangian L = σO + Σ_i λ_iᵀ g_i the pattern is laid out for.
enum class CollocationHessian {
  gauss_newton,  ///< σ∇²O only: the constraints' curvature dropped (the paper's choice); PSD when ∇²O is
  exact,         ///< σ∇²O + Σ_i ∇²(λ_iᵀ g_i): T_i, d2g_xu and d2g_uu of each step (docs/derivatives.md)
};

class CollocationProblem {
 public:
  /// Throws InputError when the problem is inconsistent (no steps, a robot without the system's anchors).
  /// `problem` must outlive this object.
  explicit CollocationProblem(const Problem& problem, CollocationHessian hessian = CollocationHessian::gauss_newton);

  const Problem& problem() const { return problem_; }
  int num_steps() const { return problem_.num_steps; }
  int num_dofs() const { return problem_.num_dofs(); }
  int num_controls() const { return problem_.num_controls(); }
  /// Rows of the control block of z: n (per-step controls) or m (knots).
  int num_control_rows() const { return map_ ? static_cast<int>(map_->B.cols()) : num_steps(); }
  int num_variables() const { return num_steps() * num_dofs() + num_control_rows() * num_controls(); }
  int num_constraints() const { return num_steps() * num_dofs(); }
  /// Offset of x_k in z (k = 1…n).
  int state_offset(int k) const { return (k - 1) * num_dofs(); }
  /// Offset of control row j in z: u_j (j = 0…n−1), or knot j (j = 0…m−1) with a spline.
  int control_offset(int j) const { return num_steps() * num_dofs() + j * num_controls(); }
  /// The control rows that u_i is made of, with their weights: {(i, 1)}, or row i of B with a spline.
  const std::vector<std::pair<int, double>>& step_controls(int i) const { return step_controls_[static_cast<size_t>(i)]; }
  /// The map U = B K + F (spline controls), else null.
  const SplineSamples* spline_map() const { return map_ ? &*map_ : nullptr; }

  /// The constraint Jacobian's pattern, one (row, col) per value, in the order jacobian_values writes.
  /// Per step i: ∂g_i/∂x_{i+1} (the model's fixed ∇²W pattern, full, column by column), the lag blocks
  /// ∂g_i/∂x_{i+1−l} = (c_l/h²) M (diagonal; with viscous damping, where b_l ≠ 0, + (b_l/h) D in the ∇²W
  /// pattern) for the lags that are variables (i ≥ l), and ∂g_i/∂u_i on the rows
  /// that the anchors reach (the rows of ∂(∇ₓW)/∂a's pattern) × all n_c columns.
  const std::vector<SparseEntry>& jacobian_pattern() const { return jacobian_; }
  /// The lower triangle (row ≥ col) of the Hessian of the Lagrangian's pattern: the objective terms'
  /// curvature, from their stencils (X–X and X–U as the terms emit them, U–U as dense n_c blocks); for the
  /// exact Hessian also, per step, ∇²W's pattern in (x_{i+1}, x_{i+1}), the anchor rows × n_c in
  /// (u_i, x_{i+1}) and a dense n_c block in (u_i, u_i).
  const std::vector<SparseEntry>& hessian_pattern() const { return hessian_; }
  /// The rows of ∂(∇ₓW)/∂a's pattern: where ∂g_i/∂u_i can be nonzero.
  const std::vector<int>& anchor_rows() const { return anchor_rows_; }
  CollocationHessian hessian() const { return hessian_kind_; }
  /// Value index of the Hessian pattern entry (row, col), row ≥ col, or −1 when it is not in the pattern.
  int hessian_slot(int row, int col) const;

 private:
  const Problem& problem_;
  CollocationHessian hessian_kind_;
  std::optional<SplineSamples> map_;
  std::vector<std::vector<std::pair<int, double>>> step_controls_;
  std::vector<SparseEntry> jacobian_, hessian_;
  std::vector<int> anchor_rows_;
  SpMat hessian_slots_;  ///< slot + 1 at each lower-triangle pattern entry
};

/// Everything an evaluation writes, allocated once per CollocationProblem.
struct CollocationData {
  explicit CollocationData(const CollocationProblem& cp);

  std::vector<VecX> states;  ///< x_0 … x_n decoded from z (x_0 fixed)
  MatX controls;             ///< n × n_c decoded from z (B K + F with a spline)
  MatX knots;                ///< m × n_c decoded from z (spline controls only)
  std::vector<VecX> anchors;  ///< a(u_i) per step
  SpMat dg_dx;               ///< ∂g_i/∂x_{i+1}, the model's pattern
  SpMat curvature;           ///< T_i = ∂²(λ_iᵀg_i)/∂x_{i+1}², the same pattern
  VecX residual;             ///< one step's g
  RobotPointsData points;
  ControlDerivativesData control;
  AssemblyScratch scratch;
};

/// z from states x_0 … x_n (x_0 ignored) and the control rows: U (n × n_c), or the knots K (m × n_c) with a spline.
VecX collocation_variables(const CollocationProblem& cp, const std::vector<VecX>& states, const MatX& U);

/// O at the decoded iterate: the per-step terms, plus the spline terms of the knots. Requires decode_variables.
double collocation_objective(const CollocationProblem& cp, const CollocationData& data);
/// Writes data.states, data.controls and data.anchors from z: what every evaluation below starts with.
void decode_variables(const CollocationProblem& cp, const Eigen::Ref<const VecX>& z, CollocationData& data);

/// What the objective terms read of the decoded iterate. Requires decode_variables; valid while data lives.
TrajectoryRef collocation_trajectory(const CollocationProblem& cp, const CollocationData& data);

/// g(z), #constraints (N). Returns false when a value is not finite (an inverted element: the iterate
/// lies outside the energy's domain). Requires decode_variables.
bool constraint_values(const CollocationProblem& cp, CollocationData& data, Eigen::Ref<VecX> g);

/// The Jacobian's values in jacobian_pattern() order. Requires decode_variables.
/// @param values jacobian_pattern().size()
void jacobian_values(const CollocationProblem& cp, CollocationData& data, Eigen::Ref<VecX> values);

/// ∂O/∂z, #variables. Requires decode_variables.
void objective_gradient(const CollocationProblem& cp, const CollocationData& data, Eigen::Ref<VecX> gradient);

/// The Gauss–Newton Hessian of the Lagrangian, σ ∇²O (the constraints' curvature dropped, as the paper
/// found best), in hessian_pattern() order. Returns false if a term emitted an entry outside the pattern
/// (a term that breaks the fixed-pattern rule). Requires decode_variables.
bool gauss_newton_hessian_values(const CollocationProblem& cp, const CollocationData& data, double objective_factor,
                                 Eigen::Ref<VecX> values);

/// The exact Hessian of the Lagrangian σ∇²O + Σ_i ∇²(λ_iᵀ g_i) in hessian_pattern() order. Requires a
/// CollocationProblem made with CollocationHessian::exact and decode_variables. Returns false as
/// gauss_newton_hessian_values does.
/// @param lambda the constraints' multipliers, #constraints (λ_i at i·#x)
bool lagrangian_hessian_values(const CollocationProblem& cp, CollocationData& data, double objective_factor,
                               const Eigen::Ref<const VecX>& lambda, Eigen::Ref<VecX> values);

/// max |g| and ‖g‖₂ (N) of the constraint values.
struct ConstraintViolation {
  double max = 0;
  double norm = 0;
};
ConstraintViolation constraint_violation(const VecX& g);

}  // namespace fling
