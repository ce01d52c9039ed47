// SPDX-License-Identifier: MIT
// Viscous (Kelvin–Voigt) material damping in the step: D against the dissipation potential, the step
// residual's blocks ∂g/∂x_{i+1} and ∂g/∂x_{i+1−l} = (c_l/h²)M + (b_l/h)D against central differences of g, the
// step's minimization lands on g = 0, and the damping dissipates.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <memory>

#include "fling/core/finite_diff.hpp"
#include "fling/mesh/box_mesh.hpp"
#include "fling/sim/rollout.hpp"
#include "support/random.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

struct ViscousBar {
  TetMesh mesh = box_mesh(4, 2, 2, Vec3(0.15, 0.03, 0.03));
  MechanicalSystem system;
  VecX x0;
  explicit ViscousBar(double eta) {
    ElasticBodySpec spec;
    spec.clamped = nodes_at_min_x(mesh);
    system = elastic_body(mesh, spec);
    if (eta > 0) system.viscosity = std::make_shared<const ViscousDamping>(mesh, eta);
    x0 = flatten(mesh.rest);
  }
  VecX anchors() const {
    ElasticBodySpec spec;
    spec.clamped = nodes_at_min_x(mesh);
    return rest_anchors(mesh, spec);
  }
};

TEST(ViscousDamping, MatrixIsTheDissipationsHessianAndIgnoresTranslations) {
  const ViscousBar bar(40.0);
  const StepModel model(bar.system, BdfScheme::bdf2(), 0.01);
  const MatX D = model.viscous_matrix();
  const VecX v = uniform_vector(static_cast<int>(bar.x0.size()), -1, 1);
  const FdReport r = check_gradient([&](const VecX& w) { return bar.system.viscosity->dissipation(w); }, v, D * v);
  EXPECT_TRUE(r.passes(1e-7)) << r.summary();
  VecX Dv = VecX::Zero(v.size());
  bar.system.viscosity->add_product(v, Dv);
  EXPECT_LT((Dv - D * v).norm(), 1e-12 * Dv.norm());
  VecX translation(v.size());
  for (Eigen::Index i = 0; i < v.size(); i += 3) translation.segment<3>(i) = Vec3(0.3, -0.2, 0.5);
  EXPECT_LT((D * translation).norm(), 1e-12 * D.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(D).eigenvalues().minCoeff(), -1e-10 * D.norm());
}

class ViscousStep : public ::testing::TestWithParam<const char*> {
 protected:
  BdfScheme scheme() const { return std::string(GetParam()) == "bdf1" ? BdfScheme::bdf1() : BdfScheme::bdf2(); }
};

TEST_P(ViscousStep, BlocksMatchFiniteDifferencesOfTheResidual) {
  const ViscousBar bar(40.0);
  const double h = 0.01;
  const StepModel model(bar.system, scheme().with_damping(2.0, h), h);
  const int k = model.scheme().history_size();
  std::vector<VecX> states(k + 1);
  for (VecX& s : states) s = bar.x0 + uniform_vector(static_cast<int>(bar.x0.size()), -2e-3, 2e-3);
  const VecX a = bar.anchors();
  auto g_of = [&](int which, const VecX& x) {
    std::vector<const VecX*> ptr(k + 1);
    for (int l = 0; l <= k; ++l) ptr[l] = l == which ? &x : &states[l];
    VecX g;
    model.residual(ptr, a, g);
    return g;
  };
  SpMat A = model.pattern().hessian_structure();
  AssemblyScratch scratch;
  std::vector<const VecX*> state_ptrs;
  for (const VecX& s : states) state_ptrs.push_back(&s);
  model.step_jacobian(state_ptrs, a, A, scratch);
  const FdReport r0 = check_jacobian([&](const VecX& x) { return g_of(0, x); }, states[0], MatX(A), {.step = 1e-7});
  EXPECT_TRUE(r0.passes(1e-6)) << "dg/dx_{i+1}: " << r0.summary();
  for (int l = 1; l <= k; ++l) {
    SpMat B = model.pattern().hessian_structure();
    model.lag_block(l, B);
    const FdReport r = check_jacobian([&](const VecX& x) { return g_of(l, x); }, states[l], MatX(B), {.step = 1e-7});
    EXPECT_TRUE(r.passes(1e-6)) << "lag " << l << ": " << r.summary();
    const MatX I = MatX::Identity(bar.x0.size(), bar.x0.size());
    MatX product = MatX::Zero(I.rows(), I.cols());
    model.add_lag_block_times(state_ptrs, l, I, 1.0, product, false);
    EXPECT_LT((product - MatX(B)).norm(), 1e-12 * product.norm()) << "lag " << l;
    VecX column = VecX::Zero(I.rows());
    model.add_lag_block_times(state_ptrs, l, VecX(I.col(5)), 1.0, column, true);  // D symmetric: Bᵀ = B
    EXPECT_LT((column - MatX(B).col(5)).norm(), 1e-12 * product.norm()) << "lag " << l;
  }
  EXPECT_NE(model.viscous_weight(1), 0.0);
}

TEST_P(ViscousStep, TheMinimizationSolvesTheDampedResidualAndDissipates) {
  const double h = 0.01;
  auto kinetic_after = [&](double eta) {
    const ViscousBar bar(eta);
    const StepModel model(bar.system, scheme(), h);
    History history = history_at_rest(bar.x0, model.scheme());
    for (size_t j = 1; j < history.size(); ++j)  // moving upwards, bending: the free end faster
      for (int i = 0; i < bar.mesh.num_nodes(); ++i) history[j][3 * i + 2] -= 0.02 * j * bar.mesh.rest(i, 0);
    const Trajectory t = rollout(model, history, std::vector<VecX>(30, bar.anchors()));
    EXPECT_TRUE(t.ok()) << t.failure_message(h);
    // g = 0 at every step: the minimization's gradient is the residual, damping included.
    std::vector<const VecX*> ptr(model.scheme().history_size() + 1);
    for (int i = 0; i < t.num_steps(); ++i) {
      for (size_t l = 0; l < ptr.size(); ++l) ptr[l] = &t.state(i + 1 - static_cast<int>(l));
      VecX g;
      model.residual(ptr, bar.anchors(), g);
      EXPECT_LT(g.norm(), 1e-6 * model.force_scale()) << "step " << i;
    }
    double kinetic = 0;  // summed over the steps: the motion's energy before it settles
    for (size_t k = 1; k < t.states.size(); ++k) {
      const VecX v = (t.states[k] - t.states[k - 1]) / h;
      kinetic += 0.5 * v.cwiseAbs2().dot(model.mass_diagonal());
    }
    return kinetic;
  };
  EXPECT_LT(kinetic_after(200.0), 0.5 * kinetic_after(0.0));
}

INSTANTIATE_TEST_SUITE_P(Schemes, ViscousStep, ::testing::Values("bdf1", "bdf2"));

}  // namespace
}  // namespace fling::testing
