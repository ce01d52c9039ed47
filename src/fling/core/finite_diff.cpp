// SPDX-License-Identifier: MIT
#include "fling/core/finite_diff.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fling {

std::string FdReport::summary() const {
  std::ostringstream s;
  s.precision(3);
  s << std::scientific;
  if (!finite) s << "non-finite value at a probe point; ";
  s << "relative error " << relative_error << " (|analytic| " << analytic_norm << ", |numeric| " << numeric_norm
    << "); worst entry (" << worst_row << ", " << worst_col << "): analytic " << worst_analytic << ", numeric "
    << worst_numeric;
  return s.str();
}

FdReport compare(const MatX& analytic, const MatX& numeric, double relative_floor) {
  FdReport r;
  r.finite = analytic.allFinite() && numeric.allFinite();
  r.analytic_norm = analytic.norm();
  r.numeric_norm = numeric.norm();
  if (analytic.size() == 0) return r;
  const MatX diff = analytic - numeric;
  Eigen::Index i = 0, j = 0;
  diff.cwiseAbs().maxCoeff(&i, &j);
  r.worst_row = static_cast<int>(i);
  r.worst_col = static_cast<int>(j);
  r.worst_analytic = analytic(i, j);
  r.worst_numeric = numeric(i, j);
  r.relative_error = diff.norm() / std::max({r.analytic_norm, r.numeric_norm, relative_floor});
  return r;
}

MatX numeric_jacobian(const std::function<VecX(const VecX&)>& f, const VecX& x, const FdOptions& options) {
  VecX probe = x;
  MatX J;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = options.step * std::max(1.0, std::abs(x[j]));
    probe[j] = x[j] + h;
    const VecX plus = f(probe);
    probe[j] = x[j] - h;
    const VecX minus = f(probe);
    probe[j] = x[j];
    if (j == 0) J.resize(plus.size(), x.size());
    J.col(j) = (plus - minus) / (2.0 * h);
  }
  return J;
}

FdReport check_gradient(const std::function<double(const VecX&)>& f, const VecX& x, const VecX& analytic,
                        const FdOptions& options) {
  const MatX numeric = numeric_jacobian([&](const VecX& p) { return VecX::Constant(1, f(p)); }, x, options);
  return compare(analytic.transpose(), numeric, options.relative_floor);
}

FdReport check_jacobian(const std::function<VecX(const VecX&)>& f, const VecX& x, const MatX& analytic,
                        const FdOptions& options) {
  return compare(analytic, numeric_jacobian(f, x, options), options.relative_floor);
}

}  // namespace fling
