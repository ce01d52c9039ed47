// SPDX-License-Identifier: MIT
#pragma once
/// The poses of a robot's links over time as comma-separated text, for plotting and for checking a motion
/// outside fling.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace fling {

/// Writes the header `time,link,px,py,pz,qw,qx,qy,qz` and one row per link per frame (frames in time order,
/// links in the order of link_names); frame k is at time k·h. p is the link origin in world coordinates (m);
/// q the unit quaternion of the world ← link rotation, with qw ≥ 0. 17 significant digits.
/// @param link_names       #links; no commas, control characters or blanks at the ends (e.g. RobotModel::links)
/// @param frames_per_step  per frame, per link: world ← link transform, m (e.g. RobotData::link_frames)
/// @param time_step        h > 0, s
/// @throws InputError naming the path when it cannot be written, a bad link name, or the frame whose link count
///         differs from link_names.
void write_link_frames_csv(const std::string& path, const std::vector<std::string>& link_names,
                           const std::vector<std::vector<Eigen::Isometry3d>>& frames_per_step, double time_step);

}  // namespace fling
