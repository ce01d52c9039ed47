// SPDX-License-Identifier: MIT
#include "fling/physics/strain_rate_damping.hpp"

#include <Eigen/Eigenvalues>
#include <cassert>
#include <cmath>

#include "fling/core/error.hpp"

namespace fling {
namespace {

Mat3 green_strain(const Mat3& F) { return 0.5 * (F.transpose() * F - Mat3::Identity()); }
Mat3 symmetric_part(const Mat3& A) { return 0.5 * (A + A.transpose()); }

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Voigt12 = Eigen::Matrix<double, 6, 12>;

/// A symmetric matrix as the 6-vector whose dot products are Frobenius products.
Vec6 voigt(const Mat3& S) {
  const double r = std::sqrt(2.0);
  return (Vec6() << S(0, 0), S(1, 1), S(2, 2), r * S(0, 1), r * S(0, 2), r * S(1, 2)).finished();
}

/// Column 3a + i: voigt(sym(Aᵀ dF)) with dF = e_i G.row(a), the derivative along coordinate i of corner a of
/// sym(Aᵀ F) (A = F: dE; A = Λ: the adjoint's contraction).
Voigt12 symmetric_derivatives(const Mat3& A, const Eigen::Matrix<double, 4, 3>& G) {
  Voigt12 B;
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) B.col(3 * a + i) = voigt(symmetric_part(A.row(i).transpose() * G.row(a)));
  return B;
}

/// (G S Gᵀ) ⊗ I₃ added to a 12×12 corner-major block.
void add_geometric(const Eigen::Matrix<double, 4, 3>& G, const Mat3& S, double scale, Mat12& H) {
  const Eigen::Matrix4d g = scale * (G * S * G.transpose());
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) H.block<3, 3>(3 * a, 3 * b).diagonal().array() += g(a, b);
}

Mat3 positive_part(const Mat3& S) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(S);
  const Vec3 clamped = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

StrainRateDamping::StrainRateDamping(const TetMesh& mesh, double viscosity, int node_offset)
    : tets_(mesh, node_offset), eta_(viscosity) {
  FLING_CHECK(viscosity > 0 && std::isfinite(viscosity), "", "material/strain_rate_viscosity",
              std::to_string(viscosity), "must be a finite number > 0 (Pa·s)");
}

Mat3 StrainRateDamping::deformation(const VecX& x, int t) const { return tets_.corners(x, t) * tets_.rest[t].shape_gradients; }

void StrainRateDamping::add_strain(const VecX& x, double w, TetStrains& lag) const {
  if (lag.empty()) lag.assign(static_cast<size_t>(tets_.size()), Mat3::Zero());
  assert(lag.size() == static_cast<size_t>(tets_.size()));
  for (int t = 0; t < num_tets(); ++t) lag[t] += w * green_strain(deformation(x, t));
}

double StrainRateDamping::value(const VecX& x, double w0, const TetStrains& lag) const {
  assert(w0 > 0 && lag.size() == static_cast<size_t>(tets_.size()));
  double sum = 0.0;
  for (int t = 0; t < num_tets(); ++t)
    sum += tets_.rest[t].volume * (w0 * green_strain(deformation(x, t)) + lag[t]).squaredNorm();
  return 0.5 * eta_ / w0 * sum;
}

void StrainRateDamping::add_gradient(const VecX& x, double w0, const TetStrains& lag, VecX& g) const {
  assert(lag.size() == static_cast<size_t>(tets_.size()));
  for (int t = 0; t < num_tets(); ++t) {
    const Mat3 F = deformation(x, t);
    const Mat3 rate = w0 * green_strain(F) + lag[t];
    const Mat3 P = F * rate;  // ∂Ψ_t/∂F / (η V)
    tets_.scatter(t, P * tets_.rest[t].shape_gradients.transpose(), eta_ * tets_.rest[t].volume, g);
  }
}

void StrainRateDamping::hessian_pattern(std::vector<SparseEntry>& entries) const { tets_.append_block_pattern(entries); }

void StrainRateDamping::hessian_values(const VecX& x, double w0, const TetStrains& lag, HessianMode mode,
                                       double* out) const {
  assert(lag.size() == static_cast<size_t>(tets_.size()));
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 4, 3>& G = tets_.rest[t].shape_gradients;
    const Mat3 F = deformation(x, t);
    Mat3 rate = w0 * green_strain(F) + lag[t];
    if (mode == HessianMode::projected) rate = positive_part(rate);
    const Voigt12 B = symmetric_derivatives(F, G);  // dE along each coordinate
    Mat12 H = w0 * (B.transpose() * B);
    add_geometric(G, rate, 1.0, H);
    Eigen::Map<Mat12> block(out);
    block = (eta_ * tets_.rest[t].volume) * H;  // column-major, the pattern's order
    out += 144;
  }
}

void StrainRateDamping::tensor_values(const VecX& x, double w0, const VecX& lambda, double* out) const {
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 4, 3>& G = tets_.rest[t].shape_gradients;
    const Mat3 F = deformation(x, t);
    const Mat3 Lambda = tets_.corners(lambda, t) * G;
    const Voigt12 B = symmetric_derivatives(F, G), C = symmetric_derivatives(Lambda, G);
    Mat12 T = B.transpose() * C;
    T += T.transpose().eval();
    add_geometric(G, symmetric_part(F.transpose() * Lambda), 1.0, T);
    Eigen::Map<Mat12> block(out);
    block = (eta_ * tets_.rest[t].volume * w0) * T;
    out += 144;
  }
}

void StrainRateDamping::lag_tensor_values(const VecX& x, const VecX& x_lag, double w, const VecX& lambda,
                                          double* cross, double* own) const {
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 4, 3>& G = tets_.rest[t].shape_gradients;
    const Mat3 F = deformation(x, t);
    const Mat3 Lambda = tets_.corners(lambda, t) * G;
    const double scale = eta_ * tets_.rest[t].volume * w;
    Eigen::Map<Mat12> c(cross);
    c = scale * (symmetric_derivatives(Lambda, G).transpose() * symmetric_derivatives(deformation(x_lag, t), G));
    Mat12 geometric = Mat12::Zero();
    add_geometric(G, symmetric_part(F.transpose() * Lambda), scale, geometric);
    Eigen::Map<Mat12> o(own);
    o = geometric;
    cross += 144;
    own += 144;
  }
}

void StrainRateDamping::add_lag_product(const VecX& x, const VecX& x_lag, double w, const VecX& v, double scale,
                                        VecX& out, bool transpose) const {
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 4, 3>& G = tets_.rest[t].shape_gradients;
    const Mat3 F = deformation(x, t);
    const Mat3 F_lag = deformation(x_lag, t);
    const Mat3 dF = tets_.corners(v, t) * G;
    const Mat3 P = transpose ? Mat3(F_lag * symmetric_part(F.transpose() * dF))
                             : Mat3(F * symmetric_part(F_lag.transpose() * dF));
    tets_.scatter(t, P * G.transpose(), scale * w * eta_ * tets_.rest[t].volume, out);
  }
}

void StrainRateDamping::lag_block_values(const VecX& x, const VecX& x_lag, double w, double* out) const {
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 4, 3>& G = tets_.rest[t].shape_gradients;
    Eigen::Map<Mat12> block(out);
    block = (eta_ * tets_.rest[t].volume * w) *
            (symmetric_derivatives(deformation(x, t), G).transpose() * symmetric_derivatives(deformation(x_lag, t), G));
    out += 144;
  }
}

double StrainRateDamping::dissipation(const TetStrains& rate) const {
  assert(rate.size() == static_cast<size_t>(tets_.size()));
  double sum = 0.0;
  for (int t = 0; t < num_tets(); ++t) sum += tets_.rest[t].volume * rate[t].squaredNorm();
  return 0.5 * eta_ * sum;
}

}  // namespace fling
