// SPDX-License-Identifier: MIT
// Issue 35: joint encoder logs and recorded time series — dropouts as empty cells, bad files refused with the file
// and the line, interpolation over gaps exact for cubics and refused across long gaps.
#include <gtest/gtest.h>

#include <cmath>

#include "fling/io/encoder_log.hpp"
#include "fling/io/time_series_csv.hpp"
#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;

std::string error_of(const std::function<void()>& f) {
  const std::optional<InputError> e = testing::input_error_of(f);
  return e ? e->what() : "";
}

TEST(EncoderLog, ReadsDropoutsAsMissingAndRoundTrips) {
  testing::TempDir dir;
  const std::string path = dir.write("encoders.csv", "time,j1,j2\n0,0.1,0.2\n0.004,,0.25\n0.008,0.3,\n");
  const EncoderLog log = read_encoder_log(path);
  ASSERT_EQ(log.joint_names, (std::vector<std::string>{"j1", "j2"}));
  EXPECT_TRUE(std::isnan(log.positions(1, 0)));
  EXPECT_TRUE(std::isnan(log.positions(2, 1)));
  EXPECT_EQ(log.positions(2, 0), 0.3);
  const std::string again = dir.write("again.csv", format_encoder_log(log));
  const EncoderLog back = read_encoder_log(again);
  EXPECT_EQ(format_encoder_log(back), format_encoder_log(log));
  EXPECT_EQ(encoder_positions(log, {"j2", "j1"})(0, 0), 0.2);
  EXPECT_TRUE(contains(error_of([&] { encoder_positions(log, {"j3"}); }), "j3"));
}

TEST(EncoderLog, BadFilesNameTheFileAndTheLine) {
  testing::TempDir dir;
  const auto error = [&](const std::string& text) {
    const std::string path = dir.write("bad.csv", text);
    return error_of([&] { read_encoder_log(path); });
  };
  EXPECT_TRUE(contains(error("t,j1\n0,1\n"), "bad.csv: header"));
  EXPECT_TRUE(contains(error("time,j1,j1\n0,1,2\n"), "repeats a joint"));
  EXPECT_TRUE(contains(error("time,j1\n0,1\n0,2\n"), "line 3"));
  EXPECT_TRUE(contains(error("time,j1\n0,1,2\n"), "line 2"));
  EXPECT_TRUE(contains(error("time,j1\n,1\n"), "time is missing"));
  EXPECT_TRUE(contains(error("time,j1\n0,nan\n"), "line 2"));
  EXPECT_TRUE(contains(error("time,j1\n"), "no samples"));
  EXPECT_TRUE(contains(error("time\n0\n"), "one column per joint"));
}

TEST(SampleInterpolation, IsExactForCubicsAcrossDropoutsAndRefusesLongGaps) {
  // Uneven samples of a cubic with single dropouts: the interpolant reproduces it; a long gap gives NaN.
  VecX t(12);
  MatX q(12, 1);
  for (int i = 0; i < 12; ++i) {
    t[i] = 0.01 * i + 0.002 * std::sin(i);
    q(i, 0) = 1 + 2 * t[i] - 30 * t[i] * t[i] + 400 * t[i] * t[i] * t[i];
  }
  q(4, 0) = NAN;
  const double gap = 0.025;
  const std::vector<double> at = {0.015, 0.037, 0.052, 0.093};
  const MatX v = interpolate_samples(t, q, at, gap);
  for (size_t i = 0; i < at.size(); ++i) {
    const double s = at[i];
    EXPECT_NEAR(v(static_cast<Eigen::Index>(i), 0), 1 + 2 * s - 30 * s * s + 400 * s * s * s, 1e-12) << s;
  }
  MatX holed = q;
  for (int i = 3; i < 7; ++i) holed(i, 0) = NAN;
  EXPECT_TRUE(std::isnan(interpolate_samples(t, holed, {0.05}, gap)(0, 0)));
  EXPECT_TRUE(std::isnan(interpolate_samples(t, q, {-0.001}, gap)(0, 0)));
  EXPECT_EQ(interpolate_samples(t, q, {-0.001}, gap, 0.002)(0, 0), q(0, 0));
}

}  // namespace
}  // namespace fling
