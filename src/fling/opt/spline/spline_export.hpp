// SPDX-License-Identifier: MIT
#pragma once
/// The plan at a robot controller's rate: positions, velocities and accelerations evaluated exactly from the
/// spline (no differences of samples), and a report of each joint against the URDF's limits.
#include <string>
#include <vector>

#include "fling/opt/spline/control_spline.hpp"
#include "fling/robot/robot_model.hpp"

namespace fling {

struct SampledJointTrajectory {
  std::vector<double> times;  ///< s, 0 = t_0 < t_1 < …, the last one T
  MatX positions;             ///< #times × n_c, rad or m
  MatX velocities;            ///< rad/s or m/s
  MatX accelerations;         ///< rad/s² or m/s²
};

/// The default export rate: 10 samples per knot interval (the knots are among the samples), Hz.
double default_export_rate(const ControlSpline& spline);

/// Samples at t = k/rate for k = 0, 1, … up to T, and T itself when it is not on that grid.
/// @param rate Hz, > 0 (asserted; the CLI and the scene validate it with InputError)
SampledJointTrajectory sample_joint_trajectory(const ControlSpline& spline, const MatX& K, double rate);

/// One joint of a sampled trajectory against its URDF limits.
struct SplineJointReport {
  std::string joint;
  double lower = 0, upper = 0;            ///< position bounds (±inf for continuous joints)
  double min_position = 0, max_position = 0;
  double position_margin = 0;             ///< min over samples of the distance to the nearer bound (< 0: beyond)
  double velocity_limit = 0;              ///< +inf when none
  double peak_velocity = 0;               ///< max |u̇|
  double peak_velocity_time = 0;          ///< s
  double peak_acceleration = 0;           ///< max |ü|
  double peak_acceleration_time = 0;      ///< s
  bool within_position_limits = true;
  bool within_velocity_limit = true;
};

/// Per controlled joint, in the order of u. @param names n_c joint names
std::vector<SplineJointReport> spline_joint_report(const SampledJointTrajectory& samples, const ControlLimits& limits,
                                                 const std::vector<std::string>& names);

}  // namespace fling
