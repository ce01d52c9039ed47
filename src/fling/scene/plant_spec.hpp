// SPDX-License-Identifier: MIT
#pragma once
/// A plant: "reality" for `fling execute` / `fling correct` — the scene with changed physics (SceneOverrides),
/// the robot's joint tracking (a delay and a first-order lag per joint), noise on what is measured, and the
/// finer time step it is simulated at. Read from its own JSON file (docs/robustness.md lists the fields).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fling/core/types.hpp"
#include "fling/mesh/node_set.hpp"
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

/// A push from outside (issue 21's disturbance): an impulse J on the selected nodes at time t, shared in
/// proportion to their masses, so that each gains the velocity J / Σm at once.
struct ImpulseSpec {
  NodeSelector nodes;
  double time = 0;         ///< s, > 0, on the plant's step grid
  Vec3 impulse = Vec3::Zero();  ///< N·s
  std::string where;       ///< JSON pointer, for errors
};

/// What a lab hands over of a throw, for `fling execute --record` (the recorder that tests the real-robot chain
/// from files alone): motion capture in its own frame, clock and rate, with noise and dropouts; the joint
/// encoders' log at their own rate.
struct MocapRecordingSpec {
  double rate = 120;                 ///< Hz
  Vec3 rotation = Vec3::Zero();      ///< p_robot = R p_mocap + t with R = exp([rotation]×) (rad)
  Vec3 translation = Vec3::Zero();   ///< t, m
  double clock_offset = 0;           ///< s: robot time = mocap time + offset
  double noise = 0;                  ///< standard deviation per coordinate, m
  double dropout = 0;                ///< the fraction of each marker's samples lost, in gaps, [0, 0.5)
  double gap = 0.03;                 ///< the mean length of a gap, s
};
struct EncoderRecordingSpec {
  double rate = 250;    ///< Hz
  double noise = 0;     ///< standard deviation, rad (or m)
  double dropout = 0;   ///< the fraction of samples lost (single samples), [0, 0.5)
};
struct RecordingSpec {
  MocapRecordingSpec mocap;
  EncoderRecordingSpec encoders;
  double before = 0.2;  ///< both record from this long before the command starts, s
};

struct PlantSpec {
  std::string file;  ///< for errors
  std::string name;
  SceneOverrides overrides;
  TrackingSpec tracking;
  MeasurementNoiseSpec noise;
  int refine = 4;  ///< the plant runs at h/refine (≥ 1)
  std::vector<ImpulseSpec> disturbances;
  std::optional<RecordingSpec> recording;  ///< how a throw on it is recorded (`fling execute --record`)
};

/// Reads a plant file; errors name the file, the field and the value (unknown fields included).
PlantSpec read_plant(const std::string& path);
/// The same from JSON text; `name` stands for the file in errors.
PlantSpec read_plant_text(const std::string& text, const std::string& name);

}  // namespace fling
