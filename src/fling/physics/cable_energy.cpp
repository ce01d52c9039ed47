// SPDX-License-Identifier: MIT
#include "fling/physics/cable_energy.hpp"

#include "fling/core/error.hpp"

namespace fling {

CableEnergy::CableEnergy(std::vector<Cable> cables) : cables_(std::move(cables)) {
  for (const auto& c : cables_) {
    FLING_CHECK(c.rest_length > 0, "", "cables/rest_length", std::to_string(c.rest_length), "must be positive");
    FLING_CHECK(c.stiffness > 0, "", "cables/stiffness", std::to_string(c.stiffness), "must be positive");
    FLING_CHECK(c.transition >= 0, "", "cables/transition", std::to_string(c.transition), "must be >= 0");
  }
}

PenaltyValue CableEnergy::penalty(const Cable& c, double stretch) {
  return smooth_penalty(stretch, c.stiffness, c.transition);
}

double CableEnergy::value(const VecX& x, const VecX& a) const {
  double sum = 0.0;
  for (const auto& c : cables_) {
    const double s = (x.segment<3>(3 * c.node) - a.segment<3>(3 * c.anchor)).norm() - c.rest_length;
    sum += penalty(c, s).e;
  }
  return sum;
}

void CableEnergy::add_gradient(const VecX& x, const VecX& a, VecX& g) const {
  for (const auto& c : cables_) {
    const Vec3 r = x.segment<3>(3 * c.node) - a.segment<3>(3 * c.anchor);
    const double d = r.norm();
    const double s = d - c.rest_length;
    if (s > 0) g.segment<3>(3 * c.node) += penalty(c, s).de / d * r;
  }
}

Mat3 CableEnergy::block(const Cable& c, const VecX& x, const VecX& a) const {
  const Vec3 r = x.segment<3>(3 * c.node) - a.segment<3>(3 * c.anchor);
  const double d = r.norm();
  const double s = d - c.rest_length;
  if (s <= 0) return Mat3::Zero();
  const Vec3 n = r / d;
  const Mat3 nnT = n * n.transpose();
  // φ'' n nᵀ + (φ'/d)(I − n nᵀ), φ', φ'' ≥ 0: PSD whenever taut, so both Hessian modes agree.
  const PenaltyValue v = penalty(c, s);
  return v.d2e * nnT + (v.de / d) * (Mat3::Identity() - nnT);
}

void CableEnergy::hessian_pattern(std::vector<SparseEntry>& entries) const {
  for (const auto& c : cables_)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) entries.push_back({3 * c.node + i, 3 * c.node + j});
}

void CableEnergy::hessian_values(const VecX& x, const VecX& a, HessianMode /*mode*/, double* out) const {
  for (const auto& c : cables_) {
    Eigen::Map<Mat3>{out} = block(c, x, a);
    out += 9;
  }
}

namespace {

/// ∂/∂r of the taut cable's Hessian φ'' n nᵀ + (φ'/d)(I − n nᵀ), contracted with w: with P = I − n nᵀ and
/// ∂n/∂r = P/d it is φ''' (w·n) n nᵀ + (φ''/d − φ'/d²)[(Pw) nᵀ + n (Pw)ᵀ + (w·n) P]. The third derivative
/// of E(r) is fully symmetric, so this is also ∂²(wᵀ∂E/∂x)/∂r².
Mat3 cable_third_contraction(const PenaltyValue& v, const Vec3& r, double d, const Vec3& w) {
  const Vec3 n = r / d;
  const double wn = w.dot(n);
  const Mat3 nnT = n * n.transpose();
  return (v.d3e * wn) * nnT +
         (v.d2e / d - v.de / (d * d)) * (w * n.transpose() + n * w.transpose() + wn * (Mat3::Identity() - 3.0 * nnT));
}

}  // namespace

void CableEnergy::hessian_directional_values(const VecX& x, const VecX& a, const VecX& v, double* out) const {
  for (const auto& c : cables_) {
    const Vec3 r = x.segment<3>(3 * c.node) - a.segment<3>(3 * c.anchor);
    const double d = r.norm();
    if (d - c.rest_length <= 0)
      Eigen::Map<Mat3>{out}.setZero();
    else
      Eigen::Map<Mat3>{out} = cable_third_contraction(penalty(c, d - c.rest_length), r, d, v.segment<3>(3 * c.node));
    out += 9;
  }
}

void CableEnergy::anchor_jacobian_pattern(std::vector<SparseEntry>& entries) const {
  for (const auto& c : cables_)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) entries.push_back({3 * c.node + i, 3 * c.anchor + j});
}

void CableEnergy::anchor_jacobian_values(const VecX& x, const VecX& a, double* out) const {
  for (const auto& c : cables_) {
    Eigen::Map<Mat3>{out} = -block(c, x, a);
    out += 9;
  }
}

void CableEnergy::add_anchor_second_contractions(const VecX& x, const VecX& a, const VecX& lambda, MatX& d2_aa,
                                                 MatX& d2_xa) const {
  for (const auto& c : cables_) {
    const Vec3 r = x.segment<3>(3 * c.node) - a.segment<3>(3 * c.anchor);
    const double d = r.norm();
    if (d - c.rest_length <= 0) continue;
    // ∂f/∂r = the cable's Hessian block (f = ∂E/∂x); one more derivative, contracted with λ.
    const Mat3 T = cable_third_contraction(penalty(c, d - c.rest_length), r, d, lambda.segment<3>(3 * c.node));
    d2_aa.block<3, 3>(3 * c.anchor, 3 * c.anchor) += T;
    d2_xa.block<3, 3>(3 * c.node, 3 * c.anchor) -= T;
  }
}

}  // namespace fling
