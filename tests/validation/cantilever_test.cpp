// SPDX-License-Identifier: MIT
// A cantilever clamped at one end sags under its own weight: the static tip deflection approaches
// Euler–Bernoulli's δ = ρgAL⁴/(8EI) under mesh refinement. E and ν are the small-strain limit of Eq. 1,
// where κ acts as Lamé's λ: E = μ(3κ + 2μ)/(κ + μ), ν = κ/(2(κ + μ)).
#include <gtest/gtest.h>

#include <cmath>

#include "fling/mesh/box_mesh.hpp"
#include "fling/sim/step_model.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

struct Beam {
  double L = 0.5, b = 0.05, t = 0.05;  // length, width, thickness, m
  double density = 100, mu = 6e6, kappa = 1e6;
  double youngs() const { return mu * (3 * kappa + 2 * mu) / (kappa + mu); }
  double euler_bernoulli() const {
    const double A = b * t, I = b * t * t * t / 12;
    return density * 9.81 * A * std::pow(L, 4) / (8 * youngs() * I);
  }
};

/// Tip deflection (mean vertical displacement of the free end's nodes) of an n_x × n_t × n_t mesh.
double tip_deflection(const Beam& beam, int nx, int nt) {
  const TetMesh mesh = box_mesh(nx, nt, nt, Vec3(beam.L, beam.b, beam.t));
  ElasticBodySpec spec;
  spec.density = beam.density;
  spec.mu = beam.mu;
  spec.kappa = beam.kappa;
  spec.clamped = nodes_at_min_x(mesh);
  spec.clamp_weight = 1e9;  // stiff against the beam (≈ μ·t ≈ 3e5 N/m per node): a clamp
  StepModel model(elastic_body(mesh, spec), BdfScheme::bdf1(), 1.0);
  StepData data(model);
  const VecX x0 = flatten(mesh.rest);
  EXPECT_EQ(solve_static_equilibrium(model, x0, rest_anchors(mesh, spec), data), StepStatus::converged);
  double sum = 0;
  int count = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (mesh.rest(i, 0) > beam.L * (1 - 1e-9)) {
      sum += x0[3 * i + 2] - data.x[3 * i + 2];
      ++count;
    }
  return sum / count;
}

TEST(Cantilever, TipDeflectionConvergesToEulerBernoulli) {
  const Beam beam;
  const double expected = beam.euler_bernoulli();
  const double nu = beam.kappa / (2 * (beam.kappa + beam.mu));
  std::printf("[cantilever] L = %.2f m, %.2f × %.2f m, E = %.4g Pa, ν = %.3f: Euler–Bernoulli δ = %.4e m\n", beam.L,
              beam.b, beam.t, beam.youngs(), nu, expected);
  double previous_error = 1e9;
  double error = 0;
  for (auto [nx, nt] : {std::pair{21, 3}, std::pair{41, 5}, std::pair{61, 7}, std::pair{81, 9}}) {
    const double delta = tip_deflection(beam, nx, nt);
    error = std::abs(delta - expected) / expected;
    std::printf("[cantilever] %d×%d×%d nodes: δ = %.4e m, relative error %.2f%%\n", nx, nt, nt, delta, 100 * error);
    EXPECT_LT(error, previous_error) << "the error must fall under refinement";
    previous_error = error;
  }
  EXPECT_LT(error, 0.05) << "finest mesh within 5% of Euler–Bernoulli";
}

}  // namespace
}  // namespace fling::testing
