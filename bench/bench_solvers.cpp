// SPDX-License-Identifier: MIT
// One Newton iteration's derivative work at the whip scene's size (68-node rod, 40 BDF2 steps, 7 controls):
// the linearization, the adjoint gradient, S (whole, and only the rows Gauss–Newton needs), the
// Gauss–Newton Hessian (Eq. 11) and the tensor terms of Eq. 10; and one iLQR backward pass's ingredients.
#include <benchmark/benchmark.h>

#include <string>

#include "fling/opt/full_newton_hessian.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {
namespace {

struct WhipFixture {
  Scene scene = load_scene(std::string(FLING_SOURCE_DIR) + "/scenes/whip_1.json");
  Objective objective = scene_objective(scene);
  Problem problem = build_problem(scene, objective);
  MatX U;
  Trajectory traj;
  ObjectiveDerivatives d;
  TrajectoryLinearization lin;
  std::vector<VecX> lambdas;
  MatX S;
  WhipFixture() {
    bool held = false;
    U = scene_controls(scene, "", held);
    traj = simulate(problem, U, true);
    d = objective_derivatives(problem, trajectory_ref(problem, traj, U), true);
    lin = linearize(problem, traj, U);
    adjoint_gradient(problem, traj, lin, d.dO_dX, d.dO_dU, &lambdas);
    S = sensitivity_matrix(problem, traj, lin);
  }
};

WhipFixture& whip() {
  static WhipFixture f;
  return f;
}

void sizes(benchmark::State& state) {
  state.counters["nodes"] = whip().problem.model->system().num_nodes();
  state.counters["n_t"] = whip().problem.num_steps;
  state.counters["n_c"] = whip().problem.num_controls();
}

void Rollout(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(simulate(whip().problem, whip().U, true));
  sizes(state);
}
void Linearize(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(linearize(whip().problem, whip().traj, whip().U));
  sizes(state);
}
void AdjointGradient(benchmark::State& state) {
  WhipFixture& f = whip();
  for (auto _ : state) benchmark::DoNotOptimize(adjoint_gradient(f.problem, f.traj, f.lin, f.d.dO_dX, f.d.dO_dU));
  sizes(state);
}
void SensitivityMatrix(benchmark::State& state) {
  WhipFixture& f = whip();
  for (auto _ : state) benchmark::DoNotOptimize(sensitivity_matrix(f.problem, f.traj, f.lin));
  sizes(state);
}
void GaussNewtonFromFullS(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(gauss_newton_hessian(whip().S, whip().d));
  sizes(state);
}
void GaussNewtonFromRowsOfS(benchmark::State& state) {
  WhipFixture& f = whip();
  for (auto _ : state) {
    const std::vector<int> rows = hessian_state_rows(f.d);
    benchmark::DoNotOptimize(gauss_newton_hessian(sensitivity_rows(f.problem, f.traj, f.lin, rows), rows, f.d));
  }
  sizes(state);
}
void TensorTerms(benchmark::State& state) {
  WhipFixture& f = whip();
  for (auto _ : state) benchmark::DoNotOptimize(adjoint_tensor_terms(f.problem, f.traj, f.U, f.S, f.lambdas));
  sizes(state);
}

BENCHMARK(Rollout)->Unit(benchmark::kMillisecond);
BENCHMARK(Linearize)->Unit(benchmark::kMillisecond);
BENCHMARK(AdjointGradient)->Unit(benchmark::kMillisecond);
BENCHMARK(SensitivityMatrix)->Unit(benchmark::kMillisecond);
BENCHMARK(GaussNewtonFromFullS)->Unit(benchmark::kMillisecond);
BENCHMARK(GaussNewtonFromRowsOfS)->Unit(benchmark::kMillisecond);
BENCHMARK(TensorTerms)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fling

BENCHMARK_MAIN();
