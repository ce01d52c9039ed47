// SPDX-License-Identifier: MIT
#pragma once
/// A plant: "reality" for `fling execute` / `fling correct` — the scene with changed physics (SceneOverrides),
/// the robot's joint tracking (a delay and a first-order lag per joint), noise on what is measured, and the
/// finer time step it is simulated at. Read from its own JSON file (docs/robustness.md lists the fields).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fling/scene/scene_overrides.hpp"

namespace fling {

/// Joint tracking: the joint follows the commanded trajectory delayed by `delay` through a first-order lag
/// T q̇ = q_cmd(t − delay) − q. One value for every joint, or one per controlled joint (in the scene's order).
struct TrackingSpec {
  std::vector<double> delay;  ///< s, each > 0; empty: none
  std::vector<double> lag;    ///< T, s, each > 0; empty: none
};

struct MeasurementNoiseSpec {
  double position = 0;    ///< standard deviation of each measured marker coordinate, m (≥ 0)
  std::uint64_t seed = 1;  ///< trial k draws from seed + k
};

struct PlantSpec {
  std::string file;  ///< for errors
  std::string name;
  SceneOverrides overrides;
  TrackingSpec tracking;
  MeasurementNoiseSpec noise;
  int refine = 4;  ///< the plant runs at h/refine (≥ 1)
};

/// Reads a plant file; errors name the file, the field and the value (unknown fields included).
PlantSpec read_plant(const std::string& path);
/// The same from JSON text; `name` stands for the file in errors.
PlantSpec read_plant_text(const std::string& text, const std::string& name);

}  // namespace fling
