// SPDX-License-Identifier: MIT
#include "fling/estimator/rigid_registration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "fling/core/error.hpp"

namespace fling {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

std::string meters(double v) { return detail::concat(v, " m"); }

}  // namespace

RigidTransform fit_rigid_transform(const Eigen::Matrix3Xd& mocap, const Eigen::Matrix3Xd& robot) {
  // Kabsch/Umeyama without scale: R maximizes tr(Rᵀ Σ) for the cross-covariance Σ of the centred points; the sign
  // of the last singular direction keeps det R = +1 (a reflection fits a planar set as well).
  const Vec3 m_mean = mocap.rowwise().mean(), r_mean = robot.rowwise().mean();
  const Mat3 sigma = (robot.colwise() - r_mean) * (mocap.colwise() - m_mean).transpose();
  const Eigen::JacobiSVD<Mat3> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec3 s = Vec3::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s[2] = -1;
  RigidTransform out;
  out.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  out.translation = r_mean - out.rotation * m_mean;
  return out;
}

Eigen::Matrix<double, 3, 6> registration_residual_jacobian(const RigidTransform& transform, const Vec3& p_mocap) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = -skew(transform.rotation * p_mocap);  // δθ × (R p) = −[R p]× δθ
  J.rightCols<3>().setIdentity();
  return J;
}

RegistrationEstimate register_points(const Eigen::Matrix3Xd& mocap, const Eigen::Matrix3Xd& robot,
                                     const std::string& source) {
  FLING_CHECK(mocap.cols() == robot.cols(), source, "points", std::to_string(mocap.cols()),
              "mocap has ", mocap.cols(), " points but the robot-frame reference has ", robot.cols());
  std::vector<Eigen::Index> usable;
  for (Eigen::Index i = 0; i < mocap.cols(); ++i)
    if (mocap.col(i).allFinite() && robot.col(i).allFinite()) usable.push_back(i);
  const int n = static_cast<int>(usable.size());
  FLING_CHECK(n >= 3, source, "points", std::to_string(n),
              "fewer than 3 usable point pairs (", n, " of ", mocap.cols(),
              " have no NaN): the registration needs at least 3 non-collinear points");
  Eigen::Matrix3Xd m(3, n), p(3, n);
  for (int k = 0; k < n; ++k) {
    m.col(k) = mocap.col(usable[k]);
    p.col(k) = robot.col(usable[k]);
  }

  RegistrationEstimate out;
  out.num_pairs = n;
  out.mocap_to_robot = fit_rigid_transform(m, p);
  const RigidTransform& X = out.mocap_to_robot;
  double sse = 0;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < n; ++k) {
    sse += (X.apply(m.col(k)) - p.col(k)).squaredNorm();
    const Eigen::Matrix<double, 3, 6> J = registration_residual_jacobian(X, m.col(k));
    H.noalias() += J.transpose() * J;
  }
  out.rms_residual = std::sqrt(sse / n);
  const double noise = std::sqrt(sse / std::max(1, 3 * n - 6));  // per coordinate, unbiased

  // The rotation is fixed by the spread of the points about their centroid: along at least two directions it must
  // stand above the noise, or a rotation about the remaining line (or point) only fits noise.
  const Vec3 centroid = m.rowwise().mean();
  const Eigen::Matrix3Xd c = m.colwise() - centroid;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(c * c.transpose() / n);
  const Vec3 spread = eig.eigenvalues().cwiseMax(0).cwiseSqrt();  // ascending, rms extent per principal axis, m
  FLING_CHECK(spread[2] > std::max(3 * noise, 1e-9), source, "points", meters(spread[2]),
              "the ", n, " mocap points are (nearly) coincident: their rms spread ", spread[2],
              " m is not above 3x the residual noise ", noise, " m, so the rotation is undetermined");
  FLING_CHECK(spread[1] > std::max(3 * noise, 1e-5 * spread[2]), source, "points", meters(spread[1]),
              "the ", n, " mocap points are (nearly) collinear: their rms spread across the line is ", spread[1],
              " m against ", spread[2], " m along it and a residual noise of ", noise,
              " m, so the rotation about the line is undetermined");

  out.covariance = noise * noise * H.inverse();
  out.rotation_sigma = out.covariance.diagonal().head<3>().cwiseSqrt();
  out.translation_sigma = out.covariance.diagonal().tail<3>().cwiseSqrt();
  return out;
}

}  // namespace fling
