// SPDX-License-Identifier: MIT
#pragma once
/// ParaView output of a robot's motion as a stick figure: one VTK XML PolyData file (.vtp, ASCII, 17 significant
/// digits) per frame, with the link origins as points (and vertices), a line from each link's parent to it, and
/// the link frame axes as point vectors; plus a .pvd collection with the frame times.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "fling/robot/robot_model.hpp"

namespace fling {

/// Per link, the index of its parent link (−1 for the root), from the model's joints.
std::vector<int> parent_links(const RobotModel& model);

/// Writes one frame as a .vtp file. Point data "x_axis", "y_axis", "z_axis": the columns of each link's rotation
/// (unit vectors, world coordinates), for ParaView's Glyph filter.
/// @param path            file to write (its directory is created if missing)
/// @param link_frames     per link: world ← link transform, m
/// @param parent_of_link  per link: parent link index, or −1 (no line)
/// @param time            s (field data "TimeValue")
/// @throws InputError naming the path when it cannot be written or a parent index is invalid.
void write_vtp_robot_frame(const std::string& path, const std::vector<Eigen::Isometry3d>& link_frames,
                           const std::vector<int>& parent_of_link, double time);

/// Writes `dir/<name>_0000.vtp` … (frame k at time k·h) and `dir/<name>.pvd`. Creates `dir` if missing.
/// @param link_frames_per_frame  per frame, per link: world ← link transform, m (e.g. RobotData::link_frames
///                               after forward_kinematics at each step's controls); every frame has as many
///                               links as parent_of_link
/// @param parent_of_link         per link: parent link index or −1 (see parent_links)
/// @param time_step              h > 0, s
/// @param stride                 write every stride-th frame (and the last), ≥ 1; file k stays frame k
/// @return path of the .pvd file
/// @throws InputError naming the directory or file that cannot be written, or the frame with a wrong link count.
std::string write_robot_series(const std::string& dir, const std::string& name,
                               const std::vector<std::vector<Eigen::Isometry3d>>& link_frames_per_frame,
                               const std::vector<int>& parent_of_link, double time_step, int stride = 1);

}  // namespace fling
