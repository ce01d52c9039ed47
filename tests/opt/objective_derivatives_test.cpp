// SPDX-License-Identifier: MIT
// Every objective term, every case of the factory: gradient and Hessian against central differences over
// exactly the stencil's variables (in stencil stacking), a symmetric Hessian, a sorted stencil of decision
// variables only, and a value that depends on nothing outside the stencil but the fixed x_0, x_{−1}, u_{−1}.
#include <gtest/gtest.h>

#include <algorithm>

#include "fling/core/finite_diff.hpp"
#include "support/objective_cases.hpp"

namespace fling::testing {
namespace {

class ObjectiveDerivatives : public ::testing::TestWithParam<ObjectiveCase> {};

VecX gradient_of(const ObjectiveTerm& term, const TrajectoryStore& t) {
  VecX g;
  term.gradient(t.ref(), g);
  return g;
}

TEST_P(ObjectiveDerivatives, GradientMatchesFiniteDifferences) {
  const ObjectiveCase& c = GetParam();
  const Stencil s = c.term->stencil();
  const TrajectoryStore& t = *c.trajectory;
  const VecX z = gather(s, t);
  const VecX g = gradient_of(*c.term, t);
  ASSERT_EQ(g.size(), z.size()) << c.name;
  auto f = [&](const VecX& zz) { return c.term->value(scatter(s, t, zz).ref()); };
  const FdReport r = check_gradient(f, z, g, {.step = c.fd_step});
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
}

TEST_P(ObjectiveDerivatives, HessianMatchesFiniteDifferencesAndIsSymmetric) {
  const ObjectiveCase& c = GetParam();
  const Stencil s = c.term->stencil();
  const TrajectoryStore& t = *c.trajectory;
  const VecX z = gather(s, t);
  Triplets triplets;
  c.term->hessian(t.ref(), triplets);
  for (const Triplet& e : triplets) {
    ASSERT_TRUE(e.row() >= 0 && e.row() < z.size() && e.col() >= 0 && e.col() < z.size())
        << c.name << ": triplet (" << e.row() << ", " << e.col() << ") outside the stencil's " << z.size();
  }
  const MatX H = dense_hessian(*c.term, t);
  auto grad = [&](const VecX& zz) { return gradient_of(*c.term, scatter(s, t, zz)); };
  const FdReport r = check_jacobian(grad, z, H, {.step = c.fd_step});
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * (1.0 + H.norm())) << c.name << ": Hessian not symmetric";
}

TEST_P(ObjectiveDerivatives, StencilIsSortedAndHoldsDecisionVariablesOnly) {
  const ObjectiveCase& c = GetParam();
  const Stencil s = c.term->stencil();
  const int n = c.trajectory->num_steps();
  EXPECT_FALSE(s.states.empty() && s.controls.empty()) << c.name << ": reads no decision variable";
  EXPECT_TRUE(std::is_sorted(s.states.begin(), s.states.end())) << c.name;
  EXPECT_TRUE(std::is_sorted(s.controls.begin(), s.controls.end())) << c.name;
  EXPECT_EQ(std::adjacent_find(s.states.begin(), s.states.end()), s.states.end()) << c.name << ": repeated state";
  EXPECT_EQ(std::adjacent_find(s.controls.begin(), s.controls.end()), s.controls.end()) << c.name << ": repeated control";
  for (int k : s.states) EXPECT_TRUE(k >= 1 && k <= n) << c.name << ": state " << k;
  for (int k : s.controls) EXPECT_TRUE(k >= 0 && k <= n - 1) << c.name << ": control " << k;
}

TEST_P(ObjectiveDerivatives, ValueDependsOnNoOtherDecisionVariable) {
  const ObjectiveCase& c = GetParam();
  const Stencil s = c.term->stencil();
  TrajectoryStore t = *c.trajectory;
  const double before = c.term->value(t.ref());
  for (int k = 1; k <= t.num_steps(); ++k)
    if (std::find(s.states.begin(), s.states.end(), k) == s.states.end()) t.states[k].array() += 0.37;
  for (int k = 0; k < t.num_steps(); ++k)
    if (std::find(s.controls.begin(), s.controls.end(), k) == s.controls.end()) t.controls.row(k).array() -= 0.29;
  EXPECT_EQ(c.term->value(t.ref()), before) << c.name;
}

INSTANTIATE_TEST_SUITE_P(AllObjectiveTerms, ObjectiveDerivatives, ::testing::ValuesIn(all_objective_cases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace fling::testing
