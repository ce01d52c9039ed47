// SPDX-License-Identifier: MIT
#pragma once
/// The browser viewer's data from a scene and its rollout (every result folder), and the bundled
/// viewer script embedded in the library at build time (web/viewer/, generated viewer_script.cpp).
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "fling/io/viewer_page.hpp"
#include "fling/opt/solve_result.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

/// The bundled viewer (three.js + web/viewer/src), empty when built with FLING_BUILD_VIEWER=OFF.
std::string_view viewer_script();

/// @param states       x_0 … x_k
/// @param link_frames  per frame, per link: robot links (robot scenes) or prescribed handles; may be empty
/// @param controls     robot scenes: u_i per step (row i, at t_{i+1}), where the cables' anchors are; else unused
/// @param convergence  the solver's log; empty for `simulate`
ViewerData viewer_data(const Scene& scene, const std::string& command, const std::vector<VecX>& states,
                       const std::vector<std::vector<Eigen::Isometry3d>>& link_frames, const MatX& controls,
                       const std::vector<IterationLog>& convergence);

}  // namespace fling
