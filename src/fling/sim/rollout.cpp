// SPDX-License-Identifier: MIT
#include "fling/sim/rollout.hpp"

#include <cstdio>
#include <optional>

#include "fling/core/error.hpp"

namespace fling {

History history_at_rest(const VecX& x0, const BdfScheme& scheme) { return History(scheme.history_size(), x0); }

const VecX& Trajectory::state(int k) const {
  if (k >= 0) return states.at(k);
  return initial_history.at(-k);
}

std::string Trajectory::failure_message(double h) const {
  if (ok()) return "ok";
  const StepRecord& r = steps.at(failed_step);
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "step %d (t = %.4g s): %s after %d Newton iterations, |g| = %.3e N",
                failed_step, (failed_step + 1) * h, std::string(to_string(r.status)).c_str(), r.iterations,
                r.residual_norm);
  return buffer;
}

void recycle_step_data(Trajectory& trajectory, std::vector<StepData>& pool) {
  for (StepData& data : trajectory.data) pool.push_back(std::move(data));
  trajectory.data.clear();
}

StepData take_step_data(const StepModel& model, std::vector<StepData>* recycled) {
  if (recycled && !recycled->empty() && recycled->back().model == &model) {
    StepData data = std::move(recycled->back());
    recycled->pop_back();
    return data;
  }
  return StepData(model);
}

StepData& add_step_data(const StepModel& model, std::vector<StepData>* recycled, std::vector<StepData>& data) {
  data.push_back(take_step_data(model, recycled));
  return data.back();
}

bool factor_trajectory(const StepModel& model, const std::vector<VecX>& anchors, Trajectory& trajectory,
                       std::vector<StepData>* recycled) {
  const int n = trajectory.num_steps();
  FLING_CHECK(trajectory.ok() && trajectory.data.empty() && n <= static_cast<int>(anchors.size()), "", "trajectory",
              "", "factor_trajectory needs a complete rollout without step data");
  const int k = model.scheme().history_size();
  std::vector<const VecX*> history(k);
  trajectory.data.reserve(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < k; ++j) history[j] = &trajectory.state(i - j);
    StepData& data = add_step_data(model, recycled, trajectory.data);
    const StepStatus status = factor_step_solution(model, history, anchors[i], trajectory.states[i + 1], data);
    StepRecord& record = trajectory.steps[i];
    record.factorizations += data.factorizations;
    data.iterations = record.iterations;
    data.line_search_halvings = record.line_search_halvings;
    data.factorizations = record.factorizations;
    if (status != StepStatus::converged) {
      record.status = status;
      trajectory.failed_step = i;
      trajectory.states.resize(i + 1);
      trajectory.steps.resize(i + 1);
      return false;
    }
  }
  return true;
}

Trajectory rollout(const StepModel& model, const History& initial_history, const std::vector<VecX>& anchors,
                   const RolloutOptions& options) {
  const int k = model.scheme().history_size();
  FLING_CHECK(static_cast<int>(initial_history.size()) >= k, "", "initial_history",
              std::to_string(initial_history.size()), "needs ", k, " states");
  Trajectory traj;
  traj.initial_history = initial_history;
  traj.states.reserve(anchors.size() + 1);
  traj.states.push_back(initial_history[0]);
  traj.steps.reserve(anchors.size());

  // A plain rollout solves every step in one scratch, from the pool too; a kept one needs none.
  std::optional<StepData> scratch;
  if (!options.keep_step_data) scratch.emplace(take_step_data(model, options.recycled));
  std::vector<const VecX*> history(k);
  for (size_t i = 0; i < anchors.size(); ++i) {
    const int step = static_cast<int>(i);
    for (int j = 0; j < k; ++j) history[j] = &traj.state(step - j);
    StepData& data = options.keep_step_data ? add_step_data(model, options.recycled, traj.data) : *scratch;
    solve_step(model, history, anchors[i], data, options.keep_step_data, nullptr, i > 0 ? &anchors[i - 1] : nullptr);
    traj.steps.push_back({data.iterations, data.line_search_halvings, data.residual_norm, data.status, data.factorizations});
    if (options.on_step) options.on_step(step, data);
    if (data.status != StepStatus::converged) {
      traj.failed_step = step;
      break;
    }
    traj.states.push_back(data.x);
  }
  if (scratch && options.recycled) options.recycled->push_back(std::move(*scratch));
  return traj;
}

}  // namespace fling
