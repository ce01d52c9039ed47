// SPDX-License-Identifier: MIT
#include "fling/opt/collocation/collocation_problem.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "fling/core/error.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/opt/spline/knot_objective.hpp"

namespace fling {
namespace {

/// x_{i+1−l} of step i: a variable (i ≥ l) or the fixed history (x_0, x_{−1}, …).
const VecX& lagged_state(const Problem& p, const CollocationData& data, int i, int lag) {
  const int k = i + 1 - lag;
  return k >= 0 ? data.states[k] : p.initial_history.at(-k);
}

}  // namespace

CollocationProblem::CollocationProblem(const Problem& problem, CollocationHessian hessian)
    : problem_(problem), hessian_kind_(hessian) {
  problem.model->require_constant_lag_blocks("direct collocation (Ipopt)");
  FLING_CHECK(problem.num_steps >= 1, "", "steps", std::to_string(problem.num_steps), "collocation needs a step");
  FLING_CHECK(static_cast<int>(problem.initial_history.size()) >= problem.model->scheme().history_size(), "",
              "initial_history", std::to_string(problem.initial_history.size()), "too short for the scheme");
  const int n = num_steps(), nx = num_dofs(), nc = num_controls();
  const int lags = problem.model->scheme().history_size();
  step_controls_.resize(static_cast<size_t>(n));
  if (problem.spline) {
    map_ = problem_step_samples(problem);
    const Eigen::SparseMatrix<double, Eigen::RowMajor> B = map_->B;
    for (int i = 0; i < n; ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(B, i); it; ++it)
        step_controls_[i].emplace_back(static_cast<int>(it.col()), it.value());
  } else {
    for (int i = 0; i < n; ++i) step_controls_[i].emplace_back(i, 1.0);
  }

  const SpMat& anchor = problem.model->pattern().anchor_jacobian_structure();
  std::vector<char> reached(nx, 0);
  for (int c = 0; c < anchor.outerSize(); ++c)
    for (SpMat::InnerIterator it(anchor, c); it; ++it) reached[it.row()] = 1;
  for (int r = 0; r < nx; ++r)
    if (reached[r]) anchor_rows_.push_back(r);

  const SpMat& A = problem.model->pattern().hessian_structure();
  for (int i = 0; i < n; ++i) {
    const int row0 = i * nx;
    for (int c = 0; c < A.outerSize(); ++c)
      for (SpMat::InnerIterator it(A, c); it; ++it) jacobian_.push_back({row0 + static_cast<int>(it.row()), state_offset(i + 1) + c});
    for (int l = 1; l <= lags && i >= l; ++l) {
      if (problem.model->viscous_weight(l) != 0.0) {  // B_l = (c_l/h²)M + (b_l/h)D: the Hessian's pattern
        for (int c = 0; c < A.outerSize(); ++c)
          for (SpMat::InnerIterator it(A, c); it; ++it)
            jacobian_.push_back({row0 + static_cast<int>(it.row()), state_offset(i + 1 - l) + c});
      } else {
        for (int r = 0; r < nx; ++r) jacobian_.push_back({row0 + r, state_offset(i + 1 - l) + r});
      }
    }
    for (const auto& [j, w] : step_controls_[i])
      for (int r : anchor_rows_)
        for (int c = 0; c < nc; ++c) jacobian_.push_back({row0 + r, control_offset(j) + c});
  }

  // The Hessian's pattern from the terms' triplets at any point (they emit their whole stencil, zeros
  // included), here the start held still; the U–U blocks as dense n_c × n_c per pair of stencil controls.
  CollocationData data(*this);
  for (int k = 1; k <= n; ++k) data.states[k] = problem.initial_history[0];
  for (int i = 0; i < n; ++i) data.controls.row(i) = problem.initial_controls.transpose();
  if (map_) data.knots = problem.spline->held_knots();
  const ObjectiveDerivatives d = objective_derivatives(problem, collocation_trajectory(*this, data), true);
  Triplets lower;
  for (int c = 0; c < d.d2O_dX2.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dX2, c); it; ++it)
      if (it.row() >= c) lower.emplace_back(static_cast<int>(it.row()), c, 1.0);
  for (int c = 0; c < d.d2O_dXdU.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dXdU, c); it; ++it)
      for (const auto& [j, w] : step_controls_[c / nc])
        lower.emplace_back(control_offset(j) + c % nc, static_cast<int>(it.row()), 1.0);
  const auto control_block = [&](int a, int b) {  // a dense n_c block between control rows a and b
    for (int r = 0; r < nc; ++r)
      for (int c = 0; c < nc; ++c)
        if (control_offset(a) + r >= control_offset(b) + c) lower.emplace_back(control_offset(a) + r, control_offset(b) + c, 1.0);
  };
  for (const auto& term : problem.terms) {
    const Stencil s = term->stencil();
    for (int a : s.controls)
      for (int b : s.controls)
        for (const auto& ja : step_controls_[a])
          for (const auto& jb : step_controls_[b]) control_block(ja.first, jb.first);
  }
  // The spline terms couple the knots of one support (4 control points): a band of dense n_c blocks.
  if (map_ && !problem.spline_terms.empty())
    for (int a = 0; a < num_control_rows(); ++a)
      for (int b = std::max(0, a - 3); b <= a; ++b) control_block(a, b);
  // The whole diagonal, so that a regularization of any variable has a slot.
  for (int j = 0; j < num_variables(); ++j) lower.emplace_back(j, j, 1.0);
  if (hessian == CollocationHessian::exact) {
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < A.outerSize(); ++c)
        for (SpMat::InnerIterator it(A, c); it; ++it)
          if (it.row() >= c) lower.emplace_back(state_offset(i + 1) + static_cast<int>(it.row()), state_offset(i + 1) + c, 1.0);
      for (const auto& [j, w] : step_controls_[i]) {
        for (int c = 0; c < nc; ++c)
          for (int r : anchor_rows_) lower.emplace_back(control_offset(j) + c, state_offset(i + 1) + r, 1.0);
        for (const auto& jb : step_controls_[i])
          for (int c = 0; c < nc; ++c)
            for (int r = 0; r < nc; ++r)
              if (control_offset(j) + r >= control_offset(jb.first) + c)
                lower.emplace_back(control_offset(j) + r, control_offset(jb.first) + c, 1.0);
      }
    }
  }
  hessian_slots_.resize(num_variables(), num_variables());
  hessian_slots_.setFromTriplets(lower.begin(), lower.end(), [](double a, double) { return a; });
  hessian_slots_.makeCompressed();
  double* slot = hessian_slots_.valuePtr();
  for (int c = 0; c < hessian_slots_.outerSize(); ++c)
    for (SpMat::InnerIterator it(hessian_slots_, c); it; ++it) {
      *slot++ = static_cast<double>(hessian_.size() + 1);
      hessian_.push_back({static_cast<int>(it.row()), c});
    }
}

int CollocationProblem::hessian_slot(int row, int col) const {
  const int* first = hessian_slots_.innerIndexPtr() + hessian_slots_.outerIndexPtr()[col];
  const int* last = hessian_slots_.innerIndexPtr() + hessian_slots_.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(first, last, row);
  if (it == last || *it != row) return -1;
  return static_cast<int>(hessian_slots_.valuePtr()[it - hessian_slots_.innerIndexPtr()]) - 1;
}

CollocationData::CollocationData(const CollocationProblem& cp)
    : states(cp.num_steps() + 1, cp.problem().initial_history[0]),
      controls(MatX::Zero(cp.num_steps(), cp.num_controls())),
      knots(MatX::Zero(cp.spline_map() ? cp.num_control_rows() : 0, cp.num_controls())),
      anchors(cp.num_steps()),
      dg_dx(cp.problem().model->pattern().hessian_structure()),
      curvature(cp.problem().model->pattern().hessian_structure()),
      residual(VecX::Zero(cp.num_dofs())),
      points(*cp.problem().points),
      control(*cp.problem().model, *cp.problem().points) {}

VecX collocation_variables(const CollocationProblem& cp, const std::vector<VecX>& states, const MatX& U) {
  FLING_CHECK(static_cast<int>(states.size()) == cp.num_steps() + 1, "", "states", std::to_string(states.size()),
              "expected x_0 … x_n");
  FLING_CHECK(U.rows() == cp.num_control_rows() && U.cols() == cp.num_controls(), "", cp.spline_map() ? "knots" : "controls",
              std::to_string(U.rows()) + "x" + std::to_string(U.cols()), cp.spline_map() ? "expected m × n_c" : "expected n × n_c");
  VecX z(cp.num_variables());
  for (int k = 1; k <= cp.num_steps(); ++k) z.segment(cp.state_offset(k), cp.num_dofs()) = states[k];
  for (int i = 0; i < cp.num_control_rows(); ++i) z.segment(cp.control_offset(i), cp.num_controls()) = U.row(i).transpose();
  return z;
}

void decode_variables(const CollocationProblem& cp, const Eigen::Ref<const VecX>& z, CollocationData& data) {
  for (int k = 1; k <= cp.num_steps(); ++k) data.states[k] = z.segment(cp.state_offset(k), cp.num_dofs());
  if (const SplineSamples* map = cp.spline_map()) {
    for (int j = 0; j < cp.num_control_rows(); ++j)
      data.knots.row(j) = z.segment(cp.control_offset(j), cp.num_controls()).transpose();
    data.controls = sample(*map, *cp.problem().spline, data.knots);
  }
  for (int i = 0; i < cp.num_steps(); ++i) {
    if (!cp.spline_map()) data.controls.row(i) = z.segment(cp.control_offset(i), cp.num_controls()).transpose();
    robot_points_forward(*cp.problem().points, data.controls.row(i).transpose(), data.points);
    data.anchors[i] = data.points.a;
  }
}

TrajectoryRef collocation_trajectory(const CollocationProblem& cp, const CollocationData& data) {
  const Problem& p = cp.problem();
  TrajectoryRef t;
  t.states = &data.states;
  t.state_before_start = p.initial_history.size() > 1 ? &p.initial_history[1] : &p.initial_history[0];
  t.controls = &data.controls;
  t.initial_controls = &p.initial_controls;
  t.control_before_start = &p.control_before_start;
  t.time_step = p.time_step();
  return t;
}

double collocation_objective(const CollocationProblem& cp, const CollocationData& data) {
  const double per_step = objective_value(cp.problem(), collocation_trajectory(cp, data));
  return cp.spline_map() ? per_step + spline_terms_value(cp.problem(), data.knots) : per_step;
}

bool constraint_values(const CollocationProblem& cp, CollocationData& data, Eigen::Ref<VecX> g) {
  const Problem& p = cp.problem();
  const int nx = cp.num_dofs(), k = p.model->scheme().history_size();
  std::vector<const VecX*> states(static_cast<size_t>(k) + 1);
  for (int i = 0; i < cp.num_steps(); ++i) {
    for (int l = 0; l <= k; ++l) states[static_cast<size_t>(l)] = &lagged_state(p, data, i, l);
    p.model->residual(states, data.anchors[i], data.residual);
    g.segment(static_cast<Eigen::Index>(i) * nx, nx) = data.residual;
  }
  return g.allFinite();
}

void jacobian_values(const CollocationProblem& cp, CollocationData& data, Eigen::Ref<VecX> values) {
  const Problem& p = cp.problem();
  const StepModel& model = *p.model;
  const int nx = cp.num_dofs(), nc = cp.num_controls();
  const Eigen::Index nnz = data.dg_dx.nonZeros();
  Eigen::Index v = 0;
  for (int i = 0; i < cp.num_steps(); ++i) {
    // ∂g_i/∂x_{i+1}: the exact matrix (never projected: these are the true constraints).
    const VecX* step_states[] = {&data.states[i + 1]};  // Ipopt refuses strain-rate damping: no lags needed
    model.step_jacobian(step_states, data.anchors[i], data.dg_dx, data.scratch);
    values.segment(v, nnz) = Eigen::Map<const VecX>(data.dg_dx.valuePtr(), nnz);
    v += nnz;
    for (int l = 1; l <= model.scheme().history_size() && i >= l; ++l) {
      if (model.viscous_weight(l) != 0.0) {
        model.lag_block(l, data.dg_dx);
        values.segment(v, nnz) = Eigen::Map<const VecX>(data.dg_dx.valuePtr(), nnz);
        v += nnz;
      } else {
        values.segment(v, nx) = model.lag_mass(l);
        v += nx;
      }
    }
    // ∂g_i/∂u_i = ∂(∇ₓW)/∂a · ∂a/∂u.
    robot_points_forward(*p.points, data.controls.row(i).transpose(), data.points);
    robot_points_jacobian(*p.points, data.points);
    control_jacobian(model, data.states[i + 1], data.points, data.control);
    for (const auto& [j, w] : cp.step_controls(i))  // ∂g_i/∂u_i (B_i ⊗ I) with a spline
      for (int r : cp.anchor_rows())
        for (int c = 0; c < nc; ++c) values[v++] = cp.spline_map() ? w * data.control.dg_du(r, c) : data.control.dg_du(r, c);
  }
  assert(v == values.size());
}

void objective_gradient(const CollocationProblem& cp, const CollocationData& data, Eigen::Ref<VecX> gradient) {
  const ObjectiveDerivatives d = objective_derivatives(cp.problem(), collocation_trajectory(cp, data), false);
  const Eigen::Index nX = d.dO_dX.size();
  gradient.head(nX) = d.dO_dX;
  if (const SplineSamples* map = cp.spline_map())
    gradient.tail(cp.num_variables() - nX) = knot_gradient(cp.problem(), *map, data.knots, d.dO_dU);
  else
    gradient.tail(d.dO_dU.size()) = d.dO_dU;
}

bool gauss_newton_hessian_values(const CollocationProblem& cp, const CollocationData& data, double objective_factor,
                                 Eigen::Ref<VecX> values) {
  const ObjectiveDerivatives d = objective_derivatives(cp.problem(), collocation_trajectory(cp, data), true);
  const int nX = static_cast<int>(d.dO_dX.size());
  values.setZero();
  bool inside = true;
  auto add = [&](int row, int col, double value) {
    const int slot = cp.hessian_slot(row, col);
    if (slot < 0) {
      inside = inside && value == 0.0;
      return;
    }
    values[slot] += objective_factor * value;
  };
  for (int c = 0; c < d.d2O_dX2.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dX2, c); it; ++it)
      if (it.row() >= c) add(static_cast<int>(it.row()), c, it.value());
  const SplineSamples* map = cp.spline_map();
  const int nc = cp.num_controls();
  for (int c = 0; c < d.d2O_dXdU.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dXdU, c); it; ++it) {
      if (!map) {
        add(nX + c, static_cast<int>(it.row()), it.value());
        continue;
      }
      for (const auto& [j, w] : cp.step_controls(c / nc)) add(cp.control_offset(j) + c % nc, static_cast<int>(it.row()), w * it.value());
    }
  // U–U: the per-step block, or in the knots (B⊗I)ᵀ ∂²O/∂U² (B⊗I) + the spline terms' Hessian.
  MatX knot_block;
  if (map) {
    const SpMat J = flattened_jacobian(*map);
    const SpMat UUJ = d.d2O_dU2 * J;
    knot_block = MatX(SpMat(J.transpose() * UUJ));
    add_spline_terms_hessian(cp.problem(), data.knots, knot_block);
  }
  const auto UU = [&](Eigen::Index r, Eigen::Index c) { return map ? knot_block(r, c) : d.d2O_dU2.coeff(r, c); };
  const std::vector<SparseEntry>& pattern = cp.hessian_pattern();
  for (size_t s = 0; s < pattern.size(); ++s)
    if (pattern[s].row >= nX && pattern[s].col >= nX)
      values[static_cast<Eigen::Index>(s)] += objective_factor * UU(pattern[s].row - nX, pattern[s].col - nX);
  // A spline term's entry outside the band of the pattern would be lost: check (the band holds any term
  // that reads one support at a time).
  if (map)
    for (Eigen::Index c = 0; c < knot_block.cols(); ++c)
      for (Eigen::Index r = c; r < knot_block.rows(); ++r)
        if (knot_block(r, c) != 0.0 && cp.hessian_slot(nX + static_cast<int>(r), nX + static_cast<int>(c)) < 0) inside = false;
  return inside;
}

bool lagrangian_hessian_values(const CollocationProblem& cp, CollocationData& data, double objective_factor,
                               const Eigen::Ref<const VecX>& lambda, Eigen::Ref<VecX> values) {
  assert(cp.hessian() == CollocationHessian::exact);
  bool inside = gauss_newton_hessian_values(cp, data, objective_factor, values);
  const Problem& p = cp.problem();
  const StepModel& model = *p.model;
  const int nx = cp.num_dofs(), nc = cp.num_controls();
  auto add = [&](int row, int col, double value) {
    const int slot = cp.hessian_slot(row, col);
    if (slot < 0) {
      inside = inside && value == 0.0;
      return;
    }
    values[slot] += value;
  };
  VecX lambda_i(nx);
  for (int i = 0; i < cp.num_steps(); ++i) {
    lambda_i = lambda.segment(static_cast<Eigen::Index>(i) * nx, nx);
    const VecX& x = data.states[i + 1];
    const int xo = cp.state_offset(i + 1), uo = cp.control_offset(i);
    // λ_iᵀg_i is nonlinear only in x_{i+1} and u_i (the inertia is linear): T_i, d2g_xu, d2g_uu.
    assemble_hessian_directional(model.system(), model.pattern(), x, data.anchors[i], lambda_i, data.curvature, data.scratch);
    for (int c = 0; c < data.curvature.outerSize(); ++c)
      for (SpMat::InnerIterator it(data.curvature, c); it; ++it)
        if (it.row() >= c) add(xo + static_cast<int>(it.row()), xo + c, it.value());
    robot_points_forward(*p.points, data.controls.row(i).transpose(), data.points);
    robot_points_jacobian(*p.points, data.points);
    control_jacobian(model, x, data.points, data.control);
    control_second_derivatives(model, *p.points, x, lambda_i, data.points, data.control);
    if (!cp.spline_map()) {
      for (int c = 0; c < nc; ++c) {
        for (int r = 0; r < nx; ++r)
          if (data.control.d2g_xu(r, c) != 0.0) add(uo + c, xo + r, data.control.d2g_xu(r, c));
        for (int r = c; r < nc; ++r) add(uo + r, uo + c, data.control.d2g_uu(r, c));
      }
      continue;
    }
    // In the knots: u_i = Σ_j w_j K_j, so (B_i⊗I)ᵀ D^{xu}ᵀ and (B_i⊗I)ᵀ D^{uu} (B_i⊗I), lower triangle.
    for (const auto& [ja, wa] : cp.step_controls(i)) {
      const int ka = cp.control_offset(ja);
      for (int c = 0; c < nc; ++c)
        for (int r = 0; r < nx; ++r)
          if (data.control.d2g_xu(r, c) != 0.0) add(ka + c, xo + r, wa * data.control.d2g_xu(r, c));
      for (const auto& [jb, wb] : cp.step_controls(i)) {
        const int kb = cp.control_offset(jb);
        for (int c = 0; c < nc; ++c)
          for (int r = 0; r < nc; ++r)
            if (ka + r >= kb + c) add(ka + r, kb + c, wa * wb * data.control.d2g_uu(r, c));
      }
    }
  }
  return inside;
}

ConstraintViolation constraint_violation(const VecX& g) {
  return {g.size() ? g.lpNorm<Eigen::Infinity>() : 0.0, g.norm()};
}

}  // namespace fling
