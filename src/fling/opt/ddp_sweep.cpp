// SPDX-License-Identifier: MIT
#include "fling/opt/ddp_sweep.hpp"

#include <algorithm>

#include "fling/opt/stage_transition.hpp"

namespace fling {

VecX stage_state(const StageLayout& L, const Trajectory& traj, const MatX& U, const VecX& u_initial,
                 const VecX& u_before, int i) {
  const StageShape shape = L.at(i);
  VecX z(shape.size());
  for (int l = 0; l < shape.state_blocks; ++l) {
    const int k = i - l;
    const VecX& x = k >= 0 ? traj.states[k] : traj.initial_history[std::min<size_t>(-k, traj.initial_history.size() - 1)];
    z.segment(shape.state_offset(l), L.num_dofs) = x;
  }
  for (int m = 0; m < shape.control_blocks; ++m) {
    const int j = i - 1 - m;
    z.segment(shape.control_offset(m), L.num_controls) =
        j >= 0 ? VecX(U.row(j).transpose()) : (j == -2 && u_before.size() > 0 ? u_before : u_initial);
  }
  return z;
}

void stage_cost_derivatives(const Problem& p, const StageLayout& L, const TrajectoryRef& t, int i, VecX& g, MatX& H) {
  Triplets entries;
  stage_cost_entries(p, L, t, i, g, entries);
  const int nw = L.size(i) + L.num_controls;
  H.setZero(nw, nw);
  for (const Triplet& e : entries) H(e.row(), e.col()) += e.value();
}

void stage_cost_entries(const Problem& p, const StageLayout& L, const TrajectoryRef& t, int i, VecX& g, Triplets& H) {
  const int nw = L.size(i) + L.num_controls;
  g.setZero(nw);
  H.clear();
  VecX gl;
  Triplets hl;
  for (int term : L.stage_terms[i]) {
    const Stencil s = p.terms[term]->stencil();
    const std::vector<int> offsets = stage_offsets(L, s, i);
    std::vector<int> sizes(s.states.size(), L.num_dofs);
    sizes.insert(sizes.end(), s.controls.size(), L.num_controls);
    std::vector<int> local_start(offsets.size());
    for (size_t b = 1; b < offsets.size(); ++b) local_start[b] = local_start[b - 1] + sizes[b - 1];
    auto to_stage = [&](int local) {
      size_t b = 0;
      while (b + 1 < offsets.size() && local >= local_start[b + 1]) ++b;
      return offsets[b] + (local - local_start[b]);
    };
    p.terms[term]->gradient(t, gl);
    for (size_t b = 0; b < offsets.size(); ++b) g.segment(offsets[b], sizes[b]) += gl.segment(local_start[b], sizes[b]);
    hl.clear();
    p.terms[term]->hessian(t, hl);
    for (const Triplet& e : hl) H.emplace_back(to_stage(e.row()), to_stage(e.col()), e.value());
  }
}

void symmetrize(MatX& A) {
  constexpr Eigen::Index kTile = 32;
  const Eigen::Index n = A.rows();
  Eigen::Matrix<double, kTile, kTile> mean;
  for (Eigen::Index j = 0; j < n; j += kTile) {
    const Eigen::Index nj = std::min(kTile, n - j);
    for (Eigen::Index i = j; i < n; i += kTile) {
      const Eigen::Index ni = std::min(kTile, n - i);
      auto lower = A.block(i, j, ni, nj);
      auto upper = A.block(j, i, nj, ni);
      auto m = mean.topLeftCorner(ni, nj);
      m = 0.5 * (lower + upper.transpose());
      lower = m;
      upper = m.transpose();
    }
  }
}

std::vector<StageTransition> all_stage_transitions(const Problem& p, Trajectory& traj, const TrajectoryLinearization& lin) {
  std::vector<StageTransition> transitions(p.num_steps);
#pragma omp parallel for schedule(dynamic) if (p.num_dofs() >= 96)
  for (int i = 0; i < p.num_steps; ++i) stage_transition_blocks(p, traj, lin, i, transitions[i]);
  return transitions;
}

bool backward_pass(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U,
                   const std::vector<StageTransition>& transitions, double lambda, bool second_order,
                   SweepWorkspace& w, BackwardPass& out) {
  const int n = p.num_steps, nc = L.num_controls;
  const TrajectoryRef t = trajectory_ref(p, traj, U);
  stage_cost_derivatives(p, L, t, n, w.g, w.H);
  w.Vz = w.g.head(L.size(n));
  w.Vzz = w.H.topLeftCorner(L.size(n), L.size(n));
  out.k.assign(n, VecX());
  out.K.assign(n, MatX());
  out.dV1 = out.dV2 = 0;
  for (int i = n - 1; i >= 0; --i) {
    const StageTransition& f = transitions[i];
    const int nz = L.size(i);
    stage_cost_entries(p, L, t, i, w.g, w.cost_entries);
    // DDP adds V'_x · f_ww through the implicit function theorem: its T(μ) part through the products (as
    // V_xx + T), the rest below.
    if (second_order) transition_curvature_pieces(p, traj, U, i, w.Vz.head(L.num_dofs), w.curvature);
    riccati_products(p, L, i, f, w.Vzz, w.products, second_order ? &w.curvature.T : nullptr);
    transition_transpose_times(p, L, i, f, w.Vz, w.Fz_t_v, w.Fu_t_v);
    w.Qz = w.g.head(nz) + w.Fz_t_v;
    w.Qu = w.g.tail(nc) + w.Fu_t_v;
    // Q = the stage cost's few entries + Fᵀ V F (taken over, not copied: riccati_products refills it). Q_zz
    // and V are made on and below the diagonal only (their upper triangles hold stale values, never read).
    std::swap(w.Qzz, w.products.FzVFz);
    w.Quu = w.products.FuVFu;
    w.Quz = w.products.FuVFz;
    for (const Triplet& e : w.cost_entries) {
      if (e.row() < nz && e.col() < nz) w.Qzz(e.row(), e.col()) += e.value();
      else if (e.row() >= nz && e.col() >= nz) w.Quu(e.row() - nz, e.col() - nz) += e.value();
      else if (e.row() >= nz) w.Quz(e.row() - nz, e.col()) += e.value();  // the (z, u) triangle is Q_uzᵀ
    }
    if (second_order) add_control_curvature(p, L, i, f, w.curvature, w.Qzz, w.Quz, w.Quu);
    w.Quu_reg = w.Quu;
    w.Quu_reg.diagonal().array() += lambda;
    w.llt.compute(w.Quu_reg);
    if (w.llt.info() != Eigen::Success) return false;
    out.k[i] = -w.llt.solve(w.Qu);
    out.K[i] = -w.llt.solve(w.Quz);
    const VecX& k = out.k[i];
    const MatX& K = out.K[i];
    out.dV1 += k.dot(w.Qu);
    out.dV2 += 0.5 * k.dot(w.Quu * k);
    w.Vz = w.Qz;
    w.Vz.noalias() += K.transpose() * (w.Quu * k);
    w.Vz.noalias() += K.transpose() * w.Qu;
    w.Vz.noalias() += w.Quz.transpose() * k;
    // V_i = Q_zz + KᵀQ_uuK + KᵀQ_uz + Q_uzᵀK = Q_zz + KᵀW + WᵀK with W = ½Q_uuK + Q_uz: one rank-2n_c product
    // [Kᵀ Wᵀ][W; K], its lower triangle only.
    w.KW_right.resize(2 * nc, nz);
    w.KW_right.topRows(nc).noalias() = 0.5 * (w.Quu * K);
    w.KW_right.topRows(nc) += w.Quz;
    w.KW_right.bottomRows(nc) = K;
    w.KW_left.resize(nz, 2 * nc);
    w.KW_left.leftCols(nc) = K.transpose();
    w.KW_left.rightCols(nc) = w.KW_right.topRows(nc).transpose();
    std::swap(w.Vzz, w.Qzz);  // V_{i+1} is spent
    w.Vzz.triangularView<Eigen::Lower>() += w.KW_left * w.KW_right;  // riccati_products reads no more of V
  }
  return true;
}

void start_forward_pass(const Trajectory& nominal, int num_steps, Trajectory& new_traj) {
  new_traj = Trajectory{};
  new_traj.initial_history = nominal.initial_history;
  new_traj.states.reserve(num_steps + 1);
  new_traj.states.push_back(nominal.states[0]);
}

bool forward_step(const Problem& p, int i, const MatX& new_U, RobotPointsData& points, VecX& previous_anchors,
                  Trajectory& new_traj, StepData& data) {
  const int hist = p.model->scheme().history_size();
  if (i > 0) previous_anchors = points.a;
  robot_points_forward(*p.points, new_U.row(i).transpose(), points);
  std::vector<const VecX*> history(hist);
  for (int j = 0; j < hist; ++j) history[j] = &new_traj.state(i - j);
  // From the usual start (the extrapolation), as rollout() does: the nominal trajectory was made the same
  // way, so unchanged controls reproduce it bit for bit, and every accepted trajectory is the one a replay
  // of its controls gives. (A warm start from the nominal state held branches of the sheet's step that the
  // usual start does not reach: a two-arm toss replayed 3.8 cm away, docs/experiments.md.)
  solve_step(*p.model, history, points.a, data, false, nullptr, i > 0 ? &previous_anchors : nullptr);
  new_traj.steps.push_back({data.iterations, data.line_search_halvings, data.residual_norm, data.status, data.factorizations});
  if (data.status != StepStatus::converged) {
    new_traj.failed_step = i;
    return false;
  }
  new_traj.states.push_back(data.x);
  return true;
}

bool forward_pass(const Problem& p, const StageLayout& L, const Trajectory& traj, const MatX& U, const BackwardPass& bp,
                  double alpha, Trajectory& new_traj, MatX& new_U, std::vector<StepData>* recycled) {
  const int n = p.num_steps;
  new_U = U;
  start_forward_pass(traj, n, new_traj);
  RobotPointsData points(*p.points);
  VecX previous_anchors;  // the last step's: where a branch choice's half steps start (as in rollout())
  StepData scratch = take_step_data(*p.model, recycled);
  bool ok = true;
  for (int i = 0; i < n && ok; ++i) {
    const VecX dz = stage_state(L, new_traj, new_U, p.initial_controls, p.control_before_start, i) -
                    stage_state(L, traj, U, p.initial_controls, p.control_before_start, i);
    new_U.row(i) = (U.row(i).transpose() + alpha * bp.k[i] + bp.K[i] * dz).transpose();
    ok = forward_step(p, i, new_U, points, previous_anchors, new_traj, scratch);
  }
  if (recycled) recycled->push_back(std::move(scratch));
  return ok;
}

}  // namespace fling
