// SPDX-License-Identifier: MIT
#include "fling/opt/objective_derivatives.hpp"

namespace fling {

ObjectiveDerivatives objective_derivatives(const Problem& problem, const TrajectoryRef& t, bool hessians) {
  const int n = problem.num_steps, nx = problem.num_dofs(), nc = problem.num_controls();
  ObjectiveDerivatives d;
  d.dO_dX = VecX::Zero(static_cast<Eigen::Index>(n) * nx);
  d.dO_dU = VecX::Zero(static_cast<Eigen::Index>(n) * nc);
  Triplets xx, xu, uu;
  VecX g;
  Triplets local;
  for (const auto& term : problem.terms) {
    const Stencil s = term->stencil();
    // Global offset of each stacked local variable block: states first, then controls.
    std::vector<std::pair<int, int>> blocks;  // (global offset, size); X blocks then U blocks
    for (int k : s.states) blocks.emplace_back((k - 1) * nx, nx);
    for (int k : s.controls) blocks.emplace_back(k * nc, nc);
    const int state_part = static_cast<int>(s.states.size()) * nx;
    term->gradient(t, g);
    int local_offset = 0;
    for (size_t b = 0; b < blocks.size(); ++b) {
      const bool is_state = b < s.states.size();
      VecX& target = is_state ? d.dO_dX : d.dO_dU;
      target.segment(blocks[b].first, blocks[b].second) += g.segment(local_offset, blocks[b].second);
      local_offset += blocks[b].second;
    }
    if (!hessians) continue;
    local.clear();
    term->hessian(t, local);
    // Map a local index to (is_state, global index).
    auto global = [&](int i) -> std::pair<bool, int> {
      if (i < state_part) return {true, (s.states[i / nx] - 1) * nx + i % nx};
      const int j = i - state_part;
      return {false, s.controls[j / nc] * nc + j % nc};
    };
    for (const Triplet& e : local) {
      const auto [rs, r] = global(e.row());
      const auto [cs, c] = global(e.col());
      if (rs && cs) xx.emplace_back(r, c, e.value());
      else if (rs && !cs) xu.emplace_back(r, c, e.value());
      else if (!rs && !cs) uu.emplace_back(r, c, e.value());
      // (!rs && cs) is the transpose of an X–U entry, already counted through its mirror.
    }
  }
  if (hessians) {
    d.d2O_dX2.resize(n * nx, n * nx);
    d.d2O_dX2.setFromTriplets(xx.begin(), xx.end());
    d.d2O_dXdU.resize(n * nx, n * nc);
    d.d2O_dXdU.setFromTriplets(xu.begin(), xu.end());
    d.d2O_dU2.resize(n * nc, n * nc);
    d.d2O_dU2.setFromTriplets(uu.begin(), uu.end());
  }
  return d;
}

}  // namespace fling
