// SPDX-License-Identifier: MIT
#pragma once
/// Readers of scene sections shared between the scene's JSON files. Internal to scene/.
#include <string>

#include "fling/mesh/node_set.hpp"
#include "fling/scene/json_reader.hpp"
#include "fling/scene/objective_spec.hpp"

namespace fling::scene_detail {

/// A node selection (docs/scenes.md, "Node selections") at parent[key].
NodeSelector read_selector(const JsonObject& parent, const std::string& key);

/// The top-level "objective" object (objective_json.cpp).
ObjectiveSpec read_objective(const JsonObject& o);

}  // namespace fling::scene_detail
