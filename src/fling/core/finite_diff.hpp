// SPDX-License-Identifier: MIT
#pragma once
/// The one finite-difference engine: central differences against an analytic derivative, with a report
/// (relative error, worst entry, readable log) in the manner of Ceres' gradient checker. Every energy,
/// kinematic map, dynamics derivative and objective term is tested through it.
#include <functional>
#include <string>

#include "fling/core/types.hpp"

namespace fling {

struct FdOptions {
  double step = 1e-6;          ///< central-difference step, scaled by max(1, |x_j|) per coordinate
  double relative_floor = 1e-8;  ///< norms below this (absolute) count as this, so an all-zero pair passes
};

/// Outcome of one comparison. `relative_error` = ‖A − N‖_F / max(‖A‖_F, ‖N‖_F, floor).
struct FdReport {
  double relative_error = 0.0;
  double analytic_norm = 0.0;
  double numeric_norm = 0.0;
  int worst_row = -1;  ///< entry with the largest |A − N|
  int worst_col = -1;
  double worst_analytic = 0.0;
  double worst_numeric = 0.0;
  bool finite = true;  ///< false when f returned a non-finite value at a probe point

  bool passes(double tolerance) const { return finite && relative_error <= tolerance; }
  std::string summary() const;  ///< one readable line for test failures and `fling check`
};

/// f: Rⁿ → R. Compares `analytic` (n) with the central-difference gradient at x.
FdReport check_gradient(const std::function<double(const VecX&)>& f, const VecX& x, const VecX& analytic,
                        const FdOptions& options = {});

/// f: Rⁿ → Rᵐ. Compares `analytic` (m×n) with the central-difference Jacobian at x.
FdReport check_jacobian(const std::function<VecX(const VecX&)>& f, const VecX& x, const MatX& analytic,
                        const FdOptions& options = {});

/// The central-difference Jacobian of f at x (m×n), for callers that need the numbers themselves.
MatX numeric_jacobian(const std::function<VecX(const VecX&)>& f, const VecX& x, const FdOptions& options = {});

/// Compares two matrices of the same shape with the report's metric.
FdReport compare(const MatX& analytic, const MatX& numeric, double relative_floor = 1e-8);

}  // namespace fling
