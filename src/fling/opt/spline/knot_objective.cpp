// SPDX-License-Identifier: MIT
#include "fling/opt/spline/knot_objective.hpp"

#include <cassert>

namespace fling {

SplineSamples problem_step_samples(const Problem& problem) {
  assert(problem.spline);
  return step_samples(*problem.spline, problem.time_step(), problem.num_steps);
}

MatX knot_controls(const Problem& problem, const MatX& K) {
  return sample(problem_step_samples(problem), *problem.spline, K);
}

double spline_terms_value(const Problem& problem, const MatX& K, std::vector<double>* per_term) {
  double sum = 0.0;
  if (per_term) per_term->clear();
  for (const auto& term : problem.spline_terms) {
    const double v = term->value(K);
    sum += v;
    if (per_term) per_term->push_back(v);
  }
  return sum;
}

void add_spline_terms_gradient(const Problem& problem, const MatX& K, VecX& g) {
  for (const auto& term : problem.spline_terms) term->add_gradient(K, g);
}

void add_spline_terms_hessian(const Problem& problem, const MatX& K, MatX& H) {
  Triplets triplets;
  for (const auto& term : problem.spline_terms) term->add_hessian(K, triplets);
  for (const Triplet& t : triplets) H(t.row(), t.col()) += t.value();
}

VecX knot_gradient(const Problem& problem, const SplineSamples& map, const MatX& K, const VecX& dO_dU) {
  VecX g = pull_gradient(map, dO_dU);
  add_spline_terms_gradient(problem, K, g);
  return g;
}

VecX flatten_knots(const MatX& K) {
  VecX v(K.size());
  for (Eigen::Index i = 0; i < K.rows(); ++i) v.segment(i * K.cols(), K.cols()) = K.row(i).transpose();
  return v;
}

MatX unflatten_knots(const VecX& k, int num_controls) {
  assert(k.size() % num_controls == 0);
  MatX K(k.size() / num_controls, num_controls);
  for (Eigen::Index i = 0; i < K.rows(); ++i) K.row(i) = k.segment(i * num_controls, num_controls).transpose();
  return K;
}

}  // namespace fling
