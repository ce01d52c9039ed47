// SPDX-License-Identifier: MIT
// Cost of implicit time stepping on the clamped bar (bar_fixture.hpp), per scheme (BDF1, BDF2), linear
// solver backend and mesh size: one step from a mid-motion state, and a 40-step rollout (h = 0.025 s,
// exact Hessian, default Newton options). Counters: Newton iterations per step, line-search halvings per
// step, wall milliseconds per step. The model (with its symbolic analysis) is built outside the timing.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "bar_fixture.hpp"
#include "fling/sim/rollout.hpp"

namespace {

using fling::bench::BarSize;
using fling::bench::ClampedBar;
using fling::bench::kRolloutSteps;
using fling::bench::kTimeStep;

constexpr int kWarmSteps = 8;  // the single-step benchmark solves step 8 → 9 (t = 0.225 s), mid-motion

/// The bar of one size, its anchor path, and the first states of a BDF1 rollout (the single step's history).
struct BarCase {
  ClampedBar bar;
  std::vector<fling::VecX> path;
  fling::Trajectory warm;
  explicit BarCase(BarSize size) : bar(size), path(bar.anchor_path(kRolloutSteps, kTimeStep)) {
    const fling::StepModel model(bar.system, fling::BdfScheme::bdf1(), kTimeStep);
    const std::vector<fling::VecX> first(path.begin(), path.begin() + kWarmSteps);
    warm = fling::rollout(model, fling::history_at_rest(bar.x0, model.scheme()), first);
  }
};

const BarCase& bar_case(BarSize size) {
  static std::vector<std::unique_ptr<BarCase>> cache;
  for (const auto& c : cache)
    if (c->bar.size.nodes() == size.nodes()) return *c;
  cache.push_back(std::make_unique<BarCase>(size));
  return *cache.back();
}

fling::StepModel make_model(const BarCase& c, const fling::BdfScheme& scheme, fling::LinearSolverKind solver) {
  fling::NewtonOptions options;
  options.linear_solver = solver;
  return fling::StepModel(c.bar.system, scheme, kTimeStep, options);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BM_Step(benchmark::State& state, BarSize size, fling::BdfScheme scheme, fling::LinearSolverKind solver) {
  const BarCase& c = bar_case(size);
  if (!c.warm.ok()) {
    state.SkipWithError(("warm-up rollout failed: " + c.warm.failure_message(kTimeStep)).c_str());
    return;
  }
  const fling::StepModel model = make_model(c, scheme, solver);
  fling::StepData data(model);
  std::vector<const fling::VecX*> history;
  for (int j = 0; j < scheme.history_size(); ++j) history.push_back(&c.warm.state(kWarmSteps - j));
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    fling::solve_step(model, history, c.path[kWarmSteps], data);
    seconds += seconds_since(start);
    if (data.status != fling::StepStatus::converged) {
      state.SkipWithError(("step did not converge: " + std::string(fling::to_string(data.status))).c_str());
      break;
    }
  }
  state.counters["nodes"] = c.bar.mesh.num_nodes();
  state.counters["newton_its"] = data.iterations;
  state.counters["halvings"] = data.line_search_halvings;
  state.counters["ms_per_step"] = 1e3 * seconds / static_cast<double>(state.iterations());
}

void BM_Rollout(benchmark::State& state, BarSize size, fling::BdfScheme scheme, fling::LinearSolverKind solver) {
  const BarCase& c = bar_case(size);
  const fling::StepModel model = make_model(c, scheme, solver);
  const fling::History start = fling::history_at_rest(c.bar.x0, scheme);
  double seconds = 0.0;
  int iterations = 0, halvings = 0, steps = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const fling::Trajectory traj = fling::rollout(model, start, c.path);
    seconds += seconds_since(t0);
    if (!traj.ok()) {
      state.SkipWithError(traj.failure_message(kTimeStep).c_str());
      break;
    }
    for (const fling::StepRecord& r : traj.steps) {
      iterations += r.iterations;
      halvings += r.line_search_halvings;
    }
    steps += traj.num_steps();
  }
  if (steps == 0) return;
  state.counters["nodes"] = c.bar.mesh.num_nodes();
  state.counters["newton_its_per_step"] = static_cast<double>(iterations) / steps;
  state.counters["halvings_per_step"] = static_cast<double>(halvings) / steps;
  state.counters["ms_per_step"] = 1e3 * seconds / steps;
  state.counters["rollout_s"] = seconds / static_cast<double>(state.iterations());
}

double process_cpu_seconds() {  // every thread of the process: OpenMP and BLAS workers, spinning or not
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Issue #25's rollout floor: a 40-step BDF1 rollout of the bar with default options (automatic backend,
/// chord Newton) or plain Newton (chord_contraction 0: a factorization every iteration), as a simulation
/// ("plain") or keeping each step's exact factorization (an optimizer's rollout, "kept"; "recycled": in the
/// step data of the previous rollout, as Newton's line search does). Counters: process CPU and wall seconds
/// per rollout, factorizations and Newton iterations (chord ones included) per step.
enum class Keep { plain, kept, recycled };

void BM_RolloutFloor(benchmark::State& state, BarSize size, Keep keep, bool chord) {
  const BarCase& c = bar_case(size);
  fling::NewtonOptions newton;
  if (!chord) newton.chord_contraction = 0.0;
  const fling::StepModel model(c.bar.system, fling::BdfScheme::bdf1(), kTimeStep, newton);
  const fling::History start = fling::history_at_rest(c.bar.x0, model.scheme());
  fling::RolloutOptions options;
  options.keep_step_data = keep != Keep::plain;
  std::vector<fling::StepData> spare;
  if (keep == Keep::recycled) options.recycled = &spare;
  double wall = 0.0, cpu = 0.0;
  int iterations = 0, factorizations = 0, steps = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = process_cpu_seconds();
    fling::Trajectory traj = fling::rollout(model, start, c.path, options);
    cpu += process_cpu_seconds() - c0;
    wall += seconds_since(t0);
    if (!traj.ok()) {
      state.SkipWithError(traj.failure_message(kTimeStep).c_str());
      break;
    }
    for (const fling::StepRecord& r : traj.steps) iterations += r.iterations, factorizations += r.factorizations;
    steps += traj.num_steps();
    if (keep == Keep::recycled) fling::recycle_step_data(traj, spare);
  }
  if (steps == 0) return;
  const double n = static_cast<double>(state.iterations());
  state.counters["nodes"] = c.bar.mesh.num_nodes();
  state.counters["newton_its_per_step"] = static_cast<double>(iterations) / steps;
  state.counters["factorizations_per_step"] = static_cast<double>(factorizations) / steps;
  state.counters["rollout_s"] = wall / n;
  state.counters["rollout_cpu_s"] = cpu / n;
}

void register_all() {
  for (const BarSize size : {fling::bench::kRod68, fling::bench::kBar1k, fling::bench::kBar5k})
    for (const Keep keep : {Keep::plain, Keep::kept, Keep::recycled})
      for (const bool chord : {true, false}) {
        if (keep == Keep::recycled && !chord) continue;
        const char* kind = keep == Keep::plain ? "plain" : keep == Keep::kept ? "kept" : "recycled";
        const std::string name = "RolloutFloor/" + std::string(kind) + "/" + (chord ? "chord" : "newton") + "/" + size.label();
        auto* b = benchmark::RegisterBenchmark(name.c_str(), BM_RolloutFloor, size, keep, chord)
                      ->UseRealTime()
                      ->Unit(benchmark::kMillisecond);
        if (size.nodes() > 2000) b->Iterations(1);
      }

  const fling::LinearSolverKind solvers[] = {fling::LinearSolverKind::eigen_ldlt,
                                             fling::LinearSolverKind::cholmod_simplicial,
                                             fling::LinearSolverKind::cholmod_supernodal};
  const BarSize sizes[] = {fling::bench::kRod68, fling::bench::kBar1k, fling::bench::kBar5k, fling::bench::kBar10k};
  for (const fling::BdfScheme& scheme : {fling::BdfScheme::bdf1(), fling::BdfScheme::bdf2()})
    for (const BarSize size : sizes)
      for (const fling::LinearSolverKind solver : solvers) {
        const std::string suffix =
            "/" + scheme.name + "/" + std::string(fling::to_string(solver)) + "/" + size.label();
        const bool large = size.nodes() > 2000;
        benchmark::RegisterBenchmark(("Step" + suffix).c_str(), BM_Step, size, scheme, solver)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
        auto* rollout = benchmark::RegisterBenchmark(("Rollout" + suffix).c_str(), BM_Rollout, size, scheme, solver)
                            ->UseRealTime()
                            ->Unit(benchmark::kMillisecond);
        if (large) rollout->Iterations(1);
      }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
