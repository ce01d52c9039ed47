// SPDX-License-Identifier: MIT
// dO/dU through whole rollouts (Eq. 8): the adjoint gradient against central differences of O(rollout(U)),
// and against the explicit sensitivity matrix S (Eq. 9); BDF1 and BDF2, with coupling, contact and cable.
#include <gtest/gtest.h>

#include <memory>

#include "fling/core/finite_diff.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/physics/plane_contact_energy.hpp"
#include "support/random.hpp"
#include "support/robot_systems.hpp"
#include "support/test_objective_terms.hpp"

namespace fling::testing {
namespace {

struct GradientCase {
  std::string name;
  CarriedSystem carried;
  BdfScheme scheme;
  bool contact;
  double viscosity = 0;  ///< η, Pa·s
  double strain_rate_viscosity = 0;  ///< η of the rotation-free damping, Pa·s
};
void PrintTo(const GradientCase& c, std::ostream* os) { *os << c.name; }

std::vector<GradientCase> gradient_cases() {
  std::vector<GradientCase> cases;
  for (const auto& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    cases.push_back({"bar_coupling_" + scheme.name, yumi_gripped_bar(), scheme, false});
    cases.push_back({"bar_coupling_contact_" + scheme.name, yumi_gripped_bar(), scheme, true});
    cases.push_back({"pendulum_cable_" + scheme.name, yumi_tcp_pendulum(), scheme, false});
    // Mass-proportional damping changes every c_j (make_problem's h = 0.01).
    cases.push_back({"bar_coupling_contact_damped_" + scheme.name, yumi_gripped_bar(), scheme.with_damping(5.0, 0.01), true});
    // Viscous material damping (Kelvin–Voigt): the lag blocks gain (b_l/h)D, both dampings together.
    cases.push_back({"bar_coupling_contact_viscous_" + scheme.name, yumi_gripped_bar(), scheme.with_damping(5.0, 0.01), true, 40.0});
    // Strain-rate damping: lag blocks that depend on the step's states and are not symmetric.
    cases.push_back({"bar_coupling_contact_strain_rate_" + scheme.name, yumi_gripped_bar(), scheme.with_damping(5.0, 0.01),
                     true, 0.0, 300.0});
  }
  return cases;
}

Problem make_problem(const GradientCase& c, int steps) {
  MechanicalSystem system = c.carried.system;
  if (c.contact) {  // a table through the bar: the lower nodes are in contact
    double zmin = 1e9, zmax = -1e9;
    for (int i = 0; i < system.num_nodes(); ++i) {
      zmin = std::min(zmin, c.carried.x0[3 * i + 2]);
      zmax = std::max(zmax, c.carried.x0[3 * i + 2]);
    }
    ContactPlane plane;
    plane.offset = zmin + 0.3 * (zmax - zmin);
    plane.stiffness = 500;
    plane.transition = 2e-3;
    std::vector<int> nodes(system.num_nodes());
    for (int i = 0; i < system.num_nodes(); ++i) nodes[i] = i;
    system.terms.push_back(std::make_shared<PlaneContactEnergy>(plane, nodes));
  }
  if (c.viscosity > 0) system.viscosity = std::make_shared<const ViscousDamping>(c.carried.mesh, c.viscosity);
  if (c.strain_rate_viscosity > 0)
    system.strain_rate_damping = std::make_shared<const StrainRateDamping>(c.carried.mesh, c.strain_rate_viscosity);
  Problem p;
  p.model = std::make_shared<const StepModel>(system, c.scheme, 0.01);
  p.points = c.carried.points;
  p.initial_history = history_at_rest(c.carried.x0, c.scheme);
  p.initial_controls = c.carried.u0;
  p.num_steps = steps;
  const int last_node = system.num_nodes() - 1;
  p.terms.push_back(test_node_term(last_node, steps, c.carried.x0.segment<3>(3 * last_node) + Vec3(0.05, 0, 0.02), 100, 30));
  p.terms.push_back(test_node_term(0, 2, c.carried.x0.head<3>() + Vec3(0, 0.03, 0), 50, 0));
  p.terms.push_back(test_velocity_term(last_node, steps, Vec3(0, 0.6, -0.8), 0.5));
  p.terms.push_back(test_velocity_term(0, 1, Vec3(1, 0, 0), 0.3));
  for (int k = 0; k < steps; ++k) p.terms.push_back(test_control_term(k, last_node, 2.0, 2.0));
  return p;
}

class TrajectoryGradient : public ::testing::TestWithParam<GradientCase> {};

TEST_P(TrajectoryGradient, AdjointMatchesFiniteDifferencesAndTheSensitivityMatrix) {
  const GradientCase& c = GetParam();
  const int steps = 4;
  const Problem p = make_problem(c, steps);
  const int nc = p.num_controls();
  MatX U(steps, nc);
  for (int k = 0; k < steps; ++k) U.row(k) = (c.carried.u0 + uniform_vector(nc, -0.03, 0.03) * (k + 1)).transpose();

  Trajectory traj = simulate(p, U, true);
  ASSERT_TRUE(traj.ok()) << traj.failure_message(p.time_step());
  const TrajectoryRef t = trajectory_ref(p, traj, U);
  const ObjectiveDerivatives d = objective_derivatives(p, t, false);
  const TrajectoryLinearization lin = linearize(p, traj, U);
  const VecX adjoint = adjoint_gradient(p, traj, lin, d.dO_dX, d.dO_dU);

  auto objective = [&](const VecX& u_flat) {
    const MatX Uf = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(u_flat.data(), steps, nc);
    const Trajectory tr = simulate(p, Uf, false);
    EXPECT_TRUE(tr.ok());
    return objective_value(p, trajectory_ref(p, tr, Uf));
  };
  const VecX u_flat = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 1>>(
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>(U).data(), steps * nc);
  const FdReport r = check_gradient(objective, u_flat, adjoint, {.step = 1e-6});
  std::printf("[dO/dU] %s: relative error vs central differences %.2e\n", c.name.c_str(), r.relative_error);
  EXPECT_TRUE(r.passes(1e-5)) << c.name << ": " << r.summary();

  const MatX S = sensitivity_matrix(p, traj, lin);
  const VecX via_S = S.transpose() * d.dO_dX + d.dO_dU;
  EXPECT_LT((via_S - adjoint).norm(), 1e-10 * adjoint.norm()) << c.name;

  // The multi right-hand-side adjoint passes (Gauss–Newton's rows of S) against the forward pass's S.
  const int nx = p.num_dofs();
  const std::vector<int> rows{3, nx + 7, 2 * nx + 1, (steps - 1) * nx + nx - 2};
  const MatX S_rows = sensitivity_rows(p, traj, lin, rows);
  MatX W(rows.size(), 2);
  W.col(0) = uniform_vector(static_cast<int>(rows.size()), -1, 1);
  W.col(1) = uniform_vector(static_cast<int>(rows.size()), -1, 1);
  const MatX S_comb = sensitivity_combinations(p, traj, lin, rows, W);
  MatX S_expected(rows.size(), S.cols());
  for (size_t r = 0; r < rows.size(); ++r) S_expected.row(static_cast<Eigen::Index>(r)) = S.row(rows[r]);
  EXPECT_LT((S_rows - S_expected).norm(), 1e-10 * S_expected.norm()) << c.name;
  EXPECT_LT((S_comb - W.transpose() * S_expected).norm(), 1e-10 * S_expected.norm()) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Rollouts, TrajectoryGradient, ::testing::ValuesIn(gradient_cases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace fling::testing
