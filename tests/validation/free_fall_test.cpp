// SPDX-License-Identifier: MIT
// An unconstrained elastic body under gravity falls rigidly: every node follows the scheme's discrete
// solution of ẍ = γ exactly (to solver tolerance), and ½γt² to O(h).
#include <gtest/gtest.h>

#include <cmath>

#include "fling/mesh/box_mesh.hpp"
#include "fling/sim/rollout.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

/// s_n with Σ_j c_j s_{n−j} = 1 and s_{≤0} = 0: the discrete x_n − x_0 in units of γh².
std::vector<double> discrete_fall(const BdfScheme& scheme, int n) {
  std::vector<double> s(n + 1, 0.0);
  for (int i = 1; i <= n; ++i) {
    double rhs = 1.0;
    for (int j = 1; j <= scheme.history_size(); ++j)
      if (i - j > 0) rhs -= scheme.c[j] * s[i - j];
    s[i] = rhs / scheme.c[0];
  }
  return s;
}

double fall_error(const BdfScheme& scheme, double h, double T, double& discrete_error) {
  const TetMesh mesh = box_mesh(3, 2, 2, Vec3(0.1, 0.05, 0.05));
  ElasticBodySpec spec;
  StepModel model(elastic_body(mesh, spec), scheme, h);
  const VecX x0 = flatten(mesh.rest);
  const int n = static_cast<int>(std::lround(T / h));
  const Trajectory traj = rollout(model, history_at_rest(x0, scheme), std::vector<VecX>(n, VecX()));
  EXPECT_TRUE(traj.ok());
  const std::vector<double> s = discrete_fall(scheme, n);
  discrete_error = 0.0;
  for (int i = 0; i <= n; ++i)
    for (int v = 0; v < mesh.num_nodes(); ++v) {
      Vec3 expected = x0.segment<3>(3 * v) + spec.gravity * h * h * s[i];
      discrete_error = std::max(discrete_error, (traj.states[i].segment<3>(3 * v) - expected).norm());
    }
  const double analytic = 0.5 * spec.gravity.norm() * T * T;
  return std::abs((x0[2] - traj.states[n][2]) - analytic);
}

TEST(FreeFall, FollowsTheDiscreteSolutionExactlyAndHalfGTSquaredToFirstOrder) {
  const double T = 0.5;
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    double d1 = 0, d2 = 0;
    const double e1 = fall_error(scheme, 0.01, T, d1);
    const double e2 = fall_error(scheme, 0.005, T, d2);
    std::printf("[free fall] %s: |x − ½gt²| at t = %.1f s: %.3e m (h = 0.01), %.3e m (h = 0.005), ratio %.2f; "
                "max deviation from the discrete solution %.1e m\n",
                scheme.name.c_str(), T, e1, e2, e1 / e2, std::max(d1, d2));
    EXPECT_LT(std::max(d1, d2), 1e-9) << scheme.name;
    EXPECT_NEAR(e1 / e2, 2.0, 0.1) << scheme.name << ": error should halve with h (O(h))";
    EXPECT_LT(e1, 0.1 * T * T) << scheme.name;
  }
}

// With mass-proportional damping ζ the body falls rigidly towards the terminal velocity g/ζ:
//   z(t) − z(0) = −(g/ζ)(t − (1 − e^{−ζt})/ζ).
// A constant velocity makes every backward difference exact, so the discrete terminal velocity is g/ζ
// exactly at any h; the displacement converges to the analytic curve at first order (the at-rest start).
double damped_fall(const BdfScheme& plain, double zeta, double h, double T, double& terminal_velocity) {
  const TetMesh mesh = box_mesh(3, 2, 2, Vec3(0.1, 0.05, 0.05));
  ElasticBodySpec spec;
  const BdfScheme scheme = plain.with_damping(zeta, h);
  StepModel model(elastic_body(mesh, spec), scheme, h);
  const VecX x0 = flatten(mesh.rest);
  const int n = static_cast<int>(std::lround(T / h));
  const Trajectory traj = rollout(model, history_at_rest(x0, scheme), std::vector<VecX>(n, VecX()));
  EXPECT_TRUE(traj.ok());
  terminal_velocity = (traj.states[n - 1][2] - traj.states[n][2]) / h;
  const double g = spec.gravity.norm();
  const double analytic = (g / zeta) * (T - (1.0 - std::exp(-zeta * T)) / zeta);
  return std::abs((x0[2] - traj.states[n][2]) - analytic);
}

TEST(FreeFall, WithDampingReachesTheExactTerminalVelocityAndTheAnalyticCurve) {
  const double g = ElasticBodySpec{}.gravity.norm();
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    double v = 0, v2 = 0;
    const double zeta = 4.0;
    const double e1 = damped_fall(scheme, zeta, 0.01, 0.5, v);
    const double e2 = damped_fall(scheme, zeta, 0.005, 0.5, v2);
    double terminal = 0;
    damped_fall(scheme, zeta, 0.02, 6.0, terminal);  // ζT = 24: e^{−24} ≈ 4e-11
    std::printf("[damped fall] %s, zeta = %g 1/s: |z − analytic| at 0.5 s: %.3e m (h = 0.01), %.3e m (h = 0.005), "
                "ratio %.2f; terminal velocity %.9f m/s (g/zeta = %.9f)\n",
                scheme.name.c_str(), zeta, e1, e2, e1 / e2, terminal, g / zeta);
    EXPECT_NEAR(terminal, g / zeta, 1e-6 * g / zeta) << scheme.name;
    EXPECT_NEAR(e1 / e2, 2.0, 0.15) << scheme.name << ": error should halve with h (O(h))";
    EXPECT_LT(e1, 0.02 * (g / zeta) * 0.5) << scheme.name;
  }
}

}  // namespace
}  // namespace fling::testing
