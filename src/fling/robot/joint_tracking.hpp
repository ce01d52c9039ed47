// SPDX-License-Identifier: MIT
#pragma once
/// How a robot's joints follow a commanded trajectory (a plant's tracking, execute_plan): each joint j sees the
/// command delayed by d_j and follows it through a first-order lag T_j q̇_j = q_cmd,j(t − d_j) − q_j. The command
/// is piecewise linear between its samples (u before t = 0 before the first one, held after the last one).
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

struct JointTracking {
  VecX delay;  ///< per joint, s, ≥ 0 (0: none)
  VecX lag;    ///< per joint, T, s, ≥ 0 (0: the joint is at the delayed command)
};

/// The joint values at `at_times` (ascending, ≥ 0, s).
/// @param times      the command's sample times, ascending, s (a sample at t = 0 must be `initial`)
/// @param positions  #times × #joints, rad or m
/// @param initial    the configuration before t = 0 (#joints); the joints start at rest there
/// @param max_substep  the lag is integrated exactly for a command linear over substeps of at most this, s
/// @return #at_times × #joints
MatX track_joint_trajectory(const std::vector<double>& times, const MatX& positions, const VecX& initial,
                            const JointTracking& tracking, const std::vector<double>& at_times,
                            double max_substep = 1e-3);

}  // namespace fling
