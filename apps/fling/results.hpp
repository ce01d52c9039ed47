// SPDX-License-Identifier: MIT
#pragma once
/// Writing what users look at, shared by `simulate` and `solve`: the mesh's ParaView series and states CSV,
/// for robot scenes, the robot's link frames (ParaView + CSV) and the joint trajectory used, and the browser
/// viewer's index.html.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fling/opt/solve_result.hpp"
#include "fling/scene/scene.hpp"

namespace fling::cli {

/// @param states   x_0 … x_k (k ≤ n if the rollout stopped early)
/// @param controls robot scenes: rows u_0 … u_{n−1}; ignored otherwise
/// @param command     "simulate" or "solve", for the viewer's title
/// @param convergence the solver's log (the viewer's convergence plot); empty for `simulate`
/// Adds the written file names to `summary["files"]`.
void write_results(const std::string& dir, const Scene& scene, const std::vector<VecX>& states, const MatX& controls,
                   const std::string& command, const std::vector<IterationLog>& convergence, nlohmann::json& summary);

}  // namespace fling::cli
