// SPDX-License-Identifier: MIT
#pragma once
/// A recorder for tests of the real-robot chain (`fling execute --record`): what a lab would hand over of a
/// throw on the plant — motion capture of the object's and the robot's markers in the mocap system's frame, on
/// its clock and at its rate, with noise and dropouts; the joint encoders' log at their rate; the command as
/// sent — and, apart, the truth the chain must recover from those files (frame, clock offset, tracking).
#include <string>
#include <vector>

#include "fling/api/execute_plan.hpp"
#include "fling/io/encoder_log.hpp"
#include "fling/robot/robot_markers.hpp"

namespace fling {

struct RecordingTruth {
  Mat3 rotation = Mat3::Identity();  ///< p_robot = R p_mocap + t
  Vec3 translation = Vec3::Zero();
  double clock_offset = 0;           ///< s: robot time = mocap time + offset
  VecX delay, lag;                   ///< per controlled joint, s
};

struct TrialRecording {
  MotionData mocap;             ///< the object's markers, then the robot's; mocap frame and clock
  EncoderLog encoders;          ///< the controlled joints; robot clock
  CommandedTrajectory command;  ///< as sent to the robot (robot clock, from t = 0 at the initial configuration)
  RecordingTruth truth;
};

/// The recording of an execution whose command was `sent` (execute_plan's, after its lead). InputError for a
/// plant without a "recording" section or a run that failed.
TrialRecording record_execution(const PlanExecution& execution, const Scene& scene, const CommandedTrajectory& sent,
                                const std::vector<Marker>& object_markers, const std::vector<RobotMarker>& robot_markers,
                                int trial);

/// DIR/markers.csv (motion capture), encoders.csv, command.csv (the joint trajectory sent), truth.json.
void write_trial_recording(const std::string& dir, const Scene& scene, const TrialRecording& recording);

}  // namespace fling
