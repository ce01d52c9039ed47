// SPDX-License-Identifier: MIT
#include "fling/opt/spline/knot_sweep.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "fling/core/error.hpp"

namespace fling {

namespace {

/// N: u_i = N ω for ω = (W_i, v_i) (n_c × 4n_c or 5n_c): the step's weights on its window G, which is W_i or
/// W_i shifted by one with v_i last.
MatX window_weights(const KnotStage& s, int nc) {
  const int shift = s.new_knot ? 1 : 0;
  MatX N = MatX::Zero(nc, (4 + shift) * nc);
  for (int r = 0; r < 4; ++r) N.block(0, (r + shift) * nc, nc, nc).diagonal().setConstant(s.w[r]);
  return N;
}

/// E: W_{i+1} = G = E ω (4n_c × 4n_c or 5n_c).
MatX window_shift(const KnotStage& s, int nc) {
  const int shift = s.new_knot ? 1 : 0;
  MatX E = MatX::Zero(4 * nc, (4 + shift) * nc);
  E.rightCols(4 * nc).setIdentity();
  return E;
}

/// (P_{newest−3}, …, P_newest) flattened; P_{−1} (before the fixed start, never read: weight 0) as u_{−1}.
VecX window(const ControlSpline& spline, const MatX& K, int newest) {
  const int nc = spline.num_controls();
  VecX W(4 * nc);
  for (int r = 0; r < 4; ++r) {
    const int p = newest - 3 + r;
    W.segment(r * nc, nc) = p < 0 ? spline.initial() : spline.control_point(K, p);
  }
  return W;
}

}  // namespace

std::vector<KnotStage> knot_stages(const ControlSpline& spline, double time_step, int num_steps) {
  std::vector<KnotStage> stages(static_cast<size_t>(num_steps));
  int newest = ControlSpline::kFixedPoints - 1;
  for (int i = 0; i < num_steps; ++i) {
    const SplineBasis b = spline.basis((i + 1) * time_step, 0);  // the sample times of step_samples
    KnotStage s{b.first, b.w, false};
    // A sample on a knot is read at s = 0 of the next interval, where P_{first+3} has weight 0 (up to
    // round-off): it is the end of the interval before, whose newest point is already known.
    if (s.newest() > newest + 1 && std::abs(s.w[3]) < 1e-12) {
      s.first -= 1;
      s.w << 0.0, b.w[0], b.w[1], b.w[2];
    }
    FLING_CHECK(s.newest() == newest || s.newest() == newest + 1, "", "/solver/controls/spline/knot_spacing",
                std::to_string(spline.knot_spacing()), "iLQR/DDP need knots at least one step apart (h = ",
                time_step, " s): step ", i, " would choose two knots");
    s.new_knot = s.newest() == newest + 1;
    newest = s.newest();
    stages[static_cast<size_t>(i)] = s;
  }
  FLING_CHECK(newest == spline.num_knots() + ControlSpline::kFixedPoints - 1, "", "/solver/controls/spline", "",
              "the steps read ", newest - ControlSpline::kFixedPoints + 1, " of the spline's ", spline.num_knots(),
              " knots");
  return stages;
}

KnotStageCosts knot_stage_costs(const Problem& p, const std::vector<KnotStage>& stages, const MatX& K) {
  const int nc = p.num_controls(), m = static_cast<int>(K.rows()), n = static_cast<int>(stages.size());
  std::vector<int> stage_of(static_cast<size_t>(m), -1);
  KnotStageCosts costs;
  costs.gradient.resize(static_cast<size_t>(n));
  costs.hessian.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (!stages[i].new_knot) continue;
    stage_of[static_cast<size_t>(stages[i].newest() - ControlSpline::kFixedPoints)] = i;
    costs.gradient[i].setZero(5 * nc);
    costs.hessian[i].setZero(5 * nc, 5 * nc);
  }
  if (p.spline_terms.empty()) return costs;
  VecX g = VecX::Zero(m * nc);
  Triplets H;
  for (const auto& term : p.spline_terms) {
    term->add_gradient(K, g);
    term->add_hessian(K, H);
  }
  for (int j = 0; j < m; ++j) costs.gradient[stage_of[j]].tail(nc) += g.segment(j * nc, nc);
  for (const Triplet& e : H) {
    const int a = e.row() / nc, b = e.col() / nc, newest = std::max(a, b);
    assert(newest - std::min(a, b) <= 3);  // a cubic B-spline's terms couple at most four consecutive knots
    // In the stage that chooses knot `newest`, ω = (K_{newest−4}, …, K_{newest−1}, K_newest).
    const auto at = [&](int knot, int flat) { return (knot - newest + 4) * nc + flat % nc; };
    costs.hessian[stage_of[newest]](at(a, e.row()), at(b, e.col())) += e.value();
  }
  return costs;
}

bool knot_backward_pass(const Problem& p, const StageLayout& L, const std::vector<KnotStage>& stages, Trajectory& traj,
                        const MatX& U, const MatX& K, const std::vector<StageTransition>& transitions, double lambda,
                        bool second_order, SweepWorkspace& w, BackwardPass& out) {
  const int n = p.num_steps, nc = L.num_controls, nW = 4 * nc;
  const TrajectoryRef t = trajectory_ref(p, traj, U);
  const KnotStageCosts spline_costs = knot_stage_costs(p, stages, K);
  // V'(z^s, W) in blocks: Vs, VW; Vss (w.Vzz), VsW, VWW.
  stage_cost_derivatives(p, L, t, n, w.g, w.H);
  VecX Vs = w.g.head(L.size(n)), VW = VecX::Zero(nW);
  w.Vzz = w.H.topLeftCorner(L.size(n), L.size(n));
  MatX VsW = MatX::Zero(L.size(n), nW), VWW = MatX::Zero(nW, nW);
  MatX FzT_VsW, FuT_VsW(nc, nW);
  VecX column, Fz_t_col, Fu_t_col;
  out.k.assign(n, VecX());
  out.K.assign(n, MatX());
  out.dV1 = out.dV2 = 0;
  for (int i = n - 1; i >= 0; --i) {
    const KnotStage& stage = stages[i];
    const StageTransition& f = transitions[i];
    const int ns = L.size(i), nz = ns + nW;
    stage_cost_derivatives(p, L, t, i, w.g, w.H);
    if (second_order) add_implicit_transition_curvature(p, L, traj, U, i, f, Vs.head(L.num_dofs), w.H, w.curvature);
    riccati_products(p, L, i, f, w.Vzz, w.products);
    mirror_lower(w.products.FzVFz);
    transition_transpose_times(p, L, i, f, Vs, w.Fz_t_v, w.Fu_t_v);
    FzT_VsW.resize(ns, nW);
    for (int c = 0; c < nW; ++c) {
      column = VsW.col(c);
      transition_transpose_times(p, L, i, f, column, Fz_t_col, Fu_t_col);
      FzT_VsW.col(c) = Fz_t_col;
      FuT_VsW.col(c) = Fu_t_col;
    }
    const MatX N = window_weights(stage, nc), E = window_shift(stage, nc);
    const MatX Quu_step = w.H.bottomRightCorner(nc, nc) + w.products.FuVFu;
    const MatX Qus_step = w.H.bottomLeftCorner(nc, ns) + w.products.FuVFz;
    const MatX FuT_VsW_E = FuT_VsW * E;
    w.Qzz = w.H.topLeftCorner(ns, ns) + w.products.FzVFz;  // Q_ss
    MatX Qos = N.transpose() * Qus_step;
    Qos.noalias() += E.transpose() * FzT_VsW.transpose();
    MatX Qoo = N.transpose() * Quu_step * N;
    Qoo.noalias() += N.transpose() * FuT_VsW_E;
    Qoo.noalias() += FuT_VsW_E.transpose() * N;
    Qoo.noalias() += E.transpose() * VWW * E;
    const VecX Qs = w.g.head(ns) + w.Fz_t_v;
    VecX Qo = N.transpose() * (w.g.tail(nc) + w.Fu_t_v);
    Qo.noalias() += E.transpose() * VW;
    if (stage.new_knot) {
      Qoo += spline_costs.hessian[i];
      Qo += spline_costs.gradient[i];
    }
    if (!stage.new_knot) {  // nothing chosen here: V = Q
      w.Vzz = w.Qzz;
      VsW = Qos.transpose();
      VWW = Qoo;
      Vs = Qs;
      VW = Qo;
    } else {
      // ω = (W, v): minimize over v.
      const MatX Quu = Qoo.bottomRightCorner(nc, nc);
      const VecX Qu = Qo.tail(nc);
      MatX Quz(nc, nz);
      Quz << Qos.bottomRows(nc), Qoo.bottomLeftCorner(nc, nW);
      w.Quu_reg = Quu;
      w.Quu_reg.diagonal().array() += lambda;
      w.llt.compute(w.Quu_reg);
      if (w.llt.info() != Eigen::Success) return false;
      out.k[i] = -w.llt.solve(Qu);
      out.K[i] = -w.llt.solve(Quz);
      const VecX& k = out.k[i];
      const MatX Ks = out.K[i].leftCols(ns), KW = out.K[i].rightCols(nW);
      const MatX Qvs = Quz.leftCols(ns), QvW = Quz.rightCols(nW);
      out.dV1 += k.dot(Qu);
      out.dV2 += 0.5 * k.dot(Quu * k);
      const VecX Quu_k_plus_Qu = Quu * k + Qu;
      Vs = Qs;
      Vs.noalias() += Ks.transpose() * Quu_k_plus_Qu;
      Vs.noalias() += Qvs.transpose() * k;
      VW = Qo.head(nW);
      VW.noalias() += KW.transpose() * Quu_k_plus_Qu;
      VW.noalias() += QvW.transpose() * k;
      const MatX QuuK = Quu * out.K[i];
      w.Vzz = w.Qzz;
      w.KtQuz.noalias() = Ks.transpose() * Qvs;
      w.Vzz.noalias() += Ks.transpose() * QuuK.leftCols(ns);
      w.Vzz += w.KtQuz;
      w.Vzz += w.KtQuz.transpose();
      VsW = Qos.topRows(nW).transpose();
      VsW.noalias() += Ks.transpose() * QuuK.rightCols(nW);
      VsW.noalias() += Ks.transpose() * QvW;
      VsW.noalias() += Qvs.transpose() * KW;
      const MatX KWtQvW = KW.transpose() * QvW;
      VWW = Qoo.topLeftCorner(nW, nW);
      VWW.noalias() += KW.transpose() * QuuK.rightCols(nW);
      VWW += KWtQvW + KWtQvW.transpose();
    }
    symmetrize(w.Vzz);  // V exactly symmetric against round-off drift over the stages
    const MatX VWW_t = VWW.transpose();
    VWW = 0.5 * (VWW + VWW_t);
  }
  return true;
}

bool knot_forward_pass(const Problem& p, const StageLayout& L, const std::vector<KnotStage>& stages,
                       const Trajectory& traj, const MatX& U, const MatX& K, const BackwardPass& bp, double alpha,
                       Trajectory& new_traj, MatX& new_U, MatX& new_K, std::vector<StepData>* recycled) {
  const ControlSpline& spline = *p.spline;
  const int n = p.num_steps, nc = L.num_controls;
  new_U = U;
  new_K = K;
  start_forward_pass(traj, n, new_traj);
  RobotPointsData points(*p.points);
  VecX previous_anchors, dz;
  StepData scratch = take_step_data(*p.model, recycled);
  bool ok = true;
  for (int i = 0; i < n && ok; ++i) {
    const KnotStage& stage = stages[i];
    if (stage.new_knot) {
      dz.resize(L.size(i) + 4 * nc);
      const int before = stage.newest() - 1, knot = stage.newest() - ControlSpline::kFixedPoints;
      dz << stage_state(L, new_traj, new_U, p.initial_controls, p.control_before_start, i) -
                stage_state(L, traj, U, p.initial_controls, p.control_before_start, i),
          window(spline, new_K, before) - window(spline, K, before);
      new_K.row(knot) = (K.row(knot).transpose() + alpha * bp.k[i] + bp.K[i] * dz).transpose();
    }
    VecX u = VecX::Zero(nc);
    for (int r = 0; r < 4; ++r) u += stage.w[r] * spline.control_point(new_K, stage.first + r);
    new_U.row(i) = u.transpose();
    ok = forward_step(p, i, new_U, points, previous_anchors, new_traj, scratch);
  }
  if (recycled) recycled->push_back(std::move(scratch));
  return ok;
}

}  // namespace fling
