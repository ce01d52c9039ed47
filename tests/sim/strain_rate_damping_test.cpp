// SPDX-License-Identifier: MIT
// Rotation-free (Green strain rate) damping: Ψ's gradient, Hessian and lag blocks against central differences
// on a bent, rotated bar; exact invariance under large rigid rotations; the step residual's blocks; the step
// solve lands on g = 0, damps vibration and leaves a free spin alone (where Kelvin–Voigt on Ḟ brakes it).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "fling/core/finite_diff.hpp"
#include "fling/mesh/box_mesh.hpp"
#include "fling/sim/rollout.hpp"
#include "support/random.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

const TetMesh& bar_mesh() {
  static const TetMesh mesh = box_mesh(4, 2, 2, Vec3(0.15, 0.03, 0.03));
  return mesh;
}

/// The rest bar rotated by R, bent (z grows with x²) and perturbed: a non-trivial F in every tet.
VecX deformed_bar(const Mat3& R, double bend, double noise) {
  const TetMesh& mesh = bar_mesh();
  VecX x(3 * mesh.num_nodes());
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    Vec3 p = mesh.rest.row(i).transpose();
    p.z() += bend * p.x() * p.x();
    x.segment<3>(3 * i) = R * p + Vec3(0.1, -0.2, 0.3);
  }
  return x + uniform_vector(static_cast<int>(x.size()), -noise, noise);
}

MatX dense_hessian(const StrainRateDamping& d, const VecX& x, double w0, const TetStrains& lag, HessianMode mode) {
  std::vector<SparseEntry> entries;
  d.hessian_pattern(entries);
  std::vector<double> values(entries.size());
  d.hessian_values(x, w0, lag, mode, values.data());
  MatX H = MatX::Zero(x.size(), x.size());
  for (size_t e = 0; e < entries.size(); ++e) H(entries[e].row, entries[e].col) += values[e];
  return H;
}

TEST(StrainRateDamping, GradientHessianAndLagBlocksMatchFiniteDifferences) {
  const StrainRateDamping damping(bar_mesh(), 30.0);
  const double w0 = 1.5 / 0.01, w1 = -2.0 / 0.01, w2 = 0.5 / 0.01;  // BDF2 at h = 10 ms
  const VecX x_lag1 = deformed_bar(random_rotation(), 2.0, 2e-3);
  const VecX x_lag2 = deformed_bar(random_rotation(), 1.0, 2e-3);
  const VecX x = deformed_bar(random_rotation(), 3.0, 2e-3);
  TetStrains lag;
  damping.add_strain(x_lag1, w1, lag);
  damping.add_strain(x_lag2, w2, lag);

  const auto gradient_at = [&](const VecX& at, const TetStrains& l) {
    VecX g = VecX::Zero(at.size());
    damping.add_gradient(at, w0, l, g);
    return g;
  };
  const FdReport rg = check_gradient([&](const VecX& v) { return damping.value(v, w0, lag); }, x, gradient_at(x, lag));
  EXPECT_TRUE(rg.passes(1e-7)) << rg.summary();
  const MatX H = dense_hessian(damping, x, w0, lag, HessianMode::exact);
  const FdReport rh = check_jacobian([&](const VecX& v) { return gradient_at(v, lag); }, x, H);
  EXPECT_TRUE(rh.passes(1e-6)) << rh.summary();
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());

  // ∂∇Ψ/∂x_lag1 (through L's w₁E(x_lag1)), column by column, and its transpose.
  const int n = static_cast<int>(x.size());
  MatX B(n, n), Bt(n, n);
  for (int c = 0; c < n; ++c) {
    VecX e = VecX::Zero(n), col = VecX::Zero(n), col_t = VecX::Zero(n);
    e[c] = 1.0;
    damping.add_lag_product(x, x_lag1, w1, e, 1.0, col, false);
    damping.add_lag_product(x, x_lag1, w1, e, 1.0, col_t, true);
    B.col(c) = col;
    Bt.col(c) = col_t;
  }
  const auto gradient_of_lag = [&](const VecX& v) {
    TetStrains l;
    damping.add_strain(v, w1, l);
    damping.add_strain(x_lag2, w2, l);
    return gradient_at(x, l);
  };
  const FdReport rb = check_jacobian(gradient_of_lag, x_lag1, B);
  EXPECT_TRUE(rb.passes(1e-6)) << rb.summary();
  EXPECT_LT((Bt - B.transpose()).norm(), 1e-12 * B.norm());
  EXPECT_GT((B - B.transpose()).norm(), 1e-3 * B.norm());  // not symmetric: the adjoint must take Bᵀ
}

MatX dense_of(const StrainRateDamping& d, const std::vector<double>& values, int n) {
  std::vector<SparseEntry> entries;
  d.hessian_pattern(entries);
  MatX M = MatX::Zero(n, n);
  for (size_t e = 0; e < entries.size(); ++e) M(entries[e].row, entries[e].col) += values[e];
  return M;
}

TEST(StrainRateDamping, TensorTermsAreTheDerivativesOfTheAdjointWeightedBlocks) {
  const StrainRateDamping damping(bar_mesh(), 30.0);
  const double w0 = 1.5 / 0.01, w1 = -2.0 / 0.01;
  const VecX x = deformed_bar(random_rotation(), 3.0, 2e-3);
  const VecX x_lag = deformed_bar(random_rotation(), 1.0, 2e-3);
  const int n = static_cast<int>(x.size());
  const VecX lambda = uniform_vector(n, -1, 1);
  const auto lag_of = [&](const VecX& v) {
    TetStrains l;
    damping.add_strain(v, w1, l);
    return l;
  };
  std::vector<SparseEntry> entries;
  damping.hessian_pattern(entries);
  std::vector<double> T(entries.size()), cross(entries.size()), own(entries.size());
  damping.tensor_values(x, w0, lambda, T.data());
  damping.lag_tensor_values(x, x_lag, w1, lambda, cross.data(), own.data());
  // ∂(∇²Ψ λ)/∂x, ∂(∇²Ψ λ)/∂x_lag (∇²Ψ symmetric: it is ∂(λᵀ∇Ψ)/∂x's derivative) and ∂(B_lagᵀλ)/∂x_lag.
  const auto hessian_times_lambda = [&](const VecX& at, const VecX& lag_state) {
    return VecX(dense_hessian(damping, at, w0, lag_of(lag_state), HessianMode::exact) * lambda);
  };
  const FdReport r0 = check_jacobian([&](const VecX& v) { return hessian_times_lambda(v, x_lag); }, x, dense_of(damping, T, n));
  EXPECT_TRUE(r0.passes(1e-6)) << "x x: " << r0.summary();
  const FdReport rc = check_jacobian([&](const VecX& v) { return hessian_times_lambda(x, v); }, x_lag, dense_of(damping, cross, n));
  EXPECT_TRUE(rc.passes(1e-6)) << "x x_lag: " << rc.summary();
  const auto lag_block_t_lambda = [&](const VecX& v) {
    VecX out = VecX::Zero(n);
    damping.add_lag_product(x, v, w1, lambda, 1.0, out, true);
    return out;
  };
  const FdReport ro = check_jacobian(lag_block_t_lambda, x_lag, dense_of(damping, own, n));
  EXPECT_TRUE(ro.passes(1e-6)) << "x_lag x_lag: " << ro.summary();
}

TEST(StrainRateDamping, ProjectedHessianIsPositiveSemiDefinite) {
  const StrainRateDamping damping(bar_mesh(), 30.0);
  const double w0 = 100.0;
  TetStrains lag;  // a strain rate with negative eigenvalues: the state moves back toward rest
  damping.add_strain(deformed_bar(Mat3::Identity(), 6.0, 3e-3), -w0, lag);
  const VecX x = deformed_bar(Mat3::Identity(), 1.0, 3e-3);
  const auto min_eigenvalue = [&](HessianMode mode) {
    const MatX H = dense_hessian(damping, x, w0, lag, mode);
    return Eigen::SelfAdjointEigenSolver<MatX>(H).eigenvalues().minCoeff() / H.norm();
  };
  EXPECT_LT(min_eigenvalue(HessianMode::exact), -1e-6);  // the geometric term is indefinite here
  EXPECT_GT(min_eigenvalue(HessianMode::projected), -1e-12);
}

TEST(StrainRateDamping, LargeRigidRotationsCostNothing) {
  const StrainRateDamping damping(bar_mesh(), 30.0);
  const VecX shape = deformed_bar(Mat3::Identity(), 2.0, 1e-3);
  const auto rotated = [&](const Mat3& R, const Vec3& shift) {
    VecX y(shape.size());
    for (Eigen::Index i = 0; i < shape.size(); i += 3) y.segment<3>(i) = R * shape.segment<3>(i) + shift;
    return y;
  };
  // BDF2 over three states a quarter turn apart: Ė = 0, so no force and no dissipation.
  const double h = 0.01, w0 = 1.5 / h;
  const Mat3 quarter = Eigen::AngleAxisd(M_PI / 2, Vec3(0.3, 0.9, -0.2).normalized()).toRotationMatrix();
  TetStrains lag;
  damping.add_strain(rotated(quarter, Vec3(0.1, 0, 0)), -2.0 / h, lag);
  damping.add_strain(rotated(quarter * quarter, Vec3(0, 0.2, 0)), 0.5 / h, lag);
  const VecX x = rotated(Mat3::Identity(), Vec3::Zero());
  VecX g = VecX::Zero(x.size());
  damping.add_gradient(x, w0, lag, g);
  VecX kv_force = VecX::Zero(x.size());  // Kelvin–Voigt at the same backward-difference velocity
  ViscousDamping(bar_mesh(), 30.0).add_product((1.5 * x - 2.0 * rotated(quarter, Vec3(0.1, 0, 0)) +
                                                0.5 * rotated(quarter * quarter, Vec3(0, 0.2, 0))) / h,
                                               kv_force);
  EXPECT_LT(g.norm(), 1e-10 * kv_force.norm());
  EXPECT_LT(damping.value(x, w0, lag), 1e-20);
}

struct DampedBar {
  MechanicalSystem system;
  VecX x0, anchors;
  DampedBar(double strain_rate_eta, double kv_eta, bool clamped) {
    ElasticBodySpec spec;
    if (clamped) spec.clamped = nodes_at_min_x(bar_mesh());
    if (!clamped) spec.gravity = Vec3::Zero();
    system = elastic_body(bar_mesh(), spec);
    if (strain_rate_eta > 0) system.strain_rate_damping = std::make_shared<const StrainRateDamping>(bar_mesh(), strain_rate_eta);
    if (kv_eta > 0) system.viscosity = std::make_shared<const ViscousDamping>(bar_mesh(), kv_eta);
    x0 = flatten(bar_mesh().rest);
    anchors = rest_anchors(bar_mesh(), spec);
  }
};

class StrainRateStep : public ::testing::TestWithParam<const char*> {
 protected:
  BdfScheme scheme() const { return std::string(GetParam()) == "bdf1" ? BdfScheme::bdf1() : BdfScheme::bdf2(); }
};

TEST_P(StrainRateStep, ResidualBlocksMatchFiniteDifferences) {
  const DampedBar bar(200.0, 0.0, true);
  const double h = 0.01;
  const StepModel model(bar.system, scheme().with_damping(2.0, h), h);
  const int k = model.scheme().history_size();
  std::vector<VecX> states(k + 1);
  for (int l = 0; l <= k; ++l) states[l] = deformed_bar(random_rotation(), 1.0 + l, 2e-3);
  std::vector<const VecX*> ptr(k + 1);
  for (int l = 0; l <= k; ++l) ptr[l] = &states[l];
  auto g_of = [&](int which, const VecX& x) {
    std::vector<const VecX*> p = ptr;
    p[which] = &x;
    VecX g;
    model.residual(p, bar.anchors, g);
    return g;
  };
  SpMat A = model.pattern().hessian_structure();
  AssemblyScratch scratch;
  model.step_jacobian(ptr, bar.anchors, A, scratch);
  const FdReport r0 = check_jacobian([&](const VecX& x) { return g_of(0, x); }, states[0], MatX(A), {.step = 1e-7});
  EXPECT_TRUE(r0.passes(1e-6)) << "dg/dx_{i+1}: " << r0.summary();
  const int n = static_cast<int>(states[0].size());
  const MatX I = MatX::Identity(n, n);
  for (int l = 1; l <= k; ++l) {
    MatX B = MatX::Zero(n, n), Bt = MatX::Zero(n, n);
    model.add_lag_block_times(ptr, l, I, 1.0, B, false);
    model.add_lag_block_times(ptr, l, I, 1.0, Bt, true);
    const FdReport r = check_jacobian([&](const VecX& x) { return g_of(l, x); }, states[l], B, {.step = 1e-7});
    EXPECT_TRUE(r.passes(1e-6)) << "lag " << l << ": " << r.summary();
    EXPECT_LT((Bt - B.transpose()).norm(), 1e-12 * B.norm()) << "lag " << l;
  }
}

double kinetic_energy(const StepModel& model, const Trajectory& t, int k, double h) {
  const VecX v = (t.states[k] - t.states[k - 1]) / h;
  return 0.5 * v.cwiseAbs2().dot(model.mass_diagonal());
}

TEST_P(StrainRateStep, TheStepSolvesTheResidualDampsVibrationAndLeavesASpinAlone) {
  const double h = 0.005;
  const int steps = 40;
  // A clamped bar set vibrating: g = 0 at every step, and the damping takes the motion's energy.
  const auto vibration = [&](double eta) {
    const DampedBar bar(eta, 0.0, true);
    const StepModel model(bar.system, scheme(), h);
    History history = history_at_rest(bar.x0, model.scheme());
    for (size_t j = 1; j < history.size(); ++j)
      for (int i = 0; i < bar_mesh().num_nodes(); ++i) history[j][3 * i + 2] -= 0.02 * j * bar_mesh().rest(i, 0);
    const Trajectory t = rollout(model, history, std::vector<VecX>(steps, bar.anchors));
    EXPECT_TRUE(t.ok()) << t.failure_message(h);
    std::vector<const VecX*> ptr(model.scheme().history_size() + 1);
    for (int i = 0; i < t.num_steps(); ++i) {
      for (size_t l = 0; l < ptr.size(); ++l) ptr[l] = &t.state(i + 1 - static_cast<int>(l));
      VecX g;
      model.residual(ptr, bar.anchors, g);
      EXPECT_LT(g.norm(), 1e-6 * model.force_scale()) << "step " << i;
    }
    double kinetic = 0;
    for (int k = 1; k <= t.num_steps(); ++k) kinetic += kinetic_energy(model, t, k, h);
    return kinetic;
  };
  EXPECT_LT(vibration(300.0), 0.5 * vibration(0.0));

  // A free bar (no gravity, no clamp) spinning at 20 rad/s: strain-rate damping keeps what the undamped
  // step keeps; Kelvin–Voigt with the same η brakes the rotation.
  const auto spin_energy = [&](double strain_rate_eta, double kv_eta) {
    const DampedBar bar(strain_rate_eta, kv_eta, false);
    const StepModel model(bar.system, scheme(), h);
    History history = history_at_rest(bar.x0, model.scheme());
    const Vec3 centre = bar_mesh().rest.colwise().mean().transpose();
    for (size_t j = 1; j < history.size(); ++j) {
      const Mat3 R = Eigen::AngleAxisd(-20.0 * h * static_cast<double>(j), Vec3::UnitZ()).toRotationMatrix();
      for (int i = 0; i < bar_mesh().num_nodes(); ++i)
        history[j].segment<3>(3 * i) = centre + R * (bar.x0.segment<3>(3 * i) - centre);
    }
    const Trajectory t = rollout(model, history, std::vector<VecX>(steps, bar.anchors));
    EXPECT_TRUE(t.ok()) << t.failure_message(h);
    return kinetic_energy(model, t, t.num_steps(), h);
  };
  const double undamped = spin_energy(0.0, 0.0);
  EXPECT_NEAR(spin_energy(300.0, 0.0), undamped, 0.02 * undamped);
  EXPECT_LT(spin_energy(0.0, 300.0), 0.8 * undamped);
}

INSTANTIATE_TEST_SUITE_P(Schemes, StrainRateStep, ::testing::Values("bdf1", "bdf2"));

}  // namespace
}  // namespace fling::testing
