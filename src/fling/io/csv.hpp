// SPDX-License-Identifier: MIT
#pragma once
/// Comma-separated text for spreadsheets and scripts: simulated states out, joint trajectories in and out.
/// Numbers are written with 17 significant digits, so they read back bit for bit.
#include <string>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

/// Writes `time,x0,y0,z0,x1,…` and one row per state; row k has time (first_index + k)·h.
/// @param states       each 3·#nodes, m, all the same size (e.g. Trajectory::states)
/// @param time_step    h > 0, s
/// @param first_index  index of states[0] in the simulation (0 for x_0)
/// @throws InputError naming the path when it cannot be written, or the state of the wrong size.
void write_states_csv(const std::string& path, const std::vector<VecX>& states, double time_step,
                      int first_index = 0);

/// Joint positions sampled over time, one column per joint (named as in the URDF).
struct JointTrajectory {
  std::vector<std::string> joint_names;  ///< #joints, unique
  std::vector<double> times;             ///< #samples, strictly increasing, s
  MatX positions;                        ///< #samples×#joints, rad (revolute, continuous) or m (prismatic)
  std::string source_file;               ///< file it was read from, for error messages; empty if built in code

  int num_samples() const { return static_cast<int>(times.size()); }
  int num_joints() const { return static_cast<int>(joint_names.size()); }
};

/// Reads a joint trajectory. Format: a header `time,<joint name>,…`, then one row of numbers per sample.
/// Fields are separated by commas, with optional spaces or tabs around them; blank lines and lines whose first
/// non-blank character is `#` are ignored; a UTF-8 byte-order mark and CRLF line ends are accepted.
/// @throws InputError naming the file and, where there is one, the line and column: the file cannot be opened
///         or has no header or no samples; the first column is not `time`; a joint name is empty or repeated;
///         a row has the wrong number of fields; a value is not a finite number; times do not increase strictly.
JointTrajectory read_joint_trajectory_csv(const std::string& path);

/// The same from the file's text (read_joint_trajectory_csv reads a regular file of at most kMaxTextInputBytes);
/// `path` names it in errors.
JointTrajectory read_joint_trajectory_csv_text(std::string text, const std::string& path);

/// Writes `trajectory` in the format read_joint_trajectory_csv reads (which returns it unchanged, apart from
/// source_file).
/// @throws InputError naming the path when it cannot be written, or when the trajectory would not read back:
///         inconsistent sizes, a joint name that is empty, repeated, contains a comma or control character or
///         has blanks at its ends, non-finite values or times that do not increase strictly.
void write_joint_trajectory_csv(const std::string& path, const JointTrajectory& trajectory);

/// Piecewise-linear interpolation of the joint positions at the requested times. A simulation of n steps with
/// time step h needs the controls at t_1 … t_n = h … n·h (Trajectory: anchors[i] act at t_{i+1}), so a trajectory
/// may start at t = 0 (with the initial configuration) or at t = h. Times within 1e-9·max(1, |t|) s of the range
/// count as inside (so that k·h rounding is no error).
/// @param at_times  any order, s
/// @return #at_times×#joints, rows in the order of at_times
/// @throws InputError naming the trajectory's source file and the first requested time outside
///         [times.front(), times.back()], or the inconsistency of a trajectory built in code.
MatX sample_joint_trajectory(const JointTrajectory& trajectory, const std::vector<double>& at_times);

}  // namespace fling
