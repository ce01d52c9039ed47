// SPDX-License-Identifier: MIT
// Cost of the physics layer: the neo-Hookean tet kernels per element (energy + gradient, Hessian exact and
// PSD-projected), and whole-mesh energy, gradient and fixed-pattern Hessian assembly for bars of 68, 1025,
// 5100 and 10100 nodes. Rates are in elements (tets) per second; mesh-level benchmarks use wall time
// because the Hessian assembly runs on OpenMP threads, and exclude the first call (page faults on the
// scratch), as a rollout reuses its buffers.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bar_fixture.hpp"
#include "fling/physics/assembly.hpp"
#include "fling/physics/neo_hookean.hpp"

namespace {

using fling::bench::BarSize;
using fling::bench::ClampedBar;

constexpr double kMu = 21149, kKappa = 98696;

/// The bar of `size`, built once, at a smoothly bent and slightly jittered (non-rest) state.
struct DeformedBar {
  ClampedBar bar;
  fling::VecX x;
  explicit DeformedBar(BarSize size) : bar(size), x(bar.x0) {
    std::mt19937 rng(3);
    const double jitter = 0.02 * 0.1 / size.ny;  // 2 % of the cross-section spacing: no tet inverts
    std::uniform_real_distribution<double> u(-jitter, jitter);
    for (int i = 0; i < bar.mesh.num_nodes(); ++i) {
      const double s = bar.mesh.rest(i, 0) / 1.6;
      x[3 * i + 2] -= 0.3 * s * s;
      for (int d = 0; d < 3; ++d) x[3 * i + d] += u(rng);
    }
  }
};

const DeformedBar& deformed_bar(BarSize size) {
  static std::vector<std::unique_ptr<DeformedBar>> cache;
  for (const auto& b : cache)
    if (b->bar.size.nodes() == size.nodes()) return *b;
  cache.push_back(std::make_unique<DeformedBar>(size));
  return *cache.back();
}

/// 64 deformed tets with their rest data (from the 68-node rod), cycled through by the kernel benchmarks.
struct TetSamples {
  std::vector<Eigen::Matrix<double, 3, 4>> corners;
  std::vector<fling::TetRest> rest;
  TetSamples() {
    const DeformedBar& d = deformed_bar(fling::bench::kRod68);
    for (int t = 0; t < 64; ++t) {
      Eigen::Matrix<double, 3, 4> X;
      fling::Vec3 c[4];
      for (int k = 0; k < 4; ++k) {
        const int n = d.bar.mesh.tets(t, k);
        X.col(k) = d.x.segment<3>(3 * n);
        c[k] = d.bar.mesh.rest.row(n).transpose();
      }
      corners.push_back(X);
      rest.push_back(fling::make_tet_rest(c[0], c[1], c[2], c[3]));
    }
  }
};

const TetSamples& samples() {
  static const TetSamples s;
  return s;
}

void per_element_rate(benchmark::State& state) {
  state.counters["elements/s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_TetEnergyGradient(benchmark::State& state) {
  const TetSamples& s = samples();
  size_t i = 0;
  for (auto _ : state) {
    const size_t t = i++ % s.rest.size();
    const double e = fling::tet_energy(s.corners[t], s.rest[t], kMu, kKappa);
    const fling::Vec12 g = fling::tet_gradient(s.corners[t], s.rest[t], kMu, kKappa);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(g.data());
  }
  per_element_rate(state);
}

void BM_TetHessian(benchmark::State& state, bool project) {
  const TetSamples& s = samples();
  size_t i = 0;
  for (auto _ : state) {
    const size_t t = i++ % s.rest.size();
    const fling::Mat12 K = fling::tet_hessian(s.corners[t], s.rest[t], kMu, kKappa, project);
    benchmark::DoNotOptimize(K.data());
  }
  per_element_rate(state);
}

void mesh_counters(benchmark::State& state, const ClampedBar& bar) {
  state.counters["nodes"] = bar.mesh.num_nodes();
  state.counters["tets"] = bar.mesh.num_tets();
  state.counters["elements/s"] = benchmark::Counter(bar.mesh.num_tets(), benchmark::Counter::kIsIterationInvariantRate);
}

/// W(x): what each line-search trial evaluates.
void BM_Energy(benchmark::State& state, BarSize size) {
  const DeformedBar& d = deformed_bar(size);
  for (auto _ : state) benchmark::DoNotOptimize(d.bar.system.energy(d.x, d.bar.rest_anchors));
  mesh_counters(state, d.bar);
}

void BM_Gradient(benchmark::State& state, BarSize size) {
  const DeformedBar& d = deformed_bar(size);
  fling::VecX g(d.x.size());
  for (auto _ : state) {
    d.bar.system.gradient(d.x, d.bar.rest_anchors, g);
    benchmark::DoNotOptimize(g.data());
  }
  mesh_counters(state, d.bar);
}

void BM_AssembleHessian(benchmark::State& state, BarSize size, fling::HessianMode mode) {
  const DeformedBar& d = deformed_bar(size);
  const fling::SystemPattern pattern(d.bar.system);
  fling::SpMat H = pattern.hessian_structure();
  fling::AssemblyScratch scratch;
  // One call outside the timing: the first touches the scratch pages (56 MB at 10k nodes).
  fling::assemble_hessian(d.bar.system, pattern, d.x, d.bar.rest_anchors, mode, H, scratch);
  for (auto _ : state) {
    fling::assemble_hessian(d.bar.system, pattern, d.x, d.bar.rest_anchors, mode, H, scratch);
    benchmark::DoNotOptimize(H.valuePtr());
  }
  mesh_counters(state, d.bar);
  state.counters["nnz"] = static_cast<double>(H.nonZeros());
}

void register_all() {
  benchmark::RegisterBenchmark("TetEnergyGradient", BM_TetEnergyGradient);
  benchmark::RegisterBenchmark("TetHessian/exact", BM_TetHessian, false);
  benchmark::RegisterBenchmark("TetHessian/projected", BM_TetHessian, true);
  for (const BarSize size : {fling::bench::kRod68, fling::bench::kBar1k, fling::bench::kBar5k, fling::bench::kBar10k}) {
    const std::string s = std::string("/").append(size.label());
    benchmark::RegisterBenchmark(("Energy" + s).c_str(), BM_Energy, size)->UseRealTime()->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("Gradient" + s).c_str(), BM_Gradient, size)->UseRealTime()->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("AssembleHessian/exact" + s).c_str(), BM_AssembleHessian, size, fling::HessianMode::exact)
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("AssembleHessian/projected" + s).c_str(), BM_AssembleHessian, size,
                                 fling::HessianMode::projected)
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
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
