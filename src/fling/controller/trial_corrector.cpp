// SPDX-License-Identifier: MIT
#include "fling/controller/trial_corrector.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "fling/core/error.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/objective_derivatives.hpp"

namespace fling {
namespace {

/// The model at one plan: its rollout (kept for the derivatives), O, the task residuals and R = O − ½‖r‖².
struct ModelPoint {
  Trajectory traj;
  bool ok = false;
  double objective = 0;
  VecX residual;
  double others() const { return objective - 0.5 * residual.squaredNorm(); }
};

ModelPoint model_at(const Problem& problem, const std::vector<TaskObservation>& observations, const MatX& U) {
  ModelPoint m;
  m.traj = simulate(problem, U, true);
  m.ok = m.traj.ok();
  if (!m.ok) return m;
  m.objective = objective_value(problem, trajectory_ref(problem, m.traj, U));
  m.residual = task_residuals(observations, m.traj.states, 1, problem.time_step());
  return m;
}

/// The Levenberg–Marquardt system of Φ at the model point: gradient and Gauss–Newton Hessian of
/// O(U) + Jᵀ(e − r) (the model's residuals replaced by the measured ones), and J.
struct CorrectionSystem {
  VecX gradient;
  MatX hessian;
  MatX J;
};

CorrectionSystem correction_system(const Problem& problem, const std::vector<TaskObservation>& observations,
                                   ModelPoint& m, const MatX& U, const VecX& measured) {
  const ObjectiveDerivatives d = objective_derivatives(problem, trajectory_ref(problem, m.traj, U), true);
  const TrajectoryLinearization lin = linearize(problem, m.traj, U);
  CorrectionSystem s;
  s.gradient = adjoint_gradient(problem, m.traj, lin, d.dO_dX, d.dO_dU);
  const std::vector<int> rows = hessian_state_rows(d);
  const MatX S_rows = sensitivity_rows(problem, m.traj, lin, rows);
  s.hessian = gauss_newton_hessian(S_rows, rows, d);
  s.J = task_residual_jacobian(observations, problem, m.traj, lin);
  s.gradient += s.J.transpose() * (measured - m.residual);
  return s;
}

double max_position_miss(const std::vector<TaskObservation>& observations, const std::vector<double>& miss) {
  double m = 0;
  for (size_t i = 0; i < observations.size(); ++i)
    if (observations[i].kind != "velocity") m = std::max(m, miss[i]);
  return m;
}

/// The step −(H + λ·scale·I)⁻¹ g, λ raised (log-bisected) until it fits within `radius` when one is set.
VecX lm_step(const CorrectionSystem& system, double& lambda, double radius) {
  const double scale = std::max(system.hessian.diagonal().cwiseAbs().mean(), 1e-12);
  const auto step = [&](double l) {
    MatX A = system.hessian;
    A.diagonal().array() += l * scale;
    return VecX(-Eigen::LDLT<MatX>(A).solve(system.gradient));
  };
  VecX delta = step(lambda);
  if (radius > 0 && delta.norm() > radius) {
    // ‖δ(λ)‖ falls as λ grows: bisect log λ for the largest step within the radius.
    double lo = lambda, hi = lambda;
    while (step(hi).norm() > radius && hi < 1e12 * lambda) hi *= 100;
    for (int it = 0; it < 40 && hi / lo > 1.01; ++it) {
      const double mid = std::sqrt(lo * hi);
      (step(mid).norm() > radius ? lo : hi) = mid;
    }
    lambda = hi;
    delta = step(lambda);
  }
  return delta;
}

}  // namespace

void CorrectSettings::validate() const {
  FLING_CHECK(trials >= 1, "", "trials", std::to_string(trials), "must be at least 1");
  FLING_CHECK(lambda > 0 && std::isfinite(lambda), "", "lambda", std::to_string(lambda), "must be a finite number > 0");
  FLING_CHECK(lambda_factor > 1 && std::isfinite(lambda_factor), "", "lambda_factor", std::to_string(lambda_factor), "must be > 1");
  FLING_CHECK(shrink > 0 && shrink < 1, "", "shrink", std::to_string(shrink), "must lie in (0, 1)");
  FLING_CHECK(tolerance >= 0 && std::isfinite(tolerance), "", "tolerance", std::to_string(tolerance), "must be >= 0 (m)");
  FLING_CHECK(lead >= 0 && std::isfinite(lead), "", "lead", std::to_string(lead), "must be a finite time >= 0 s");
  FLING_CHECK(rate >= 0 && std::isfinite(rate), "", "rate", std::to_string(rate), "must be a finite rate >= 0 Hz (0: the plan's steps)");
}

std::vector<double> observation_misses(const std::vector<TaskObservation>& observations, const VecX& residual) {
  std::vector<double> out;
  Eigen::Index at = 0;
  for (const TaskObservation& o : observations) {
    const VecX observed = o.reference + residual.segment(at, o.reference.size()) / std::sqrt(o.weight);
    out.push_back(observation_miss(o, observed));
    at += o.reference.size();
  }
  return out;
}

TrialCorrector::TrialCorrector(const Scene& scene, const CorrectSettings& settings)
    : scene_(scene), settings_(settings), objective_(scene_objective(scene)), problem_(build_problem(scene, objective_)) {
  settings_.validate();
  FLING_CHECK(!problem_.spline, scene.spec.file, "/solver/controls/spline", "",
              "correction works on per-step controls; this scene plans a spline");
  observations_ = task_observations(scene);
  FLING_CHECK(!observations_.empty(), scene.spec.file, "/objective", "",
              "nothing to correct: the objective has no target, velocity target or placement");
  limits_ = controlled_limits(*scene.robot);
}

CorrectorState TrialCorrector::start(const MatX& U0) const {
  FLING_CHECK(U0.rows() == problem_.num_steps && U0.cols() == problem_.num_controls(), scene_.spec.file, "plan",
              std::to_string(U0.rows()) + "x" + std::to_string(U0.cols()), "expected ", problem_.num_steps, " × ",
              problem_.num_controls(), " (steps × controlled joints)");
  CorrectorState state;
  state.next.controls = U0;
  state.lambda = settings_.lambda;
  return state;
}

void TrialCorrector::record(CorrectorState& state, const std::vector<VecX>& measured, const std::string& source) const {
  FLING_CHECK(!state.finished, source, "trial", std::to_string(state.trials.size()),
              "the correction is finished: no plan was sent for another trial");
  const size_t n_obs = observations_.size();
  FLING_CHECK(measured.empty() || measured.size() == n_obs, source, "observations", std::to_string(measured.size()),
              "expected ", n_obs, " measured observations (", observations_.front().name, ", …)");
  for (size_t i = 0; i < measured.size(); ++i) {
    FLING_CHECK(measured[i].size() == observations_[i].reference.size(), source, observations_[i].name,
                std::to_string(measured[i].size()) + " values", "expected ", observations_[i].reference.size());
    FLING_CHECK(measured[i].allFinite(), source, observations_[i].name, "", "a measured value is not a finite number");
  }
  TrialRecord t = std::move(state.next);
  state.next = TrialRecord{};
  t.measured = measured;
  ModelPoint m = model_at(problem_, observations_, t.controls);
  t.ok = !measured.empty() && m.ok;
  if (t.ok) {
    t.residual = measured_residuals(observations_, measured);
    t.measured_miss = observation_misses(observations_, t.residual);
    t.predicted_miss = observation_misses(observations_, m.residual);
    t.measured_objective = m.others() + 0.5 * t.residual.squaredNorm();
    t.max_position_miss = max_position_miss(observations_, t.measured_miss);
  }
  if (t.trial > 0) t.expected_miss = observation_misses(observations_, t.expected_residual);
  if (t.trial == 0) {
    FLING_CHECK(t.ok, source, "trial 0", "", measured.empty() ? "the open-loop throw failed: nothing to correct from"
                                                              : "the plan's model rollout fails");
    t.accepted = true;
  } else {
    t.accepted = t.ok && t.measured_objective < state.trials[static_cast<size_t>(state.best_trial)].measured_objective;
  }
  state.trials.push_back(std::move(t));
  const TrialRecord& last = state.trials.back();
  if (last.accepted) {
    if (last.trial > 0) state.lambda = std::max(state.lambda / settings_.lambda_factor, 1e-12);
    state.best_trial = last.trial;
    state.radius = 0;
  } else {
    state.radius = settings_.shrink * last.step_norm;
  }
  const TrialRecord& best = state.trials[static_cast<size_t>(state.best_trial)];
  state.finished = static_cast<int>(state.trials.size()) > settings_.trials ||
                   (settings_.tolerance > 0 && best.max_position_miss <= settings_.tolerance);
  if (state.finished) return;

  // The next plan: a step from the best plan, on the system there (the model point just computed when the
  // last trial was accepted, a new rollout of the best plan otherwise).
  ModelPoint at_best = last.accepted ? std::move(m) : model_at(problem_, observations_, best.controls);
  const CorrectionSystem system = correction_system(problem_, observations_, at_best, best.controls, best.residual);
  TrialRecord next;
  next.trial = static_cast<int>(state.trials.size());
  next.radius = state.radius;
  const VecX delta = lm_step(system, state.lambda, state.radius);
  next.lambda = state.lambda;
  next.step_norm = delta.norm();
  next.controls = best.controls;
  const int nc = problem_.num_controls();
  for (int i = 0; i < problem_.num_steps; ++i)
    for (int j = 0; j < nc; ++j)
      next.controls(i, j) = std::clamp(next.controls(i, j) + delta[i * nc + j], limits_.lower[j], limits_.upper[j]);
  next.expected_residual = best.residual + system.J * delta;
  state.next = std::move(next);
}

}  // namespace fling
