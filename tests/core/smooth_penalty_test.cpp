// SPDX-License-Identifier: MIT
// The one-sided penalty of contact and joint limits is C³: e, e', e'', e''' continuous at p = 0 and p = δ, each derivative the central
// difference of the one before in all three regions, and exactly the shifted quadratic beyond δ.
#include <gtest/gtest.h>

#include <cmath>

#include "fling/core/smooth_penalty.hpp"

namespace fling::testing {
namespace {

constexpr double k = 1e4, delta = 1e-3;

double component(const PenaltyValue& v, int order) {
  const double c[] = {v.e, v.de, v.d2e, v.d3e};
  return c[order];
}

TEST(SmoothPenalty, IsThriceContinuouslyDifferentiable) {
  for (const double at : {0.0, delta}) {
    const double eps = 1e-12 * delta;
    const PenaltyValue below = smooth_penalty(at - eps, k, delta), above = smooth_penalty(at + eps, k, delta);
    // Scale of each derivative near the switch: e ~ kδ², e' ~ kδ, e'' ~ k, e''' ~ k/δ.
    const double scale[] = {k * delta * delta, k * delta, k, k / delta};
    for (int order = 0; order < 4; ++order)
      EXPECT_NEAR(component(below, order), component(above, order), 1e-9 * scale[order])
          << "derivative " << order << " jumps at p = " << at;
  }
}

TEST(SmoothPenalty, EachDerivativeIsTheCentralDifferenceOfThePreviousOne) {
  const double h = 1e-7 * delta;
  for (const double p : {-0.5 * delta, 0.1 * delta, 0.37 * delta, 0.5 * delta, 0.93 * delta, 1.7 * delta, 12.0 * delta}) {
    const PenaltyValue plus = smooth_penalty(p + h, k, delta), minus = smooth_penalty(p - h, k, delta);
    const PenaltyValue at = smooth_penalty(p, k, delta);
    for (int order = 1; order < 4; ++order) {
      const double fd = (component(plus, order - 1) - component(minus, order - 1)) / (2 * h);
      EXPECT_NEAR(component(at, order), fd, 1e-6 * (std::abs(fd) + k * std::pow(delta, 2 - order)))
          << "order " << order << " at p = " << p;
    }
  }
}

TEST(SmoothPenalty, IsTheShiftedQuadraticBeyondTheTransitionAndZeroAbove) {
  const PenaltyValue free = smooth_penalty(-1e-3, k, delta);
  EXPECT_EQ(free.e, 0.0);
  EXPECT_EQ(free.de, 0.0);
  EXPECT_EQ(free.d2e, 0.0);
  const double p = 5 * delta;
  const PenaltyValue deep = smooth_penalty(p, k, delta);
  EXPECT_DOUBLE_EQ(deep.d2e, k);
  EXPECT_EQ(deep.d3e, 0.0);
  EXPECT_NEAR(deep.de, k * (p - 0.5 * delta), 1e-12 * k * p);  // the force of k/2 p² shifted by δ/2
  // The curvature ramps up monotonically inside the transition (smoothstep).
  double previous = 0.0;
  for (int i = 1; i <= 10; ++i) {
    const double d2e = smooth_penalty(0.1 * i * delta, k, delta).d2e;
    EXPECT_GT(d2e, previous);
    previous = d2e;
  }
  EXPECT_NEAR(previous, k, 1e-9 * k);
}

TEST(SmoothPenalty, WithoutTransitionIsThePlainQuadratic) {
  const PenaltyValue v = smooth_penalty(0.3, 7.0, 0.0);
  EXPECT_DOUBLE_EQ(v.e, 0.5 * 7.0 * 0.09);
  EXPECT_DOUBLE_EQ(v.de, 7.0 * 0.3);
  EXPECT_DOUBLE_EQ(v.d2e, 7.0);
  EXPECT_EQ(smooth_penalty(-0.3, 7.0, 0.0).e, 0.0);
}

}  // namespace
}  // namespace fling::testing
