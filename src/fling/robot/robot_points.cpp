// SPDX-License-Identifier: MIT
#include "fling/robot/robot_points.hpp"

#include <cassert>

#include "fling/core/error.hpp"

namespace fling {
namespace {

void check_link(const RobotModel& model, int link, const std::string& field) {
  FLING_CHECK(link >= 0 && link < static_cast<int>(model.links.size()), model.source_file, field,
              std::to_string(link), "no such link (the robot has ", model.links.size(), ")");
}

}  // namespace

RobotPoints::RobotPoints(std::shared_ptr<const RobotModel> robot, std::vector<RobotPoint> points)
    : robot_(std::move(robot)), points_(std::move(points)) {
  FLING_CHECK(robot_ != nullptr, "", "robot", "null", "robot points need a robot model");
  for (size_t k = 0; k < points_.size(); ++k)
    check_link(*robot_, points_[k].link, detail::concat("points[", k, "].link"));
}

RobotPointsData::RobotPointsData(const RobotPoints& points)
    : robot(points.robot()),
      a(VecX::Zero(points.num_coordinates())),
      da_du(MatX::Zero(points.num_coordinates(), points.num_controls())),
      hessian_scratch(MatX::Zero(points.num_controls(), points.num_controls())) {}

std::vector<RobotPoint> attach_points(const RobotModel& model, const RobotData& data, int link,
                                      const std::vector<Vec3>& world_points) {
  check_link(model, link, "link");
  const Eigen::Isometry3d world_to_link = link_frame(data, link).inverse(Eigen::Isometry);
  std::vector<RobotPoint> points;
  points.reserve(world_points.size());
  for (const Vec3& p : world_points) points.push_back({link, world_to_link * p});
  return points;
}

void robot_points_forward(const RobotPoints& points, const Eigen::Ref<const VecX>& u, RobotPointsData& data) {
  assert(data.a.size() == points.num_coordinates());
  forward_kinematics(points.robot(), u, data.robot);
  for (int k = 0; k < points.num_points(); ++k) {
    const RobotPoint& p = points.points()[k];
    data.a.segment<3>(3 * k) = point_position(points.robot(), data.robot, p.link, p.local);
  }
}

void robot_points_jacobian(const RobotPoints& points, RobotPointsData& data) {
  assert(data.da_du.rows() == points.num_coordinates() && data.da_du.cols() == points.num_controls());
  for (int k = 0; k < points.num_points(); ++k) {
    const RobotPoint& p = points.points()[k];
    point_jacobian(points.robot(), data.robot, p.link, p.local, data.da_du.middleRows<3>(3 * k));
  }
}

void robot_points_hessian_contract(const RobotPoints& points, RobotPointsData& data,
                                   const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> H) {
  assert(lambda.size() == points.num_coordinates());
  assert(H.rows() == points.num_controls() && H.cols() == points.num_controls());
  H.setZero();
  for (int k = 0; k < points.num_points(); ++k) {
    const Vec3 w = lambda.segment<3>(3 * k);
    if (w.isZero(0.0)) continue;  // a point λ does not weigh adds nothing
    const RobotPoint& p = points.points()[k];
    point_hessian_contract(points.robot(), data.robot, p.link, p.local, w, data.hessian_scratch);
    H += data.hessian_scratch;
  }
}

std::array<MatX, 3> robot_point_hessian(const RobotPoints& points, const RobotPointsData& data, int k) {
  assert(k >= 0 && k < points.num_points());
  const RobotPoint& p = points.points()[k];
  return point_hessian(points.robot(), data.robot, p.link, p.local);
}

}  // namespace fling
