// SPDX-License-Identifier: MIT
#pragma once
/// What a robot's joint encoders logged during a throw: `time,<joint>,…` (io/time_series_csv.hpp) on the robot's
/// clock, at the logger's own rate (250 Hz for YuMi's external control, 1 kHz for a Franka), with empty cells where
/// a sample was dropped.
#include <string>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

struct EncoderLog {
  std::string file;                      ///< where it was read from (for errors)
  std::vector<std::string> joint_names;  ///< in column order, unique
  VecX times;                            ///< strictly increasing, s (robot clock)
  MatX positions;                        ///< #times × #joints, rad or m; NaN where a sample is missing
};

/// InputError naming the file and the line or column (as read_time_series_csv), a repeated or empty joint name.
EncoderLog read_encoder_log(const std::string& path);
std::string format_encoder_log(const EncoderLog& log);

/// The log's columns in the order of `joints` (InputError naming the file for a joint it lacks): #times × #joints.
MatX encoder_positions(const EncoderLog& log, const std::vector<std::string>& joints);


}  // namespace fling
