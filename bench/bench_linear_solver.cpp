// SPDX-License-Identifier: MIT
// Cost of the linear solver backends on a step matrix ∂g/∂x = (c₀/h²)M + ∇²W of the clamped bar at rest
// (BDF1, h = 0.025 s): symbolic analysis (once per model), numeric factorization and one solve (each
// Newton iteration), for 68 to 10100 nodes. Single-threaded except for what the backend itself does.
#include <benchmark/benchmark.h>

#include <string>
#include <utility>

#include "bar_fixture.hpp"
#include "fling/physics/assembly.hpp"
#include "fling/sim/linear_solver.hpp"

namespace {

using fling::bench::BarSize;

/// The bar's step matrix at rest: elastic Hessian plus the BDF1 inertia on the diagonal.
fling::SpMat step_matrix(BarSize size) {
  const fling::bench::ClampedBar bar(size);
  const fling::SystemPattern pattern(bar.system);
  fling::SpMat A = pattern.hessian_structure();
  fling::AssemblyScratch scratch;
  fling::assemble_hessian(bar.system, pattern, bar.x0, bar.rest_anchors, fling::HessianMode::exact, A, scratch);
  const fling::VecX m = bar.system.mass_diagonal();
  const double w = 1.0 / (fling::bench::kTimeStep * fling::bench::kTimeStep);
  for (int i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += w * m[i];
  return A;
}

void counters(benchmark::State& state, const fling::SpMat& A) {
  state.counters["dofs"] = static_cast<double>(A.rows());
  state.counters["nnz"] = static_cast<double>(A.nonZeros());
  state.counters["flops"] = fling::factorization_flops(A);
}

void BM_Analyze(benchmark::State& state, BarSize size, fling::LinearSolverKind kind) {
  const fling::SpMat A = step_matrix(size);
  for (auto _ : state) benchmark::DoNotOptimize(fling::make_factorization(kind, A));
  counters(state, A);
}

void BM_Factorize(benchmark::State& state, BarSize size, fling::LinearSolverKind kind) {
  const fling::SpMat A = step_matrix(size);
  const auto factor = fling::make_factorization(kind, A);
  for (auto _ : state)
    if (!factor->factorize(A)) state.SkipWithError("not positive definite");
  counters(state, A);
}

void BM_Solve(benchmark::State& state, BarSize size, fling::LinearSolverKind kind) {
  const fling::SpMat A = step_matrix(size);
  const auto factor = fling::make_factorization(kind, A);
  if (!factor->factorize(A)) {
    state.SkipWithError("not positive definite");
    return;
  }
  const fling::VecX b = fling::VecX::Ones(A.rows());
  fling::VecX x;
  for (auto _ : state) {
    factor->solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
  counters(state, A);
}

void register_all() {
  // Between the rod and the 1k bar: where `automatic` switches from Eigen's LDLᵀ to CHOLMOD supernodal.
  constexpr BarSize kBar189{21, 3, 3}, kBar279{31, 3, 3}, kBar496{31, 4, 4};
  for (const BarSize size :
       {fling::bench::kRod68, kBar189, kBar279, kBar496, fling::bench::kBar1k, fling::bench::kBar5k, fling::bench::kBar10k})
    for (const auto kind : {fling::LinearSolverKind::eigen_ldlt, fling::LinearSolverKind::cholmod_simplicial,
                            fling::LinearSolverKind::cholmod_supernodal}) {
      const std::string suffix = std::string("/").append(fling::to_string(kind)).append("/").append(size.label());
      using Fn = void (*)(benchmark::State&, BarSize, fling::LinearSolverKind);
      const std::pair<std::string, Fn> benchmarks[] = {
          {"Analyze", BM_Analyze}, {"Factorize", BM_Factorize}, {"Solve", BM_Solve}};
      for (const auto& [name, fn] : benchmarks)
        benchmark::RegisterBenchmark((name + suffix).c_str(), fn, size, kind)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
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
