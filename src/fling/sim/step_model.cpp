// SPDX-License-Identifier: MIT
#include "fling/sim/step_model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fling/core/error.hpp"
#include "fling/core/sparse_dense_product.hpp"

namespace fling {
namespace {

/// matrix += ∇²Ψ(x; w₀, lag) of the system's strain-rate damping, through the pattern's slots.
void add_strain_rate_hessian(const StepModel& model, const VecX& x, double w0, const TetStrains& lag,
                             HessianMode mode, SpMat& matrix, AssemblyScratch& scratch) {
  const std::vector<int>& slots = model.pattern().strain_rate_slots();
  scratch.values.resize(std::max(scratch.values.size(), slots.size()));
  model.system().strain_rate_damping->hessian_values(x, w0, lag, mode, scratch.values.data());
  double* values = matrix.valuePtr();
  for (size_t e = 0; e < slots.size(); ++e) values[slots[e]] += scratch.values[e];
}

/// matrix := (c_l/h²) M + (b_l/h) D, the lag block's part that does not depend on the states.
void fill_constant_lag_block(const StepModel& model, int l, SpMat& matrix) {
  assert(matrix.nonZeros() == model.viscous_matrix().nonZeros());
  const SpMat& D = model.viscous_matrix();
  Eigen::Map<VecX>(matrix.valuePtr(), matrix.nonZeros()) =
      model.viscous_weight(l) * Eigen::Map<const VecX>(D.valuePtr(), D.nonZeros());
  const std::vector<int>& diagonal = model.pattern().diagonal_slots();
  for (size_t r = 0; r < diagonal.size(); ++r) matrix.valuePtr()[diagonal[r]] += model.lag_mass(l)[static_cast<Eigen::Index>(r)];
}

}  // namespace

StepModel::StepModel(MechanicalSystem system, BdfScheme scheme, double time_step, NewtonOptions options)
    : system_(std::move(system)), scheme_(std::move(scheme)), h_(time_step), options_(options) {
  FLING_CHECK(h_ > 0 && std::isfinite(h_), "", "integrator/time_step", std::to_string(h_), "must be positive");
  FLING_CHECK(system_.num_nodes() > 0, "", "object", "", "the system has no nodes");
  FLING_CHECK((system_.node_mass.array() > 0).all(), "", "object", "", "every node needs a positive mass");
  options_.validate();
  mass_ = system_.mass_diagonal();
  const double h2 = h_ * h_;
  for (double c : scheme_.c) lag_mass_.push_back((c / h2) * mass_);
  mass_over_h2_ = mass_ / h2;
  force_scale_ = 9.81 * system_.node_mass.norm();
  pattern_ = std::make_shared<const SystemPattern>(system_);
  symbolic_ = make_factorization(options_.linear_solver, pattern_->hessian_structure());
  viscous_ = pattern_->hessian_structure();
  has_viscosity_ = system_.viscosity && system_.viscosity->viscosity() > 0;
  viscous_weight_.assign(scheme_.c.size(), 0.0);
  rate_weight_.assign(scheme_.c.size(), 0.0);
  for (size_t l = 0; l < scheme_.b.size() && l < rate_weight_.size(); ++l) rate_weight_[l] = scheme_.b[l] / h_;
  if (has_viscosity_) {
    std::vector<double> values(pattern_->viscous_slots().size());
    system_.viscosity->matrix_values(values.data());
    double* v = viscous_.valuePtr();
    for (size_t e = 0; e < values.size(); ++e) v[pattern_->viscous_slots()[e]] += values[e];
    for (size_t l = 0; l < scheme_.b.size() && l < viscous_weight_.size(); ++l) viscous_weight_[l] = scheme_.b[l] / h_;
  }
}

void StepModel::strain_rate_lag(std::span<const VecX* const> states, TetStrains& lag) const {
  lag.clear();
  if (!has_strain_rate_damping()) return;
  for (size_t l = 1; l < states.size(); ++l)
    if (rate_weight_[l] != 0.0) system_.strain_rate_damping->add_strain(*states[l], rate_weight_[l], lag);
}

void StepModel::require_constant_lag_blocks(std::string_view who) const {
  if (!has_strain_rate_damping()) return;
  char value[32];
  std::snprintf(value, sizeof value, "%g", system_.strain_rate_damping->viscosity());
  FLING_CHECK(false, "", "/object/material/strain_rate_viscosity", value, who,
              " does not support strain-rate damping yet (it assumes lag blocks that do not depend on the states); "
              "Newton does");
}

void StepModel::add_lag_block_times(int l, const MatX& in, double scale, MatX& out) const {
  assert(!has_strain_rate_damping());
  out.noalias() += (scale * lag_mass(l)).asDiagonal() * in;
  const double w = viscous_weight(l);
  if (w != 0.0) add_sparse_times_dense(viscous_, in, scale * w, out, false);
}

void StepModel::add_lag_block_times(int l, const VecX& in, double scale, VecX& out) const {
  assert(!has_strain_rate_damping());
  out.array() += scale * lag_mass(l).array() * in.array();
  const double w = viscous_weight(l);
  if (w != 0.0) out.noalias() += (scale * w) * (viscous_ * in);
}

void StepModel::add_lag_block_times(std::span<const VecX* const> states, int l, const VecX& in, double scale,
                                    VecX& out, bool transpose) const {
  out.array() += scale * lag_mass(l).array() * in.array();
  const double w = viscous_weight(l);
  if (w != 0.0) out.noalias() += (scale * w) * (viscous_ * in);  // D symmetric
  if (has_strain_rate_damping() && rate_weight_[static_cast<size_t>(l)] != 0.0)
    system_.strain_rate_damping->add_lag_product(*states[0], *states[static_cast<size_t>(l)],
                                                 rate_weight_[static_cast<size_t>(l)], in, scale, out, transpose);
}

void StepModel::add_lag_block_times(std::span<const VecX* const> states, int l, const MatX& in, double scale,
                                    MatX& out, bool transpose) const {
  if (!has_strain_rate_damping()) return add_lag_block_times(l, in, scale, out);
  SpMat B = pattern_->hessian_structure();  // assembled once: many columns share it
  lag_block(states, l, B);
  add_sparse_times_dense(B, in, scale, out, transpose);
}

void StepModel::add_strain_rate_tensor_terms(std::span<const VecX* const> states, const VecX& lambda, SpMat& T,
                                             std::vector<SpMat>& cross, std::vector<SpMat>& own,
                                             AssemblyScratch& scratch) const {
  if (!has_strain_rate_damping()) return;
  const StrainRateDamping& damping = *system_.strain_rate_damping;
  const std::vector<int>& slots = pattern_->strain_rate_slots();
  scratch.values.resize(std::max(scratch.values.size(), 2 * slots.size()));
  double* first = scratch.values.data();
  double* second = first + slots.size();
  damping.tensor_values(*states[0], rate_weight_[0], lambda, first);
  for (size_t e = 0; e < slots.size(); ++e) T.valuePtr()[slots[e]] += first[e];
  const int k = scheme_.history_size();
  cross.resize(static_cast<size_t>(k), pattern_->hessian_structure());
  own.resize(static_cast<size_t>(k), pattern_->hessian_structure());
  for (int l = 1; l <= k; ++l) {
    SpMat& c = cross[static_cast<size_t>(l - 1)];
    SpMat& o = own[static_cast<size_t>(l - 1)];
    Eigen::Map<VecX>(c.valuePtr(), c.nonZeros()).setZero();
    Eigen::Map<VecX>(o.valuePtr(), o.nonZeros()).setZero();
    const double w = rate_weight_[static_cast<size_t>(l)];
    if (w == 0.0) continue;
    damping.lag_tensor_values(*states[0], *states[static_cast<size_t>(l)], w, lambda, first, second);
    for (size_t e = 0; e < slots.size(); ++e) {
      c.valuePtr()[slots[e]] += first[e];
      o.valuePtr()[slots[e]] += second[e];
    }
  }
}

void StepModel::lag_block(int l, SpMat& matrix) const {
  require_constant_lag_blocks("direct collocation (Ipopt)");
  fill_constant_lag_block(*this, l, matrix);
}

void StepModel::lag_block(std::span<const VecX* const> states, int l, SpMat& matrix) const {
  fill_constant_lag_block(*this, l, matrix);
  if (!has_strain_rate_damping()) return;
  double* values = matrix.valuePtr();
  const double rate = rate_weight_[static_cast<size_t>(l)];
  if (rate == 0.0) return;
  const std::vector<int>& slots = pattern_->strain_rate_slots();
  std::vector<double> block(slots.size());
  system_.strain_rate_damping->lag_block_values(*states[0], *states[static_cast<size_t>(l)], rate, block.data());
  for (size_t e = 0; e < slots.size(); ++e) values[slots[e]] += block[e];
}

void StepModel::residual(std::span<const VecX* const> states, const VecX& anchors, VecX& g) const {
  assert(static_cast<int>(states.size()) == scheme_.history_size() + 1);
  system_.gradient(*states[0], anchors, g);
  for (size_t l = 0; l < states.size(); ++l) g.array() += lag_mass_[l].array() * states[l]->array();
  if (has_strain_rate_damping()) {
    TetStrains lag;
    strain_rate_lag(states, lag);
    system_.strain_rate_damping->add_gradient(*states[0], rate_weight_[0], lag, g);
  }
  if (!has_viscosity_) return;
  VecX velocity = VecX::Zero(g.size());  // ẋ_{i+1} = Σ_l (b_l/h) x_{i+1−l}
  for (size_t l = 0; l < states.size(); ++l)
    if (viscous_weight_[l] != 0.0) velocity += viscous_weight_[l] * *states[l];
  g.noalias() += viscous_ * velocity;
}

void StepModel::step_jacobian(std::span<const VecX* const> states, const VecX& anchors, SpMat& matrix,
                              AssemblyScratch& scratch) const {
  const VecX& x = *states[0];
  assemble_hessian(system_, *pattern_, x, anchors, HessianMode::exact, matrix, scratch);
  double* values = matrix.valuePtr();
  const std::vector<int>& diagonal = pattern_->diagonal_slots();
  for (size_t r = 0; r < diagonal.size(); ++r) values[diagonal[r]] += lag_mass_[0][static_cast<Eigen::Index>(r)];
  if (has_viscosity_) Eigen::Map<VecX>(values, matrix.nonZeros()) += viscous_weight_[0] * Eigen::Map<const VecX>(viscous_.valuePtr(), viscous_.nonZeros());
  if (has_strain_rate_damping()) {
    TetStrains lag;
    strain_rate_lag(states, lag);
    add_strain_rate_hessian(*this, x, rate_weight_[0], lag, HessianMode::exact, matrix, scratch);
  }
}

StepData::StepData(const StepModel& model)
    : model(&model),
      x(VecX::Zero(model.system().num_dofs())),
      g(VecX::Zero(model.system().num_dofs())),
      dg_dx(model.pattern().hessian_structure()),
      factor(model.new_factorization()) {}

void inertial_target(const BdfScheme& scheme, std::span<const VecX* const> history, VecX& y) {
  assert(static_cast<int>(history.size()) >= scheme.history_size());
  y.setZero(history[0]->size());
  for (int j = 1; j <= scheme.history_size(); ++j) y.noalias() -= (scheme.c[j] / scheme.c[0]) * *history[j - 1];
}

void viscous_target(const BdfScheme& scheme, std::span<const VecX* const> history, VecX& z) {
  z.setZero(history[0]->size());
  for (size_t j = 1; j < scheme.b.size() && j <= history.size(); ++j) z.noalias() -= (scheme.b[j] / scheme.b[0]) * *history[j - 1];
}

namespace {

/// U(x) = (w/2)(x − y)ᵀM(x − y) + (wv/2)(x − z)ᵀD(x − z) + W(x, a) and its derivatives; w = wv = 0 for
/// statics. The viscous part's gradient is D·(b₀x + Σ_{j≥1} b_j x_{i+1−j})/h = D ẋ_{i+1} with wv = b₀/h.
struct IncrementalPotential {
  const StepModel& model;
  double w;
  const VecX& y;
  const VecX& anchors;
  double wv = 0.0;
  const VecX* z = nullptr;
  double ws = 0.0;  ///< b₀/h of the strain-rate damping's Ψ (0: none)
  const TetStrains* strain_lag = nullptr;

  double value(const VecX& x) const {
    const double W = model.system().energy(x, anchors);
    if (!std::isfinite(W)) return std::numeric_limits<double>::infinity();
    return with_damped_inertia(x, W);
  }
  /// U(x) from W(x, a).
  double with_damped_inertia(const VecX& x, double W) const {
    if (w == 0.0) return W;
    double U = 0.5 * w * (x - y).cwiseAbs2().dot(model.mass_diagonal()) + W;
    if (wv != 0.0) {
      const VecX d = x - *z;
      const VecX Dd = model.viscous_matrix() * d;
      U += 0.5 * wv * d.dot(Dd);
    }
    if (ws != 0.0) U += model.system().strain_rate_damping->value(x, ws, *strain_lag);
    return U;
  }
  void gradient(const VecX& x, VecX& g) const {
    model.system().gradient(x, anchors, g);
    add_damped_inertia_gradient(x, g);
  }
  /// value(x), and gradient(x) into g where it is finite: the system's energy and gradient in one pass, the
  /// same values bit for bit.
  double value_and_gradient(const VecX& x, VecX& g) const {
    const double W = model.system().energy_and_gradient(x, anchors, g);
    if (!std::isfinite(W)) return std::numeric_limits<double>::infinity();
    add_damped_inertia_gradient(x, g);
    return with_damped_inertia(x, W);
  }
  /// g += the gradient of every term but W.
  void add_damped_inertia_gradient(const VecX& x, VecX& g) const {
    if (w != 0.0) g.array() += w * model.mass_diagonal().array() * (x - y).array();
    if (wv != 0.0) {
      const VecX d = x - *z;
      g.noalias() += wv * (model.viscous_matrix() * d);
    }
    if (ws != 0.0) model.system().strain_rate_damping->add_gradient(x, ws, *strain_lag, g);
  }
  void hessian(const VecX& x, HessianMode mode, StepData& data, double shift) const {
    assemble_hessian(model.system(), model.pattern(), x, anchors, mode, data.dg_dx, data.scratch);
    if (ws != 0.0) add_strain_rate_hessian(model, x, ws, *strain_lag, mode, data.dg_dx, data.scratch);
    double* values = data.dg_dx.valuePtr();
    if (wv != 0.0)
      Eigen::Map<VecX>(values, data.dg_dx.nonZeros()) +=
          wv * Eigen::Map<const VecX>(model.viscous_matrix().valuePtr(), model.viscous_matrix().nonZeros());
    const auto& diag = model.pattern().diagonal_slots();
    for (size_t i = 0; i < diag.size(); ++i) values[diag[i]] += w * model.mass_diagonal()[i] + shift;
  }
};

/// Factorizes the Hessian at x; when it is not positive definite, shifts its diagonal by growing multiples
/// of its scale (Levenberg–Marquardt) until it is. Returns false if no shift helps.
bool factorize_descent_matrix(const IncrementalPotential& U, const VecX& x, HessianMode mode, StepData& data,
                              bool& unshifted) {
  U.hessian(x, mode, data, 0.0);
  unshifted = true;
  ++data.factorizations;
  if (data.factor->factorize(data.dg_dx)) return true;
  unshifted = false;
  double scale = 0.0;
  const double* values = data.dg_dx.valuePtr();
  for (int slot : U.model.pattern().diagonal_slots()) scale = std::max(scale, std::abs(values[slot]));
  if (scale == 0.0) scale = 1.0;
  for (double shift = 1e-10 * scale; shift < 1e12 * scale; shift *= 10.0) {
    U.hessian(x, mode, data, shift);
    ++data.factorizations;
    if (data.factor->factorize(data.dg_dx)) return true;
  }
  return false;
}

enum class ChordResult { rejected, accepted, contracting };

/// One chord iteration: the Newton step with the factorization data.factor already holds (of U's matrix at
/// an earlier iterate), taken only in full and only when it satisfies the Armijo condition (or, at round-off
/// level of U, reduces ‖g‖). `contracting`: accepted, and ‖g‖ shrank by NewtonOptions::chord_contraction,
/// so the factorization may serve again. On rejection data.x, data.g, data.residual_norm and `value` are
/// unchanged.
ChordResult chord_step(const IncrementalPotential& U, StepData& data, double& value) {
  const NewtonOptions& opt = U.model.options();
  data.factor->solve(data.g, data.direction);
  data.direction = -data.direction;
  const double slope = data.g.dot(data.direction);
  if (!(slope < 0)) return ChordResult::rejected;
  data.trial = data.x + data.direction;
  const double trial_value = U.value_and_gradient(data.trial, data.trial_g);
  if (!std::isfinite(trial_value)) return ChordResult::rejected;
  const double trial_residual = data.trial_g.norm();
  bool ok = trial_value <= value + opt.armijo * slope;
  if (!ok && std::abs(trial_value - value) <= 1e-12 * std::max(1.0, std::abs(value)))
    ok = trial_residual < data.residual_norm;
  if (!ok) return ChordResult::rejected;
  const double previous_residual = data.residual_norm;
  data.x.swap(data.trial);
  data.g.swap(data.trial_g);
  value = trial_value;
  data.residual_norm = trial_residual;
  return trial_residual <= opt.chord_contraction * previous_residual ? ChordResult::contracting : ChordResult::accepted;
}

/// Factorizes U's exact Hessian at data.x, a solution: what the implicit-function-theorem derivatives need.
/// Not positive definite: data.status = unstable_solution.
void factor_exact_at_x(const IncrementalPotential& U, StepData& data) {
  U.hessian(data.x, HessianMode::exact, data, 0.0);
  ++data.factorizations;
  data.factor_valid = data.factor->factorize(data.dg_dx);
  data.factor_exact_at_x = data.factor_valid;
  if (!data.factor_valid) data.status = StepStatus::unstable_solution;
}

/// Minimizes U from data.x, whose value U(data.x) the caller has already evaluated (`value`). With
/// `nonconvex`, stops at the first Hessian that is not positive definite and sets *nonconvex (data.x is
/// then wherever Newton got to).
StepStatus newton_minimize(const IncrementalPotential& U, StepData& data, bool factor_at_solution, double value,
                           bool* nonconvex = nullptr) {
  const NewtonOptions& opt = U.model.options();
  const double tolerance = opt.tolerance * U.model.force_scale();
  data.iterations = 0;
  data.line_search_halvings = 0;
  data.factorizations = 0;
  data.factor_valid = false;
  data.factor_exact_at_x = false;

  if (!std::isfinite(value)) return data.status = StepStatus::invalid_start;
  U.gradient(data.x, data.g);
  data.residual_norm = data.g.norm();

  bool stagnated = false;
  bool chord = false;  // data.factor (an SPD matrix of U at an earlier iterate) may serve the next iteration
  for (;;) {
    if (data.residual_norm <= tolerance || stagnated) {
      data.status = StepStatus::converged;
      if (factor_at_solution) factor_exact_at_x(U, data);
      return data.status;
    }
    if (data.iterations == opt.max_iterations) return data.status = StepStatus::max_iterations;
    ++data.iterations;

    if (chord) {
      const ChordResult result = chord_step(U, data, value);
      chord = result == ChordResult::contracting;
      if (result != ChordResult::rejected) continue;
      // Rejected: this iteration becomes a fresh Newton iteration from the same x.
    }

    bool unshifted = false;
    data.factor_valid = factorize_descent_matrix(U, data.x, opt.hessian, data, unshifted);
    data.factor_exact_at_x = false;
    if (!data.factor_valid) return data.status = StepStatus::line_search_failed;
    if (!unshifted && nonconvex) {
      *nonconvex = true;
      return data.status = StepStatus::max_iterations;  // not a solution; the caller chooses the branch
    }
    data.factor->solve(data.g, data.direction);
    data.direction = -data.direction;
    const double slope = data.g.dot(data.direction);  // < 0: the matrix is positive definite
    if (unshifted && data.direction.lpNorm<Eigen::Infinity>() <= opt.step_tolerance * (1.0 + data.x.lpNorm<Eigen::Infinity>())) {
      data.x += data.direction;  // a full Newton step at round-off level: x is as exact as it gets
      U.gradient(data.x, data.g);
      data.residual_norm = data.g.norm();
      stagnated = true;
      continue;
    }

    double alpha = 1.0;
    bool accepted = false;
    for (int halving = 0; halving <= opt.max_line_search; ++halving, alpha *= 0.5) {
      data.trial = data.x + alpha * data.direction;
      const double trial_value = U.value_and_gradient(data.trial, data.trial_g);
      if (!std::isfinite(trial_value)) {
        ++data.line_search_halvings;
        continue;  // an inverted element: infinite energy, never accepted
      }
      bool ok = trial_value <= value + opt.armijo * alpha * slope;
      // Near the solution the decrease drops below the round-off of U itself; there a step that reduces
      // the residual is accepted.
      if (!ok && std::abs(trial_value - value) <= 1e-12 * std::max(1.0, std::abs(value)))
        ok = data.trial_g.norm() < data.residual_norm;
      if (ok) {
        data.x.swap(data.trial);
        data.g.swap(data.trial_g);
        value = trial_value;
        accepted = true;
        break;
      }
      ++data.line_search_halvings;
    }
    if (!accepted) return data.status = StepStatus::line_search_failed;
    data.residual_norm = data.g.norm();
    chord = opt.chord_contraction > 0 && unshifted && alpha == 1.0;
  }
}

/// The scheme for a step of h/2 where `scheme` (for h) folds in damping ζ: c_j − ζ (h/2) b_j.
BdfScheme half_step_scheme(const BdfScheme& scheme, double h) {
  BdfScheme half = scheme;
  for (size_t j = 0; j < half.b.size() && j < half.c.size(); ++j) half.c[j] -= scheme.damping * 0.5 * h * half.b[j];
  return half;
}

/// The potential of a step of size h with `scheme` from `history` to `anchors`; its targets (and the
/// strain-rate damping's lag) live in data.
IncrementalPotential step_potential(const StepModel& model, const BdfScheme& scheme, double h,
                                    std::span<const VecX* const> history, const VecX& anchors, StepData& data) {
  inertial_target(scheme, history, data.target);
  const bool viscous = model.has_viscosity();
  if (viscous) viscous_target(scheme, history, data.viscous_target);
  const bool strain_rate = model.has_strain_rate_damping();
  if (strain_rate) {  // L = Σ_{j≥1} (b_j/h) E(x_{i+1−j}) at this (maybe half) step's h
    data.strain_rate_lag.clear();
    for (size_t j = 1; j < scheme.b.size() && j <= history.size(); ++j)
      model.system().strain_rate_damping->add_strain(*history[j - 1], scheme.b[j] / h, data.strain_rate_lag);
  }
  return IncrementalPotential{model,           scheme.inertia_weight(h),
                              data.target,     anchors,
                              viscous ? scheme.b[0] / h : 0.0, &data.viscous_target,
                              strain_rate ? scheme.b[0] / h : 0.0, &data.strain_rate_lag};
}

struct StepCounts {
  int iterations = 0;
  int halvings = 0;
  int factorizations = 0;
  void add(const StepData& d) {
    iterations += d.iterations, halvings += d.line_search_halvings, factorizations += d.factorizations;
  }
};

/// One step of size h with `scheme` (solve_step's contract); `depth` half-step levels left for choosing the
/// branch. Adds every Newton iteration spent to `counts`.
StepStatus solve_step_at(const StepModel& model, const BdfScheme& scheme, double h,
                         std::span<const VecX* const> history, const VecX& anchors, const VecX& previous_anchors,
                         int depth, StepData& data, bool factor_at_solution, const VecX* guess, StepCounts& counts) {
  const IncrementalPotential U = step_potential(model, scheme, h, history, anchors, data);
  const auto start_value = [&]() {  // U at data.x, else at x_i (an inverted element at the start)
    double value = U.value(data.x);
    if (!std::isfinite(value)) {
      data.x = *history[0];
      value = U.value(data.x);
    }
    return value;
  };
  const auto from_extrapolation = [&]() {
    if (guess) data.x = *guess;
    else data.x = 2.0 * *history[0] - *history[1];
  };
  from_extrapolation();
  bool nonconvex = false;
  StepStatus status = newton_minimize(U, data, factor_at_solution, start_value(), depth > 0 ? &nonconvex : nullptr);
  counts.add(data);
  if (!nonconvex) return status;

  // Two half steps (BDF history at spacing h/2: x_i, x_{i−1/2}, x_{i−1}, the midpoint interpolated through
  // the last three states), the anchors halfway at the first; then the full step from where they end.
  const VecX target = data.target, target_viscous = data.viscous_target;  // the half steps reuse data's buffers
  const TetStrains strain_lag = data.strain_rate_lag;
  const VecX& x0 = *history[0];
  const VecX& x1 = *history[1];
  const VecX x_half_before = history.size() >= 3 ? VecX((3.0 * x0 + 6.0 * x1 - *history[2]) / 8.0) : VecX(0.5 * (x0 + x1));
  const VecX anchors_half = 0.5 * (previous_anchors + anchors);
  const BdfScheme half = half_step_scheme(scheme, h);
  const VecX* h1[3] = {&x0, &x_half_before, &x1};
  status = solve_step_at(model, half, 0.5 * h, std::span<const VecX* const>(h1, history.size()), anchors_half,
                         previous_anchors, depth - 1, data, false, nullptr, counts);
  if (status == StepStatus::converged) {
    const VecX x_half = data.x;
    const VecX* h2[3] = {&x_half, &x0, &x_half_before};
    status = solve_step_at(model, half, 0.5 * h, std::span<const VecX* const>(h2, history.size()), anchors,
                           anchors_half, depth - 1, data, false, nullptr, counts);
  }
  data.target = target;
  data.viscous_target = target_viscous;
  data.strain_rate_lag = strain_lag;
  // A failed half step has nothing to say about the branch: the full step from the extrapolation, as always.
  if (status != StepStatus::converged) from_extrapolation();
  status = newton_minimize(U, data, factor_at_solution, start_value());
  counts.add(data);
  return status;
}

}  // namespace

StepStatus solve_step(const StepModel& model, std::span<const VecX* const> history, const VecX& anchors,
                      StepData& data, bool factor_at_solution, const VecX* guess, const VecX* previous_anchors) {
  const BdfScheme& scheme = model.scheme();
  FLING_CHECK(static_cast<int>(history.size()) >= scheme.history_size(), "", "history",
              std::to_string(history.size()), "a ", scheme.name, " step needs ", scheme.history_size(), " previous states");
  FLING_CHECK(anchors.size() == 3 * model.system().num_anchors, "", "anchors", std::to_string(anchors.size()),
              "expected ", 3 * model.system().num_anchors, " anchor coordinates");
  StepCounts counts;
  const std::span<const VecX* const> used = history.first(static_cast<size_t>(scheme.history_size()));
  const StepStatus status = solve_step_at(model, scheme, model.time_step(), used, anchors,
                                          previous_anchors ? *previous_anchors : anchors,
                                          model.options().branch_selection_depth, data, factor_at_solution, guess, counts);
  data.iterations = counts.iterations;
  data.line_search_halvings = counts.halvings;
  data.factorizations = counts.factorizations;
  return status;
}

StepStatus factor_step_solution(const StepModel& model, std::span<const VecX* const> history, const VecX& anchors,
                                const VecX& x, StepData& data) {
  const std::span<const VecX* const> used = history.first(static_cast<size_t>(model.scheme().history_size()));
  const IncrementalPotential U = step_potential(model, model.scheme(), model.time_step(), used, anchors, data);
  data.x = x;
  U.gradient(data.x, data.g);
  data.residual_norm = data.g.norm();
  data.status = StepStatus::converged;
  data.iterations = data.line_search_halvings = data.factorizations = 0;
  factor_exact_at_x(U, data);
  return data.status;
}

StepStatus solve_static_equilibrium(const StepModel& model, const VecX& guess, const VecX& anchors, StepData& data) {
  // ∇²W alone may be singular (a slack cable, free directions), so approach the equilibrium through proximal
  // steps x_{k+1} = argmin (τ/2)‖x − x_k‖²_M + W(x) — heavily damped implicit steps, each well posed — with
  // τ shrinking tenfold per step, then finish with Newton on W itself.
  const double tolerance = model.options().tolerance * model.force_scale();
  data.x = guess;
  int iterations = 0;
  VecX previous;
  for (double tau = 1e2; tau >= 1e-4; tau *= 0.1) {
    previous = data.x;
    const IncrementalPotential proximal{model, tau, previous, anchors};
    const StepStatus status = newton_minimize(proximal, data, false, proximal.value(data.x));
    iterations += data.iterations;
    if (status == StepStatus::invalid_start) return data.status = status;
    if (status != StepStatus::converged) data.x = previous;
    model.system().gradient(data.x, anchors, data.g);
    if (data.g.norm() <= tolerance) break;
  }
  data.target.setZero(model.system().num_dofs());
  const IncrementalPotential U{model, 0.0, data.target, anchors};
  newton_minimize(U, data, false, U.value(data.x));
  data.iterations += iterations;
  return data.status;
}

}  // namespace fling
