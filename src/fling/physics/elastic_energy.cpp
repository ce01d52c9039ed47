// SPDX-License-Identifier: MIT
#include "fling/physics/elastic_energy.hpp"

#include <cmath>
#include <limits>

#include "fling/core/error.hpp"

namespace fling {

ElasticEnergy::ElasticEnergy(const TetMesh& mesh, double mu, double kappa, int node_offset)
    : tets_(mesh, node_offset), mu_(mu), kappa_(kappa) {
  FLING_CHECK(mu > 0, "", "material/shear_modulus", std::to_string(mu), "must be positive");
  FLING_CHECK(kappa >= 0, "", "material/bulk_modulus", std::to_string(kappa), "must be non-negative");
}

namespace {
// The element loops run on OpenMP threads only where the loop itself is long: waking the team and, under
// libgomp's default wait policy, the workers' spin-wait after the region (milliseconds) cost more CPU than
// the exact Hessian's or the energy's loop saves, and the spinning worker takes the core from the
// factorization that follows in every Newton iteration. Measured on the benchmark bar up to 24300 tets
// (docs/benchmarks.md, "Rollout floor"). The projected Hessian costs ~30× more per element (a 9×9
// eigen-decomposition) and keeps its low threshold.
constexpr size_t kParallelTetsEnergy = 200000;  // ~0.1 µs per tet
constexpr size_t kParallelTetsExact = 100000;   // ~0.25 µs per tet
constexpr size_t kParallelTetsProjected = 200;  // ~7 µs per tet
constexpr size_t kParallelTetsDirectional = 20000;  // the exact Hessian's third derivatives: a few × its cost
}  // namespace

double ElasticEnergy::value(const VecX& x, const VecX& /*anchors*/) const {
  double sum = 0.0;
  bool inverted = false;
#pragma omp parallel for reduction(+ : sum) reduction(|| : inverted) schedule(static) if (tets_.rest.size() > kParallelTetsEnergy)
  for (int t = 0; t < num_tets(); ++t) {
    const double e = tet_energy(tets_.corners(x, t), tets_.rest[t], mu_, kappa_);
    if (std::isfinite(e))
      sum += e;
    else
      inverted = true;
  }
  return inverted ? std::numeric_limits<double>::infinity() : sum;
}

void ElasticEnergy::add_gradient(const VecX& x, const VecX& /*anchors*/, VecX& g) const {
  // Serial scatter: the per-element work is small next to the Hessian's; keeps g free of races.
  for (int t = 0; t < num_tets(); ++t) {
    const Vec12 ge = tet_gradient(tets_.corners(x, t), tets_.rest[t], mu_, kappa_);
    for (int k = 0; k < 4; ++k) g.segment<3>(3 * tets_.nodes[t][k]) += ge.segment<3>(3 * k);
  }
}

double ElasticEnergy::add_value_and_gradient(const VecX& x, const VecX& anchors, VecX& g) const {
  if (tets_.rest.size() > kParallelTetsEnergy) return EnergyTerm::add_value_and_gradient(x, anchors, g);
  double sum = 0.0;
  Vec12 ge;
  for (int t = 0; t < num_tets(); ++t) {
    const double e = tet_energy_and_gradient(tets_.corners(x, t), tets_.rest[t], mu_, kappa_, ge);
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    sum += e;
    for (int k = 0; k < 4; ++k) g.segment<3>(3 * tets_.nodes[t][k]) += ge.segment<3>(3 * k);
  }
  return sum;
}

void ElasticEnergy::add_parameter_gradients(const VecX& x, VecX& g_mu, VecX& g_kappa) const {
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 3, 4> X = tets_.corners(x, t);
    const Vec12 gm = tet_gradient(X, tets_.rest[t], 1.0, 0.0);
    const Vec12 gk = tet_gradient(X, tets_.rest[t], 0.0, 1.0);
    for (int k = 0; k < 4; ++k) {
      g_mu.segment<3>(3 * tets_.nodes[t][k]) += gm.segment<3>(3 * k);
      g_kappa.segment<3>(3 * tets_.nodes[t][k]) += gk.segment<3>(3 * k);
    }
  }
}

void ElasticEnergy::hessian_pattern(std::vector<SparseEntry>& entries) const { tets_.append_block_pattern(entries); }

void ElasticEnergy::hessian_values(const VecX& x, const VecX& /*anchors*/, HessianMode mode, double* out) const {
  const bool project = mode == HessianMode::projected;
  const size_t parallel_from = project ? kParallelTetsProjected : kParallelTetsExact;
#pragma omp parallel for schedule(static) if (tets_.rest.size() > parallel_from)
  for (int t = 0; t < num_tets(); ++t) {
    const Mat12 K = tet_hessian(tets_.corners(x, t), tets_.rest[t], mu_, kappa_, project);
    Eigen::Map<Mat12>(out + 144 * static_cast<size_t>(t)) = K;  // column-major = the pattern's order
  }
}

void ElasticEnergy::hessian_directional_values(const VecX& x, const VecX& /*anchors*/, const VecX& v, double* out) const {
#pragma omp parallel for schedule(static) if (tets_.rest.size() > kParallelTetsDirectional)
  for (int t = 0; t < num_tets(); ++t) {
    const Mat12 dK = tet_hessian_directional(tets_.corners(x, t), tets_.corners(v, t), tets_.rest[t], mu_, kappa_);
    Eigen::Map<Mat12>(out + 144 * static_cast<size_t>(t)) = dK;
  }
}

}  // namespace fling
