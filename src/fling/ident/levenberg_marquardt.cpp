// SPDX-License-Identifier: MIT
#include "fling/ident/levenberg_marquardt.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "fling/core/error.hpp"

namespace fling {

void LmOptions::validate() const {
  FLING_CHECK(max_iterations >= 0, "", "max_iterations", std::to_string(max_iterations), "must be >= 0");
  FLING_CHECK(initial_lambda >= 0, "", "initial_lambda", std::to_string(initial_lambda), "must be >= 0");
}

LmResult levenberg_marquardt(const std::function<bool(const VecX&, VecX&, MatX&)>& f, const VecX& phi0,
                             const VecX& lower, const VecX& upper, const LmOptions& options,
                             const std::function<void(const LmIteration&, const VecX&)>& on_iteration) {
  options.validate();
  LmResult out;
  out.phi = phi0.cwiseMax(lower).cwiseMin(upper);
  ++out.evaluations;
  if (!f(out.phi, out.r, out.J)) {
    out.status = "failed_start";
    return out;
  }
  out.cost = 0.5 * out.r.squaredNorm();
  double lambda = -1.0, nu = 2.0;
  VecX trial_r;
  MatX trial_J;
  out.status = "max_iterations";
  for (int it = 1; it <= options.max_iterations; ++it) {
    const MatX H = out.J.transpose() * out.J;
    const VecX g = out.J.transpose() * out.r;
    const VecX scale = H.diagonal().cwiseMax(1e-300);
    const double column_scale = std::sqrt(scale.maxCoeff());
    if (g.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance * std::sqrt(std::max(2 * out.cost, 1e-300)) * column_scale) {
      out.status = "converged";
      break;
    }
    if (lambda < 0) lambda = options.initial_lambda;
    LmIteration log{it, out.cost, lambda, 0.0, 0};
    bool accepted = false;
    for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
      MatX A = H;
      A.diagonal() += lambda * scale;
      const VecX delta_free = A.ldlt().solve(-g);
      const VecX trial = (out.phi + delta_free).cwiseMax(lower).cwiseMin(upper);
      const VecX delta = trial - out.phi;
      ++log.evaluations;
      ++out.evaluations;
      const bool ok = f(trial, trial_r, trial_J);
      const double trial_cost = ok ? 0.5 * trial_r.squaredNorm() : INFINITY;
      const double predicted = -(g.dot(delta) + 0.5 * delta.dot(H * delta));
      if (ok && std::isfinite(trial_cost) && trial_cost < out.cost) {
        const double gain = predicted > 0 ? (out.cost - trial_cost) / predicted : 0.0;
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
        nu = 2.0;
        const double decrease = out.cost - trial_cost;
        const double previous = out.cost;
        out.phi = trial;
        out.r.swap(trial_r);
        out.J.swap(trial_J);
        out.cost = trial_cost;
        log.step = delta.lpNorm<Eigen::Infinity>();
        accepted = true;
        if (log.step <= options.step_tolerance || decrease <= options.cost_tolerance * previous) out.status = "converged";
      } else {
        lambda *= nu;
        nu *= 2.0;
        if (delta.lpNorm<Eigen::Infinity>() <= options.step_tolerance) break;  // nothing left to try
      }
    }
    log.cost = out.cost;
    log.lambda = lambda;
    out.iterations = it;
    out.log.push_back(log);
    if (on_iteration) on_iteration(log, out.phi);
    if (!accepted) {
      out.status = out.status == "converged" ? out.status : "no_progress";
      // At a zero-residual or round-off-limited minimum no trial decreases C: that is convergence.
      if (out.cost <= 1e-28 || g.lpNorm<Eigen::Infinity>() <= 1e-8 * std::sqrt(2 * out.cost) * column_scale)
        out.status = "converged";
      break;
    }
    if (out.status == "converged") break;
  }
  return out;
}

}  // namespace fling
