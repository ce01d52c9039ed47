// SPDX-License-Identifier: MIT
#include "fling/sim/linear_solver.hpp"

#include <gtest/gtest.h>

#include "fling/core/error.hpp"

namespace fling {
namespace {

/// A 1D Laplacian plus a diagonal: SPD, sparse, full storage.
SpMat laplacian(int n, double diagonal) {
  Triplets t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 + diagonal);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  SpMat A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

class LinearSolverBackends : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(LinearSolverBackends, SolvesSpdSystemsAndClonesShareTheAnalysis) {
  const SpMat A = laplacian(50, 0.1);
  auto solver = make_factorization(GetParam(), A);
  ASSERT_TRUE(solver->factorize(A));
  const VecX b = VecX::LinSpaced(50, -1, 2);
  VecX x;
  solver->solve(b, x);
  EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm());

  // A clone factorizes another matrix of the same pattern; the original's factor is untouched.
  auto clone = solver->clone_symbolic();
  const SpMat A2 = laplacian(50, 3.0);
  ASSERT_TRUE(clone->factorize(A2));
  const MatX B = MatX::Random(50, 3);
  MatX X;
  clone->solve(B, X);
  EXPECT_LT((A2 * X - B).norm(), 1e-10 * B.norm());
  solver->solve(b, x);
  EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm());
}

TEST_P(LinearSolverBackends, ReportsIndefiniteMatrices) {
  const SpMat A = laplacian(20, -2.5);  // eigenvalues 2 − 2cos(kπ/21) − 2.5 < 0 for small k
  auto solver = make_factorization(GetParam(), A);
  EXPECT_FALSE(solver->factorize(A));
}

INSTANTIATE_TEST_SUITE_P(All, LinearSolverBackends,
                         ::testing::Values(LinearSolverKind::eigen_ldlt, LinearSolverKind::cholmod_simplicial,
                                           LinearSolverKind::cholmod_supernodal),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(LinearSolver, UnknownNameIsAnInputError) {
  EXPECT_THROW(parse_linear_solver("umfpack", "newton/linear_solver"), InputError);
  EXPECT_EQ(parse_linear_solver("cholmod_supernodal", "x"), LinearSolverKind::cholmod_supernodal);
}

}  // namespace
}  // namespace fling
