// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Eigenvalues>

namespace fling {

/// The nearest positive semi-definite matrix (in the Frobenius norm) to the symmetric matrix A: negative
/// eigenvalues clamped to zero.
template <int N>
Eigen::Matrix<double, N, N> project_to_psd(const Eigen::Matrix<double, N, N>& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(A);
  if (eig.eigenvalues().minCoeff() >= 0.0) return A;
  const Eigen::Matrix<double, N, 1> clamped = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace fling
