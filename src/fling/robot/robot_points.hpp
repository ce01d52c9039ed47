// SPDX-License-Identifier: MIT
#pragma once
/// Points fixed in robot links: the anchors a(u) = (K(l_1, u), …, K(l_m, u)) of the paper's Eq. 3 that a
/// robot carries, with their exact first and second derivatives with respect to the controls u.
/// RobotPoints is the model (the robot and the list of (link, l), fixed after set-up); RobotPointsData holds
/// everything an evaluation writes, allocated once, so the hot path does not allocate. Usage per u:
///   robot_points_forward(points, u, data);   // forward kinematics and a(u)
///   robot_points_jacobian(points, data);     // da/du
///   robot_points_hessian_contract(points, data, lambda, H);  // Σ_k λ_k ∂²a_k/∂u²
#include <array>
#include <memory>
#include <vector>

#include "fling/robot/kinematics.hpp"

namespace fling {

/// A point fixed in a link: K(local, u) is its world position.
struct RobotPoint {
  int link = -1;            ///< index into RobotModel::links
  Vec3 local = Vec3::Zero();  ///< l, link coordinates (m)
};

/// The model: a robot and the points it carries, in the order of the stacked anchors a.
class RobotPoints {
 public:
  /// Throws InputError naming the robot's file if `robot` is null or a point's link index is out of range.
  RobotPoints(std::shared_ptr<const RobotModel> robot, std::vector<RobotPoint> points);

  const RobotModel& robot() const { return *robot_; }
  const std::shared_ptr<const RobotModel>& robot_ptr() const { return robot_; }
  const std::vector<RobotPoint>& points() const { return points_; }
  int num_points() const { return static_cast<int>(points_.size()); }
  /// The length of a: 3·num_points().
  int num_coordinates() const { return 3 * num_points(); }
  /// n_c, the length of u.
  int num_controls() const { return robot_->num_controlled(); }

 private:
  std::shared_ptr<const RobotModel> robot_;
  std::vector<RobotPoint> points_;
};

/// What an evaluation writes. Construct once per RobotPoints; every function below reuses its buffers.
struct RobotPointsData {
  explicit RobotPointsData(const RobotPoints& points);

  RobotData robot;  ///< forward kinematics at the last u
  VecX a;           ///< stacked positions, 3·#points (m); written by robot_points_forward
  MatX da_du;       ///< ∂a/∂u, 3·#points × n_c (m per rad or m/m); written by robot_points_jacobian
  MatX hessian_scratch;  ///< n_c × n_c, one point's contraction
};

/// Points of `link` that coincide with `world_points` (m) at the configuration of `data` (the initial pose
/// u0; requires forward_kinematics there): l = T_link(u0)⁻¹ · p. This is how a gripped node is coupled to
/// the gripper point that touches it at the start. Throws InputError if `link` is out of range.
std::vector<RobotPoint> attach_points(const RobotModel& model, const RobotData& data, int link,
                                      const std::vector<Vec3>& world_points);

/// Runs forward kinematics at u and writes data.robot and data.a = a(u).
/// @param u n_c (rad or m); throws InputError naming the robot's file if its size is not n_c.
void robot_points_forward(const RobotPoints& points, const Eigen::Ref<const VecX>& u, RobotPointsData& data);

/// data.da_du = ∂a/∂u: rows 3k…3k+2 are point k's point_jacobian. Requires robot_points_forward.
void robot_points_jacobian(const RobotPoints& points, RobotPointsData& data);

/// H = Σ_k λ_k ∂²a_k/∂u², n_c × n_c, symmetric: the Hessian of λᵀa(u). Requires robot_points_forward.
/// @param lambda 3·#points (any unit; H has the unit of λ·m per unit of u²)
/// @param H n_c × n_c, overwritten
void robot_points_hessian_contract(const RobotPoints& points, RobotPointsData& data,
                                   const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> H);

/// The full second derivative of point k: H[d](i, j) = ∂²a_{3k+d}/∂u_i∂u_j (for tests and tools;
/// optimisers should use robot_points_hessian_contract). Allocates. Requires robot_points_forward.
std::array<MatX, 3> robot_point_hessian(const RobotPoints& points, const RobotPointsData& data, int k);

}  // namespace fling
