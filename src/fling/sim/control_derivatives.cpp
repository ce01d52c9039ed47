// SPDX-License-Identifier: MIT
#include "fling/sim/control_derivatives.hpp"

#include <cassert>

#include "fling/core/error.hpp"

namespace fling {

ControlDerivativesData::ControlDerivativesData(const StepModel& model, const RobotPoints& points)
    : dgradw_da(model.pattern().anchor_jacobian_structure()) {
  const int nx = model.system().num_dofs();
  const int na = 3 * model.system().num_anchors;
  const int nc = points.num_controls();
  FLING_CHECK(points.num_coordinates() == na, points.robot().source_file, "robot points",
              std::to_string(points.num_points()), "the system reads ", model.system().num_anchors,
              " anchors, so the robot must carry as many points");
  dg_du.setZero(nx, nc);
  mu.setZero(na);
  d2w_aa.setZero(na, na);
  d2w_xa.setZero(nx, na);
  d2g_uu.setZero(nc, nc);
  d2g_xu.setZero(nx, nc);
  aa_du.setZero(na, nc);
}

void control_jacobian(const StepModel& model, const VecX& x, const RobotPointsData& points_data,
                      ControlDerivativesData& data) {
  assert(x.size() == model.system().num_dofs());
  assert(points_data.a.size() == 3 * model.system().num_anchors);
  assemble_anchor_jacobian(model.system(), model.pattern(), x, points_data.a, data.dgradw_da, data.scratch);
  data.dg_du.noalias() = data.dgradw_da * points_data.da_du;
}

void control_second_derivatives(const StepModel& model, const RobotPoints& points, const VecX& x,
                                const VecX& lambda, RobotPointsData& points_data, ControlDerivativesData& data) {
  assert(lambda.size() == model.system().num_dofs());
  const MatX& J = points_data.da_du;
  // The kinematic part: Σ_k μ_k ∂²a_k/∂u² with μ = Aᵀλ, the force λ "sees" at each anchor coordinate.
  data.mu.noalias() = data.dgradw_da.transpose() * lambda;
  robot_points_hessian_contract(points, points_data, data.mu, data.d2g_uu);
  // The energy part: zero for the coupling (∇ₓW linear in a), nonzero for cables.
  model.system().anchor_second_contractions(x, points_data.a, lambda, data.d2w_aa, data.d2w_xa);
  data.aa_du.noalias() = data.d2w_aa * J;
  data.d2g_uu.noalias() += J.transpose() * data.aa_du;
  data.d2g_xu.noalias() = data.d2w_xa * J;
}

}  // namespace fling
