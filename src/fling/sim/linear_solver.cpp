// SPDX-License-Identifier: MIT
#include "fling/sim/linear_solver.hpp"

#include <cholmod.h>
#include <dlfcn.h>
#include <omp.h>

#include <Eigen/SparseCholesky>
#include <stdexcept>

#include "fling/core/error.hpp"

namespace fling {

std::string_view to_string(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::automatic: return "automatic";
    case LinearSolverKind::eigen_ldlt: return "eigen_ldlt";
    case LinearSolverKind::cholmod_simplicial: return "cholmod_simplicial";
    case LinearSolverKind::cholmod_supernodal: return "cholmod_supernodal";
  }
  return "?";
}

LinearSolverKind parse_linear_solver(const std::string& name, const std::string& field) {
  for (auto kind : {LinearSolverKind::automatic, LinearSolverKind::eigen_ldlt, LinearSolverKind::cholmod_simplicial,
                    LinearSolverKind::cholmod_supernodal})
    if (name == to_string(kind)) return kind;
  throw InputError("", field, name, "unknown linear solver (automatic, eigen_ldlt, cholmod_simplicial, cholmod_supernodal)");
}

namespace {

/// A pattern's AMD ordering P (Eigen's, computed as SimplicialLDLT computes it) and the upper triangle of
/// P A Pᵀ with, for each of its entries, the slot of A's values it comes from: analysed once per model and
/// shared by every factorization of it, so a factorization gathers its matrix in one indexed copy where
/// Eigen's ordered LDLᵀ permutes it entry by entry (with a fresh matrix) at every call.
struct PermutedPattern {
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P, Pinv;
  SpMat upper;              ///< the upper triangle of P A Pᵀ (its values: scratch for the gather)
  std::vector<int> source;  ///< upper.valuePtr()[k] = A.valuePtr()[source[k]]
};

std::shared_ptr<const PermutedPattern> permuted_pattern(const SpMat& pattern) {
  auto p = std::make_shared<PermutedPattern>();
  {
    SpMat C;
    C = pattern.selfadjointView<Eigen::Lower>();
    Eigen::AMDOrdering<int>()(C, p->Pinv);
  }
  p->P = p->Pinv.inverse();
  SpMat slots = pattern;  // values = their own slots, permuted exactly as the values would be
  for (Eigen::Index k = 0; k < slots.nonZeros(); ++k) slots.valuePtr()[k] = static_cast<double>(k);
  p->upper.resize(pattern.rows(), pattern.cols());
  p->upper.selfadjointView<Eigen::Upper>() = slots.selfadjointView<Eigen::Lower>().twistedBy(p->P);
  p->source.resize(static_cast<size_t>(p->upper.nonZeros()));
  for (size_t k = 0; k < p->source.size(); ++k) p->source[k] = static_cast<int>(p->upper.valuePtr()[k]);
  return p;
}

/// Eigen's simplicial LDLᵀ in AMD order, on the pre-permuted upper triangle (PermutedPattern): the factor and
/// the solves are those of Eigen's ordered SimplicialLDLT, operation for operation. Eigen's solvers cannot be
/// copied, so a clone repeats the (cheap: no ordering) elimination-tree analysis.
class EigenLdlt final : public SpdFactorization {
 public:
  explicit EigenLdlt(std::shared_ptr<const PermutedPattern> pattern)
      : pattern_(std::move(pattern)), permuted_(pattern_->upper) {
    ldlt_.analyzePattern(permuted_);
  }
  std::string_view name() const override { return "eigen_ldlt"; }
  bool factorize(const SpMat& A) override {
    const double* from = A.valuePtr();
    double* to = permuted_.valuePtr();
    const std::vector<int>& source = pattern_->source;
    for (size_t k = 0; k < source.size(); ++k) to[k] = from[source[k]];
    ldlt_.factorize(permuted_);
    if (ldlt_.info() != Eigen::Success || !(ldlt_.vectorD().array() > 0.0).all()) return false;
    inverse_d_ = ldlt_.vectorD().cwiseInverse();  // the 1/d_i Eigen's solve forms at every call
    return true;
  }
  void solve(const VecX& b, VecX& x) override {
    thread_local VecX work;  // P b: no in-place permutation (which allocates) on the way back
    solve_ordered(b, work, x);
  }
  void solve(const MatX& B, MatX& X) override {
    thread_local MatX work;
    if (B.cols() < kColumnsAcross) solve_ordered(B, work, X);
    else solve_across(B, X);
  }
  std::unique_ptr<SpdFactorization> clone_symbolic() const override { return std::make_unique<EigenLdlt>(pattern_); }

 private:
  /// From this many right-hand sides on, the triangular solves run across them (solve_across).
  static constexpr Eigen::Index kColumnsAcross = 16;

  /// X ← A⁻¹B as Eigen's SimplicialLDLT solves: P, L, D⁻¹, Lᵀ, P⁻¹ (in `work`).
  template <typename Matrix>
  void solve_ordered(const Matrix& B, Matrix& work, Matrix& X) const {
    work = pattern_->P * B;
    const bool unit = ldlt_.matrixL().nestedExpression().nonZeros() == 0;  // L = I: Eigen skips the solves
    if (!unit) ldlt_.matrixL().solveInPlace(work);
    work = inverse_d_.asDiagonal() * work;
    if (!unit) ldlt_.matrixU().solveInPlace(work);
    X = pattern_->Pinv * work;
  }

  /// X ← A⁻¹B with the right-hand sides side by side: each entry of L then updates one contiguous row of all
  /// of them (a vectorized axpy), where Eigen's solve walks L's indices once per right-hand side with scalar
  /// updates (DDP's transitions solve #x + n_c of them per step). The same operations in the same order per
  /// right-hand side as Eigen's (P, L, D⁻¹, Lᵀ, P⁻¹), so the same values up to contraction into FMAs.
  void solve_across(const MatX& B, MatX& X) {
    const SpMat& L = ldlt_.matrixL().nestedExpression();  // strictly lower (LDLᵀ keeps D apart), column-major
    const Eigen::Index n = B.rows(), m = B.cols();
    // Y = (P B)ᵀ, one column per unknown. Per thread (stages solve in parallel), so its pages are kept.
    thread_local MatX Y;
    Y.resize(m, n);
    const auto& perm = pattern_->P.indices();
    for (Eigen::Index i = 0; i < n; ++i) Y.col(perm(i)) = B.row(i).transpose();
    for (Eigen::Index j = 0; j < n; ++j)  // L y = b: column j of L scatters y_j
      for (SpMat::InnerIterator it(L, j); it; ++it)
        if (it.index() > j) Y.col(it.index()) -= it.value() * Y.col(j);
    for (Eigen::Index j = 0; j < n; ++j) Y.col(j) *= inverse_d_(j);
    for (Eigen::Index j = n - 1; j >= 0; --j)  // Lᵀ x = y: column j of L gathers into x_j
      for (SpMat::InnerIterator it(L, j); it; ++it)
        if (it.index() > j) Y.col(j) -= it.value() * Y.col(it.index());
    X.resize(n, m);
    const auto& inverse = pattern_->Pinv.indices();
    for (Eigen::Index i = 0; i < n; ++i) X.row(inverse(i)) = Y.col(i).transpose();
  }

  std::shared_ptr<const PermutedPattern> pattern_;
  SpMat permuted_;  ///< P A Pᵀ's upper triangle, gathered from A at each factorization
  VecX inverse_d_;  ///< 1/D of the factor
  Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
};

/// A non-owning cholmod_sparse view of an Eigen matrix; stype 1: only the upper triangle is read.
cholmod_sparse view(const SpMat& A) {
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.x = const_cast<double*>(A.valuePtr());
  s.stype = 1;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

cholmod_dense view(const double* data, Eigen::Index rows, Eigen::Index cols) {
  cholmod_dense d{};
  d.nrow = static_cast<size_t>(rows);
  d.ncol = static_cast<size_t>(cols);
  d.nzmax = d.nrow * d.ncol;
  d.d = d.nrow;
  d.x = const_cast<double*>(data);
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

void configure(cholmod_common& c, bool supernodal) {
  cholmod_start(&c);
  c.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  c.final_ll = 0;
  c.print = 0;
  c.quick_return_if_not_posdef = 1;
}

/// The symbolic analysis of one pattern, shared by every factorization object of that pattern.
struct CholmodSymbolic {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  /// Below this many flops per factorization (the benchmark bars up to 10k nodes) the supernodes are small
  /// and neither BLAS threads nor CHOLMOD's OpenMP teams paid (docs/benchmarks.md, "Rollout floor"); above
  /// it, where bigger supernodes may let them pay (not measured), the caller's threads are kept.
  static constexpr double kSingleThreadedFlops = 1e10;
  bool single_threaded = true;
  CholmodSymbolic(const SpMat& pattern, bool supernodal) {
    configure(common, supernodal);
    cholmod_sparse A = view(pattern);
    factor = cholmod_analyze(&A, &common);
    if (!factor) throw std::runtime_error("CHOLMOD symbolic analysis failed");
    single_threaded = common.fl < kSingleThreadedFlops;
  }
  ~CholmodSymbolic() {
    cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  CholmodSymbolic(const CholmodSymbolic&) = delete;
  CholmodSymbolic& operator=(const CholmodSymbolic&) = delete;
};

/// While alive (and `active`), OpenBLAS (when it is the process's BLAS) runs on one thread. CHOLMOD's
/// supernodal factorization of thin meshes calls the BLAS on small supernodes, where more OpenBLAS threads
/// gain no wall time and busy-wait between calls beside fling's own work (docs/benchmarks.md, "Rollout
/// floor"). Looked up at run time, so the reference BLAS (no such symbol) is left alone; the caller's setting
/// is restored. Solves with many right-hand sides too: at 2500 cloth nodes (~150 of them) a second BLAS
/// thread saved no wall time and cost 19 % more CPU.
class SingleThreadedBlas {
 public:
  explicit SingleThreadedBlas(bool active) {
    if (active && api().set && api().get) {
      previous_ = api().get();
      if (previous_ != 1) api().set(1);
    }
  }
  ~SingleThreadedBlas() {
    if (previous_ > 1) api().set(previous_);
  }
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;

 private:
  struct Api {
    void (*set)(int) = nullptr;
    int (*get)() = nullptr;
  };
  static const Api& api() {
    static const Api a = [] {
      Api r;
      r.set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
      r.get = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
      return r;
    }();
    return a;
  }
  int previous_ = 1;
};

/// While alive (and `active`), parallel regions started on the calling thread run on it alone.
/// CHOLMOD 3's supernodal numeric factorization opens OpenMP loops with a team size compiled into the
/// library (4), whatever OMP_NUM_THREADS says; on small supernodes the team's hand-offs cost more than the
/// loops (1025-node bar: 3.5 ms per factorization without, 35 ms wall with; docs/benchmarks.md). libgomp
/// keeps max-active-levels per thread, so other threads are not affected; the caller's value is restored.
class NoOpenMpTeams {
 public:
  explicit NoOpenMpTeams(bool active) : previous_(active ? omp_get_max_active_levels() : -1) {
    if (active) omp_set_max_active_levels(0);
  }
  ~NoOpenMpTeams() {
    if (previous_ >= 0) omp_set_max_active_levels(previous_);
  }
  NoOpenMpTeams(const NoOpenMpTeams&) = delete;
  NoOpenMpTeams& operator=(const NoOpenMpTeams&) = delete;

 private:
  int previous_;
};

/// CHOLMOD: each object owns a copy of the shared symbolic factor and factorizes numerically into it.
class Cholmod final : public SpdFactorization {
 public:
  Cholmod(std::shared_ptr<const CholmodSymbolic> symbolic, bool supernodal)
      : symbolic_(std::move(symbolic)), supernodal_(supernodal) {
    configure(common_, supernodal_);
    factor_ = cholmod_copy_factor(symbolic_->factor, &common_);
    if (!factor_) throw std::runtime_error("CHOLMOD could not copy the symbolic factor");
  }
  ~Cholmod() override {
    cholmod_free_dense(&y_, &common_);
    cholmod_free_dense(&e_, &common_);
    cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;

  std::string_view name() const override { return supernodal_ ? "cholmod_supernodal" : "cholmod_simplicial"; }
  bool factorize(const SpMat& A) override {
    cholmod_sparse view_A = view(A);
    const SingleThreadedBlas single_thread(symbolic_->single_threaded);
    const NoOpenMpTeams no_teams(symbolic_->single_threaded);
    const int ok = cholmod_factorize(&view_A, factor_, &common_);
    if (!ok || common_.status != CHOLMOD_OK || factor_->minor != factor_->n) return false;
    if (factor_->is_super || factor_->is_ll) return true;  // a Cholesky factor exists only for SPD matrices
    // Simplicial LDLᵀ succeeds on some indefinite matrices: D (first entry of each column) must be > 0.
    const int* p = static_cast<const int*>(factor_->p);
    const double* x = static_cast<const double*>(factor_->x);
    for (size_t j = 0; j < factor_->n; ++j)
      if (!(x[p[j]] > 0.0)) return false;
    return true;
  }
  void solve(const VecX& b, VecX& x) override {
    x.resize(b.size());
    const SingleThreadedBlas single_thread(symbolic_->single_threaded);  // one right-hand side
    solve_into(b.data(), x.data(), b.size(), 1);
  }
  void solve(const MatX& B, MatX& X) override {
    X.resize(B.rows(), B.cols());
    const SingleThreadedBlas single_thread(symbolic_->single_threaded);  // many right-hand sides: measured too
    solve_into(B.data(), X.data(), B.rows(), B.cols());
  }
  std::unique_ptr<SpdFactorization> clone_symbolic() const override {
    return std::make_unique<Cholmod>(symbolic_, supernodal_);
  }

 private:
  void solve_into(const double* b, double* x, Eigen::Index rows, Eigen::Index cols) {
    cholmod_dense B = view(b, rows, cols);
    cholmod_dense* X = nullptr;
    cholmod_solve2(CHOLMOD_A, factor_, &B, nullptr, &X, nullptr, &y_, &e_, &common_);
    if (!X) throw std::runtime_error("CHOLMOD solve failed");
    std::copy(static_cast<const double*>(X->x), static_cast<const double*>(X->x) + rows * cols, x);
    cholmod_free_dense(&X, &common_);
  }

  std::shared_ptr<const CholmodSymbolic> symbolic_;
  bool supernodal_;
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* y_ = nullptr;  // solve workspaces, reused across solves
  cholmod_dense* e_ = nullptr;
};

/// Whether the supernodal factorization pays: decided from the symbolic analysis' flop count (fill-in, not
/// size). Measured on bars, one thread (docs/benchmarks.md, "Which backend automatic picks"): Eigen's
/// simplicial LDLᵀ is faster up to ~1e6 flops (0.31 vs 0.58 ms at 7.8e5), CHOLMOD supernodal from a few 1e6
/// on (1.2 vs 2.0 ms at 5.2e6, 3.5 vs 9.5 ms at 2.5e7, 93 vs 920 ms at 1.75e9).
bool supernodal_pays(const SpMat& pattern) {
  constexpr double kSupernodalFlops = 2e6;
  return factorization_flops(pattern) >= kSupernodalFlops;
}

}  // namespace

double factorization_flops(const SpMat& pattern) {
  cholmod_common c{};
  cholmod_start(&c);
  c.supernodal = CHOLMOD_SIMPLICIAL;
  c.print = 0;
  cholmod_sparse A = view(pattern);
  cholmod_factor* L = cholmod_analyze(&A, &c);
  const bool analysed = L != nullptr;
  const double flops = c.fl;
  cholmod_free_factor(&L, &c);
  cholmod_finish(&c);
  if (!analysed) throw std::runtime_error("CHOLMOD symbolic analysis failed");
  return flops;
}

std::unique_ptr<SpdFactorization> make_factorization(LinearSolverKind kind, const SpMat& pattern) {
  if (kind == LinearSolverKind::automatic)
    kind = supernodal_pays(pattern) ? LinearSolverKind::cholmod_supernodal : LinearSolverKind::eigen_ldlt;
  switch (kind) {
    case LinearSolverKind::eigen_ldlt: return std::make_unique<EigenLdlt>(permuted_pattern(pattern));
    case LinearSolverKind::cholmod_simplicial:
    case LinearSolverKind::cholmod_supernodal: {
      const bool supernodal = kind == LinearSolverKind::cholmod_supernodal;
      return std::make_unique<Cholmod>(std::make_shared<const CholmodSymbolic>(pattern, supernodal), supernodal);
    }
    case LinearSolverKind::automatic: break;
  }
  throw std::logic_error("unreachable");
}

}  // namespace fling
