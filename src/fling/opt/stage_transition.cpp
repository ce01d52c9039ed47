// SPDX-License-Identifier: MIT
#include "fling/opt/stage_transition.hpp"

#include "fling/physics/assembly.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {

void stage_transition_blocks(const Problem& p, Trajectory& traj, const TrajectoryLinearization& lin, int i,
                             StageTransition& out) {
  const MatX mass_over_h2 = p.model->mass_over_h2().asDiagonal();
  traj.data[i].factor->solve(mass_over_h2, out.P);
  if (p.model->has_viscosity()) {
    const MatX D = p.model->viscous_matrix();
    traj.data[i].factor->solve(D, out.Q);
  } else {
    out.Q.resize(0, 0);
  }
  traj.data[i].factor->solve(lin.dg_du[i], out.Xu);
  out.Xu = -out.Xu;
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
  const VecX Ptv = t.P.transpose() * v.head(nx);
  Fz_t_v.setZero(from.size());
  for (int l = 1; l <= hist; ++l) Fz_t_v.segment(from.state_offset(l - 1), nx) = -c[l] * Ptv;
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

void riccati_products(const Problem& p, const StageLayout& L, int i, const StageTransition& t, const MatX& V,
                      RiccatiProducts& out) {
  const StageShape from = L.at(i), to = L.at(i + 1);
  const int nx = L.num_dofs, nc = L.num_controls, nz = from.size(), nz_next = to.size();
  const int hist = p.model->scheme().history_size();
  const std::vector<double>& c = p.model->scheme().c;
  const bool control_shift = to.control_blocks > 0;
  // V F_z: the dense block row (−c_l V_{:,x} P for lag l), then the shifts (column block l−1 of F_z picks
  // row block l of z_{i+1}).
  out.VP.noalias() = V.leftCols(nx) * t.P;
  out.VFz.setZero(nz_next, nz);
  for (int l = 1; l <= hist; ++l) out.VFz.middleCols(from.state_offset(l - 1), nx) = -c[l] * out.VP;
  const bool viscous = t.Q.size() > 0;
  if (viscous) {
    out.VQ.noalias() = V.leftCols(nx) * t.Q;
    for (int l = 1; l <= hist; ++l) out.VFz.middleCols(from.state_offset(l - 1), nx) -= p.model->viscous_weight(l) * out.VQ;
  }
  for (int l = 1; l < to.state_blocks; ++l) out.VFz.middleCols(from.state_offset(l - 1), nx) += V.middleCols(to.state_offset(l), nx);
  for (int m = 1; m < to.control_blocks; ++m)
    out.VFz.middleCols(from.control_offset(m - 1), nc) += V.middleCols(to.control_offset(m), nc);
  out.VFu.noalias() = V.leftCols(nx) * t.Xu;
  if (control_shift) out.VFu += V.middleCols(to.control_offset(0), nc);
  // F_zᵀ (V F_z): the same structure on the rows.
  out.PtVFz.noalias() = t.P.transpose() * out.VFz.topRows(nx);
  out.FzVFz.setZero(nz, nz);
  for (int l = 1; l <= hist; ++l) out.FzVFz.middleRows(from.state_offset(l - 1), nx) = -c[l] * out.PtVFz;
  if (viscous) {
    out.QtVFz.noalias() = t.Q.transpose() * out.VFz.topRows(nx);
    for (int l = 1; l <= hist; ++l)
      out.FzVFz.middleRows(from.state_offset(l - 1), nx) -= p.model->viscous_weight(l) * out.QtVFz;
  }
  for (int l = 1; l < to.state_blocks; ++l)
    out.FzVFz.middleRows(from.state_offset(l - 1), nx) += out.VFz.middleRows(to.state_offset(l), nx);
  for (int m = 1; m < to.control_blocks; ++m)
    out.FzVFz.middleRows(from.control_offset(m - 1), nc) += out.VFz.middleRows(to.control_offset(m), nc);
  // F_uᵀ (V F_z) and F_uᵀ (V F_u).
  out.FuVFz.noalias() = t.Xu.transpose() * out.VFz.topRows(nx);
  out.FuVFu.noalias() = t.Xu.transpose() * out.VFu.topRows(nx);
  if (control_shift) {
    out.FuVFz += out.VFz.middleRows(to.control_offset(0), nc);
    out.FuVFu += out.VFu.middleRows(to.control_offset(0), nc);
  }
}

void add_implicit_transition_curvature(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U, int i,
                                       const StageTransition& t, const VecX& v, MatX& H) {
  const StageShape from = L.at(i);
  const int nx = L.num_dofs, nc = L.num_controls, nz = from.size();
  const int hist = p.model->scheme().history_size();
  VecX lambda;
  traj.data[i].factor->solve(v, lambda);
  lambda = -lambda;
  const VecX& x = traj.states[i + 1];
  // ∂²(λᵀg)/∂x² = T(λ); the u-parts through the coupling and the kinematics.
  RobotPointsData points(*p.points);
  robot_points_forward(*p.points, U.row(i).transpose(), points);
  robot_points_jacobian(*p.points, points);
  ControlDerivativesData cd(*p.model, *p.points);
  control_jacobian(*p.model, x, points, cd);
  control_second_derivatives(*p.model, *p.points, x, lambda, points, cd);
  SpMat T = p.model->pattern().hessian_structure();
  AssemblyScratch scratch;
  assemble_hessian_directional(p.model->system(), p.model->pattern(), x, points.a, lambda, T, scratch);
  // G's x rows: ∂x_{i+1}/∂w = [−c_1 P, …, −c_k P, 0 …, X_u]. Every lag shares P, so Gᵀ T G needs only
  // PᵀTP, PᵀT X_u and X_uᵀ T X_u (one #x³ product instead of a (#z + n_c)² · #x one). The #x-square pieces are
  // symmetrized before they are added, so H stays exactly symmetric without a pass over all of it.
  const std::vector<double>& c = p.model->scheme().c;
  const MatX TP = T * t.P, TXu = T * t.Xu;
  MatX PtTP = t.P.transpose() * TP;
  PtTP = 0.5 * (PtTP + PtTP.transpose()).eval();
  const MatX xu = t.P.transpose() * (TXu + cd.d2g_xu);  // the x–u block seen through G, and T's
  const MatX Xut_d2g_xu = t.Xu.transpose() * cd.d2g_xu;
  MatX uu = t.Xu.transpose() * TXu + Xut_d2g_xu + Xut_d2g_xu.transpose() + cd.d2g_uu;
  for (int l = 1; l <= hist; ++l) {
    const int ol = from.state_offset(l - 1);
    for (int m = 1; m <= hist; ++m) H.block(ol, from.state_offset(m - 1), nx, nx) += (c[l] * c[m]) * PtTP;
    H.block(ol, nz, nx, nc) -= c[l] * xu;
    H.block(nz, ol, nc, nx) -= c[l] * xu.transpose();
  }
  if (t.Q.size() > 0) {
    // Viscous damping: lag l's x rows are −Y_l = −(c_l P + w_l Q), so Y_lᵀTY_m gains the Q products.
    const MatX TQ = T * t.Q;
    const MatX PtTQ = t.P.transpose() * TQ;
    MatX QtTQ = t.Q.transpose() * TQ;
    QtTQ = 0.5 * (QtTQ + QtTQ.transpose()).eval();
    const MatX Qt_xu = t.Q.transpose() * (TXu + cd.d2g_xu);
    for (int l = 1; l <= hist; ++l) {
      const int ol = from.state_offset(l - 1);
      const double wl = p.model->viscous_weight(l);
      for (int m = 1; m <= hist; ++m) {
        const double wm = p.model->viscous_weight(m);
        H.block(ol, from.state_offset(m - 1), nx, nx) +=
            (c[l] * wm) * PtTQ + (wl * c[m]) * PtTQ.transpose() + (wl * wm) * QtTQ;
      }
      H.block(ol, nz, nx, nc) -= wl * Qt_xu;
      H.block(nz, ol, nc, nx) -= wl * Qt_xu.transpose();
    }
  }
  H.block(nz, nz, nc, nc) += 0.5 * (uu + uu.transpose());
}

MatX implicit_transition_curvature(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U, int i,
                                   const StageTransition& t, const VecX& v) {
  const int nw = L.size(i) + L.num_controls;
  MatX C = MatX::Zero(nw, nw);
  add_implicit_transition_curvature(p, L, traj, U, i, t, v, C);
  return C;
}

}  // namespace fling
