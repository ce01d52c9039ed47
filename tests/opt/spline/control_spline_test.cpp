// SPDX-License-Identifier: MIT
// The control spline and its map to samples: derivatives in t and in the knots against central differences,
// the start at rest, C² continuity at the knots, locality (≤ 4 nonzeros per row), the chain rule helpers, the
// bijection with per-step controls when the knots coincide with the steps, and exact quadrature.
#include <gtest/gtest.h>

#include <cmath>

#include "fling/core/finite_diff.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_export.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "fling/opt/spline/spline_samples.hpp"
#include "support/random.hpp"

namespace fling::testing {
namespace {

MatX random_knots(const ControlSpline& s) {
  MatX K(s.num_knots(), s.num_controls());
  for (int j = 0; j < K.rows(); ++j) K.row(j) = uniform_vector(s.num_controls(), -1, 1).transpose();
  return K;
}

TEST(ControlSpline, TimeDerivativesMatchFiniteDifferences) {
  const ControlSpline s(0.1, 0.55, uniform_vector(3, -0.5, 0.5));
  const MatX K = random_knots(s);
  for (const double t : {0.013, 0.1 + 1e-3, 0.237, 0.399, 0.54}) {
    for (int d = 0; d < 2; ++d) {
      const auto f = [&](const VecX& tt) { return s.evaluate(K, tt[0], d); };
      const MatX analytic = s.evaluate(K, t, d + 1);
      const FdReport r = check_jacobian(f, VecX::Constant(1, t), analytic, {.step = 1e-7});
      EXPECT_TRUE(r.passes(1e-6)) << "t = " << t << ", d = " << d << ": " << r.summary();
    }
  }
}

TEST(ControlSpline, StartsAtRestAndIsTwiceContinuouslyDifferentiableAtTheKnots) {
  const VecX u0 = uniform_vector(4, -0.5, 0.5);
  const ControlSpline s(0.05, 0.4, u0);
  const MatX K = random_knots(s);
  EXPECT_LT((s.evaluate(K, 0.0, 0) - u0).norm(), 1e-15);
  EXPECT_LT(s.evaluate(K, 0.0, 1).norm(), 1e-12);
  EXPECT_LT(s.evaluate(K, 0.0, 2).norm(), 1e-12);
  for (int j = 1; j < s.num_intervals(); ++j)
    for (int d = 0; d <= 2; ++d) {
      const double t = j * s.knot_spacing(), e = 1e-11;
      EXPECT_LT((s.evaluate(K, t - e, d) - s.evaluate(K, t + e, d)).norm(), 1e-5) << "knot " << j << ", d = " << d;
    }
  // Holding: every control point at u_{−1} (partition of unity).
  for (const double t : {0.0, 0.07, 0.4}) {
    EXPECT_LT((s.evaluate(s.held_knots(), t, 0) - u0).norm(), 1e-14);
    EXPECT_LT(s.evaluate(s.held_knots(), t, 1).norm(), 1e-12);
  }
}

TEST(SplineSamples, MapMatchesFiniteDifferencesAndIsLocal) {
  const ControlSpline s(0.1, 0.55, uniform_vector(3, -0.5, 0.5));
  const MatX K = random_knots(s);
  std::vector<double> times;
  for (int q = 0; q <= 40; ++q) times.push_back(0.55 * q / 40);
  for (int d = 0; d <= 2; ++d) {
    const SplineSamples m = spline_samples(s, times, d);
    for (int q = 0; q < m.B.rows(); ++q) {
      const SpMat row = m.B.row(q);
      EXPECT_LE(row.nonZeros(), 4) << "row " << q;
    }
    const auto f = [&](const VecX& k) { return flatten_knots(sample(m, s, unflatten_knots(k, 3))); };
    const FdReport r = check_jacobian(f, flatten_knots(K), MatX(flattened_jacobian(m)));
    EXPECT_TRUE(r.passes(1e-7)) << "d = " << d << ": " << r.summary();
    // The samples are the spline's own values.
    const MatX V = sample(m, s, K);
    for (size_t q = 0; q < times.size(); ++q)
      EXPECT_LT((V.row(q).transpose() - s.evaluate(K, times[q], d)).norm(), 1e-12);
  }
}

TEST(SplineSamples, ChainRuleHelpersEqualTheFlattenedJacobian) {
  const ControlSpline s(0.1, 0.6, uniform_vector(2, -0.5, 0.5));
  const SplineSamples m = step_samples(s, 0.05, 12);
  const MatX J = flattened_jacobian(m);
  const VecX g = uniform_vector(static_cast<int>(J.rows()), -1, 1);
  EXPECT_LT((pull_gradient(m, g) - J.transpose() * g).norm(), 1e-12);
  MatX H = MatX::Random(J.rows(), J.rows());
  H = H * H.transpose();
  const MatX expected = J.transpose() * H * J;
  EXPECT_LT((pull_hessian(m, H) - expected).norm(), 1e-10 * expected.norm());
}

TEST(SplineSamples, KnotsAtEveryStepAreABijectionWithPerStepControls) {
  // Δ = h: u_i = u(t_{i+1}) = (P_{i+1} + 4 P_{i+2} + P_{i+3})/6 with P_0…P_2 fixed, so B is lower triangular
  // with 1/6 on its diagonal: every U is the image of exactly one K. (Its condition number grows like 3.73^n:
  // a wiggle of the last knots with period 2h vanishes at every sample; docs/derivatives.md.)
  const double h = 0.02;
  const int n = 8;
  const ControlSpline s(h, n * h, uniform_vector(3, -0.5, 0.5));
  ASSERT_EQ(s.num_knots(), n);
  const SplineSamples m = step_samples(s, h, n);
  const MatX B(m.B);
  EXPECT_LT(B.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm(), 1e-14);
  EXPECT_LT((B.diagonal().array() - 1.0 / 6.0).abs().maxCoeff(), 1e-12);
  MatX U(n, 3);
  for (int i = 0; i < n; ++i) U.row(i) = uniform_vector(3, -1, 1).transpose();
  const MatX K = fit_knots(m, s, U);
  EXPECT_LT((sample(m, s, K) - U).norm(), 1e-11);
}

TEST(SplineQuadrature, IntegratesTheRegularizersExactly) {
  const ControlSpline s(0.1, 0.55, uniform_vector(2, -0.5, 0.5));
  const SplineQuadrature q = spline_quadrature(s);
  double total = 0;
  for (double w : q.weights) total += w;
  EXPECT_NEAR(total, 0.55, 1e-14);
  const MatX K = random_knots(s);
  for (int d = 1; d <= 2; ++d) {
    // Composite Simpson on a fine grid aligned with the knots: exact to ~1e-10 for these piecewise polynomials.
    const int per = 200;  // panels per 0.05 s
    double integral = 0;
    for (int piece = 0; piece < 11; ++piece) {
      const double a = 0.05 * piece, step = 0.05 / per;
      for (int i = 0; i < per; i += 2) {
        const double t0 = a + i * step;
        integral += step / 3 *
                    (s.evaluate(K, t0, d).squaredNorm() + 4 * s.evaluate(K, t0 + step, d).squaredNorm() +
                     s.evaluate(K, t0 + 2 * step, d).squaredNorm());
      }
    }
    const double w = 3.0;
    const SplineRegularizerTerm term(s, d, w);
    EXPECT_NEAR(term.value(K), w / (2 * 0.1) * integral, 1e-9 * std::abs(term.value(K))) << "d = " << d;
  }
}

TEST(SplineExport, SamplesExactRatesAtTheRequestedRateAndReportsPeaks) {
  const ControlSpline s(0.1, 0.55, uniform_vector(2, -0.5, 0.5));
  const MatX K = random_knots(s);
  const SampledJointTrajectory e = sample_joint_trajectory(s, K, 40.0);  // every 25 ms, then T = 0.55
  ASSERT_EQ(e.times.size(), 23u);
  EXPECT_DOUBLE_EQ(e.times.front(), 0.0);
  EXPECT_NEAR(e.times[22], 0.55, 1e-12);  // 22/40 = 0.55 is on the grid
  const SampledJointTrajectory f = sample_joint_trajectory(s, K, 30.0);
  EXPECT_NEAR(f.times.back(), 0.55, 1e-15);  // off the grid: T appended
  EXPECT_NEAR(f.times[f.times.size() - 2], 16.0 / 30.0, 1e-15);
  for (size_t q = 0; q < e.times.size(); ++q) {
    EXPECT_LT((e.velocities.row(q).transpose() - s.evaluate(K, e.times[q], 1)).norm(), 1e-14);
    EXPECT_LT((e.accelerations.row(q).transpose() - s.evaluate(K, e.times[q], 2)).norm(), 1e-14);
  }
  ControlLimits limits{VecX::Constant(2, -0.2), VecX::Constant(2, 0.2), VecX::Constant(2, 1.0)};
  const std::vector<SplineJointReport> r = spline_joint_report(e, limits, {"a", "b"});
  ASSERT_EQ(r.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    EXPECT_DOUBLE_EQ(r[c].peak_velocity, e.velocities.col(c).cwiseAbs().maxCoeff());
    EXPECT_DOUBLE_EQ(r[c].peak_acceleration, e.accelerations.col(c).cwiseAbs().maxCoeff());
    EXPECT_EQ(r[c].within_velocity_limit, r[c].peak_velocity <= 1.0);
    EXPECT_EQ(r[c].within_position_limits, e.positions.col(c).cwiseAbs().maxCoeff() <= 0.2);
  }
  EXPECT_NEAR(default_export_rate(s), 100.0, 1e-12);
}

}  // namespace
}  // namespace fling::testing
