// SPDX-License-Identifier: MIT
#pragma once
/// Sparse symmetric positive-definite factorizations for matrices of one fixed pattern: the symbolic analysis
/// (fill-reducing ordering, elimination tree, supernodes) is done once per pattern, and each new numeric
/// factorization reuses it — a rollout keeps one factor per step for the implicit-function-theorem
/// derivatives without redoing the analysis.
///
/// Backends: Eigen's SimplicialLDLT (fastest on small or thin meshes) and CHOLMOD (simplicial, or supernodal
/// once fill-in matters). `automatic` picks by problem size (see linear_solver.cpp and docs/benchmarks.md).
#include <memory>
#include <string>
#include <string_view>

#include "fling/core/types.hpp"

namespace fling {

enum class LinearSolverKind { automatic, eigen_ldlt, cholmod_simplicial, cholmod_supernodal };

std::string_view to_string(LinearSolverKind kind);
/// Parses "automatic", "eigen_ldlt", "cholmod_simplicial", "cholmod_supernodal"; throws InputError.
LinearSolverKind parse_linear_solver(const std::string& name, const std::string& field);

class SpdFactorization {
 public:
  virtual ~SpdFactorization() = default;
  virtual std::string_view name() const = 0;
  /// Numeric factorization of the symmetric A (full storage, the analysed pattern). False when A is not
  /// (numerically) positive definite; the object then holds no usable factor.
  virtual bool factorize(const SpMat& A) = 0;
  /// x ← A⁻¹ b. Requires a successful `factorize`.
  virtual void solve(const VecX& b, VecX& x) = 0;
  /// X ← A⁻¹ B for many right-hand sides at once.
  virtual void solve(const MatX& B, MatX& X) = 0;
  /// A new, unfactorized object for the same pattern that reuses this one's symbolic analysis.
  virtual std::unique_ptr<SpdFactorization> clone_symbolic() const = 0;
};

/// Floating-point operations of one numeric factorization of `pattern` (CHOLMOD's simplicial analysis with
/// its default ordering): the measure of fill-in `automatic` decides by.
double factorization_flops(const SpMat& pattern);

/// Analyses `pattern` (square, symmetric structure, full storage) once for the chosen backend.
std::unique_ptr<SpdFactorization> make_factorization(LinearSolverKind kind, const SpMat& pattern);

}  // namespace fling
