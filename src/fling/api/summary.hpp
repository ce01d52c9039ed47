// SPDX-License-Identifier: MIT
#pragma once
/// summary.json: what a solve or a simulation did, as JSON text (the file's content; Python's
/// Plan.summary() parses the same text).
#include <string>

#include "fling/api/result_folder.hpp"

namespace fling {

/// Status, objective and its terms, the controls (per step, or the spline's knots), task metrics, joint-limit
/// report, replay and refined checks, the accuracy loop's levels, the robot-rate export, timing (wall, CPU,
/// per iteration and its split), Ipopt's report; "files" when given.
std::string solve_summary_json(const ScenePlan& plan, const ResultFiles* files = nullptr);
/// Status, Newton iterations, sizes, timing; "files" when given.
std::string simulation_summary_json(const Scene& scene, const SceneSimulation& simulation,
                                    const ResultFiles* files = nullptr);

}  // namespace fling
