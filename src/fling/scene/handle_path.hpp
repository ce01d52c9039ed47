// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Geometry>

#include "fling/scene/scene_spec.hpp"

namespace fling {

/// The pose of a prescribed handle at time t: keyframes interpolated (position linearly or eased with
/// s² (3 − 2s), rotation by slerp), the last pose held afterwards.
Eigen::Isometry3d handle_pose(const HandleSpec& handle, double t);

/// R = Rz(yaw)·Ry(pitch)·Rx(roll), the URDF convention.
Mat3 rotation_from_rpy(const Vec3& rpy);

}  // namespace fling
