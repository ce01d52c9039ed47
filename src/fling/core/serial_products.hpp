// SPDX-License-Identifier: MIT
#pragma once
/// Eigen's own OpenMP-parallel GEMM off for the lifetime of the object (the caller's setting restored after).
/// The solvers' dense products are mid-sized (a few hundred rows): Eigen's team spends more in its barriers
/// and libgomp's spin-wait than it gains, and takes the core from the factorizations between them (measured:
/// the one-arm cloth's Newton solve 31 → 13 CPU s with one thread, docs/benchmarks.md). The solvers'
/// own parallel loops (stages, variants, motions) stay.
#include <Eigen/Core>

namespace fling {

struct SerialEigenProducts {
  SerialEigenProducts() : saved(Eigen::nbThreads()) { Eigen::setNbThreads(1); }
  ~SerialEigenProducts() { Eigen::setNbThreads(saved); }
  SerialEigenProducts(const SerialEigenProducts&) = delete;
  SerialEigenProducts& operator=(const SerialEigenProducts&) = delete;
  int saved;
};

}  // namespace fling
