// SPDX-License-Identifier: MIT
#pragma once
/// Shared by the estimator tests: seeded random rigid transforms and the error of an estimated rotation.
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "fling/estimator/rigid_registration.hpp"

namespace fling::testing {

inline double uniform_in(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline Vec3 gaussian3(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Vec3(n(rng), n(rng), n(rng));
}
inline Vec3 unit3(std::mt19937& rng) {
  Vec3 v = gaussian3(rng, 1.0);
  return v / v.norm();
}
/// A rotation by `angle` (rad) about a random axis.
inline Mat3 rotation_by(std::mt19937& rng, double angle) { return Eigen::AngleAxisd(angle, unit3(rng)).toRotationMatrix(); }

/// δθ with estimate = exp(δθ) truth: the error as a small rotation vector in the robot frame, rad.
inline Vec3 rotation_error(const Mat3& estimate, const Mat3& truth) {
  const Eigen::AngleAxisd e(estimate * truth.transpose());
  return e.angle() * e.axis();
}

/// A mocap-to-robot transform: any rotation (case k of 4 is within 1e-3 rad of 180°), translation of metres.
inline RigidTransform random_transform(std::mt19937& rng, int k) {
  RigidTransform X;
  X.rotation = rotation_by(rng, k % 4 == 3 ? M_PI - uniform_in(rng, 0, 1e-3) : uniform_in(rng, 0, M_PI));
  X.translation = Vec3(uniform_in(rng, -3, 3), uniform_in(rng, -3, 3), uniform_in(rng, -1, 1));
  return X;
}

}  // namespace fling::testing
