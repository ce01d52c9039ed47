// SPDX-License-Identifier: MIT
#include "fling/opt/robust/robust_problem.hpp"

#include <cmath>

#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/objective_derivatives.hpp"

namespace fling {

RobustEvaluation robust_evaluate(const RobustProblem& p, const MatX& U, bool keep_step_data) {
  const int V = static_cast<int>(p.variants.size());
  RobustEvaluation e;
  e.trajectories.resize(V);
  e.task_values = VecX::Zero(V);
  std::vector<char> ok(V, 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (int v = 0; v < V; ++v) {
    e.trajectories[v] = simulate(p.variants[v], U, keep_step_data);
    ok[v] = e.trajectories[v].ok();
    if (ok[v]) e.task_values[v] = objective_value(p.variants[v], trajectory_ref(p.variants[v], e.trajectories[v], U));
  }
  for (int v = 0; v < V; ++v)
    if (!ok[v]) {
      e.failed_variant = v;
      return e;
    }
  e.ok = true;
  if (!p.control_terms.terms.empty())
    e.controls_value = objective_value(p.control_terms, trajectory_ref(p.control_terms, e.trajectories[0], U));
  double aggregate = 0;
  if (p.aggregate == RobustAggregate::mean) {
    e.weights = VecX::Constant(V, 1.0 / V);
    aggregate = e.task_values.mean();
  } else {
    const double beta = p.sharpness, top = e.task_values.maxCoeff();
    const VecX w = (beta * (e.task_values.array() - top)).exp().matrix();  // shifted: no overflow
    e.weights = w / w.sum();
    aggregate = top + std::log(w.sum() / V) / beta;
  }
  e.objective = aggregate + e.controls_value;
  return e;
}

bool keep_step_data(const RobustProblem& p, const MatX& U, RobustEvaluation& e) {
  const int V = static_cast<int>(p.variants.size());
  std::vector<char> ok(V, 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (int v = 0; v < V; ++v) ok[v] = keep_step_data(p.variants[v], U, e.trajectories[v]);
  for (int v = 0; v < V; ++v)
    if (!ok[v]) {
      e.ok = false;
      e.failed_variant = v;
      return false;
    }
  return true;
}

RobustDerivatives robust_derivatives(const RobustProblem& p, RobustEvaluation& e, const MatX& U, bool hessian) {
  const int V = static_cast<int>(p.variants.size());
  const Eigen::Index m = static_cast<Eigen::Index>(p.num_steps()) * p.num_controls();
  std::vector<VecX> g(V);
  std::vector<MatX> H(V);
#pragma omp parallel for schedule(dynamic, 1)
  for (int v = 0; v < V; ++v) {
    const Problem& q = p.variants[v];
    Trajectory& traj = e.trajectories[v];
    const ObjectiveDerivatives d = objective_derivatives(q, trajectory_ref(q, traj, U), hessian);
    const TrajectoryLinearization lin = linearize(q, traj, U);
    g[v] = adjoint_gradient(q, traj, lin, d.dO_dX, d.dO_dU);
    if (hessian) {
      const std::vector<int> rows = hessian_state_rows(d);
      H[v] = gauss_newton_hessian(sensitivity_rows(q, traj, lin, rows), rows, d);
    }
  }
  RobustDerivatives out;
  out.gradient = VecX::Zero(m);
  if (hessian) out.hessian = MatX::Zero(m, m);
  for (int v = 0; v < V; ++v) {
    out.gradient += e.weights[v] * g[v];
    if (hessian) out.hessian += e.weights[v] * H[v];
  }
  if (hessian && p.aggregate == RobustAggregate::smooth_max)
    for (int v = 0; v < V; ++v) {
      const VecX dv = g[v] - out.gradient;  // Σ w (g − ḡ)(g − ḡ)ᵀ = Σ w g gᵀ − ḡ ḡᵀ
      out.hessian.noalias() += p.sharpness * e.weights[v] * dv * dv.transpose();
    }
  if (!p.control_terms.terms.empty()) {
    const ObjectiveDerivatives d =
        objective_derivatives(p.control_terms, trajectory_ref(p.control_terms, e.trajectories[0], U), hessian);
    out.gradient += d.dO_dU;
    if (hessian) out.hessian += d.d2O_dU2;
  }
  return out;
}

}  // namespace fling
