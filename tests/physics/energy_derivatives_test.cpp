// SPDX-License-Identifier: MIT
// Every energy term, every case of the factory: gradient, Hessian, the Hessian's directional derivative,
// anchor Jacobian and the anchor contractions of the third derivative against central differences; the projected Hessian is PSD and the
// pattern protocol is respected.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <limits>

#include "fling/core/finite_diff.hpp"
#include "support/energy_cases.hpp"
#include "support/random.hpp"

namespace fling::testing {
namespace {

class EnergyDerivatives : public ::testing::TestWithParam<EnergyCase> {};

VecX gradient_of(const EnergyTerm& term, const VecX& x, const VecX& a) {
  VecX g = VecX::Zero(x.size());
  term.add_gradient(x, a, g);
  return g;
}

TEST_P(EnergyDerivatives, GradientMatchesFiniteDifferences) {
  const EnergyCase& c = GetParam();
  auto f = [&](const VecX& x) { return c.term->value(x, c.anchors); };
  const FdReport r = check_gradient(f, c.x, gradient_of(*c.term, c.x, c.anchors), {.step = c.fd_step});
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
}

// One pass (what every trial point of a step's Newton solve evaluates) gives the two passes' values bit for
// bit, adds to g like add_gradient, and says +inf where the value does (an inverted tet).
TEST_P(EnergyDerivatives, ValueAndGradientInOnePassAreTheTwoPasses) {
  const EnergyCase& c = GetParam();
  const VecX offset = VecX::LinSpaced(c.x.size(), -1.0, 1.0);
  VecX g = offset;
  const double value = c.term->add_value_and_gradient(c.x, c.anchors, g);
  EXPECT_EQ(value, c.term->value(c.x, c.anchors)) << c.name;
  VecX expected = offset;
  c.term->add_gradient(c.x, c.anchors, expected);
  EXPECT_EQ(g, expected) << c.name;
  if (c.name.rfind("elastic", 0) == 0) {  // flip the first tet's first corner through its opposite face
    VecX inverted = c.x;
    inverted.head<3>() = 3.0 * c.x.segment<3>(3) - 2.0 * c.x.head<3>();
    const double inf = std::numeric_limits<double>::infinity();
    ASSERT_EQ(c.term->value(inverted, c.anchors), inf) << c.name << ": no tet inverted";
    EXPECT_EQ(c.term->add_value_and_gradient(inverted, c.anchors, g), inf) << c.name;
  }
}

TEST_P(EnergyDerivatives, HessianMatchesFiniteDifferences) {
  const EnergyCase& c = GetParam();
  auto grad = [&](const VecX& x) { return gradient_of(*c.term, x, c.anchors); };
  const MatX H = dense_hessian(*c.term, c.x, c.anchors, HessianMode::exact);
  const FdReport r = check_jacobian(grad, c.x, H, {.step = c.fd_step});
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
  EXPECT_LT((H - H.transpose()).norm(), 1e-10 * (1.0 + H.norm())) << c.name << ": Hessian not symmetric";
}

TEST_P(EnergyDerivatives, AnchorJacobianMatchesFiniteDifferences) {
  const EnergyCase& c = GetParam();
  if (c.anchors.size() == 0) {  // a term without anchors declares no anchor-Jacobian entries
    std::vector<SparseEntry> pattern;
    c.term->anchor_jacobian_pattern(pattern);
    EXPECT_TRUE(pattern.empty()) << c.name;
    return;
  }
  auto grad = [&](const VecX& a) { return gradient_of(*c.term, c.x, a); };
  const FdReport r = check_jacobian(grad, c.anchors, dense_anchor_jacobian(*c.term, c.x, c.anchors), {.step = c.fd_step});
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
}

TEST_P(EnergyDerivatives, AnchorSecondContractionsMatchFiniteDifferences) {
  // ∂(λᵀ∇ₓE)/∂a = Aᵀλ with A the (separately tested) anchor Jacobian; its derivatives in a and in x are the
  // two contractions of the third derivative.
  const EnergyCase& c = GetParam();
  if (c.anchors.size() == 0) GTEST_SKIP() << c.name << " reads no anchors";
  const VecX lambda = uniform_vector(static_cast<int>(c.x.size()), -1.0, 1.0);
  auto mu = [&](const VecX& x, const VecX& a) -> VecX {
    return dense_anchor_jacobian(*c.term, x, a).transpose() * lambda;
  };
  const Eigen::Index na = c.anchors.size(), nx = c.x.size();
  const MatX pre_aa = MatX::Constant(na, na, 0.5), pre_xa = MatX::Constant(nx, na, -0.5);
  MatX d2_aa = pre_aa, d2_xa = pre_xa;  // the method adds
  c.term->add_anchor_second_contractions(c.x, c.anchors, lambda, d2_aa, d2_xa);
  d2_aa -= pre_aa;
  d2_xa -= pre_xa;

  const FdReport r_aa =
      check_jacobian([&](const VecX& a) { return mu(c.x, a); }, c.anchors, d2_aa, {.step = c.fd_step});
  EXPECT_TRUE(r_aa.passes(1e-6)) << c.name << ", d2_aa: " << r_aa.summary();
  const FdReport r_xa =
      check_jacobian([&](const VecX& x) { return mu(x, c.anchors); }, c.x, d2_xa.transpose(), {.step = c.fd_step});
  EXPECT_TRUE(r_xa.passes(1e-6)) << c.name << ", d2_xa: " << r_xa.summary();
  EXPECT_LT((d2_aa - d2_aa.transpose()).norm(), 1e-10 * (1.0 + d2_aa.norm())) << c.name << ": d2_aa not symmetric";
}

TEST_P(EnergyDerivatives, HessianDirectionalMatchesFiniteDifferences) {
  // d/dε ∇²E(x + εv): central differences in ε of the (separately tested) assembled Hessian, random v. The
  // values must come in the Hessian's pattern order (dense_hessian_directional places them by that pattern).
  const EnergyCase& c = GetParam();
  const VecX v = uniform_vector(static_cast<int>(c.x.size()), -1.0, 1.0);
  const Eigen::Index n = c.x.size();
  auto H = [&](const VecX& e) -> VecX {
    const MatX h = dense_hessian(*c.term, c.x + e[0] * v, c.anchors, HessianMode::exact);
    return Eigen::Map<const VecX>(h.data(), n * n);
  };
  const MatX T = dense_hessian_directional(*c.term, c.x, c.anchors, v);
  const FdReport r = check_jacobian(H, VecX::Zero(1), Eigen::Map<const VecX>(T.data(), n * n), {.step = c.fd_step});
  EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
  EXPECT_LT((T - T.transpose()).norm(), 1e-10 * (1.0 + T.norm())) << c.name << ": not symmetric";
  // Linear in v.
  const MatX T2 = dense_hessian_directional(*c.term, c.x, c.anchors, -2.5 * v);
  EXPECT_LT((T2 + 2.5 * T).norm(), 1e-12 * (1.0 + T.norm())) << c.name << ": not linear in v";
}

TEST_P(EnergyDerivatives, ProjectedHessianIsPositiveSemiDefinite) {
  const EnergyCase& c = GetParam();
  const MatX H = dense_hessian(*c.term, c.x, c.anchors, HessianMode::projected);
  if (H.size() == 0) return;
  const double min_eig = Eigen::SelfAdjointEigenSolver<MatX>(H).eigenvalues().minCoeff();
  EXPECT_GE(min_eig, -1e-9 * (1.0 + H.norm())) << c.name;
}

TEST_P(EnergyDerivatives, PatternIsFixed) {
  // The number of entries written does not depend on the configuration (fixed sparsity for CHOLMOD).
  const EnergyCase& c = GetParam();
  std::vector<SparseEntry> p1, p2;
  c.term->hessian_pattern(p1);
  c.term->hessian_pattern(p2);
  ASSERT_EQ(p1.size(), p2.size());
  for (const auto& e : p1) {
    EXPECT_GE(e.row, 0);
    EXPECT_LT(e.row, c.x.size());
    EXPECT_GE(e.col, 0);
    EXPECT_LT(e.col, c.x.size());
  }
}

INSTANTIATE_TEST_SUITE_P(AllEnergies, EnergyDerivatives, ::testing::ValuesIn(all_energy_cases()),
                         [](const ::testing::TestParamInfo<EnergyCase>& info) { return info.param.name; });

}  // namespace
}  // namespace fling::testing
