// SPDX-License-Identifier: MIT
#pragma once
/// A forward simulation: from an initial state and the anchor positions of every step, all states.
/// u_i (here: the anchors a_i) drives the step from x_i to x_{i+1} (the paper's Eq. 6b), so anchors[i]
/// are the anchor points at time t_{i+1} = (i+1)h.
#include <functional>
#include <string>
#include <vector>

#include "fling/sim/step_model.hpp"

namespace fling {

/// The states a step may read before t = 0: history[0] = x_0, history[1] = x_{−1}, …
using History = std::vector<VecX>;

/// x_0 at rest: every earlier state equals x_0 (the paper's start).
History history_at_rest(const VecX& x0, const BdfScheme& scheme);

struct RolloutOptions {
  /// Keep every step's data, with the factorization of the exact ∂g/∂x_{i+1} at its solution, for the
  /// implicit-function-theorem derivatives (memory: one factor per step).
  bool keep_step_data = false;
  /// Step data of earlier rollouts (`recycle_step_data`), reused from the back instead of allocated — no fresh
  /// factor, scratch and matrix per step, and for Eigen's LDLᵀ no repeated symbolic analysis; a plain rollout
  /// takes its one scratch from here and gives it back. Entries of another model are left alone. (A solver's pool holds the replaced iterate's data
  /// until its next rollout: one trajectory's factors more while the derivatives are formed.)
  std::vector<StepData>* recycled = nullptr;
  /// Called after every step (converged or not) with its index i (x_i → x_{i+1}) and data: for progress.
  std::function<void(int step, const StepData& data)> on_step;
};

struct StepRecord {
  int iterations = 0;
  int line_search_halvings = 0;
  double residual_norm = 0.0;
  StepStatus status = StepStatus::converged;
  int factorizations = 0;  ///< numeric factorizations the step spent
};

struct Trajectory {
  History initial_history;       ///< x_0, x_{−1}, … as given
  std::vector<VecX> states;      ///< x_0 … x_n (x_0 = initial_history[0]); shorter when a step failed
  std::vector<StepRecord> steps;  ///< one per attempted step
  std::vector<StepData> data;    ///< per step, when RolloutOptions::keep_step_data
  int failed_step = -1;          ///< index i of the step x_i → x_{i+1} that failed, or −1

  bool ok() const { return failed_step < 0; }
  int num_steps() const { return static_cast<int>(states.size()) - 1; }
  /// x_k for k ≥ −(history−1): negative indices read the initial history.
  const VecX& state(int k) const;
  /// One line: "step 17 (t = 0.450 s): line_search_failed, ‖g‖ = …" or "ok".
  std::string failure_message(double time_step) const;
};

/// Step data for `model`: the last entry of `recycled` (taken from it) when that belongs to `model`, else fresh.
StepData take_step_data(const StepModel& model, std::vector<StepData>* recycled);

/// Appends take_step_data(model, recycled) to `data`. Returns it.
StepData& add_step_data(const StepModel& model, std::vector<StepData>* recycled, std::vector<StepData>& data);

/// Moves `trajectory`'s step data (if any) to the back of `pool`, for a later rollout's
/// RolloutOptions::recycled; the trajectory keeps its states.
void recycle_step_data(Trajectory& trajectory, std::vector<StepData>& pool);

/// Gives `trajectory`, rolled out from `anchors` without keep_step_data, the step data a kept rollout has —
/// bit for bit: each step's exact factorization at its solution — e.g. for the one candidate of a line search
/// that is accepted, where the rejected ones never need theirs. A step whose matrix is not positive definite
/// ends the trajectory there, as a kept rollout ends (failed_step, status unstable_solution). Each step's
/// record counts the factorization. Returns trajectory.ok().
bool factor_trajectory(const StepModel& model, const std::vector<VecX>& anchors, Trajectory& trajectory,
                       std::vector<StepData>* recycled = nullptr);

/// Runs anchors.size() steps. Stops at the first step whose Newton solve does not converge (recorded in
/// failed_step; the states up to it are kept).
Trajectory rollout(const StepModel& model, const History& initial_history, const std::vector<VecX>& anchors,
                   const RolloutOptions& options = {});

}  // namespace fling
