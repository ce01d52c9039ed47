// SPDX-License-Identifier: MIT
#include "fling/core/finite_diff.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fling {
namespace {

TEST(FiniteDiff, AcceptsCorrectGradient) {
  auto f = [](const VecX& x) { return std::sin(x[0]) * x[1] * x[1] + std::exp(0.3 * x[2]); };
  VecX x(3);
  x << 0.7, -1.3, 0.4;
  VecX g(3);
  g << std::cos(x[0]) * x[1] * x[1], 2 * std::sin(x[0]) * x[1], 0.3 * std::exp(0.3 * x[2]);
  const FdReport r = check_gradient(f, x, g);
  EXPECT_TRUE(r.passes(1e-8)) << r.summary();
}

TEST(FiniteDiff, RejectsWrongGradientAndNamesTheEntry) {
  auto f = [](const VecX& x) { return x[0] * x[1] + x[2] * x[2]; };
  VecX x(3);
  x << 1.0, 2.0, 3.0;
  VecX g(3);
  g << 2.0, 1.0, 6.0 * 1.01;  // last entry off by 1%
  const FdReport r = check_gradient(f, x, g);
  EXPECT_FALSE(r.passes(1e-4)) << r.summary();
  EXPECT_EQ(r.worst_col, 2);
}

TEST(FiniteDiff, JacobianOfLinearMapIsExact) {
  MatX A = MatX::Random(4, 3);
  auto f = [&](const VecX& x) -> VecX { return A * x; };
  const FdReport r = check_jacobian(f, VecX::Random(3), A);
  EXPECT_TRUE(r.passes(1e-9)) << r.summary();
}

TEST(FiniteDiff, NonFiniteProbeFails) {
  auto f = [](const VecX& x) { return std::log(x[0]); };
  VecX x = VecX::Constant(1, 1e-9);  // the probe at x − h is negative: log is NaN
  const FdReport r = check_gradient(f, x, VecX::Constant(1, 1e9));
  EXPECT_FALSE(r.finite);
  EXPECT_FALSE(r.passes(1.0));
}

}  // namespace
}  // namespace fling
