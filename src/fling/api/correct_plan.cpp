// SPDX-License-Identifier: MIT
#include "fling/api/correct_plan.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <ctime>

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

std::vector<double> misses(const std::vector<TaskObservation>& observations, const VecX& residual) {
  std::vector<double> out;
  Eigen::Index at = 0;
  for (const TaskObservation& o : observations) {
    const VecX observed = o.reference + residual.segment(at, o.reference.size()) / std::sqrt(o.weight);
    out.push_back(observation_miss(o, observed));
    at += o.reference.size();
  }
  return out;
}

double max_position_miss(const std::vector<TaskObservation>& observations, const std::vector<double>& miss) {
  double m = 0;
  for (size_t i = 0; i < observations.size(); ++i)
    if (observations[i].kind != "velocity") m = std::max(m, miss[i]);
  return m;
}

}  // namespace

void CorrectSettings::validate() const {
  FLING_CHECK(trials >= 1, "", "trials", std::to_string(trials), "must be at least 1");
  FLING_CHECK(lambda > 0 && std::isfinite(lambda), "", "lambda", std::to_string(lambda), "must be a finite number > 0");
  FLING_CHECK(lambda_factor > 1 && std::isfinite(lambda_factor), "", "lambda_factor", std::to_string(lambda_factor), "must be > 1");
  FLING_CHECK(shrink > 0 && shrink < 1, "", "shrink", std::to_string(shrink), "must lie in (0, 1)");
  FLING_CHECK(tolerance >= 0 && std::isfinite(tolerance), "", "tolerance", std::to_string(tolerance), "must be >= 0 (m)");
  FLING_CHECK(lead >= 0 && std::isfinite(lead), "", "lead", std::to_string(lead), "must be a finite time >= 0 s");
}

PlanCorrection correct_plan(const Scene& scene, const MatX& U0, const PlantSpec& plant_spec, const CorrectSettings& settings,
                            const std::function<void(const CorrectionTrial&)>& on_trial) {
  settings.validate();
  const std::clock_t cpu = std::clock();
  const Objective objective = scene_objective(scene);
  const Problem problem = build_problem(scene, objective);
  FLING_CHECK(!problem.spline, scene.spec.file, "/solver/controls/spline", "",
              "correction works on per-step controls; this scene plans a spline");
  FLING_CHECK(U0.rows() == problem.num_steps && U0.cols() == problem.num_controls(), scene.spec.file, "plan",
              std::to_string(U0.rows()) + "x" + std::to_string(U0.cols()), "expected ", problem.num_steps, " × ",
              problem.num_controls(), " (steps × controlled joints)");
  PlanCorrection c;
  c.observations = task_observations(scene);
  FLING_CHECK(!c.observations.empty(), scene.spec.file, "/objective", "",
              "nothing to correct: the objective has no target, velocity target or placement");
  c.plant = build_plant(scene, plant_spec);
  c.lead = settings.lead;
  const ControlLimits limits = controlled_limits(*scene.robot);
  const int n = problem.num_steps, nc = problem.num_controls();

  // One trial of plan U: the plant (measured), the model there (for Φ and the next step).
  const auto run_trial = [&](int k, const MatX& U, ModelPoint& m) {
    CorrectionTrial t;
    t.trial = k;
    t.controls = U;
    t.run = run_plant(c.plant, c.observations, scene, advanced(commanded_from_controls(scene, U), settings.lead), k);
    m = model_at(problem, c.observations, U);
    if (t.run.ok && m.ok) {
      t.measured_miss = misses(c.observations, t.run.residual);
      t.true_miss.clear();
      for (size_t i = 0; i < c.observations.size(); ++i)
        t.true_miss.push_back(observation_miss(c.observations[i], observe(c.observations[i], t.run.states, c.plant.spec.refine,
                                                                          scene.spec.time_step)));
      t.predicted_miss = misses(c.observations, m.residual);
      t.measured_objective = m.others() + 0.5 * t.run.residual.squaredNorm();
      t.max_position_miss = max_position_miss(c.observations, t.measured_miss);
    }
    return t;
  };

  ModelPoint current;
  c.trials.push_back(run_trial(0, U0, current));
  FLING_CHECK(c.trials[0].run.ok, plant_spec.file, "", "", "the plan fails on the plant: ", c.trials[0].run.failure);
  FLING_CHECK(current.ok, scene.spec.file, "", "", "the plan's model rollout fails");
  if (on_trial) on_trial(c.trials[0]);
  double lambda = settings.lambda;
  double radius = 0;  // the trust radius on ‖δU‖ after a rejected trial; 0: none
  CorrectionSystem system = correction_system(problem, c.observations, current, U0, c.trials[0].run.residual);
  for (int k = 1; k <= settings.trials; ++k) {
    const CorrectionTrial& best = c.trials[c.best_trial];
    if (settings.tolerance > 0 && best.max_position_miss <= settings.tolerance) break;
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
    MatX U = best.controls;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < nc; ++j)
        U(i, j) = std::clamp(U(i, j) + delta[i * nc + j], limits.lower[j], limits.upper[j]);
    ModelPoint m;
    CorrectionTrial t = run_trial(k, U, m);
    t.lambda = lambda;
    t.step_norm = delta.norm();
    t.radius = radius;
    t.expected_residual = best.run.residual + system.J * delta;
    t.expected_miss = misses(c.observations, t.expected_residual);
    t.accepted = t.run.ok && m.ok && t.measured_objective < best.measured_objective;
    if (t.accepted) {
      c.trials.push_back(std::move(t));
      c.best_trial = k;
      current = std::move(m);
      system = correction_system(problem, c.observations, current, U, c.trials.back().run.residual);
      lambda = std::max(lambda / settings.lambda_factor, 1e-12);
      radius = 0;
    } else {
      c.trials.push_back(std::move(t));
      radius = settings.shrink * c.trials.back().step_norm;
    }
    if (on_trial) on_trial(c.trials.back());
  }
  c.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  return c;
}

}  // namespace fling
