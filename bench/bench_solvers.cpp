// SPDX-License-Identifier: MIT
// One Newton iteration's derivative work on the whip scene (40 BDF2 steps, 7 controls) with its rod meshed
// at 2×2×17 = 68 nodes (the scene's), 5×5×41 = 1025 and 10×10×101 = 10100 (the argument is the node count
// along the rod): the rollout, the linearization, the adjoint gradient, S (whole, and only the rows
// Gauss–Newton needs), the Gauss–Newton Hessian (Eq. 11) and the tensor terms of Eq. 10; and one iLQR and
// one DDP iteration's parts (f_z, f_u of every stage; the backward pass), 68 nodes only: the dense blocks of
// the augmented state (#z ≈ 3·#x) make the backward pass O(n_t·#z·#x²), hours at 1k nodes.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/full_newton_hessian.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {
namespace {

/// whip_1 with `along` nodes along the rod and a square cross-section of about the rod's aspect ratio.
Scene whip_scene(int along) {
  SceneSpec spec = read_scene(std::string(FLING_SOURCE_DIR) + "/scenes/whip_1.json");
  const int across = along <= 17 ? 2 : (along <= 41 ? 5 : 10);
  spec.object.box->nodes = {across, across, along};
  return build_scene(spec);
}

struct WhipFixture {
  explicit WhipFixture(int along) : scene(whip_scene(along)) { prepare(); }
  Scene scene;
  Objective objective = scene_objective(scene);
  Problem problem = build_problem(scene, objective);
  MatX U;
  Trajectory traj;
  ObjectiveDerivatives d;
  TrajectoryLinearization lin;
  std::vector<VecX> lambdas;
  MatX S;
  void prepare() {
    bool held = false;
    U = scene_controls(scene, "", held);
    traj = simulate(problem, U, true);
    d = objective_derivatives(problem, trajectory_ref(problem, traj, U), true);
    lin = linearize(problem, traj, U);
    adjoint_gradient(problem, traj, lin, d.dO_dX, d.dO_dU, &lambdas);
    S = sensitivity_matrix(problem, traj, lin);
  }
};

/// One fixture per mesh, built on first use and kept (the 10k one takes a while).
WhipFixture& whip(int along) {
  static std::map<int, std::unique_ptr<WhipFixture>> fixtures;
  auto& f = fixtures[along];
  if (!f) f = std::make_unique<WhipFixture>(along);
  return *f;
}

void sizes(benchmark::State& state, const WhipFixture& f) {
  state.counters["nodes"] = f.problem.model->system().num_nodes();
  state.counters["n_s"] = f.problem.num_dofs();
  state.counters["n_t"] = f.problem.num_steps;
  state.counters["n_c"] = f.problem.num_controls();
}

void Rollout(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(f.problem, f.U, true));
  sizes(state, f);
}
void Linearize(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(linearize(f.problem, f.traj, f.U));
  sizes(state, f);
}
void AdjointGradient(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(adjoint_gradient(f.problem, f.traj, f.lin, f.d.dO_dX, f.d.dO_dU));
  sizes(state, f);
}
void SensitivityMatrix(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(sensitivity_matrix(f.problem, f.traj, f.lin));
  sizes(state, f);
}
void GaussNewtonFromFullS(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(gauss_newton_hessian(f.S, f.d));
  sizes(state, f);
}
void GaussNewtonFromRowsOfS(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const std::vector<int> rows = hessian_state_rows(f.d);
    benchmark::DoNotOptimize(gauss_newton_hessian(sensitivity_rows(f.problem, f.traj, f.lin, rows), rows, f.d));
  }
  sizes(state, f);
}
void GaussNewtonFromCurvatureRange(benchmark::State& state) {  // what Newton does (the tip's means: rank 6)
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const ObjectiveCurvature c = objective_curvature(f.d);
    benchmark::DoNotOptimize(gauss_newton_hessian(sensitivity_combinations(f.problem, f.traj, f.lin, c.rows, c.basis), c, f.d));
  }
  sizes(state, f);
}
void TensorTerms(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(adjoint_tensor_terms(f.problem, f.traj, f.U, f.S, f.lambdas));
  sizes(state, f);
}

/// One iLQR (range(1) = 0) or DDP (1) iteration from the scene's start, timed by its own log: manual time is
/// the backward pass (Eqs. 19, 22; DDP takes the tensor terms once steps are full, hence its second
/// iteration is timed), wall seconds as the solver logs them (retries with a larger λ included), with f_z,
/// f_u (Eq. 30) and the line-search rollouts as counters.
void StagewiseIteration(benchmark::State& state) {
  WhipFixture& f = whip(static_cast<int>(state.range(0)));
  IlqrOptions o;
  o.second_order = state.range(1) == 1;
  o.max_iterations = o.second_order ? 2 : 1;
  double transition = 0, rollout = 0, passes = 0;
  for (auto _ : state) {
    const SolveResult r = solve_ilqr(f.problem, f.U, o);
    const IterationLog& last = r.log.back();
    state.SetIterationTime(last.solve_seconds);
    // The linearization a backward pass uses is made (and logged) after the previous iteration's step.
    transition += r.log[r.log.size() - 2].transition_seconds;
    rollout += last.rollout_seconds;
    passes += 1;
  }
  state.counters["transition_s"] = transition / passes;
  state.counters["rollout_s"] = rollout / passes;
  sizes(state, f);
}

// Arg: nodes along the rod (17: 68 nodes, 41: 1025, 101: 10100; run.sh runs 101 only with --full).
/// The pendulum scenes (pendulum_hit_<hits>.json: a point mass, 7 joints, a control per step): a plain
/// rollout of the solved plan against the dense Cholesky factorization of Newton's (n_t·n_c)² Hessian there,
/// which every Newton direction needs: the floor of a Newton iteration in rollouts on these scenes
/// (docs/benchmarks.md).
struct PendulumFixture {
  explicit PendulumFixture(int hits)
      : scene(build_scene(read_scene(std::string(FLING_SOURCE_DIR) + "/scenes/pendulum_hit_" + std::to_string(hits) + ".json"))) {
    bool held = false;
    U = solve_newton(problem, scene_controls(scene, "", held)).controls;  // the plan: a swing, not the rest
    Trajectory traj = simulate(problem, U, true);
    const ObjectiveDerivatives d = objective_derivatives(problem, trajectory_ref(problem, traj, U), true);
    const TrajectoryLinearization lin = linearize(problem, traj, U);
    const std::vector<int> rows = hessian_state_rows(d);
    H = gauss_newton_hessian(sensitivity_rows(problem, traj, lin, rows), rows, d);
    H.diagonal().array() += 1e-6 * H.diagonal().cwiseAbs().mean();  // Newton's smallest λ
  }
  Scene scene;
  Objective objective = scene_objective(scene);
  Problem problem = build_problem(scene, objective);
  MatX U, H;
};

PendulumFixture& pendulum(int hits) {
  static std::map<int, std::unique_ptr<PendulumFixture>> fixtures;
  auto& f = fixtures[hits];
  if (!f) f = std::make_unique<PendulumFixture>(hits);
  return *f;
}

void PendulumRollout(benchmark::State& state) {
  PendulumFixture& f = pendulum(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(f.problem, f.U, false));
  state.counters["n_t"] = f.problem.num_steps;
}
void PendulumNewtonDirection(benchmark::State& state) {
  PendulumFixture& f = pendulum(static_cast<int>(state.range(0)));
  const VecX g = VecX::Ones(f.H.rows());
  for (auto _ : state) {
    const Eigen::LLT<MatX> llt(f.H);
    benchmark::DoNotOptimize(VecX(llt.solve(g)));
  }
  state.counters["n_u"] = static_cast<double>(f.H.rows());
}

// Process CPU time (every OpenMP thread), as the sweep reports.
#define FLING_WHIP_SIZES \
  ArgName("along")->Arg(17)->Arg(41)->Arg(101)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond)
BENCHMARK(Rollout)->FLING_WHIP_SIZES;
BENCHMARK(Linearize)->FLING_WHIP_SIZES;
BENCHMARK(AdjointGradient)->FLING_WHIP_SIZES;
BENCHMARK(SensitivityMatrix)->FLING_WHIP_SIZES;
BENCHMARK(GaussNewtonFromFullS)->FLING_WHIP_SIZES;
BENCHMARK(GaussNewtonFromRowsOfS)->FLING_WHIP_SIZES;
BENCHMARK(GaussNewtonFromCurvatureRange)->FLING_WHIP_SIZES;
BENCHMARK(TensorTerms)->FLING_WHIP_SIZES;
BENCHMARK(PendulumRollout)->ArgName("hits")->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(PendulumNewtonDirection)->ArgName("hits")->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(StagewiseIteration)->ArgNames({"along", "ddp"})->Args({17, 0})->Args({17, 1})->UseManualTime()
    ->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fling

BENCHMARK_MAIN();
