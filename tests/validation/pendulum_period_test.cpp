// SPDX-License-Identifier: MIT
// A point mass on a stiff unilateral cable, released at a small angle: its period is 2π√(L/g).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "fling/physics/cable_energy.hpp"
#include "fling/physics/gravity_energy.hpp"
#include "fling/sim/rollout.hpp"

namespace fling {
namespace {

double measured_period(const BdfScheme& scheme, double h) {
  const double m = 0.045, L = 0.5, k = 1e5, g = 9.81, theta0 = 0.05;
  MechanicalSystem s;
  s.node_mass = VecX::Constant(1, m);
  s.num_anchors = 1;
  s.terms.push_back(std::make_shared<GravityEnergy>(s.node_mass, Vec3(0, 0, -g)));
  s.terms.push_back(std::make_shared<CableEnergy>(std::vector<Cable>{{0, 0, L, k}}));
  StepModel model(s, scheme, h);
  const VecX anchor = Vec3(0, 0, 1);
  const double r = L + m * g / k;  // the cable's static stretch
  const VecX x0 = Vec3(r * std::sin(theta0), 0, 1 - r * std::cos(theta0));
  const double T = 2 * M_PI * std::sqrt(L / g);
  const int steps = static_cast<int>(4.2 * T / h);
  const Trajectory traj = rollout(model, history_at_rest(x0, scheme), std::vector<VecX>(steps, anchor));
  EXPECT_TRUE(traj.ok()) << traj.failure_message(h);
  // Downward zero crossings of the horizontal coordinate, linearly interpolated.
  std::vector<double> crossings;
  for (int i = 1; i < traj.num_steps(); ++i) {
    const double a = traj.states[i - 1][0], b = traj.states[i][0];
    if (a > 0 && b <= 0) crossings.push_back(h * (i - 1 + a / (a - b)));
  }
  EXPECT_GE(crossings.size(), 3u);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(PendulumPeriod, MatchesSmallAmplitudeTheoryWithin1Percent) {
  const double T = 2 * M_PI * std::sqrt(0.5 / 9.81);
  const double h = 1e-3;  // s
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    const double period = measured_period(scheme, h);
    const double error = std::abs(period - T) / T;
    std::printf("[pendulum] %s h = %.0e s: period %.6f s vs 2π√(L/g) = %.6f s (error %.3f%%)\n", scheme.name.c_str(),
                h, period, T, 100 * error);
    EXPECT_LT(error, 0.01) << scheme.name;
  }
}

}  // namespace
}  // namespace fling
