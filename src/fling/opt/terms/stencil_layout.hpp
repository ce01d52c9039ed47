// SPDX-License-Identifier: MIT
#pragma once
/// Where each stencil variable sits in the stacked vector z = [x_{s_1}; …; x_{s_p}; u_{c_1}; …; u_{c_q}] of
/// ObjectiveTerm::gradient / hessian. Internal to opt/terms.
#include <algorithm>
#include <cassert>

#include "fling/opt/objective_term.hpp"

namespace fling::terms_detail {

struct StencilLayout {
  Stencil stencil;
  int state_size = 0;    ///< 3·#nodes
  int control_size = 0;  ///< n_c

  StencilLayout(Stencil s, const TrajectoryRef& t)
      : stencil(std::move(s)),
        state_size(static_cast<int>(t.x(0).size())),
        control_size(t.controls ? t.num_controls() : 0) {}

  int size() const {
    return state_size * static_cast<int>(stencil.states.size()) +
           control_size * static_cast<int>(stencil.controls.size());
  }
  /// Offset of x_k in z, or −1 when x_k is not a stencil variable (fixed).
  int state_offset(int k) const {
    const auto it = std::find(stencil.states.begin(), stencil.states.end(), k);
    if (it == stencil.states.end()) return -1;
    return state_size * static_cast<int>(it - stencil.states.begin());
  }
  /// Offset of u_k in z, or −1 when u_k is not a stencil variable (fixed).
  int control_offset(int k) const {
    const auto it = std::find(stencil.controls.begin(), stencil.controls.end(), k);
    if (it == stencil.controls.end()) return -1;
    return state_size * static_cast<int>(stencil.states.size()) +
           control_size * static_cast<int>(it - stencil.controls.begin());
  }
};

/// Appends s·I (n×n) at (row, col) as n diagonal triplets. Requires row, col ≥ 0 (callers skip fixed variables).
inline void add_scaled_identity(Triplets& H, int row, int col, int n, double s) {
  assert(row >= 0 && col >= 0);
  for (int d = 0; d < n; ++d) H.emplace_back(row + d, col + d, s);
}

}  // namespace fling::terms_detail
