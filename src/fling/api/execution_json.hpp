// SPDX-License-Identifier: MIT
#pragma once
/// summary.json of `fling execute`, `fling correct` and `fling control` (Python's Execution.summary(),
/// Correction.summary(), ClosedLoop.summary()).
#include <string>

#include "fling/api/closed_loop.hpp"
#include "fling/api/correct_plan.hpp"
#include "fling/api/execute_plan.hpp"
#include "fling/api/result_folder.hpp"

namespace fling {

/// The plant (its overrides, tracking, noise, step), the task on the plant's motion and in the model's
/// prediction, what was measured, the misses, timing; "files" when given.
std::string execution_summary_json(const Scene& scene, const PlanExecution& execution, const ResultFiles* files = nullptr);
/// Every trial: its misses (measured, true, predicted by the model, expected by the corrector), Φ, λ, accepted;
/// the best trial; timing; "files" when given.
std::string correction_summary_json(const Scene& scene, const PlanCorrection& correction, const ResultFiles* files = nullptr);
/// The controller and its budget, the task on the plant's motion, every update (its time, compute and CPU
/// time, when it took over, iterations, the task it predicted), the real-time factors; "files" when given.
std::string closed_loop_summary_json(const Scene& scene, const ClosedLoopRun& run, const ResultFiles* files = nullptr);

}  // namespace fling
