// SPDX-License-Identifier: MIT
#include "fling/opt/stage_transition.hpp"

#include "fling/core/sparse_dense_product.hpp"
#include "fling/physics/assembly.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {


void stage_transition_blocks(const Problem& p, Trajectory& traj, const TrajectoryLinearization& lin, int i,
                             StageTransition& out) {
  // M/h² and ∂g_i/∂u_i side by side: one solve of #x + n_c right-hand sides.
  const int nx = p.num_dofs(), nc = static_cast<int>(lin.dg_du[i].cols());
  if (p.model->has_strain_rate_damping()) {
    // Each lag's own block: [B_1 … B_k, ∂g_i/∂u_i] in one solve.
    const int k = p.model->scheme().history_size();
    std::vector<const VecX*> states(static_cast<size_t>(k) + 1);
    for (int l = 0; l <= k; ++l) states[static_cast<size_t>(l)] = &traj.state(i + 1 - l);
    MatX B(nx, k * nx + nc), X;
    SpMat lag = p.model->pattern().hessian_structure();
    for (int l = 1; l <= k; ++l) {
      p.model->lag_block(states, l, lag);
      B.middleCols((l - 1) * nx, nx) = MatX(lag);
    }
    B.rightCols(nc) = lin.dg_du[i];
    traj.data[i].factor->solve(B, X);
    out.Y.resize(static_cast<size_t>(k));
    for (int l = 1; l <= k; ++l) out.Y[static_cast<size_t>(l - 1)] = X.middleCols((l - 1) * nx, nx);
    out.Xu = -X.rightCols(nc);
    out.P.resize(0, 0);
    out.Q.resize(0, 0);
    return;
  }
  out.Y.clear();
  MatX B(nx, nx + nc), X;
  B.leftCols(nx) = p.model->mass_over_h2().asDiagonal();
  B.rightCols(nc) = lin.dg_du[i];
  traj.data[i].factor->solve(B, X);
  out.P = X.leftCols(nx);
  out.Xu = -X.rightCols(nc);
  if (p.model->has_viscosity()) {
    const MatX D = p.model->viscous_matrix();
    traj.data[i].factor->solve(D, out.Q);
  } else {
    out.Q.resize(0, 0);
  }
}

void stage_transition(const Problem& p, const StageLayout& L, Trajectory& traj, const TrajectoryLinearization& lin,
                      int i, MatX& Fz, MatX& Fu) {
  const StageShape from = L.at(i), to = L.at(i + 1);
  const int nx = L.num_dofs, nc = L.num_controls;
  const int hist = p.model->scheme().history_size();
  StageTransition t;
  stage_transition_blocks(p, traj, lin, i, t);
  Fz.setZero(to.size(), from.size());
  Fu.setZero(to.size(), nc);
  for (int l = 1; l <= hist; ++l) {
    if (!t.Y.empty()) {
      Fz.block(0, from.state_offset(l - 1), nx, nx) = -t.Y[static_cast<size_t>(l - 1)];
      continue;
    }
    Fz.block(0, from.state_offset(l - 1), nx, nx) = -p.model->scheme().c[l] * t.P;
    if (t.Q.size() > 0) Fz.block(0, from.state_offset(l - 1), nx, nx) -= p.model->viscous_weight(l) * t.Q;
  }
  Fu.topRows(nx) = t.Xu;
  for (int l = 1; l < to.state_blocks; ++l) Fz.block(to.state_offset(l), from.state_offset(l - 1), nx, nx).setIdentity();
  if (to.control_blocks > 0) Fu.block(to.control_offset(0), 0, nc, nc).setIdentity();
  for (int m = 1; m < to.control_blocks; ++m)
    Fz.block(to.control_offset(m), from.control_offset(m - 1), nc, nc).setIdentity();
}

void transition_transpose_times(const Problem& p, const StageLayout& L, int i, const StageTransition& t, const VecX& v,
                                VecX& Fz_t_v, VecX& Fu_t_v) {
  const StageShape from = L.at(i), to = L.at(i + 1);
  const int nx = L.num_dofs, nc = L.num_controls;
  const int hist = p.model->scheme().history_size();
  const std::vector<double>& c = p.model->scheme().c;
  Fz_t_v.setZero(from.size());
  if (!t.Y.empty()) {
    for (int l = 1; l <= hist; ++l)
      Fz_t_v.segment(from.state_offset(l - 1), nx).noalias() = -(t.Y[static_cast<size_t>(l - 1)].transpose() * v.head(nx));
  } else {
    const VecX Ptv = t.P.transpose() * v.head(nx);
    for (int l = 1; l <= hist; ++l) Fz_t_v.segment(from.state_offset(l - 1), nx) = -c[l] * Ptv;
  }
  if (t.Q.size() > 0) {
    const VecX Qtv = t.Q.transpose() * v.head(nx);
    for (int l = 1; l <= hist; ++l) Fz_t_v.segment(from.state_offset(l - 1), nx) -= p.model->viscous_weight(l) * Qtv;
  }
  for (int l = 1; l < to.state_blocks; ++l) Fz_t_v.segment(from.state_offset(l - 1), nx) += v.segment(to.state_offset(l), nx);
  for (int m = 1; m < to.control_blocks; ++m)
    Fz_t_v.segment(from.control_offset(m - 1), nc) += v.segment(to.control_offset(m), nc);
  Fu_t_v.noalias() = t.Xu.transpose() * v.head(nx);
  if (to.control_blocks > 0) Fu_t_v += v.segment(to.control_offset(0), nc);
}

void mirror_lower(MatX& A) {
  // Raw indices, tile by tile: each tile's strided reads stay in L1, and the plain loop compiles to straight
  // loads and stores (Eigen's transposed block assignment does not).
  constexpr Eigen::Index kTile = 32;
  const Eigen::Index n = A.rows();
  double* a = A.data();
  for (Eigen::Index jb = 0; jb < n; jb += kTile)
    for (Eigen::Index ib = jb; ib < n; ib += kTile) {
      const Eigen::Index ie = std::min(ib + kTile, n), je = std::min(jb + kTile, n);
      for (Eigen::Index r = ib; r < ie; ++r)  // A(c, r) := A(r, c) for the tile's c < r
        for (Eigen::Index c = jb, ce = std::min(je, r); c < ce; ++c) a[r * n + c] = a[c * n + r];
    }
}

void riccati_products(const Problem& p, const StageLayout& L, int i, const StageTransition& t, const MatX& V,
                      RiccatiProducts& out, const SpMat* T) {
  const StageShape from = L.at(i), to = L.at(i + 1);
  const int nx = L.num_dofs, nc = L.num_controls, nz = from.size();
  const int hist = p.model->scheme().history_size();
  const std::vector<double>& c = p.model->scheme().c;
  const bool control_shift = to.control_blocks > 0;
  const bool viscous = t.Q.size() > 0;
  const auto weight = [&](int lag) { return viscous ? p.model->viscous_weight(lag) : 0.0; };
  // The dense products: V's x columns through P (and Q), their x rows through Pᵀ (Qᵀ) and X_uᵀ. The u_i row
  // of F_u (a shift) adds V's u_i rows to the X_uᵀ ones: F_uᵀ V A_l = −(c_l XutVP + w_l XutVQ).
  // V is read on and below its diagonal only (the sweep never fills the upper triangle): its x columns are
  // the symmetric V_xx above the rest of the column block.
  const int below = to.size() - nx;
  if (T) {  // V_xx + T (lower triangles): DDP's Gᵀ T G rides on the products below
    out.Wxx = V.topLeftCorner(nx, nx);
    for (Eigen::Index j = 0; j < T->outerSize(); ++j)
      for (SpMat::InnerIterator it(*T, j); it; ++it)
        if (it.index() >= j) out.Wxx(it.index(), j) += it.value();
  }
  const Eigen::Ref<const MatX> Vxx_block = T ? Eigen::Ref<const MatX>(out.Wxx) : Eigen::Ref<const MatX>(V.topLeftCorner(nx, nx));
  const auto Vxx = Vxx_block.selfadjointView<Eigen::Lower>();
  const bool general = !t.Y.empty();  // strain-rate damping: one block per lag
  if (general) {
    out.VY.resize(static_cast<size_t>(hist));
    out.XutVY.resize(static_cast<size_t>(hist));
    out.YtVY.resize(static_cast<size_t>(hist * hist));
    for (int l = 0; l < hist; ++l) {
      const MatX& Y = t.Y[static_cast<size_t>(l)];
      MatX& VY = out.VY[static_cast<size_t>(l)];
      VY.resize(to.size(), nx);
      VY.topRows(nx).noalias() = Vxx * Y;
      VY.bottomRows(below).noalias() = V.bottomLeftCorner(below, nx) * Y;
      out.XutVY[static_cast<size_t>(l)].noalias() = t.Xu.transpose() * VY.topRows(nx);
      if (control_shift) out.XutVY[static_cast<size_t>(l)] += VY.middleRows(to.control_offset(0), nc);
    }
    for (int l = 0; l < hist; ++l)
      for (int m = 0; m <= l; ++m) {
        MatX& E = out.YtVY[static_cast<size_t>(l * hist + m)];
        E.noalias() = t.Y[static_cast<size_t>(l)].transpose() * out.VY[static_cast<size_t>(m)].topRows(nx);
        if (m < l) out.YtVY[static_cast<size_t>(m * hist + l)] = E.transpose();
      }
  } else {
    out.VP.resize(to.size(), nx);
    out.VP.topRows(nx).noalias() = Vxx * t.P;
    out.VP.bottomRows(below).noalias() = V.bottomLeftCorner(below, nx) * t.P;
    // PᵀV_xxP is symmetric: its lower triangle from the product, the upper mirrored (half the #x³ flops).
    out.PtVP.resize(nx, nx);
    out.PtVP.triangularView<Eigen::Lower>() = t.P.transpose() * out.VP.topRows(nx);
    mirror_lower(out.PtVP);
    out.XutVP.noalias() = t.Xu.transpose() * out.VP.topRows(nx);
    if (control_shift) out.XutVP += out.VP.middleRows(to.control_offset(0), nc);
  }
  if (viscous) {
    out.VQ.resize(to.size(), nx);
    out.VQ.topRows(nx).noalias() = Vxx * t.Q;
    out.VQ.bottomRows(below).noalias() = V.bottomLeftCorner(below, nx) * t.Q;
    out.PtVQ.noalias() = t.P.transpose() * out.VQ.topRows(nx);
    out.QtVQ.resize(nx, nx);
    out.QtVQ.triangularView<Eigen::Lower>() = t.Q.transpose() * out.VQ.topRows(nx);
    mirror_lower(out.QtVQ);
    out.XutVQ.noalias() = t.Xu.transpose() * out.VQ.topRows(nx);
    if (control_shift) out.XutVQ += out.VQ.middleRows(to.control_offset(0), nc);
  }
  out.VFu.resize(to.size(), nc);
  out.VFu.topRows(nx).noalias() = Vxx * t.Xu;
  out.VFu.bottomRows(below).noalias() = V.bottomLeftCorner(below, nx) * t.Xu;
  if (control_shift) {  // V's u_i columns: above the diagonal block as the transpose of its u_i rows
    const int u = to.control_offset(0), after = to.size() - u - nc;
    out.VFu.topRows(u) += V.block(u, 0, nc, u).transpose();
    out.VFu.middleRows(u, nc) += V.block(u, u, nc, nc).selfadjointView<Eigen::Lower>().toDenseMatrix();
    out.VFu.bottomRows(after) += V.block(u + nc, u, after, nc);
  }
  out.FuVFu.noalias() = t.Xu.transpose() * out.VFu.topRows(nx);
  if (control_shift) out.FuVFu += out.VFu.middleRows(to.control_offset(0), nc);

  out.blocks.clear();
  for (int l = 0; l < from.state_blocks; ++l)
    out.blocks.push_back({from.state_offset(l), nx, l < hist ? l + 1 : 0, l + 1 < to.state_blocks ? to.state_offset(l + 1) : -1});
  for (int m = 0; m < from.control_blocks; ++m)
    out.blocks.push_back({from.control_offset(m), nc, 0, m + 1 < to.control_blocks ? to.control_offset(m + 1) : -1});
  out.FzVFz.resize(nz, nz);
  out.FuVFz.resize(nc, nz);
  for (size_t bi = 0; bi < out.blocks.size(); ++bi) {
    const TransitionBlock& b = out.blocks[bi];
    const double cb = b.lag > 0 ? c[b.lag] : 0.0, wb = b.lag > 0 ? weight(b.lag) : 0.0;
    // F_uᵀ V F_z's columns b: F_uᵀ V A_b + (V F_u)_{shift b}ᵀ.
    auto fu = out.FuVFz.middleCols(b.offset, b.size);
    if (b.lag > 0) {
      if (general) fu = -out.XutVY[static_cast<size_t>(b.lag - 1)];
      else fu = -cb * out.XutVP;
      if (viscous) fu -= wb * out.XutVQ;
      if (b.shift >= 0) fu += out.VFu.middleRows(b.shift, b.size).transpose();
    } else if (b.shift >= 0) {
      fu = out.VFu.middleRows(b.shift, b.size).transpose();
    } else {
      fu.setZero();
    }
    // F_zᵀ V F_z's block (a, b) for a ≥ b: V_{SS} + V_{S,x}A_b + A_aᵀV_{x,S} + A_aᵀV_xxA_b, each where it exists
    // (the shift is monotone, so V_{SS} lies on or below V's diagonal).
    for (size_t ai = bi; ai < out.blocks.size(); ++ai) {
      const TransitionBlock& a = out.blocks[ai];
      const double ca = a.lag > 0 ? c[a.lag] : 0.0, wa = a.lag > 0 ? weight(a.lag) : 0.0;
      // Its lower triangle only on the diagonal (it reads V_{SS}'s), the whole block below.
      auto E = out.FzVFz.block(a.offset, b.offset, a.size, b.size);
      const bool diagonal = ai == bi;
      bool written = false;
      const auto add = [&](const auto& term) {
        if (diagonal && written) E.template triangularView<Eigen::Lower>() += term;
        else if (diagonal) E.template triangularView<Eigen::Lower>() = term;
        else if (written) E += term;
        else E = term;
        written = true;
      };
      if (a.shift >= 0 && b.shift >= 0) add(V.block(a.shift, b.shift, a.size, b.size));
      if (general) {
        if (a.shift >= 0 && b.lag > 0) add(-out.VY[static_cast<size_t>(b.lag - 1)].middleRows(a.shift, a.size));
        if (a.lag > 0 && b.shift >= 0) add(-out.VY[static_cast<size_t>(a.lag - 1)].middleRows(b.shift, b.size).transpose());
        if (a.lag > 0 && b.lag > 0) add(out.YtVY[static_cast<size_t>((a.lag - 1) * hist + b.lag - 1)]);
        if (!written) E.setZero();
        continue;
      }
      if (a.shift >= 0 && b.lag > 0) {
        add(-cb * out.VP.middleRows(a.shift, a.size));
        if (viscous) add(-wb * out.VQ.middleRows(a.shift, a.size));
      }
      if (a.lag > 0 && b.shift >= 0) {
        add(-ca * out.VP.middleRows(b.shift, b.size).transpose());
        if (viscous) add(-wa * out.VQ.middleRows(b.shift, b.size).transpose());
      }
      if (a.lag > 0 && b.lag > 0) {
        add((ca * cb) * out.PtVP);
        if (viscous) {
          add((ca * wb) * out.PtVQ);
          add((wa * cb) * out.PtVQ.transpose());
          add((wa * wb) * out.QtVQ);
        }
      }
      if (!written) E.setZero();
    }
  }
}

namespace {

/// out = Aᵀ T for a sparse T: T's column j gathers contiguous columns of Aᵀ (vectorized axpys, where T * A
/// walks T's indices once per column of A with scalar updates).
void transpose_times_sparse(const MatX& A, const SpMat& T, MatX& At, MatX& out) {
  At = A.transpose();
  out.setZero(A.cols(), T.cols());
  for (Eigen::Index j = 0; j < T.outerSize(); ++j)
    for (SpMat::InnerIterator it(T, j); it; ++it) out.col(j) += it.value() * At.col(it.index());
}

}  // namespace

void transition_curvature_pieces(const Problem& p, Trajectory& traj, const MatX& U, int i, const VecX& v,
                                 CurvatureWorkspace& w) {
  if (w.model != p.model.get()) {
    w.points.emplace(*p.points);
    w.control.emplace(*p.model, *p.points);
    w.T = p.model->pattern().hessian_structure();
    w.model = p.model.get();
  }
  RobotPointsData& points = *w.points;
  ControlDerivativesData& cd = *w.control;
  traj.data[i].factor->solve(v, w.lambda);
  w.lambda = -w.lambda;
  const VecX& x = traj.states[i + 1];
  // ∂²(λᵀg)/∂x² = T(λ); the u-parts through the coupling and the kinematics.
  robot_points_forward(*p.points, U.row(i).transpose(), points);
  robot_points_jacobian(*p.points, points);
  control_jacobian(*p.model, x, points, cd);
  control_second_derivatives(*p.model, *p.points, x, w.lambda, points, cd);
  assemble_hessian_directional(p.model->system(), p.model->pattern(), x, points.a, w.lambda, w.T, w.scratch);
  if (p.model->has_strain_rate_damping()) {
    std::vector<const VecX*> states(static_cast<size_t>(p.model->scheme().history_size()) + 1);
    for (size_t l = 0; l < states.size(); ++l) states[l] = &traj.state(i + 1 - static_cast<int>(l));
    p.model->add_strain_rate_tensor_terms(states, w.lambda, w.T, w.cross, w.own, w.scratch);
  }
}

namespace {

/// Strain-rate damping's lag curvature seen through G: with C_l = ∂²(μᵀg)/∂x_{i+1}∂x_{i+1−l} and
/// O_l = ∂²(μᵀg)/∂x_{i+1−l}², G's x rows −Y_m (lag m) and X_u, the (lag m, lag l) block gains
/// −(Y_mᵀC_l + C_mᵀY_l) + δ_ml O_l and Q_uz's lag-l columns X_uᵀC_l. `lower`: only the blocks on and below
/// the block diagonal (riccati_products' Q_zz), else every block (an exactly symmetric Q_zz).
void add_lag_curvature(const Problem& p, const StageLayout& L, int i, const StageTransition& t, CurvatureWorkspace& w,
                       Eigen::Ref<MatX> zz, Eigen::Ref<MatX> uz, bool lower) {
  if (t.Y.empty() || w.cross.empty()) return;
  const StageShape from = L.at(i);
  const int nx = L.num_dofs, hist = p.model->scheme().history_size();
  std::vector<MatX> YtC(static_cast<size_t>(hist * hist));  // YtC[m·k + l] = Y_mᵀ C_l
  for (int m = 0; m < hist; ++m)
    for (int l = 0; l < hist; ++l) {
      // Y_mᵀ C_l = (C_lᵀ Y_m)ᵀ, by whole-column axpys.
      MatX& out = YtC[static_cast<size_t>(m * hist + l)];
      out.setZero(nx, nx);
      add_transposed_product(w.cross[static_cast<size_t>(l)], t.Y[static_cast<size_t>(m)].transpose(), 1.0, out, true);
    }
  for (int m = 0; m < hist; ++m)
    for (int l = 0; l < hist; ++l) {
      if (lower && l > m) continue;  // lag m's block lies after lag l's: (m, l) is on or below the diagonal
      auto E = zz.block(from.state_offset(m), from.state_offset(l), nx, nx);
      E -= YtC[static_cast<size_t>(m * hist + l)] + YtC[static_cast<size_t>(l * hist + m)].transpose();
      if (l == m) E += MatX(w.own[static_cast<size_t>(l)]);
    }
  for (int l = 0; l < hist; ++l) {
    w.YtC.setZero(t.Xu.cols(), nx);  // X_uᵀ C_l
    add_transposed_product(w.cross[static_cast<size_t>(l)], t.Xu.transpose(), 1.0, w.YtC, true);
    uz.middleCols(from.state_offset(l), nx) += w.YtC;
  }
}

}  // namespace

void add_control_curvature(const Problem& p, const StageLayout& L, int i, const StageTransition& t,
                           CurvatureWorkspace& w, Eigen::Ref<MatX> zz, Eigen::Ref<MatX> uz, Eigen::Ref<MatX> uu) {
  const StageShape from = L.at(i);
  const int nx = L.num_dofs;
  const int hist = p.model->scheme().history_size();
  const std::vector<double>& c = p.model->scheme().c;
  const ControlDerivativesData& cd = *w.control;
  // Gᵀ [0, d2g_xu; d2g_xuᵀ, d2g_uu] G: lag l's x rows −(c_l P + w_l Q) (or −Y_l) against d2g_xu, and X_u's.
  if (!t.Y.empty()) {
    for (int l = 1; l <= hist; ++l)
      uz.middleCols(from.state_offset(l - 1), nx).noalias() -= cd.d2g_xu.transpose() * t.Y[static_cast<size_t>(l - 1)];
    add_lag_curvature(p, L, i, t, w, zz, uz, true);
  } else {
    w.xu.noalias() = t.P.transpose() * cd.d2g_xu;
    const bool viscous = t.Q.size() > 0;
    if (viscous) w.Qt_xu.noalias() = t.Q.transpose() * cd.d2g_xu;
    for (int l = 1; l <= hist; ++l) {
      const int ol = from.state_offset(l - 1);
      uz.middleCols(ol, nx) -= c[l] * w.xu.transpose();
      if (viscous) uz.middleCols(ol, nx) -= p.model->viscous_weight(l) * w.Qt_xu.transpose();
    }
  }
  w.Xut_d2g_xu.noalias() = t.Xu.transpose() * cd.d2g_xu;
  w.u2 = w.Xut_d2g_xu + w.Xut_d2g_xu.transpose();
  w.u2 += cd.d2g_uu;
  uu += 0.5 * (w.u2 + w.u2.transpose());
}

void add_implicit_transition_curvature(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U, int i,
                                       const StageTransition& t, const VecX& v, Eigen::Ref<MatX> zz,
                                       Eigen::Ref<MatX> uz, Eigen::Ref<MatX> uu, CurvatureWorkspace& w) {
  const StageShape from = L.at(i);
  const int nx = L.num_dofs;
  const int hist = p.model->scheme().history_size();
  transition_curvature_pieces(p, traj, U, i, v, w);
  const ControlDerivativesData& cd = *w.control;
  // G's x rows: ∂x_{i+1}/∂w = [−c_1 P, …, −c_k P, 0 …, X_u]. Every lag shares P, so Gᵀ T G needs only
  // PᵀTP, PᵀT X_u and X_uᵀ T X_u (one #x³ product instead of a (#z + n_c)² · #x one). The #x-square pieces are
  // symmetrized before they are added, so Q_zz stays exactly symmetric without a pass over all of it.
  const std::vector<double>& c = p.model->scheme().c;
  if (!t.Y.empty()) {
    // Strain-rate damping: lag l's x rows are −Y_l, each its own block.
    w.TXu.noalias() = w.T * t.Xu;
    w.TXu += cd.d2g_xu;
    std::vector<MatX> YtT(static_cast<size_t>(hist));
    for (int l = 1; l <= hist; ++l) transpose_times_sparse(t.Y[static_cast<size_t>(l - 1)], w.T, w.At, YtT[static_cast<size_t>(l - 1)]);
    for (int l = 1; l <= hist; ++l) {
      const int ol = from.state_offset(l - 1);
      for (int m = 1; m <= hist; ++m)
        zz.block(ol, from.state_offset(m - 1), nx, nx).noalias() += YtT[static_cast<size_t>(l - 1)] * t.Y[static_cast<size_t>(m - 1)];
      uz.middleCols(ol, nx).noalias() -= w.TXu.transpose() * t.Y[static_cast<size_t>(l - 1)];
    }
    w.Xut_d2g_xu.noalias() = t.Xu.transpose() * cd.d2g_xu;
    w.u2.noalias() = t.Xu.transpose() * w.TXu;
    w.u2 += w.Xut_d2g_xu.transpose();
    w.u2 += cd.d2g_uu;
    add_lag_curvature(p, L, i, t, w, zz, uz, false);
    // Y_lᵀTY_m and Y_mᵀTY_l are each other's transposes only up to round-off: keep Q_zz exactly symmetric.
    for (int l = 1; l <= hist; ++l)
      for (int m = 1; m < l; ++m) {
        auto a = zz.block(from.state_offset(l - 1), from.state_offset(m - 1), nx, nx);
        auto b = zz.block(from.state_offset(m - 1), from.state_offset(l - 1), nx, nx);
        const MatX mean = 0.5 * (a + b.transpose());
        a = mean;
        b = mean.transpose();
      }
    for (int l = 1; l <= hist; ++l) {
      auto d = zz.block(from.state_offset(l - 1), from.state_offset(l - 1), nx, nx);
      const MatX mean = 0.5 * (d + d.transpose());
      d = mean;
    }
    uu += 0.5 * (w.u2 + w.u2.transpose());
    return;
  }
  transpose_times_sparse(t.P, w.T, w.At, w.PtT);
  w.TXu.noalias() = w.T * t.Xu;
  w.PtTP.resize(nx, nx);  // symmetric: the lower triangle from the product, the upper mirrored
  w.PtTP.triangularView<Eigen::Lower>() = w.PtT * t.P;
  mirror_lower(w.PtTP);
  w.TXu += cd.d2g_xu;  // from here T X_u + d2g_xu: the x–u block seen through G
  w.xu.noalias() = t.P.transpose() * w.TXu;
  w.Xut_d2g_xu.noalias() = t.Xu.transpose() * cd.d2g_xu;
  // X_uᵀ(T X_u + d2g_xu) + d2g_xuᵀ X_u + d2g_uu = X_uᵀTX_u + X_uᵀd2g_xu + its transpose + d2g_uu
  w.u2.noalias() = t.Xu.transpose() * w.TXu;
  w.u2 += w.Xut_d2g_xu.transpose();
  w.u2 += cd.d2g_uu;
  for (int l = 1; l <= hist; ++l) {
    const int ol = from.state_offset(l - 1);
    for (int m = 1; m <= hist; ++m) zz.block(ol, from.state_offset(m - 1), nx, nx) += (c[l] * c[m]) * w.PtTP;
    uz.middleCols(ol, nx) -= c[l] * w.xu.transpose();
  }
  if (t.Q.size() > 0) {
    // Viscous damping: lag l's x rows are −Y_l = −(c_l P + w_l Q), so Y_lᵀTY_m gains the Q products.
    transpose_times_sparse(t.Q, w.T, w.At, w.QtT);
    w.PtTQ.noalias() = w.PtT * t.Q;
    w.QtTQ.resize(nx, nx);
    w.QtTQ.triangularView<Eigen::Lower>() = w.QtT * t.Q;
    mirror_lower(w.QtTQ);
    w.Qt_xu.noalias() = t.Q.transpose() * w.TXu;
    for (int l = 1; l <= hist; ++l) {
      const int ol = from.state_offset(l - 1);
      const double wl = p.model->viscous_weight(l);
      for (int m = 1; m <= hist; ++m) {
        const double wm = p.model->viscous_weight(m);
        zz.block(ol, from.state_offset(m - 1), nx, nx) +=
            (c[l] * wm) * w.PtTQ + (wl * c[m]) * w.PtTQ.transpose() + (wl * wm) * w.QtTQ;
      }
      uz.middleCols(ol, nx) -= wl * w.Qt_xu.transpose();
    }
  }
  uu += 0.5 * (w.u2 + w.u2.transpose());
}

void add_implicit_transition_curvature(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U, int i,
                                       const StageTransition& t, const VecX& v, MatX& H, CurvatureWorkspace& w) {
  const int nz = L.size(i), nc = L.num_controls;
  w.uz.setZero(nc, nz);
  add_implicit_transition_curvature(p, L, traj, U, i, t, v, H.topLeftCorner(nz, nz), w.uz, H.bottomRightCorner(nc, nc), w);
  H.bottomLeftCorner(nc, nz) += w.uz;
  H.topRightCorner(nz, nc) += w.uz.transpose();
}

MatX implicit_transition_curvature(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U, int i,
                                   const StageTransition& t, const VecX& v) {
  const int nw = L.size(i) + L.num_controls;
  MatX C = MatX::Zero(nw, nw);
  CurvatureWorkspace w;
  add_implicit_transition_curvature(p, L, traj, U, i, t, v, C, w);
  return C;
}

}  // namespace fling
