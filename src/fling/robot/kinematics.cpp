// SPDX-License-Identifier: MIT
#include "fling/robot/kinematics.hpp"

#include <cassert>

#include "fling/core/error.hpp"

namespace fling {
namespace {

bool rotates(JointType type) { return type == JointType::revolute || type == JointType::continuous; }

// ∂q_j/∂u_{control_index[j]}: the mimic multiplier, or 1.
double gain(const Joint& joint) { return joint.mimic_of >= 0 ? joint.mimic_multiplier : 1.0; }

// ∂p/∂q_j for a unit motion of joint j (not scaled by the mimic multiplier).
Vec3 joint_velocity(const Joint& joint, const Vec3& axis, const Vec3& origin, const Vec3& p) {
  if (rotates(joint.type)) return axis.cross(p - origin);
  return axis;
}

// Value of a joint that is not a mimic, from u or from the model's fixed positions.
double base_position(const RobotModel& model, const Eigen::Ref<const VecX>& u, int j) {
  const int c = model.control_index[j];
  return c >= 0 ? u[c] : model.fixed_positions[j];
}

}  // namespace

void forward_kinematics(const RobotModel& model, const Eigen::Ref<const VecX>& u, RobotData& data) {
  FLING_CHECK(u.size() == model.num_controlled(), model.source_file, "u (controlled joint values)",
              detail::concat("size ", u.size()), "expected ", model.num_controlled(), " entries");
  assert(data.link_frames.size() == model.links.size() && data.q.size() == model.joints.size());
  if (!model.links.empty()) data.link_frames[0].setIdentity();
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    const int jj = static_cast<int>(j);
    double q = 0.0;
    if (joint.mimic_of >= 0) {
      q = joint.mimic_multiplier * base_position(model, u, joint.mimic_of) + joint.mimic_offset;
    } else if (joint.movable()) {
      q = base_position(model, u, jj);
    }
    data.q[jj] = q;

    // Joint frame = parent frame · origin, written out on the 3×3 and 3×1 blocks (cheaper than the
    // general Transform product).
    const Eigen::Isometry3d& parent = data.link_frames[joint.parent_link];
    const Mat3 R = parent.linear() * joint.origin.linear();
    const Vec3 t = parent.linear() * joint.origin.translation() + parent.translation();
    data.joint_origins[j] = t;
    data.joint_axes[j] = R * joint.axis;
    Eigen::Isometry3d& child = data.link_frames[joint.child_link];
    switch (joint.type) {
      case JointType::revolute:
      case JointType::continuous:
        child.linear().noalias() = R * Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
        child.translation() = t;
        break;
      case JointType::prismatic:
        child.linear() = R;
        child.translation() = t + q * data.joint_axes[j];
        break;
      case JointType::fixed:
        child.linear() = R;
        child.translation() = t;
        break;
    }
  }
}

Vec3 point_position(const RobotModel& model, const RobotData& data, int link, const Vec3& l) {
  assert(link >= 0 && link < static_cast<int>(model.links.size()));
  (void)model;
  return data.link_frames[link] * l;
}

void point_jacobian(const RobotModel& model, const RobotData& data, int link, const Vec3& l, Eigen::Ref<Mat3X> J) {
  assert(J.cols() == model.num_controlled());
  J.setZero();
  const Vec3 p = data.link_frames[link] * l;
  for (int j : model.support[link]) {
    const int c = model.control_index[j];
    if (c < 0) continue;
    const Joint& joint = model.joints[j];
    J.col(c) += gain(joint) * joint_velocity(joint, data.joint_axes[j], data.joint_origins[j], p);
  }
}

Mat3X point_jacobian(const RobotModel& model, const RobotData& data, int link, const Vec3& l) {
  Mat3X J(3, model.num_controlled());
  point_jacobian(model, data, link, l, J);
  return J;
}

void point_hessian_contract(const RobotModel& model, const RobotData& data, int link, const Vec3& l, const Vec3& w,
                            Eigen::Ref<MatX> H) {
  assert(H.rows() == model.num_controlled() && H.cols() == model.num_controlled());
  H.setZero();
  const Vec3 p = data.link_frames[link] * l;
  const std::vector<int>& path = model.support[link];
  // Pairs (a upstream of or equal to b) along the path: ∂²p/∂q_a∂q_b = a_a × v_b for a rotating joint a,
  // where v_b = ∂p/∂q_b; zero for a prismatic a (a translation does not turn v_b). So w·(…) = (w × a_a)·v_b.
  for (std::size_t ib = 0; ib < path.size(); ++ib) {
    const int b = path[ib];
    const int cb = model.control_index[b];
    if (cb < 0) continue;
    const Joint& joint_b = model.joints[b];
    const Vec3 v_b = joint_velocity(joint_b, data.joint_axes[b], data.joint_origins[b], p);
    for (std::size_t ia = 0; ia <= ib; ++ia) {
      const int a = path[ia];
      const int ca = model.control_index[a];
      const Joint& joint_a = model.joints[a];
      if (ca < 0 || !rotates(joint_a.type)) continue;
      const double h = gain(joint_a) * gain(joint_b) * w.cross(data.joint_axes[a]).dot(v_b);
      H(ca, cb) += h;
      if (ia != ib) H(cb, ca) += h;
    }
  }
}

MatX point_hessian_contract(const RobotModel& model, const RobotData& data, int link, const Vec3& l, const Vec3& w) {
  MatX H(model.num_controlled(), model.num_controlled());
  point_hessian_contract(model, data, link, l, w, H);
  return H;
}

std::array<MatX, 3> point_hessian(const RobotModel& model, const RobotData& data, int link, const Vec3& l) {
  std::array<MatX, 3> H;
  for (int k = 0; k < 3; ++k) H[k] = point_hessian_contract(model, data, link, l, Vec3::Unit(k));
  return H;
}

}  // namespace fling
