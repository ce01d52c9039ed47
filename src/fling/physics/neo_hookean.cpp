// SPDX-License-Identifier: MIT
#include "fling/physics/neo_hookean.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "fling/physics/psd_projection.hpp"

namespace fling {

namespace {

/// Ψ and P = ∂Ψ/∂F given ln J (J = det F > 0): what the energy, the stress and their one-pass pair share.
double energy_at(const Mat3& F, double logJ, double mu, double kappa) {
  return 0.5 * mu * (F.squaredNorm() - 3.0) - mu * logJ + 0.5 * kappa * logJ * logJ;
}
Mat3 stress_at(const Mat3& F, double logJ, double mu, double kappa) {
  const Mat3 FinvT = F.inverse().transpose();
  return mu * (F - FinvT) + kappa * logJ * FinvT;
}

}  // namespace

double neo_hookean_energy(const Mat3& F, double mu, double kappa) {
  const double J = F.determinant();
  if (!(J > 0.0)) return std::numeric_limits<double>::infinity();
  return energy_at(F, std::log(J), mu, kappa);
}

Mat3 neo_hookean_stress(const Mat3& F, double mu, double kappa) {
  return stress_at(F, std::log(F.determinant()), mu, kappa);
}

Mat9 neo_hookean_hessian(const Mat3& F, double mu, double kappa) {
  // ∂P_ij/∂F_kl = μ δ_ik δ_jl + (μ − κ ln J) F⁻¹_li F⁻¹_jk + κ F⁻¹_ji F⁻¹_lk, with vec index i + 3j.
  const double logJ = std::log(F.determinant());
  const Mat3 Finv = F.inverse();
  const double c = mu - kappa * logJ;
  Mat9 H;
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
          H(i + 3 * j, k + 3 * l) = c * Finv(l, i) * Finv(j, k) + kappa * Finv(j, i) * Finv(l, k);
  H.diagonal().array() += mu;
  return H;
}

Mat9 neo_hookean_hessian_directional(const Mat3& F, const Mat3& dF, double mu, double kappa) {
  // Differentiate each factor of ∂P_ij/∂F_kl = μ δ_ik δ_jl + c F⁻¹_li F⁻¹_jk + κ F⁻¹_ji F⁻¹_lk along dF:
  //   dF⁻¹ = −F⁻¹ dF F⁻¹,  d(ln J) = tr(F⁻¹ dF),  dc = −κ tr(F⁻¹ dF);
  // the μ δδ part is constant. Closed form, a handful of 3×3 products: cheaper and shorter than pushing dual
  // numbers through the kernel (which would need a second scalar type, against the double-only rule).
  const double logJ = std::log(F.determinant());
  const Mat3 Finv = F.inverse();
  const Mat3 dFinv = -Finv * dF * Finv;
  const double c = mu - kappa * logJ;
  const double dc = -kappa * (Finv * dF).trace();
  Mat9 dH;
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
          dH(i + 3 * j, k + 3 * l) = dc * Finv(l, i) * Finv(j, k) +
                                     c * (dFinv(l, i) * Finv(j, k) + Finv(l, i) * dFinv(j, k)) +
                                     kappa * (dFinv(j, i) * Finv(l, k) + Finv(j, i) * dFinv(l, k));
  return dH;
}

TetRest make_tet_rest(const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& x3) {
  Mat3 Dm;
  Dm << x1 - x0, x2 - x0, x3 - x0;
  Eigen::Matrix<double, 4, 3> S;
  S << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  TetRest rest;
  rest.shape_gradients = S * Dm.inverse();
  rest.volume = Dm.determinant() / 6.0;
  return rest;
}

Mat3 deformation_gradient(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest) {
  return X * rest.shape_gradients;
}

double tet_energy(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa) {
  return rest.volume * neo_hookean_energy(deformation_gradient(X, rest), mu, kappa);
}

Vec12 tet_gradient(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa) {
  const Mat3 P = neo_hookean_stress(deformation_gradient(X, rest), mu, kappa);
  const Eigen::Matrix<double, 3, 4> G = rest.volume * P * rest.shape_gradients.transpose();
  return Eigen::Map<const Vec12>(G.data());
}

double tet_energy_and_gradient(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa,
                               Vec12& gradient) {
  const Mat3 F = deformation_gradient(X, rest);
  const double J = F.determinant();
  if (!(J > 0.0)) return std::numeric_limits<double>::infinity();
  const double logJ = std::log(J);
  const double e = rest.volume * energy_at(F, logJ, mu, kappa);
  if (!std::isfinite(e)) return e;
  const Mat3 P = stress_at(F, logJ, mu, kappa);
  const Eigen::Matrix<double, 3, 4> G = rest.volume * P * rest.shape_gradients.transpose();
  gradient = Eigen::Map<const Vec12>(G.data());
  return e;
}

namespace {

/// K(i+3a, k+3b) = V Σ_jl H(i+3j, k+3l) G_aj G_bl, for any 9×9 H (∂²Ψ/∂F² or its directional derivative).
Mat12 map_to_corners(const Mat9& H, const TetRest& rest) {
  // For each component pair (i, k), G·H_ik·Gᵀ with the 3×3 slice H_ik(j, l) = H(i+3j, k+3l). A third of the
  // flops of the dense (9×12)ᵀ·H·(9×12) product.
  const Eigen::Matrix<double, 4, 3>& G = rest.shape_gradients;
  Mat12 K;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) {
      Mat3 Hik;
      for (int l = 0; l < 3; ++l)
        for (int j = 0; j < 3; ++j) Hik(j, l) = H(i + 3 * j, k + 3 * l);
      const Eigen::Matrix<double, 4, 3> GH = G * Hik;
      const Eigen::Matrix4d Kik = rest.volume * (GH * G.transpose());
      for (int b = 0; b < 4; ++b)
        for (int a = 0; a < 4; ++a) K(i + 3 * a, k + 3 * b) = Kik(a, b);
    }
  return K;
}

}  // namespace

Mat12 tet_hessian(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa, bool project) {
  Mat9 H = neo_hookean_hessian(deformation_gradient(X, rest), mu, kappa);
  if (project) H = project_to_psd<9>(H);
  return map_to_corners(H, rest);
}

Mat12 tet_hessian_directional(const Eigen::Matrix<double, 3, 4>& X, const Eigen::Matrix<double, 3, 4>& dX,
                              const TetRest& rest, double mu, double kappa) {
  const Mat3 dF = dX * rest.shape_gradients;  // F is linear in X
  return map_to_corners(neo_hookean_hessian_directional(deformation_gradient(X, rest), dF, mu, kappa), rest);
}

}  // namespace fling
