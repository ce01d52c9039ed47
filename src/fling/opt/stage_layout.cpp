// SPDX-License-Identifier: MIT
#include "fling/opt/stage_layout.hpp"

#include <algorithm>

#include "fling/core/error.hpp"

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

}  // namespace fling
