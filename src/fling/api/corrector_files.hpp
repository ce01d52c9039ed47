// SPDX-License-Identifier: MIT
#pragma once
/// The files of trial-to-trial correction on a robot (`fling correct --state DIR --measured TRIAL`):
/// - DIR/state.json: the corrector's whole memory between throws (CorrectorState and its settings), rewritten
///   atomically after every trial, so a throw recorded twice or a crash between throws cannot leave it half done;
/// - DIR/trial_<k>/controls.csv and joint_trajectory.json: the plan of trial k (what the robot runs next);
/// - TRIAL/measured.json: what was measured of a throw, one value per task observation (by name), or that the
///   throw failed; `fling execute` writes it, and so does `fling ingest` from a lab's recordings.
#include <optional>
#include <string>
#include <vector>

#include "fling/controller/trial_corrector.hpp"
#include "fling/io/csv.hpp"

namespace fling {

/// Settings and state as kept in DIR/state.json.
struct StoredCorrection {
  CorrectSettings settings;
  CorrectorState state;
  /// Per trial recorded from a file: a digest of its measured.json (FNV-1a, 64 bits, hex), so the same throw
  /// given twice is refused instead of counting as the next one; "" for a trial recorded otherwise.
  std::vector<std::string> measurements;
};

/// A per-step plan as the joint trajectory files hold it: the initial configuration at t = 0, then u_i at t_{i+1}.
JointTrajectory plan_joint_trajectory(const Scene& scene, const MatX& U);

/// Whether DIR holds a corrector state.
bool has_corrector_state(const std::string& dir);
/// Writes DIR/state.json (after the plan of the next trial, if any, as DIR/trial_<k>/).
void write_corrector_state(const std::string& dir, const Scene& scene, const StoredCorrection& correction);
/// InputError naming DIR/state.json and the field: not a state, a state of another scene (name, steps or
/// controlled joints differ), malformed fields.
StoredCorrection read_corrector_state(const std::string& dir, const Scene& scene);

/// One call of a robot's correction kept in `dir` (`fling correct --state DIR`): with no state there yet, it
/// starts from `plan` with `settings` (InputError naming DIR when no plan is given); else it continues the state
/// (InputError for a new plan, or for `changed_settings`: the names of settings given again, which the state keeps
/// from its start). With `measured` (a trial folder or its measured.json) it records that throw (InputError when
/// the correction is finished, or when that file's content was recorded before). The state is written back; it is returned.
StoredCorrection advance_correction(const Scene& scene, const std::string& dir, const std::optional<MatX>& plan,
                                    const CorrectSettings& settings, const std::vector<std::string>& changed_settings,
                                    const std::string& measured);

/// What was measured of one throw: per observation its value, or nothing when the throw failed.
struct TrialMeasurement {
  bool ok = true;
  std::string failure;        ///< why the throw failed (ok false)
  std::vector<VecX> values;   ///< per observation, in task_observations' order (ok true)
};
void write_measurement_json(const std::string& path, const Scene& scene, const std::vector<TaskObservation>& observations,
                            const TrialMeasurement& measurement);
/// Reads a measured.json for `observations`; InputError naming the file and field for a missing or extra
/// observation, one of another kind or size, a value that is not a finite number, another scene's file.
TrialMeasurement read_measurement_json(const std::string& path, const Scene& scene,
                                       const std::vector<TaskObservation>& observations);
/// TRIAL/measured.json of a trial folder (or the file itself when given one).
std::string measurement_path(const std::string& trial);

}  // namespace fling
