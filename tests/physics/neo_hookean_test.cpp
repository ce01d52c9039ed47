// SPDX-License-Identifier: MIT
#include "fling/physics/neo_hookean.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "fling/core/finite_diff.hpp"
#include "support/random.hpp"

namespace fling::testing {
namespace {

constexpr double kMu = 35714, kKappa = 166667;  // the paper's cloth (Table I)

Mat3 random_deformation(double stretch) { return stretch * Mat3::Identity() + 0.2 * Mat3::Random(); }
Mat3 unvec(const VecX& f) { return Eigen::Map<const Mat3>(f.data()); }
VecX vec(const Mat3& F) { return Eigen::Map<const Vec9>(F.data()); }

TEST(NeoHookean, RestStateHasZeroEnergyAndStress) {
  EXPECT_NEAR(neo_hookean_energy(Mat3::Identity(), kMu, kKappa), 0.0, 1e-12);
  EXPECT_LT(neo_hookean_stress(Mat3::Identity(), kMu, kKappa).norm(), 1e-9);
}

TEST(NeoHookean, InvertedIsInfinite) {
  Mat3 F = Mat3::Identity();
  F(2, 2) = -0.1;
  EXPECT_TRUE(std::isinf(neo_hookean_energy(F, kMu, kKappa)));
  F(2, 2) = 0.0;
  EXPECT_TRUE(std::isinf(neo_hookean_energy(F, kMu, kKappa)));
}

TEST(NeoHookean, RotationInvariant) {
  for (int trial = 0; trial < 10; ++trial) {
    const Mat3 F = random_deformation(1.0);
    const Mat3 R = random_rotation();
    EXPECT_NEAR(neo_hookean_energy(R * F, kMu, kKappa), neo_hookean_energy(F, kMu, kKappa),
                1e-9 * std::abs(neo_hookean_energy(F, kMu, kKappa)));
  }
}

TEST(NeoHookean, StressAndHessianMatchFiniteDifferences) {
  for (double stretch : {0.6, 1.0, 1.4}) {
    const Mat3 F = random_deformation(stretch);
    ASSERT_GT(F.determinant(), 0);
    auto psi = [](const VecX& f) { return neo_hookean_energy(unvec(f), kMu, kKappa); };
    auto P = [](const VecX& f) { return vec(neo_hookean_stress(unvec(f), kMu, kKappa)); };
    const FdReport g = check_gradient(psi, vec(F), vec(neo_hookean_stress(F, kMu, kKappa)));
    EXPECT_TRUE(g.passes(1e-7)) << g.summary();
    const FdReport h = check_jacobian(P, vec(F), neo_hookean_hessian(F, kMu, kKappa));
    EXPECT_TRUE(h.passes(1e-7)) << h.summary();
  }
}

TEST(NeoHookean, HessianDirectionalMatchesFiniteDifferences) {
  // d/dε ∂²Ψ/∂F²(F + ε dF): central differences of the (separately tested) 9×9 Hessian along dF.
  for (double stretch : {0.6, 1.0, 1.4}) {
    const Mat3 F = random_deformation(stretch);
    const Mat3 dF = Mat3::Random();
    ASSERT_GT(F.determinant(), 0);
    auto H = [&](const VecX& e) -> VecX {
      const Mat9 h = neo_hookean_hessian(F + e[0] * dF, kMu, kKappa);
      return Eigen::Map<const VecX>(h.data(), 81);
    };
    const Mat9 dH = neo_hookean_hessian_directional(F, dF, kMu, kKappa);
    const FdReport r = check_jacobian(H, VecX::Zero(1), Eigen::Map<const VecX>(dH.data(), 81));
    EXPECT_TRUE(r.passes(1e-7)) << r.summary();
    EXPECT_LT((dH - dH.transpose()).norm(), 1e-10 * dH.norm());
  }
}

TEST(NeoHookean, SmallStrainLimitIsLinearElasticityWithLameLambdaKappa) {
  // Ψ ≈ μ ε:ε + κ/2 (tr ε)² for F = I + ε, ε symmetric and small: κ acts as Lamé's λ.
  Mat3 eps = 1e-5 * Mat3::Random();
  eps = 0.5 * (eps + eps.transpose()).eval();
  const double linear = kMu * eps.squaredNorm() + 0.5 * kKappa * eps.trace() * eps.trace();
  EXPECT_NEAR(neo_hookean_energy(Mat3::Identity() + eps, kMu, kKappa), linear, 1e-4 * linear);
}

TEST(NeoHookean, TetKernelsMatchFiniteDifferences) {
  const TetRest rest = make_tet_rest(Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 0.08, 0.01), Vec3(0.02, 0.01, 0.05));
  ASSERT_GT(rest.volume, 0);
  Eigen::Matrix<double, 3, 4> X;
  X << 0, 0.11, 0.01, 0.02, 0, 0.01, 0.07, 0.015, 0, 0, 0.012, 0.055;
  const VecX x0 = Eigen::Map<const Vec12>(X.data());
  auto unflat = [](const VecX& x) { return Eigen::Matrix<double, 3, 4>(Eigen::Map<const Eigen::Matrix<double, 3, 4>>(x.data())); };
  auto E = [&](const VecX& x) { return tet_energy(unflat(x), rest, kMu, kKappa); };
  auto G = [&](const VecX& x) { return VecX(tet_gradient(unflat(x), rest, kMu, kKappa)); };
  const FdReport g = check_gradient(E, x0, tet_gradient(X, rest, kMu, kKappa));
  EXPECT_TRUE(g.passes(1e-7)) << g.summary();
  const FdReport h = check_jacobian(G, x0, tet_hessian(X, rest, kMu, kKappa, false));
  EXPECT_TRUE(h.passes(1e-7)) << h.summary();
  const Eigen::Matrix<double, 3, 4> dX = 0.01 * Eigen::Matrix<double, 3, 4>::Random();
  auto K = [&](const VecX& e) -> VecX {
    const Mat12 k = tet_hessian(X + e[0] * dX, rest, kMu, kKappa, false);
    return Eigen::Map<const VecX>(k.data(), 144);
  };
  const Mat12 dK = tet_hessian_directional(X, dX, rest, kMu, kKappa);
  const FdReport d = check_jacobian(K, VecX::Zero(1), Eigen::Map<const VecX>(dK.data(), 144));
  EXPECT_TRUE(d.passes(1e-7)) << d.summary();
}

}  // namespace
}  // namespace fling::testing
