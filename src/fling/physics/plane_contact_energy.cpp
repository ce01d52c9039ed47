// SPDX-License-Identifier: MIT
#include "fling/physics/plane_contact_energy.hpp"

#include <cmath>

#include "fling/core/error.hpp"

namespace fling {

PlaneContactEnergy::PlaneContactEnergy(const ContactPlane& plane, std::vector<int> nodes)
    : plane_(plane), nodes_(std::move(nodes)) {
  FLING_CHECK(std::abs(plane.normal.norm() - 1.0) < 1e-9, "", "contact/normal", "", "must be a unit vector");
  FLING_CHECK(plane.stiffness > 0, "", "contact/stiffness", std::to_string(plane.stiffness), "must be positive");
  FLING_CHECK(plane.transition > 0, "", "contact/transition", std::to_string(plane.transition), "must be positive");
}

double PlaneContactEnergy::value(const VecX& x, const VecX& /*anchors*/) const {
  double sum = 0.0;
  for (int i : nodes_) sum += smooth_penalty(penetration(x, i), plane_.stiffness, plane_.transition).e;
  return sum;
}

void PlaneContactEnergy::add_gradient(const VecX& x, const VecX& /*anchors*/, VecX& g) const {
  for (int i : nodes_) {
    const double de = smooth_penalty(penetration(x, i), plane_.stiffness, plane_.transition).de;
    if (de != 0.0) g.segment<3>(3 * i) -= de * plane_.normal;  // ∂p/∂x = −n
  }
}

void PlaneContactEnergy::hessian_pattern(std::vector<SparseEntry>& entries) const {
  for (int i : nodes_)
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) entries.push_back({3 * i + r, 3 * i + c});
}

void PlaneContactEnergy::hessian_values(const VecX& x, const VecX& /*anchors*/, HessianMode /*mode*/, double* out) const {
  // e'' ≥ 0, so the block e'' n nᵀ is already PSD: both modes agree.
  const Mat3 nnT = plane_.normal * plane_.normal.transpose();
  for (int i : nodes_) {
    const double d2e = smooth_penalty(penetration(x, i), plane_.stiffness, plane_.transition).d2e;
    Eigen::Map<Mat3>{out} = d2e * nnT;
    out += 9;
  }
}

void PlaneContactEnergy::hessian_directional_values(const VecX& x, const VecX& /*anchors*/, const VecX& v,
                                                    double* out) const {
  const Mat3 nnT = plane_.normal * plane_.normal.transpose();
  for (int i : nodes_) {
    const double d3e = smooth_penalty(penetration(x, i), plane_.stiffness, plane_.transition).d3e;
    Eigen::Map<Mat3>{out} = (-d3e * plane_.normal.dot(v.segment<3>(3 * i))) * nnT;
    out += 9;
  }
}

}  // namespace fling
