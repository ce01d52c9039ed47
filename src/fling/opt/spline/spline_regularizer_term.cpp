// SPDX-License-Identifier: MIT
#include "fling/opt/spline/spline_regularizer_term.hpp"

#include <cassert>

namespace fling {

SplineRegularizerTerm::SplineRegularizerTerm(const ControlSpline& spline, int derivative, double weight)
    : spline_(spline), name_(derivative == 1 ? "joint_velocity" : "joint_acceleration") {
  assert((derivative == 1 || derivative == 2) && weight >= 0);
  const SplineQuadrature q = spline_quadrature(spline);
  samples_ = spline_samples(spline, q.times, derivative);
  weights_ = Eigen::Map<const VecX>(q.weights.data(), static_cast<Eigen::Index>(q.weights.size())) *
             (weight / spline.knot_spacing());
  const SpMat WB = weights_.asDiagonal() * samples_.B;
  hessian_ = SpMat(samples_.B.transpose() * WB);
}

double SplineRegularizerTerm::value(const MatX& K) const {
  const MatX D = sample(samples_, spline_, K);  // u^(d)(t_q), rows
  return 0.5 * weights_.dot(D.rowwise().squaredNorm());
}

void SplineRegularizerTerm::add_gradient(const MatX& K, VecX& g) const {
  assert(g.size() == spline_.num_variables());
  const MatX D = sample(samples_, spline_, K);
  const MatX WD = weights_.asDiagonal() * D;
  const MatX G = samples_.B.transpose() * WD;  // m × n_c
  const int nc = spline_.num_controls();
  for (Eigen::Index j = 0; j < G.rows(); ++j) g.segment(j * nc, nc) += G.row(j).transpose();
}

void SplineRegularizerTerm::add_hessian(const MatX&, Triplets& H) const {
  const int nc = spline_.num_controls();
  for (int k = 0; k < hessian_.outerSize(); ++k)
    for (SpMat::InnerIterator it(hessian_, k); it; ++it)
      for (int c = 0; c < nc; ++c)
        H.emplace_back(static_cast<int>(it.row()) * nc + c, static_cast<int>(it.col()) * nc + c, it.value());
}

}  // namespace fling
