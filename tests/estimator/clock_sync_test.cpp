// SPDX-License-Identifier: MIT
// synchronize_clocks against known offsets and transforms: markers on a moving body (sums of sines, or a throw-like
// swing between rests), mocap at 100–240 Hz from its own start, ±(5–500) ms offsets, 0.1–1 mm noise, dropouts and a
// gap; the offset to ≲ 1 ms and within the reported σ, the σ against the spread over repeats; and the refusals.
#include "fling/estimator/clock_sync.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "estimator/estimator_checks.hpp"
#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::gaussian3;
using testing::input_error_of;
using testing::rotation_error;
using testing::uniform_in;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A rigid body carrying markers in the robot frame, known over the encoder log [0, log_end].
struct Motion {
  Vec3 center = Vec3(0.5, 0, 0.8);
  Vec3 amplitude[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double frequency[3] = {0, 0, 0}, phase[3] = {0, 0, 0};
  Vec3 tilt = Vec3::Zero();  // rad, amplitude of the body's rotation
  bool swing = false;        // a throw: rest, a 0.8 s arc of 1.5 rad about the shoulder, rest
  Eigen::Matrix3Xd markers;  // body frame, m
  double log_end = 3.0;

  Eigen::Matrix3Xd at(double t) const {
    if (t < 0 || t > log_end) return Eigen::Matrix3Xd::Constant(3, markers.cols(), kNaN);
    Vec3 c = center;
    Vec3 angle = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      const double s = std::sin(2 * M_PI * frequency[k] * t + phase[k]);
      c += amplitude[k] * s;
      angle += tilt * s * (k + 1) / 3.0;
    }
    if (swing) {
      const double u = std::clamp((t - 1.0) / 0.8, 0.0, 1.0), s = u * u * u * (10 - 15 * u + 6 * u * u);
      const double a = -0.5 + 1.5 * s;  // minimum jerk along the arc
      c += 0.6 * Vec3(std::cos(a), 0.3 * s, std::sin(a));
      angle += Vec3(0, -a, 0);
    }
    const Mat3 R = angle.norm() > 0 ? Mat3(Eigen::AngleAxisd(angle.norm(), angle / angle.norm())) : Mat3::Identity();
    return (R * markers).colwise() + c;
  }
};

Motion random_motion(std::mt19937& rng, int points, bool swing) {
  Motion m;
  m.swing = swing;
  for (int k = 0; k < 3; ++k) {
    m.amplitude[k] = gaussian3(rng, swing ? 0.02 : 0.15);
    m.frequency[k] = uniform_in(rng, 0.3, 1.5);
    m.phase[k] = uniform_in(rng, 0, 2 * M_PI);
  }
  m.tilt = gaussian3(rng, 0.3);
  m.markers.resize(3, points);
  for (int j = 0; j < points; ++j) m.markers.col(j) = gaussian3(rng, 0.05);
  return m;
}

struct Recording {
  VecX times;
  MatX mocap;
};

/// What the mocap records at `rate` Hz, over robot times [−0.3, log_end + 0.3], with `noise` and `dropout`
/// (single samples of single points, and a 0.2 s gap of all of them).
Recording record(std::mt19937& rng, const Motion& motion, const RigidTransform& mocap_to_robot, double offset,
                 double rate, double noise, double dropout) {
  const double start = -0.3 - offset + uniform_in(rng, 0, 1 / rate);  // mocap clock
  const int n = static_cast<int>((motion.log_end + 0.6) * rate);
  const int points = static_cast<int>(motion.markers.cols());
  Recording r{VecX(n), MatX(n, 3 * points)};
  Motion everywhere = motion;
  everywhere.log_end = 1e9;
  const double gap = uniform_in(rng, 0.2, motion.log_end - 0.2);
  for (int i = 0; i < n; ++i) {
    r.times[i] = start + i / rate;
    const Eigen::Matrix3Xd p = everywhere.at(std::max(0.0, r.times[i] + offset));
    for (int j = 0; j < points; ++j) {
      const bool lost = uniform_in(rng, 0, 1) < dropout || std::abs(r.times[i] + offset - gap) < 0.1;
      r.mocap.row(i).segment<3>(3 * j) =
          lost ? Vec3::Constant(kNaN) : Vec3(mocap_to_robot.rotation.transpose() * (p.col(j) - mocap_to_robot.translation) + gaussian3(rng, noise));
    }
  }
  return r;
}

std::function<Eigen::Matrix3Xd(double)> reference_of(const Motion& m) {
  return [m](double t) { return m.at(t); };
}

TEST(ClockSync, RecoversOffsetAndTransformOfRandomRecordings) {
  std::mt19937 rng(21);
  const double rates[] = {100, 120, 200, 240};
  double worst_offset = 0, worst_ratio = 0, worst_rotation = 0, worst_marker = 0;
  for (int k = 0; k < 12; ++k) {
    const Motion motion = random_motion(rng, 1 + k % 4, k % 2 == 1);
    const RigidTransform truth = testing::random_transform(rng, k);
    const double offset = (k % 3 == 0 ? -1 : 1) * uniform_in(rng, 0.005, 0.5);
    const Recording rec = record(rng, motion, truth, offset, rates[k % 4], uniform_in(rng, 1e-4, 1e-3), uniform_in(rng, 0.05, 0.3));
    long calls = 0;
    const auto reference = [&](double t) { return ++calls, motion.at(t); };
    const ClockSyncEstimate e = synchronize_clocks(rec.times, rec.mocap, reference, 0.6, "take_" + std::to_string(k));
    std::printf("clock sync case %d: %ld samples, %ld reference calls, offset error %.1e s (sigma %.1e)\n", k,
                static_cast<long>(rec.times.size()), calls, e.offset - offset, e.offset_sigma);
    const Vec3 dtheta = rotation_error(e.registration.mocap_to_robot.rotation, truth.rotation);
    const Vec3 dt = e.registration.mocap_to_robot.translation - truth.translation;
    worst_offset = std::max(worst_offset, std::abs(e.offset - offset));
    worst_ratio = std::max(worst_ratio, std::abs(e.offset - offset) / e.offset_sigma);
    for (int a = 0; a < 3; ++a)
      worst_ratio = std::max({worst_ratio, std::abs(dtheta[a]) / e.registration.rotation_sigma[a],
                              std::abs(dt[a]) / e.registration.translation_sigma[a]});
    worst_rotation = std::max(worst_rotation, dtheta.norm());
    // The markers' mocap positions mid-log mapped by the estimate and by the truth.
    const Eigen::Matrix3Xd p = motion.at(1.4);
    for (int j = 0; j < p.cols(); ++j) {
      const Vec3 m = truth.rotation.transpose() * (p.col(j) - truth.translation);
      worst_marker = std::max(worst_marker, (e.registration.mocap_to_robot.apply(m) - p.col(j)).norm());
    }
    EXPECT_LT(std::abs(e.offset - offset), 1e-3) << "case " << k;
  }
  std::printf("clock sync: worst offset error %.2e s, worst |error|/sigma %.2f, worst rotation error %.2e rad, "
              "worst marker error %.2e m\n", worst_offset, worst_ratio, worst_rotation, worst_marker);
  EXPECT_LT(worst_offset, 1e-3);
  EXPECT_LT(worst_ratio, 4.5);
  EXPECT_LT(worst_rotation, 2e-3);
  EXPECT_LT(worst_marker, 1e-3);
}

TEST(ClockSync, ReportedSigmaMatchesTheSpreadOverRepeats) {
  std::mt19937 rng(22);
  Motion motion = random_motion(rng, 3, false);
  motion.log_end = 2.0;
  const RigidTransform truth = testing::random_transform(rng, 0);
  constexpr int kRepeats = 50;
  double sum2 = 0, sigma = 0, rot2 = 0, rot_sigma = 0;
  for (int r = 0; r < kRepeats; ++r) {
    const Recording rec = record(rng, motion, truth, 0.037, 100, 1e-3, 0.1);
    const ClockSyncEstimate e = synchronize_clocks(rec.times, rec.mocap, reference_of(motion), 0.1, "repeat");
    sum2 += (e.offset - 0.037) * (e.offset - 0.037) / kRepeats;
    sigma += e.offset_sigma / kRepeats;
    rot2 += rotation_error(e.registration.mocap_to_robot.rotation, truth.rotation).squaredNorm() / kRepeats;
    rot_sigma += e.registration.rotation_sigma.squaredNorm() / kRepeats;
  }
  std::printf("clock sync sigma check: offset spread %.3e s, mean sigma %.3e s; rotation spread %.3e, sigma %.3e rad\n",
              std::sqrt(sum2), sigma, std::sqrt(rot2), std::sqrt(rot_sigma));
  EXPECT_GT(std::sqrt(sum2) / sigma, 0.5);
  EXPECT_LT(std::sqrt(sum2) / sigma, 2.0);
  EXPECT_GT(std::sqrt(rot2 / rot_sigma), 0.5);
  EXPECT_LT(std::sqrt(rot2 / rot_sigma), 2.0);
}

TEST(ClockSync, RefusesPointsThatNeverMove) {
  std::mt19937 rng(23);
  Motion motion = random_motion(rng, 3, false);
  for (Vec3& a : motion.amplitude) a.setZero();
  motion.tilt.setZero();
  const Recording rec = record(rng, motion, testing::random_transform(rng, 1), 0.1, 120, 5e-4, 0.1);
  const auto e = input_error_of([&] { synchronize_clocks(rec.times, rec.mocap, reference_of(motion), 0.5, "static.c3d"); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "static.c3d"));
  EXPECT_TRUE(contains(e->what(), "the points never move"));
  EXPECT_TRUE(contains(e->what(), "offset is undetermined"));
}

TEST(ClockSync, RefusesAnOffsetBeyondTheSearchRange) {
  std::mt19937 rng(24);
  const Motion motion = random_motion(rng, 2, true);
  const Recording rec = record(rng, motion, testing::random_transform(rng, 2), 0.3, 200, 5e-4, 0.1);
  const auto e = input_error_of([&] { synchronize_clocks(rec.times, rec.mocap, reference_of(motion), 0.2, "late.c3d"); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "late.c3d"));
  EXPECT_TRUE(contains(e->what(), "edge of the search range [-0.2, 0.2] s"));
}

TEST(ClockSync, RefusesCollinearPoints) {
  std::mt19937 rng(25);
  for (const int points : {1, 2}) {
    Motion motion = random_motion(rng, points, false);
    const Vec3 u = testing::unit3(rng);
    for (Vec3& a : motion.amplitude) a = uniform_in(rng, 0.1, 0.3) * u;  // along one line ...
    motion.tilt.setZero();                                               // ... without turning
    for (int j = 0; j < points; ++j) motion.markers.col(j) = 0.05 * j * u;
    const Recording rec = record(rng, motion, testing::random_transform(rng, 3), -0.05, 120, 5e-4, 0.1);
    const auto e = input_error_of([&] { synchronize_clocks(rec.times, rec.mocap, reference_of(motion), 0.5, "rod.c3d"); });
    ASSERT_TRUE(e) << points << " points";
    EXPECT_TRUE(contains(e->what(), "rod.c3d"));
    EXPECT_TRUE(contains(e->what(), "collinear"));
  }
}

TEST(ClockSync, RefusesClocksThatDoNotOverlap) {
  std::mt19937 rng(26);
  const Motion motion = random_motion(rng, 3, false);
  Recording rec = record(rng, motion, testing::random_transform(rng, 0), 0, 100, 5e-4, 0.1);
  rec.times.array() += 10.0;  // the mocap ran 10 s after the robot's log
  const auto e = input_error_of([&] { synchronize_clocks(rec.times, rec.mocap, reference_of(motion), 0.5, "apart.c3d"); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "apart.c3d"));
  EXPECT_TRUE(contains(e->what(), "too little overlap between the clocks"));
  // An encoder log of 0.1 s: 10 mocap samples at 100 Hz meet it.
  Motion brief = motion;
  brief.log_end = 0.1;
  const Recording short_rec = record(rng, motion, testing::random_transform(rng, 1), 0.02, 100, 5e-4, 0.0);
  const auto few = input_error_of([&] { synchronize_clocks(short_rec.times, short_rec.mocap, reference_of(brief), 0.5, "brief.c3d"); });
  ASSERT_TRUE(few);
  EXPECT_TRUE(contains(few->what(), "brief.c3d"));
  EXPECT_TRUE(contains(few->what(), "too little overlap between the clocks at the best offset"));
}

}  // namespace
}  // namespace fling
