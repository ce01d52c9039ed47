// SPDX-License-Identifier: MIT
// Every spline term, every case of the factory: gradient and Hessian against central differences over the
// flattened knots, a symmetric Hessian whose pattern does not depend on the knots.
#include <gtest/gtest.h>

#include "fling/core/finite_diff.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "support/spline_term_cases.hpp"

namespace fling::testing {
namespace {

class SplineTermDerivatives : public ::testing::TestWithParam<SplineTermCase> {};

VecX gradient_of(const SplineTermCase& c, const VecX& k) {
  VecX g = VecX::Zero(k.size());
  c.term->add_gradient(unflatten_knots(k, c.num_controls), g);
  return g;
}

MatX hessian_of(const SplineTermCase& c, const VecX& k) {
  Triplets t;
  c.term->add_hessian(unflatten_knots(k, c.num_controls), t);
  SpMat H(k.size(), k.size());
  H.setFromTriplets(t.begin(), t.end());
  return MatX(H);
}

TEST_P(SplineTermDerivatives, GradientMatchesFiniteDifferences) {
  const SplineTermCase& c = GetParam();
  const VecX k = flatten_knots(c.knots);
  const auto f = [&](const VecX& kk) { return c.term->value(unflatten_knots(kk, c.num_controls)); };
  const FdReport r = check_gradient(f, k, gradient_of(c, k));
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
  EXPECT_GT(r.analytic_norm, 0.0) << c.name << ": the case exercises nothing";
}

TEST_P(SplineTermDerivatives, HessianMatchesFiniteDifferencesAndIsSymmetric) {
  const SplineTermCase& c = GetParam();
  const VecX k = flatten_knots(c.knots);
  const MatX H = hessian_of(c, k);
  const FdReport r = check_jacobian([&](const VecX& kk) { return gradient_of(c, kk); }, k, H);
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * (1.0 + H.norm())) << c.name;
}

TEST_P(SplineTermDerivatives, HessianPatternDoesNotDependOnTheKnots) {
  const SplineTermCase& c = GetParam();
  Triplets a, b;
  c.term->add_hessian(c.knots, a);
  c.term->add_hessian(MatX::Zero(c.knots.rows(), c.knots.cols()), b);
  ASSERT_EQ(a.size(), b.size()) << c.name;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].row() == b[i].row() && a[i].col() == b[i].col()) << c.name;
}

INSTANTIATE_TEST_SUITE_P(AllSplineTerms, SplineTermDerivatives, ::testing::ValuesIn(all_spline_term_cases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace fling::testing
