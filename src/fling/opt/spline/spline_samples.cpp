// SPDX-License-Identifier: MIT
#include "fling/opt/spline/spline_samples.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace fling {

SplineSamples spline_samples(const ControlSpline& spline, const std::vector<double>& times, int derivative) {
  SplineSamples s;
  s.times = times;
  s.derivative = derivative;
  s.num_controls = spline.num_controls();
  s.fixed = VecX::Zero(static_cast<Eigen::Index>(times.size()));
  Triplets triplets;
  triplets.reserve(4 * times.size());
  for (size_t q = 0; q < times.size(); ++q) {
    const SplineBasis b = spline.basis(times[q], derivative);
    for (int r = 0; r < 4; ++r) {
      const int p = b.first + r;
      if (p < ControlSpline::kFixedPoints)
        s.fixed[static_cast<Eigen::Index>(q)] += b.w[r];
      else
        triplets.emplace_back(static_cast<int>(q), p - ControlSpline::kFixedPoints, b.w[r]);
    }
  }
  s.B.resize(static_cast<Eigen::Index>(times.size()), spline.num_knots());
  s.B.setFromTriplets(triplets.begin(), triplets.end());
  return s;
}

SplineSamples step_samples(const ControlSpline& spline, double time_step, int num_steps) {
  std::vector<double> times(static_cast<size_t>(num_steps));
  for (int i = 0; i < num_steps; ++i) times[static_cast<size_t>(i)] = (i + 1) * time_step;
  return spline_samples(spline, times, 0);
}

MatX sample(const SplineSamples& s, const ControlSpline& spline, const MatX& K) {
  assert(K.rows() == s.B.cols() && K.cols() == s.num_controls);
  MatX U = s.B * K;
  U += s.fixed * spline.initial().transpose();
  return U;
}

SpMat flattened_jacobian(const SplineSamples& s) {
  const int nc = s.num_controls;
  Triplets triplets;
  triplets.reserve(static_cast<size_t>(s.B.nonZeros()) * nc);
  for (int k = 0; k < s.B.outerSize(); ++k)
    for (SpMat::InnerIterator it(s.B, k); it; ++it)
      for (int c = 0; c < nc; ++c)
        triplets.emplace_back(static_cast<int>(it.row()) * nc + c, static_cast<int>(it.col()) * nc + c, it.value());
  SpMat J(s.B.rows() * nc, s.B.cols() * nc);
  J.setFromTriplets(triplets.begin(), triplets.end());
  return J;
}

VecX pull_gradient(const SplineSamples& s, const VecX& dO_dU) {
  assert(dO_dU.size() == s.B.rows() * s.num_controls);
  // Row-major flattening: the n × n_c matrix G with G(i, c) = dO_dU[i·n_c + c] is a column-major view of
  // its transpose.
  const Eigen::Map<const MatX> Gt(dO_dU.data(), s.num_controls, s.B.rows());
  const MatX dK_t = Gt * s.B;  // (Bᵀ G)ᵀ = Gᵀ B, n_c × m
  return Eigen::Map<const VecX>(dK_t.data(), dK_t.size());
}

MatX pull_hessian(const SplineSamples& s, const MatX& H) {
  const SpMat J = flattened_jacobian(s);
  assert(H.rows() == J.rows() && H.cols() == J.rows());
  const MatX HJ = H * J;
  MatX out = J.transpose() * HJ;
  return 0.5 * (out + out.transpose());  // symmetric to round-off
}

MatX fit_knots(const SplineSamples& s, const ControlSpline& spline, const MatX& U) {
  assert(U.rows() == s.B.rows() && U.cols() == s.num_controls);
  // Least squares by QR of B (not the normal equations, which square B's condition number: with knots at
  // every step B is triangular with a condition number growing like 3.73^n, docs/derivatives.md).
  const MatX residual = U - s.fixed * spline.initial().transpose();
  const Eigen::ColPivHouseholderQR<MatX> qr{MatX(s.B)};
  MatX K = qr.solve(residual);
  return K;
}

SplineQuadrature spline_quadrature(const ControlSpline& spline) {
  static const double kNodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  static const double kWeights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  SplineQuadrature q;
  const double d = spline.knot_spacing();
  for (int j = 0; j < spline.num_intervals(); ++j) {
    const double a = j * d;
    const double b = std::min((j + 1) * d, spline.horizon());
    if (b <= a) break;
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int r = 0; r < 3; ++r) {
      q.times.push_back(mid + half * kNodes[r]);
      q.weights.push_back(half * kWeights[r]);
    }
  }
  return q;
}

}  // namespace fling
