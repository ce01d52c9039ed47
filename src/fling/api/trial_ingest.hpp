// SPDX-License-Identifier: MIT
#pragma once
/// From what a lab recorded of a throw to what the corrector needs (`fling ingest`): the motion capture
/// registered to the robot's base and synchronized to its clock (estimator/clock_sync: from the robot's markers,
/// whose robot-frame path the encoders give by forward kinematics), the robot's tracking delay and lag
/// (estimator/tracking_fit: command against encoders), and the task observations measured — the object's state
/// estimated step by step from its markers by the model driven by the encoders (MarkerObserver), observed as the
/// objective observes the model.
#include <string>
#include <vector>

#include "fling/api/corrector_files.hpp"
#include "fling/api/execute_plan.hpp"
#include "fling/estimator/clock_sync.hpp"
#include "fling/estimator/tracking_fit.hpp"
#include "fling/io/encoder_log.hpp"
#include "fling/robot/robot_markers.hpp"

namespace fling {

struct IngestSettings {
  double max_clock_offset = 1.0;  ///< s: the clocks' offset is searched within ±this
  double max_delay = 0.1;         ///< s: the largest tracking delay accepted
  double max_gap = 0.05;          ///< s: markers and encoders are interpolated over gaps at most this long
  double marker_noise = 2e-4;     ///< σ of the markers, m (the observer's weight)
  double prior_energy = 1e-3;     ///< the observer's e, J (MarkerObserver)
  void validate() const;          ///< InputError naming the setting
};

/// One recorded throw, as read from its files.
struct TrialRecordingFiles {
  MotionData mocap;             ///< the object's markers and the robot's (others ignored)
  EncoderLog encoders;          ///< every controlled joint
  CommandedTrajectory command;  ///< as sent (robot clock, t = 0 at the initial configuration)
};
/// DIR/markers.(csv|c3d), DIR/encoders.csv, DIR/command.csv; InputError naming what is missing.
TrialRecordingFiles read_trial_recording(const std::string& dir, const Scene& scene);

struct IngestReport {
  ClockSyncEstimate sync;         ///< the clocks' offset and the registration (with σ)
  TrackingEstimate tracking;      ///< the robot's delay and lag (with σ)
  TrialMeasurement measurement;   ///< the task observations measured (measured.json)
  std::vector<int> markers_seen;  ///< per observation: the object's markers seen at its step
  double marker_rms = 0;          ///< m: the estimated state's markers against the registered ones
  int marker_samples = 0;         ///< registered marker positions used
  /// The object's markers registered to the robot's frame and clock over the throw (0 ≤ t ≤ the scene's end),
  /// in the markers file's order: what `fling identify --data` reads.
  MotionData motion;
  /// The joints as the encoders logged them (gaps interpolated over), from t = 0 at the initial configuration:
  /// what `fling identify --controls` reads.
  CommandedTrajectory executed;
};

/// InputError naming `source` (the trial's folder) and what: markers or joints the recording lacks, the
/// estimators' refusals (data that cannot determine the frame, the clocks or the delay), an encoder log that
/// does not cover the throw, an observation's step without any object marker seen near it.
IngestReport ingest_trial(const Scene& scene, const TrialRecordingFiles& recording, const std::vector<Marker>& object_markers,
                          const std::vector<RobotMarker>& robot_markers, const IngestSettings& settings,
                          const std::string& source);

/// DIR/motion.csv and executed.csv (for `fling identify`), ingest.json (the estimates with their σ, the fits'
/// residuals), then measured.json (what the corrector reads), each atomically. Returns ingest.json's text.
std::string write_ingest_files(const std::string& dir, const Scene& scene, const std::vector<TaskObservation>& observations,
                               const IngestReport& report);

}  // namespace fling
