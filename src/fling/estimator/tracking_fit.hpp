// SPDX-License-Identifier: MIT
#pragma once
/// The robot's tracking delay d and first-order lag T (robot/joint_tracking: T q̇ = q_cmd(t − d) − q), one pair common
/// to all joints, fitted to what was commanded and what the encoders logged (both in the robot's clock).
#include <string>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

struct TrackingEstimate {
  double delay = 0, delay_sigma = 0;  ///< d, s
  double lag = 0, lag_sigma = 0;      ///< T ≥ 0, s (at T ≈ 0 σ is the 1σ upper bound: see fit_tracking)
  double rms_residual = 0;            ///< rad (or m for prismatic joints)
  int num_samples = 0;                ///< encoder values used (one per joint and sample without NaN)
  /// Levenberg–Marquardt's status: "converged", or "no_progress" when no trial lowered the cost further (at a minimum
  /// the FD Jacobian does not resolve to LM's gradient tolerance; the estimate is the best point either way).
  std::string solver_status;
};

/// min over d ≥ 0, T ≥ 0 of Σ ‖q_enc(t) − track(q_cmd; d, T)(t)‖² over the encoder values (NaN: dropped), with
/// track_joint_trajectory as the forward model (before t = 0 the joints rest at `initial`).
///
/// Why not (d, T) directly: the lag's kernel has mean T and variance T², so q ≈ q_cmd(t − D) + ½ T² q̈_cmd(t − D) with
/// D = d + T. To first order only D shows, and ∂q/∂T → ∂q/∂d as T → 0: the (d, T) Jacobian is singular at the
/// common T = 0. Levenberg–Marquardt (ident/) runs in (D, v = T²), v ≥ 0, where it is regular (FD Jacobian, one-sided
/// at v = 0; below a quarter of the command's or encoder's sample spacing a lag only rounds the command's kinks, so
/// ∂r/∂v there is a secant up to that T), from the best pure delay of a scan; a best point with d < 0 is refitted on
/// d = 0. σ: Gauss–Newton covariance in (D, v) with the residual variance,
/// mapped to T by σ_T = √(T̂² + σ_v) − T̂ (the delta method for T̂² ≫ σ_v, √σ_v, a bound, at T̂ = 0) and to d = D − T
/// with the same slope.
/// @param command_times      ascending, s, first = 0 (command_positions.row(0) is the command there)
/// @param command_positions  #command_times × #joints, rad or m (linear between samples, held after the last)
/// @param initial            #joints, the configuration at rest before t = 0
/// @param encoder_times      ascending, s, robot clock (any rate)
/// @param encoder_positions  #encoder_times × #joints (NaN: a dropped value)
/// @param max_delay          s, > 0: the largest delay accepted (the scan of d + T runs to twice it)
/// Throws InputError naming `source`: inconsistent sizes or unordered times; a command that never moves; fewer than
/// 10 encoder values; d and T not separable (|corr(D, T²)| > 0.999, or σ_d or σ_T above max_delay: e.g. a log that
/// only sees the middle of a ramp, where a delay and a lag look the same); a best d at max_delay.
TrackingEstimate fit_tracking(const std::vector<double>& command_times, const MatX& command_positions,
                              const VecX& initial, const VecX& encoder_times, const MatX& encoder_positions,
                              double max_delay, const std::string& source);

}  // namespace fling
