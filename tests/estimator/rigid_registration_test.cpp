// SPDX-License-Identifier: MIT
// register_points against known transforms: exact recovery without noise at every angle (180° included); with
// 0.1–1 mm noise and 5–30 % dropouts, recovery within a few reported σ and within absolute bounds; the reported σ
// against the spread over repeats; the Jacobian through the FD engine; the errors for too few and degenerate points.
#include "fling/estimator/rigid_registration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>

#include "estimator/estimator_checks.hpp"
#include "fling/core/finite_diff.hpp"
#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::gaussian3;
using testing::input_error_of;
using testing::rotation_error;
using testing::uniform_in;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// #points markers spread over a 0.1–0.5 m box about a random point of the mocap volume, never near a line (the
/// second principal spread ≥ 2 cm, so 1 mm noise determines the rotation).
Eigen::Matrix3Xd random_cluster(std::mt19937& rng, int points) {
  const Vec3 center(uniform_in(rng, -2, 2), uniform_in(rng, -2, 2), uniform_in(rng, 0, 2));
  const double size = uniform_in(rng, 0.1, 0.5);
  for (;;) {
    Eigen::Matrix3Xd m(3, points);
    for (int i = 0; i < points; ++i)
      m.col(i) = center + size * Vec3(uniform_in(rng, -1, 1), uniform_in(rng, -1, 1), uniform_in(rng, -1, 1));
    const Eigen::Matrix3Xd c = m.colwise() - m.rowwise().mean();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(c * c.transpose() / points);
    if (std::sqrt(std::max(0.0, eig.eigenvalues()[1])) >= 0.02) return m;
  }
}

struct NoisyCase {
  RigidTransform truth;
  Eigen::Matrix3Xd clean, mocap, robot;  // clean: the markers in the mocap frame without noise
};

/// Noise on the mocap side; `dropout` of the columns lose a value (a run of them, a gap, in one of the two), at
/// least 3 pairs are left.
NoisyCase noisy_case(std::mt19937& rng, int k, int points, double noise, double dropout) {
  NoisyCase c;
  c.truth = testing::random_transform(rng, k);
  c.clean = random_cluster(rng, points);
  c.robot = (c.truth.rotation * c.clean).colwise() + c.truth.translation;
  c.mocap = c.clean;
  for (int i = 0; i < points; ++i) c.mocap.col(i) += gaussian3(rng, noise);
  const int drop = std::min(points - 3, static_cast<int>(std::round(dropout * points)));
  const int start = std::uniform_int_distribution<int>(0, points - 1)(rng);
  for (int i = 0; i < drop; ++i) {
    Eigen::Matrix3Xd& side = i % 2 ? c.robot : c.mocap;
    side(i % 3, (start + i) % points) = kNaN;
  }
  return c;
}

TEST(Registration, RecoversExactTransformsAtEveryAngle) {
  std::mt19937 rng(11);
  for (int k = 0; k < 16; ++k) {
    const RigidTransform truth = testing::random_transform(rng, k);
    const Eigen::Matrix3Xd m = random_cluster(rng, 3 + k % 5);
    const Eigen::Matrix3Xd p = (truth.rotation * m).colwise() + truth.translation;
    const RegistrationEstimate e = register_points(m, p, "exact.csv");
    EXPECT_LT(rotation_error(e.mocap_to_robot.rotation, truth.rotation).norm(), 1e-9) << "case " << k;
    EXPECT_LT((e.mocap_to_robot.translation - truth.translation).norm(), 1e-9) << "case " << k;
    EXPECT_LT(e.rms_residual, 1e-9);
    EXPECT_NEAR(e.mocap_to_robot.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(Registration, RecoversNoisyTransformsWithinReportedSigma) {
  std::mt19937 rng(12);
  double worst_ratio = 0, worst_point = 0;
  for (int k = 0; k < 24; ++k) {
    const int points = 3 + k % 18;
    const NoisyCase c = noisy_case(rng, k, points, uniform_in(rng, 1e-4, 1e-3), uniform_in(rng, 0.05, 0.3));
    const RegistrationEstimate e = register_points(c.mocap, c.robot, "case.csv");
    const Vec3 dtheta = rotation_error(e.mocap_to_robot.rotation, c.truth.rotation);
    const Vec3 dt = e.mocap_to_robot.translation - c.truth.translation;
    for (int a = 0; a < 3; ++a) {
      worst_ratio = std::max({worst_ratio, std::abs(dtheta[a]) / e.rotation_sigma[a], std::abs(dt[a]) / e.translation_sigma[a]});
    }
    // What the transform is for: mapping the markers. Its error there is absolute, in m.
    for (int i = 0; i < points; ++i)
      worst_point = std::max(worst_point, (e.mocap_to_robot.apply(c.clean.col(i)) - c.truth.apply(c.clean.col(i))).norm());
    EXPECT_LT(dtheta.norm(), 0.02) << "case " << k;
    int usable = 0;
    for (int i = 0; i < points; ++i) usable += c.mocap.col(i).allFinite() && c.robot.col(i).allFinite();
    EXPECT_EQ(e.num_pairs, usable);
  }
  std::printf("registration: worst |error|/sigma %.2f, worst error at the markers %.2e m\n", worst_ratio, worst_point);
  EXPECT_LT(worst_ratio, 4.5);
  EXPECT_LT(worst_point, 3e-3);
}

TEST(Registration, ReportedSigmaMatchesTheSpreadOverRepeats) {
  std::mt19937 rng(13);
  const RigidTransform truth = testing::random_transform(rng, 1);
  const Eigen::Matrix3Xd clean = random_cluster(rng, 6);
  const Eigen::Matrix3Xd robot = (truth.rotation * clean).colwise() + truth.translation;
  constexpr int kRepeats = 60;
  Eigen::Matrix<double, 6, kRepeats> errors;
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();
  for (int r = 0; r < kRepeats; ++r) {
    Eigen::Matrix3Xd mocap = clean;
    for (int i = 0; i < mocap.cols(); ++i) mocap.col(i) += gaussian3(rng, 5e-4);
    const RegistrationEstimate e = register_points(mocap, robot, "repeat.csv");
    errors.col(r).head<3>() = rotation_error(e.mocap_to_robot.rotation, truth.rotation);
    errors.col(r).tail<3>() = e.mocap_to_robot.translation - truth.translation;
    sigma.head<3>() += e.rotation_sigma / kRepeats;
    sigma.tail<3>() += e.translation_sigma / kRepeats;
  }
  for (int a = 0; a < 6; ++a) {
    const double spread = std::sqrt(errors.row(a).squaredNorm() / kRepeats);  // about the truth
    EXPECT_GT(spread / sigma[a], 0.5) << "component " << a;
    EXPECT_LT(spread / sigma[a], 2.0) << "component " << a;
    std::printf("registration sigma check %d: spread %.3e, mean sigma %.3e\n", a, spread, sigma[a]);
  }
}

TEST(Registration, ResidualJacobianPassesTheFiniteDifferenceCheck) {
  std::mt19937 rng(14);
  for (int k = 0; k < 8; ++k) {
    const RigidTransform X = testing::random_transform(rng, k);
    const Vec3 p = gaussian3(rng, 1.0), y = gaussian3(rng, 1.0);
    const auto residual = [&](const VecX& x) -> VecX {
      const Vec3 dtheta = x.head<3>();
      const Mat3 R = dtheta.norm() > 0 ? Mat3(Eigen::AngleAxisd(dtheta.norm(), dtheta / dtheta.norm())) : Mat3::Identity();
      return R * X.rotation * p + X.translation + x.tail<3>() - y;
    };
    const FdReport report = check_jacobian(residual, VecX::Zero(6), registration_residual_jacobian(X, p));
    EXPECT_TRUE(report.passes(1e-7)) << report.summary();
  }
}

TEST(Registration, RefusesTooFewPairs) {
  Eigen::Matrix3Xd m(3, 4), p;
  m << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  p = m;
  m(0, 1) = kNaN;
  p(2, 3) = kNaN;
  const auto e = input_error_of([&] { register_points(m, p, "few.c3d"); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "few.c3d"));
  EXPECT_TRUE(contains(e->what(), "fewer than 3 usable point pairs (2 of 4"));
}

TEST(Registration, RefusesCollinearAndCoincidentPoints) {
  std::mt19937 rng(15);
  const RigidTransform X = testing::random_transform(rng, 2);
  // The markers lie on a line (at a point); both sides see them with 0.3 mm noise.
  Eigen::Matrix3Xd line(3, 8), point(3, 8);
  for (int i = 0; i < 8; ++i) {
    line.col(i) = Vec3(1, 2, 0.5) + i * 0.1 * Vec3(1, -1, 2).normalized();
    point.col(i) = Vec3(1, 2, 0.5);
  }
  const auto noisy = [&](Eigen::Matrix3Xd m) {
    for (int i = 0; i < m.cols(); ++i) m.col(i) += gaussian3(rng, 3e-4);
    return m;
  };
  const auto robot = [&](const Eigen::Matrix3Xd& m) -> Eigen::Matrix3Xd {
    return noisy((X.rotation * m).colwise() + X.translation);
  };
  const auto collinear = input_error_of([&] { register_points(noisy(line), robot(line), "line.csv"); });
  ASSERT_TRUE(collinear);
  EXPECT_TRUE(contains(collinear->what(), "line.csv"));
  EXPECT_TRUE(contains(collinear->what(), "collinear"));
  EXPECT_TRUE(contains(collinear->what(), "rotation about the line is undetermined"));
  // Exactly on a line, without noise: the relative floor.
  Eigen::Matrix3Xd exact(3, 3);
  exact << 0, 1, 2, 0, 1, 2, 0, 1, 2;
  const auto exact_line = input_error_of([&] { register_points(exact, (X.rotation * exact).colwise() + X.translation, "exact.csv"); });
  ASSERT_TRUE(exact_line);
  EXPECT_TRUE(contains(exact_line->what(), "collinear"));
  const auto coincident = input_error_of([&] { register_points(noisy(point), robot(point), "dot.csv"); });
  ASSERT_TRUE(coincident);
  EXPECT_TRUE(contains(coincident->what(), "dot.csv"));
  EXPECT_TRUE(contains(coincident->what(), "coincident"));
}

}  // namespace
}  // namespace fling
