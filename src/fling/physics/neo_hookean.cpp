// SPDX-License-Identifier: MIT
#include "fling/physics/neo_hookean.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "fling/physics/psd_projection.hpp"

namespace fling {

double neo_hookean_energy(const Mat3& F, double mu, double kappa) {
  const double J = F.determinant();
  if (!(J > 0.0)) return std::numeric_limits<double>::infinity();
  const double logJ = std::log(J);
  return 0.5 * mu * (F.squaredNorm() - 3.0) - mu * logJ + 0.5 * kappa * logJ * logJ;
}

Mat3 neo_hookean_stress(const Mat3& F, double mu, double kappa) {
  const double logJ = std::log(F.determinant());
  const Mat3 FinvT = F.inverse().transpose();
  return mu * (F - FinvT) + kappa * logJ * FinvT;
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

Mat12 tet_hessian(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa, bool project) {
  Mat9 H = neo_hookean_hessian(deformation_gradient(X, rest), mu, kappa);
  if (project) H = project_to_psd<9>(H);
  // K(i+3a, k+3b) = V Σ_jl H(i+3j, k+3l) G_aj G_bl: for each component pair (i, k), G·H_ik·Gᵀ with the
  // 3×3 slice H_ik(j, l) = H(i+3j, k+3l). A third of the flops of the dense (9×12)ᵀ·H·(9×12) product.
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

}  // namespace fling
