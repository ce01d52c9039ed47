// SPDX-License-Identifier: MIT
#pragma once
/// Task metrics as summary.json writes them, for every JSON report of api/ (internal: nlohmann's json is not
/// part of fling's public interface).
#include <nlohmann/json.hpp>
#include <vector>

#include "fling/scene/scene_problem.hpp"

namespace fling::api_detail {

inline nlohmann::json metrics_json(const std::vector<TaskMetric>& metrics) {
  nlohmann::json out = nlohmann::json::array();
  for (const TaskMetric& m : metrics) {
    nlohmann::json j = {{"name", m.name}, {"kind", m.kind}, {"step", m.step}, {"time", m.time}};
    if (m.kind == "target") j["distance"] = m.distance;
    if (m.kind == "placement") j["mean_distance"] = m.distance, j["max_distance"] = m.max_distance;
    if (m.kind == "velocity") j["speed"] = m.speed, j["speed_along"] = m.speed_along;
    out.push_back(j);
  }
  return out;
}

}  // namespace fling::api_detail
