// SPDX-License-Identifier: MIT
#pragma once
/// The rigid transform from the motion-capture frame to the robot's base frame, estimated from point pairs seen in
/// both (markers whose robot-frame positions follow from the encoders), with its uncertainty.
#include <Eigen/Core>
#include <string>

#include "fling/core/types.hpp"

namespace fling {

/// p_robot = rotation · p_mocap + translation.
struct RigidTransform {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return rotation * p + translation; }
};

struct RegistrationEstimate {
  RigidTransform mocap_to_robot;
  Vec3 rotation_sigma = Vec3::Zero();     ///< 1σ, rad, of a small rotation vector δθ in the robot frame (R = exp(δθ) R̂)
  Vec3 translation_sigma = Vec3::Zero();  ///< 1σ, m
  double rms_residual = 0;                ///< sqrt(mean ‖R m + t − p‖²), m
  int num_pairs = 0;
  /// Gauss–Newton covariance of (δθ, δt), rad and m, scaled by the residual variance.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/// robot.col(i) ≈ R mocap.col(i) + t, least squares (Kabsch, Umeyama without scale) over the columns where neither has a NaN;
/// σ from the Gauss–Newton covariance scaled by the residual variance SSE / (3n − 6).
/// Throws InputError naming `source` when fewer than 3 pairs are usable, or when the mocap points are (nearly)
/// coincident or collinear: their spread across the weakest direction is not above 3× the residual noise (or 1e-5 of
/// their largest spread), so the rotation about that line is undetermined.
/// @param mocap  3 × #pairs, m, mocap frame
/// @param robot  3 × #pairs, m, robot frame
RegistrationEstimate register_points(const Eigen::Matrix3Xd& mocap, const Eigen::Matrix3Xd& robot,
                                     const std::string& source);

/// The least-squares rigid transform over all columns (no NaN, ≥ 3 of them), without any check: for callers that
/// search over many candidate pairings (clock_sync) and check the winner with register_points.
RigidTransform fit_rigid_transform(const Eigen::Matrix3Xd& mocap, const Eigen::Matrix3Xd& robot);

/// ∂r/∂(δθ, δt) of the residual r = exp(δθ) R p + t + δt − p_robot at δθ = δt = 0: [−[R p]×, I] (3 × 6).
Eigen::Matrix<double, 3, 6> registration_residual_jacobian(const RigidTransform& transform, const Vec3& p_mocap);

}  // namespace fling
