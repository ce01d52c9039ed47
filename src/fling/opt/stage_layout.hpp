// SPDX-License-Identifier: MIT
#pragma once
/// The stagewise view of a problem for DDP (Section IV-B): the augmented state of Eq. 28,
///   z_i = (x_i, x_{i−1}, …, x_{i−p_i+1}, u_{i−1}, …, u_{i−q_i}),
/// with p_i and q_i derived per stage from the integrator's history and the objective terms' stencils (not
/// hard-coded to BDF2), and the assignment of every objective term to the stage i at which all it reads is
/// in (z_i, u_i).
#include <vector>

#include "fling/opt/problem.hpp"

namespace fling {

/// The blocks of one stage's augmented state z_i.
struct StageShape {
  int num_dofs = 0;        ///< #x
  int num_controls = 0;    ///< n_c
  int state_blocks = 1;    ///< p_i: states in z_i
  int control_blocks = 0;  ///< q_i: previous controls in z_i

  int size() const { return state_blocks * num_dofs + control_blocks * num_controls; }  ///< #z_i
  /// Offset in z_i of x_{i−l} (l = 0…p_i−1) and of u_{i−1−m} (m = 0…q_i−1).
  int state_offset(int lag) const { return lag * num_dofs; }
  int control_offset(int lag) const { return state_blocks * num_dofs + lag * num_controls; }
};

/// Each stage carries only what the dynamics and the terms from it on read: a term at the last stage that
/// reads x_{n−2} (a BDF2 velocity) makes z_n three states wide, not every z_i (p_i ≥ p_{i+1} − 1 is all the
/// transition needs).
struct StageLayout {
  int num_dofs = 0;      ///< #x
  int num_controls = 0;  ///< n_c
  std::vector<int> state_blocks;    ///< p_i, i = 0…n
  std::vector<int> control_blocks;  ///< q_i, i = 0…n
  std::vector<std::vector<int>> stage_terms;  ///< per stage i = 0…n: indices into problem.terms

  StageShape at(int i) const { return {num_dofs, num_controls, state_blocks[i], control_blocks[i]}; }
  int size(int i) const { return at(i).size(); }  ///< #z_i
  int max_size() const;                            ///< max_i #z_i
};

StageLayout make_stage_layout(const Problem& problem);

/// A term's stencil variables mapped into stage i's (z_i, u_i): for each stacked stencil variable block,
/// its offset in the stage vector w = (z_i, u_i) of size #z + n_c.
std::vector<int> stage_offsets(const StageLayout& layout, const Stencil& stencil, int stage);

}  // namespace fling
