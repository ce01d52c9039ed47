// SPDX-License-Identifier: MIT
#pragma once
/// Sparse × dense products in transposed form, as one axpy of a contiguous column per entry of the sparse
/// matrix. Eigen's own sparse × dense product walks the dense matrix's rows entry by entry, strided and
/// unvectorized; with the dense factor held transposed (a few hundred columns of #x rows), the same product
/// runs on whole columns (docs/benchmarks.md, "tensor terms").
#include "fling/core/types.hpp"

namespace fling {

/// outT += scale · (op(A) X)ᵀ with XT = Xᵀ (m × A's rows or columns) and op(A) = A, or Aᵀ with `transpose`.
/// outT must have XT's rows and op(A)'s rows as columns.
void add_transposed_product(const SpMat& A, const MatX& XT, double scale, MatX& outT, bool transpose);

/// out += scale · op(A) · X by add_transposed_product (two transposed copies, then whole-column axpys).
void add_sparse_times_dense(const SpMat& A, const MatX& X, double scale, MatX& out, bool transpose);

}  // namespace fling
