// SPDX-License-Identifier: MIT
#pragma once
/// Writing what users look at, shared by `simulate` and `solve`: the mesh's ParaView series and states CSV,
/// and, for robot scenes, the robot's link frames (ParaView + CSV) and the joint trajectory used.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fling/scene/scene.hpp"

namespace fling::cli {

/// @param states   x_0 … x_k (k ≤ n if the rollout stopped early)
/// @param controls robot scenes: rows u_0 … u_{n−1}; ignored otherwise
/// Adds the written file names to `summary["files"]`.
void write_results(const std::string& dir, const Scene& scene, const std::vector<VecX>& states, const MatX& controls,
                   nlohmann::json& summary);

}  // namespace fling::cli
