// SPDX-License-Identifier: MIT
#pragma once
/// The stagewise view of a problem for DDP (Section IV-B): the augmented state of Eq. 28,
///   z_i = (x_i, x_{i−1}, …, x_{i−p+1}, u_{i−1}, …, u_{i−q}),
/// with p and q derived from the integrator's history and the objective terms' stencils (not hard-coded to
/// BDF2), and the assignment of every objective term to the stage i at which all it reads is in (z_i, u_i).
#include <vector>

#include "fling/opt/problem.hpp"

namespace fling {

struct StageLayout {
  int num_dofs = 0;      ///< #x
  int num_controls = 0;  ///< n_c
  int state_blocks = 1;  ///< p: states in z
  int control_blocks = 0;  ///< q: previous controls in z
  std::vector<std::vector<int>> stage_terms;  ///< per stage i = 0…n: indices into problem.terms

  int size() const { return state_blocks * num_dofs + control_blocks * num_controls; }  ///< #z
  /// Offset in z of x_{i−l} (l = 0…p−1) and of u_{i−1−m} (m = 0…q−1).
  int state_offset(int lag) const { return lag * num_dofs; }
  int control_offset(int lag) const { return state_blocks * num_dofs + lag * num_controls; }
};

StageLayout make_stage_layout(const Problem& problem);

/// A term's stencil variables mapped into stage i's (z_i, u_i): for each stacked stencil variable block,
/// its offset in the stage vector w = (z_i, u_i) of size #z + n_c.
std::vector<int> stage_offsets(const StageLayout& layout, const Stencil& stencil, int stage);

}  // namespace fling
