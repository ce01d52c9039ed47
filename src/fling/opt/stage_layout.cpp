// SPDX-License-Identifier: MIT
#include "fling/opt/stage_layout.hpp"

#include <algorithm>

#include "fling/core/error.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/physics/assembly.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {

StageLayout make_stage_layout(const Problem& problem) {
  StageLayout layout;
  layout.num_dofs = problem.num_dofs();
  layout.num_controls = problem.num_controls();
  layout.state_blocks = problem.model->scheme().history_size();  // the dynamics read x_i … x_{i−k+1}
  layout.stage_terms.resize(problem.num_steps + 1);
  for (size_t t = 0; t < problem.terms.size(); ++t) {
    const Stencil s = problem.terms[t]->stencil();
    if (s.states.empty() && s.controls.empty()) continue;  // reads only fixed variables: a constant
    const int last_state = s.states.empty() ? -1 : s.states.back();
    const int last_control = s.controls.empty() ? -1 : s.controls.back();
    const int stage = std::max(last_state, last_control);
    FLING_CHECK(stage <= problem.num_steps && last_control < problem.num_steps, "", "objective", "",
                "a term reads beyond the horizon");
    layout.stage_terms[stage].push_back(static_cast<int>(t));
    if (!s.states.empty()) layout.state_blocks = std::max(layout.state_blocks, stage - s.states.front() + 1);
    for (int j : s.controls)
      if (j < stage) layout.control_blocks = std::max(layout.control_blocks, stage - j);
  }
  return layout;
}

std::vector<int> stage_offsets(const StageLayout& layout, const Stencil& stencil, int stage) {
  std::vector<int> offsets;
  for (int k : stencil.states) offsets.push_back(layout.state_offset(stage - k));
  for (int j : stencil.controls)
    offsets.push_back(j == stage ? layout.size() : layout.control_offset(stage - 1 - j));
  return offsets;
}

void stage_transition(const Problem& p, const StageLayout& L, Trajectory& traj, const TrajectoryLinearization& lin,
                      int i, MatX& Fz, MatX& Fu) {
  const int nx = L.num_dofs, nc = L.num_controls, nz = L.size();
  const int hist = p.model->scheme().history_size();
  const double h = p.time_step();
  // All lags share A⁻¹M: B_l = (c_l/h²) M.
  const VecX mass_over_h2 = p.model->mass_diagonal() / (h * h);
  MatX AinvM, Ainv_gu;
  traj.data[i].factor->solve(MatX(mass_over_h2.asDiagonal()), AinvM);
  traj.data[i].factor->solve(lin.dg_du[i], Ainv_gu);
  Fz.setZero(nz, nz);
  Fu.setZero(nz, nc);
  for (int l = 1; l <= hist; ++l) Fz.block(0, L.state_offset(l - 1), nx, nx) = -p.model->scheme().c[l] * AinvM;
  Fu.topRows(nx) = -Ainv_gu;
  for (int l = 1; l < L.state_blocks; ++l) Fz.block(L.state_offset(l), L.state_offset(l - 1), nx, nx).setIdentity();
  if (L.control_blocks > 0) Fu.block(L.control_offset(0), 0, nc, nc).setIdentity();
  for (int m = 1; m < L.control_blocks; ++m) Fz.block(L.control_offset(m), L.control_offset(m - 1), nc, nc).setIdentity();
}

void riccati_products(const Problem& p, const StageLayout& L, const MatX& Fz, const MatX& Fu, const MatX& V,
                      RiccatiProducts& out) {
  const int nx = L.num_dofs, nc = L.num_controls, nz = L.size();
  const int hist = p.model->scheme().history_size();
  const std::vector<double>& c = p.model->scheme().c;
  // The dense parts: D = ∂x'/∂x_i / (−c_1)·(−1)… written as D_l = −c_l·P with P = A⁻¹M/h², and X_u = −A⁻¹∂g/∂u.
  const MatX P = Fz.block(0, L.state_offset(0), nx, nx) / (-c[1]);
  const MatX Xu = Fu.topRows(nx);
  const bool control_shift = L.control_blocks > 0;
  // V F_z: the dense block row, then the shifts (column block l−1 of F_z picks row block l of z).
  const MatX VP = V.leftCols(nx) * P;
  out.VFz.setZero(nz, nz);
  for (int l = 1; l <= hist; ++l) out.VFz.middleCols(L.state_offset(l - 1), nx) = -c[l] * VP;
  for (int l = 1; l < L.state_blocks; ++l) out.VFz.middleCols(L.state_offset(l - 1), nx) += V.middleCols(L.state_offset(l), nx);
  for (int m = 1; m < L.control_blocks; ++m)
    out.VFz.middleCols(L.control_offset(m - 1), nc) += V.middleCols(L.control_offset(m), nc);
  // V F_u.
  out.VFu = V.leftCols(nx) * Xu;
  if (control_shift) out.VFu += V.middleCols(L.control_offset(0), nc);
  // F_zᵀ (V F_z): the same structure on the rows.
  const MatX PtTop = P.transpose() * out.VFz.topRows(nx);
  out.FzVFz.setZero(nz, nz);
  for (int l = 1; l <= hist; ++l) out.FzVFz.middleRows(L.state_offset(l - 1), nx) = -c[l] * PtTop;
  for (int l = 1; l < L.state_blocks; ++l)
    out.FzVFz.middleRows(L.state_offset(l - 1), nx) += out.VFz.middleRows(L.state_offset(l), nx);
  for (int m = 1; m < L.control_blocks; ++m)
    out.FzVFz.middleRows(L.control_offset(m - 1), nc) += out.VFz.middleRows(L.control_offset(m), nc);
  // F_uᵀ (V F_z) and F_uᵀ (V F_u).
  out.FuVFz = Xu.transpose() * out.VFz.topRows(nx);
  out.FuVFu = Xu.transpose() * out.VFu.topRows(nx);
  if (control_shift) {
    out.FuVFz += out.VFz.middleRows(L.control_offset(0), nc);
    out.FuVFu += out.VFu.middleRows(L.control_offset(0), nc);
  }
}

MatX implicit_transition_curvature(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U, int i,
                                   const MatX& Fz, const MatX& Fu, const VecX& v) {
  const int nx = L.num_dofs, nc = L.num_controls, nz = L.size(), nw = nz + nc;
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
  MatX Gx(nx, nw);
  Gx << Fz.topRows(nx), Fu.topRows(nx);
  const MatX TGx = T * Gx;
  MatX C = Gx.transpose() * TGx;
  const MatX cross = Gx.transpose() * cd.d2g_xu;  // nw × nc: the x–u block seen through G
  C.rightCols(nc) += cross;
  C.bottomRows(nc) += cross.transpose();
  C.bottomRightCorner(nc, nc) += cd.d2g_uu;
  return 0.5 * (C + C.transpose());
}

}  // namespace fling
