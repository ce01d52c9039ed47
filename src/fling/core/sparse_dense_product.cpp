// SPDX-License-Identifier: MIT
#include "fling/core/sparse_dense_product.hpp"

#include <cassert>

namespace fling {

void add_transposed_product(const SpMat& A, const MatX& XT, double scale, MatX& outT, bool transpose) {
  assert(XT.cols() == (transpose ? A.rows() : A.cols()) && outT.cols() == (transpose ? A.cols() : A.rows()));
  assert(outT.rows() == XT.rows());
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (SpMat::InnerIterator it(A, j); it; ++it) {
      const double v = scale * it.value();
      if (transpose) outT.col(j) += v * XT.col(it.index());  // (AᵀX)(j, :) += A(i, j) X(i, :)
      else outT.col(it.index()) += v * XT.col(j);            // (A X)(i, :) += A(i, j) X(j, :)
    }
}

void add_sparse_times_dense(const SpMat& A, const MatX& X, double scale, MatX& out, bool transpose) {
  const MatX XT = X.transpose();
  MatX outT = MatX::Zero(X.cols(), transpose ? A.cols() : A.rows());
  add_transposed_product(A, XT, scale, outT, transpose);
  out += outT.transpose();
}

}  // namespace fling
