// SPDX-License-Identifier: MIT
#include "fling/opt/spline/decision_map.hpp"

#include <cassert>

#include "fling/opt/spline/knot_objective.hpp"

namespace fling {

DecisionMap::DecisionMap(const Problem& problem) : problem_(problem) {
  if (problem.spline) samples_ = problem_step_samples(problem);
}

int DecisionMap::rows() const { return is_spline() ? problem_.spline->num_knots() : problem_.num_steps; }

VecX DecisionMap::flatten(const MatX& decision) const {
  assert(decision.rows() == rows() && decision.cols() == cols());
  return flatten_knots(decision);  // the same row-by-row flattening as U's
}

MatX DecisionMap::unflatten(const VecX& v) const { return unflatten_knots(v, cols()); }

MatX DecisionMap::controls(const VecX& v) const {
  return is_spline() ? sample(*samples_, *problem_.spline, unflatten(v)) : unflatten(v);
}

VecX DecisionMap::gradient(const VecX& v, const VecX& dO_dU) const {
  return is_spline() ? knot_gradient(problem_, *samples_, unflatten(v), dO_dU) : dO_dU;
}

MatX DecisionMap::hessian(const VecX& v, const MatX& H_U) const {
  if (!is_spline()) return H_U;
  MatX H = pull_hessian(*samples_, H_U);
  fling::add_spline_terms_hessian(problem_, unflatten(v), H);
  return H;
}

void DecisionMap::add_spline_terms_hessian(const VecX& v, MatX& H) const {
  if (is_spline()) fling::add_spline_terms_hessian(problem_, unflatten(v), H);
}

double DecisionMap::spline_terms(const VecX& v, std::vector<double>* per_term) const {
  if (!is_spline()) return 0.0;
  std::vector<double> values;
  const double sum = spline_terms_value(problem_, unflatten(v), &values);
  if (per_term) per_term->insert(per_term->end(), values.begin(), values.end());
  return sum;
}

}  // namespace fling
