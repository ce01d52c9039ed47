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

/// A 2D grid Laplacian (k × k unknowns) plus a diagonal: fill-in and a fill-reducing permutation that moves.
SpMat grid_laplacian(int k, double diagonal) {
  Triplets t;
  const auto at = [k](int i, int j) { return i * k + j; };
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      t.emplace_back(at(i, j), at(i, j), 4.0 + diagonal);
      if (i > 0) t.emplace_back(at(i, j), at(i - 1, j), -1.0), t.emplace_back(at(i - 1, j), at(i, j), -1.0);
      if (j > 0) t.emplace_back(at(i, j), at(i, j - 1), -1.0), t.emplace_back(at(i, j - 1), at(i, j), -1.0);
    }
  SpMat A(k * k, k * k);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// Many right-hand sides at once (the LDLᵀ backend then solves across them) give each column's own solve.
TEST_P(LinearSolverBackends, ManyRightHandSidesMatchOneAtATime) {
  const SpMat A = grid_laplacian(9, 0.3);
  auto solver = make_factorization(GetParam(), A);
  ASSERT_TRUE(solver->factorize(A));
  for (const int columns : {3, 40}) {
    const MatX B = MatX::Random(A.rows(), columns);
    MatX X;
    solver->solve(B, X);
    ASSERT_EQ(X.rows(), A.rows());
    ASSERT_EQ(X.cols(), columns);
    EXPECT_LT((A * X - B).norm(), 1e-12 * B.norm());
    VecX x;
    for (int c = 0; c < columns; ++c) {
      solver->solve(VecX(B.col(c)), x);
      EXPECT_LT((X.col(c) - x).norm(), 1e-14 * x.norm()) << columns << " columns, column " << c;
    }
  }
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
