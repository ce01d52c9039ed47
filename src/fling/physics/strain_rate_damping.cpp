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

Mat3 positive_part(const Mat3& S) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(S);
  const Vec3 clamped = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

StrainRateDamping::StrainRateDamping(const TetMesh& mesh, double viscosity, int node_offset) : eta_(viscosity) {
  FLING_CHECK(viscosity > 0 && std::isfinite(viscosity), "", "material/strain_rate_viscosity",
              std::to_string(viscosity), "must be a finite number > 0 (Pa·s)");
  tets_.resize(mesh.num_tets());
  rest_.resize(mesh.num_tets());
  for (int t = 0; t < mesh.num_tets(); ++t) {
    Vec3 c[4];
    for (int k = 0; k < 4; ++k) {
      tets_[t][k] = mesh.tets(t, k) + node_offset;
      c[k] = mesh.rest.row(mesh.tets(t, k)).transpose();
    }
    rest_[t] = make_tet_rest(c[0], c[1], c[2], c[3]);
  }
}

Eigen::Matrix<double, 3, 4> StrainRateDamping::corners(const VecX& x, int t) const {
  Eigen::Matrix<double, 3, 4> X;
  for (int k = 0; k < 4; ++k) X.col(k) = x.segment<3>(3 * tets_[t][k]);
  return X;
}

Mat3 StrainRateDamping::deformation(const VecX& x, int t) const { return corners(x, t) * rest_[t].shape_gradients; }

void StrainRateDamping::scatter(int t, const Eigen::Matrix<double, 3, 4>& f, double scale, VecX& out) const {
  for (int k = 0; k < 4; ++k) out.segment<3>(3 * tets_[t][k]) += scale * f.col(k);
}

void StrainRateDamping::add_strain(const VecX& x, double w, TetStrains& lag) const {
  if (lag.empty()) lag.assign(tets_.size(), Mat3::Zero());
  assert(lag.size() == tets_.size());
  for (int t = 0; t < num_tets(); ++t) lag[t] += w * green_strain(deformation(x, t));
}

double StrainRateDamping::value(const VecX& x, double w0, const TetStrains& lag) const {
  assert(w0 > 0 && lag.size() == tets_.size());
  double sum = 0.0;
  for (int t = 0; t < num_tets(); ++t)
    sum += rest_[t].volume * (w0 * green_strain(deformation(x, t)) + lag[t]).squaredNorm();
  return 0.5 * eta_ / w0 * sum;
}

void StrainRateDamping::add_gradient(const VecX& x, double w0, const TetStrains& lag, VecX& g) const {
  assert(lag.size() == tets_.size());
  for (int t = 0; t < num_tets(); ++t) {
    const Mat3 F = deformation(x, t);
    const Mat3 rate = w0 * green_strain(F) + lag[t];
    const Mat3 P = F * rate;  // ∂Ψ_t/∂F / (η V)
    scatter(t, P * rest_[t].shape_gradients.transpose(), eta_ * rest_[t].volume, g);
  }
}

void StrainRateDamping::hessian_pattern(std::vector<SparseEntry>& entries) const {
  entries.reserve(entries.size() + 144 * tets_.size());
  for (const auto& tet : tets_)
    for (int b = 0; b < 4; ++b)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) entries.push_back({3 * tet[a] + i, 3 * tet[b] + j});
}

void StrainRateDamping::hessian_values(const VecX& x, double w0, const TetStrains& lag, HessianMode mode,
                                       double* out) const {
  assert(lag.size() == tets_.size());
  const double root2 = std::sqrt(2.0);
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 4, 3>& G = rest_[t].shape_gradients;
    const Mat3 F = deformation(x, t);
    Mat3 rate = w0 * green_strain(F) + lag[t];
    if (mode == HessianMode::projected) rate = positive_part(rate);
    const Eigen::Matrix4d geometric = G * rate * G.transpose();
    // dE along coordinate i of corner a: sym(Fᵀ e_i G_a) = sym(F.row(i)ᵀ G.row(a)), as a Voigt 6-vector whose
    // dot products are the Frobenius products of the symmetric matrices.
    Eigen::Matrix<double, 6, 12> B;
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i) {
        const Mat3 S = symmetric_part(F.row(i).transpose() * G.row(a));
        B.col(3 * a + i) << S(0, 0), S(1, 1), S(2, 2), root2 * S(0, 1), root2 * S(0, 2), root2 * S(1, 2);
      }
    Mat12 H = w0 * (B.transpose() * B);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) H.block<3, 3>(3 * a, 3 * b).diagonal().array() += geometric(a, b);
    H *= eta_ * rest_[t].volume;
    Eigen::Map<Mat12> block(out);
    block = H;  // column-major, the pattern's order
    out += 144;
  }
}

void StrainRateDamping::add_lag_product(const VecX& x, const VecX& x_lag, double w, const VecX& v, double scale,
                                        VecX& out, bool transpose) const {
  for (int t = 0; t < num_tets(); ++t) {
    const Eigen::Matrix<double, 4, 3>& G = rest_[t].shape_gradients;
    const Mat3 F = deformation(x, t);
    const Mat3 F_lag = deformation(x_lag, t);
    const Mat3 dF = corners(v, t) * G;
    const Mat3 P = transpose ? Mat3(F_lag * symmetric_part(F.transpose() * dF))
                             : Mat3(F * symmetric_part(F_lag.transpose() * dF));
    scatter(t, P * G.transpose(), scale * w * eta_ * rest_[t].volume, out);
  }
}

double StrainRateDamping::dissipation(const TetStrains& rate) const {
  assert(rate.size() == tets_.size());
  double sum = 0.0;
  for (int t = 0; t < num_tets(); ++t) sum += rest_[t].volume * rate[t].squaredNorm();
  return 0.5 * eta_ * sum;
}

}  // namespace fling
