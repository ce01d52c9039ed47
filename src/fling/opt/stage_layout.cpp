// SPDX-License-Identifier: MIT
#include "fling/opt/stage_layout.hpp"

#include <algorithm>

#include "fling/core/error.hpp"

namespace fling {

StageLayout make_stage_layout(const Problem& problem) {
  const int n = problem.num_steps;
  StageLayout layout;
  layout.num_dofs = problem.num_dofs();
  layout.num_controls = problem.num_controls();
  layout.stage_terms.resize(n + 1);
  std::vector<int> states_read(n + 1, 1), controls_read(n + 1, 0);  // what the terms at each stage read
  for (size_t t = 0; t < problem.terms.size(); ++t) {
    const Stencil s = problem.terms[t]->stencil();
    if (s.states.empty() && s.controls.empty()) continue;  // reads only fixed variables: a constant
    const int last_state = s.states.empty() ? -1 : s.states.back();
    const int last_control = s.controls.empty() ? -1 : s.controls.back();
    const int stage = std::max(last_state, last_control);
    FLING_CHECK(stage <= n && last_control < n, "", "objective", "", "a term reads beyond the horizon");
    layout.stage_terms[stage].push_back(static_cast<int>(t));
    if (!s.states.empty()) states_read[stage] = std::max(states_read[stage], stage - s.states.front() + 1);
    for (int j : s.controls)
      if (j < stage) controls_read[stage] = std::max(controls_read[stage], stage - j);
  }
  // Backwards: z_i holds what its terms and the step read (x_i … x_{i−k+1}), and all of z_{i+1} but x_{i+1}
  // and u_i.
  const int history = problem.model->scheme().history_size();
  layout.state_blocks.assign(n + 1, 1);
  layout.control_blocks.assign(n + 1, 0);
  for (int i = n; i >= 0; --i) {
    int p = states_read[i], q = controls_read[i];
    if (i < n) {
      p = std::max({p, history, layout.state_blocks[i + 1] - 1});
      q = std::max(q, layout.control_blocks[i + 1] - 1);
    }
    layout.state_blocks[i] = p;
    layout.control_blocks[i] = q;
  }
  return layout;
}

int StageLayout::max_size() const {
  int m = 0;
  for (size_t i = 0; i < state_blocks.size(); ++i) m = std::max(m, size(static_cast<int>(i)));
  return m;
}

std::vector<int> stage_offsets(const StageLayout& layout, const Stencil& stencil, int stage) {
  std::vector<int> offsets;
  const StageShape shape = layout.at(stage);
  for (int k : stencil.states) offsets.push_back(shape.state_offset(stage - k));
  for (int j : stencil.controls)
    offsets.push_back(j == stage ? shape.size() : shape.control_offset(stage - 1 - j));
  return offsets;
}

}  // namespace fling
