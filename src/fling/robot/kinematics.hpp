// SPDX-License-Identifier: MIT
#pragma once
/// Forward kinematics and the exact first and second derivatives of K(l, u), the world position of a point l
/// fixed in a link (paper Eq. 3), with respect to the controlled joint values u. Free functions on
/// (model, data), Pinocchio style: call forward_kinematics once per configuration, then any number of the
/// point queries. All derivatives are analytic; only the returning overloads allocate (their result).
#include <array>

#include "fling/robot/robot_model.hpp"

namespace fling {

using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// Fills data (link frames, world joint axes and origins, joint positions) for the controlled joint values u.
/// @param u n_c, in the order of model.controlled (rad or m). Throws InputError naming the model's file if
///          u.size() != n_c.
void forward_kinematics(const RobotModel& model, const Eigen::Ref<const VecX>& u, RobotData& data);

/// World ← link transform. Requires forward_kinematics.
inline const Eigen::Isometry3d& link_frame(const RobotData& data, int link) { return data.link_frames[link]; }

/// K(l, u): world position (m) of the point l (m, link coordinates) of `link`. Requires forward_kinematics.
Vec3 point_position(const RobotModel& model, const RobotData& data, int link, const Vec3& l);

/// ∂K/∂u, 3×n_c. Column c is nonzero only if controlled joint c (or a joint that mimics it) lies between the
/// root and `link`: a × (p − o) for a revolute or continuous joint with world axis a through o, a for a
/// prismatic joint (times the mimic multiplier). Requires forward_kinematics.
void point_jacobian(const RobotModel& model, const RobotData& data, int link, const Vec3& l, Eigen::Ref<Mat3X> J);
Mat3X point_jacobian(const RobotModel& model, const RobotData& data, int link, const Vec3& l);

/// Σ_k w_k ∂²K_k/∂u_i∂u_j, n_c×n_c, symmetric: the Hessian of w·K(l, u). For joints i upstream of (or equal
/// to) j on the path to `link`, ∂²K/∂q_i∂q_j = a_i × J_j if i is revolute/continuous (J_j = joint j's column)
/// and 0 if i is prismatic. Requires forward_kinematics.
/// @param w 3 (any unit; the result has the unit of w·K per unit of u²)
void point_hessian_contract(const RobotModel& model, const RobotData& data, int link, const Vec3& l, const Vec3& w,
                            Eigen::Ref<MatX> H);
MatX point_hessian_contract(const RobotModel& model, const RobotData& data, int link, const Vec3& l, const Vec3& w);

/// The full second derivative: H[k](i, j) = ∂²K_k/∂u_i∂u_j, three n_c×n_c matrices (for tests and tools;
/// optimisers should use point_hessian_contract). Requires forward_kinematics.
std::array<MatX, 3> point_hessian(const RobotModel& model, const RobotData& data, int link, const Vec3& l);

}  // namespace fling
