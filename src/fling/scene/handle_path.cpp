// SPDX-License-Identifier: MIT
#include "fling/scene/handle_path.hpp"

namespace fling {

Mat3 rotation_from_rpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d handle_pose(const HandleSpec& handle, double t) {
  const auto& k = handle.keyframes;
  size_t i = 0;
  while (i + 1 < k.size() && k[i + 1].time <= t) ++i;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (i + 1 == k.size() || t <= k[i].time) {
    pose.linear() = rotation_from_rpy(k[i].rotation_rpy);
    pose.translation() = k[i].position;
    return pose;
  }
  double s = (t - k[i].time) / (k[i + 1].time - k[i].time);
  if (handle.smooth) s = s * s * (3.0 - 2.0 * s);
  const Eigen::Quaterniond q0(rotation_from_rpy(k[i].rotation_rpy)), q1(rotation_from_rpy(k[i + 1].rotation_rpy));
  pose.linear() = q0.slerp(s, q1).toRotationMatrix();
  pose.translation() = (1.0 - s) * k[i].position + s * k[i + 1].position;
  return pose;
}

}  // namespace fling
