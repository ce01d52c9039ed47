// SPDX-License-Identifier: MIT
#pragma once
/// The offset between the mocap clock and the robot's clock, estimated jointly with the mocap-to-robot registration
/// from points whose robot-frame path is known (markers on the gripper, the object's held end): at the right offset
/// one rigid transform maps the recorded markers onto the forward kinematics of the encoders.
#include <functional>
#include <string>

#include "fling/core/types.hpp"
#include "fling/estimator/rigid_registration.hpp"

namespace fling {

struct ClockSyncEstimate {
  RegistrationEstimate registration;  ///< at the offset; σ and covariance from the joint (offset, δθ, δt) fit
  double offset = 0;                  ///< s: robot_time = mocap_time + offset
  double offset_sigma = 0;            ///< 1σ, s
  int num_samples = 0;                ///< mocap samples with at least one point paired at the offset
  double scan_step = 0;               ///< s, spacing of the coarse scan
};

/// Minimizes over the offset δ ∈ [−max_offset, max_offset] the mean squared registration residual of the pairs
/// (mocap(i, point j), reference(mocap_times[i] + δ) column j): a coarse scan (step ≤ 5 ms, 41–2001 offsets) and a
/// golden section within one step of the best, both on at most ~300 evenly spread samples, then Gauss–Newton in
/// (δ, δθ, δt) on all of them. σ from that Gauss–Newton covariance with the residual variance (∂reference/∂t by
/// central differences of 0.1 ms).
/// @param mocap_times  #samples, mocap clock, s, strictly increasing (any rate)
/// @param mocap        #samples × 3·#points, m, mocap frame (x, y, z of point j in columns 3j…3j+2; NaN: missing)
/// @param reference    robot time (s) → 3 × #points, m, robot frame (NaN columns where unknown, e.g. outside the log)
/// The reference is called about 300 × (#scan offsets + 15) + 15 × #samples times (#scan offsets = 2·max_offset /
/// 5 ms + 1): make it cheap (O(log n) in the encoder log).
/// Throws InputError naming `source`, checked in this order: fewer than 20 mocap samples meet a known reference at
/// every offset (too little overlap between the clocks); the points never move (rms motion not above 3√3× the noise,
/// from the fit and from the mocap's second differences: the offset is undetermined); the best offset is at the edge
/// of the search range (the true offset lies beyond it); the registration is degenerate (register_points: too few,
/// coincident or collinear points); σ of the offset exceeds the scan step.
ClockSyncEstimate synchronize_clocks(const VecX& mocap_times, const MatX& mocap,
                                     const std::function<Eigen::Matrix3Xd(double)>& reference, double max_offset,
                                     const std::string& source);

}  // namespace fling
