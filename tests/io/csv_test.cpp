// SPDX-License-Identifier: MIT
// CSV: states out, joint trajectories in and out (round trip, every error naming file, line and column) and
// their piecewise-linear sampling.
#include "fling/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "support/mesh_checks.hpp"
#include "support/xml_peek.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::csv_rows;
using testing::input_error_of;
using testing::read_text;
using testing::TempDir;

double number(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST(IoStatesCsv, HeaderAndFullPrecisionRows) {
  const TempDir tmp;
  const std::vector<VecX> states = {Eigen::Vector3d(0.1 + 0.2, 1.0 / 3.0, -1e-300),
                                    Eigen::Vector3d(2.0 / 3.0, 1e17 + 2.0, std::nextafter(1.0, 0.0))};
  const double h = 0.1;
  write_states_csv(tmp.path("states.csv"), states, h, /*first_index=*/5);
  const auto rows = csv_rows(read_text(tmp.path("states.csv")));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "x0", "y0", "z0"}));
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(rows[k + 1].size(), 4u);
    EXPECT_EQ(number(rows[k + 1][0]), (5 + k) * h);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(number(rows[k + 1][i + 1]), states[k][i]);
  }
}

TEST(IoStatesCsv, TwoNodeHeaderAndSizeError) {
  const TempDir tmp;
  write_states_csv(tmp.path("s.csv"), {VecX::Zero(6)}, 0.5);
  EXPECT_EQ(csv_rows(read_text(tmp.path("s.csv")))[0],
            (std::vector<std::string>{"time", "x0", "y0", "z0", "x1", "y1", "z1"}));
  const auto error = input_error_of([&] { write_states_csv(tmp.path("s.csv"), {VecX::Zero(6), VecX::Zero(5)}, 0.5); });
  ASSERT_TRUE(error);
  EXPECT_TRUE(contains(error->what(), "s.csv: states[1] = 5"));
}

JointTrajectory example_trajectory() {
  JointTrajectory traj;
  traj.joint_names = {"joint_1", "joint_2", "gripper finger"};
  traj.times = {0.0, 0.1, 0.30000000000000004, 1.0 / 3.0};
  traj.positions.resize(4, 3);
  traj.positions << 0.0, 1.0 / 7.0, -0.5,  //
      0.1, 2e-17, 1e300,                    //
      0.2, -3.0, std::nextafter(0.0, 1.0),  //
      0.3, 0.25, 0.0;
  return traj;
}

TEST(IoJointTrajectoryCsv, RoundTripIsExact) {
  const TempDir tmp;
  const JointTrajectory traj = example_trajectory();
  write_joint_trajectory_csv(tmp.path("q.csv"), traj);
  const JointTrajectory back = read_joint_trajectory_csv(tmp.path("q.csv"));
  EXPECT_EQ(back.joint_names, traj.joint_names);
  EXPECT_EQ(back.times, traj.times);
  EXPECT_EQ(back.positions, traj.positions);
  EXPECT_EQ(back.source_file, tmp.path("q.csv"));
}

TEST(IoJointTrajectoryCsv, CommentsBlanksWhitespaceAndCrlf) {
  const TempDir tmp;
  const std::string path = tmp.write("q.csv",
                                     "\xEF\xBB\xBF# exported by hand\r\n"
                                     "\r\n"
                                     " time ,\tjoint_1 , joint_2\r\n"
                                     "   # a comment line inside the data\r\n"
                                     "0, 1.5, -2\r\n"
                                     "\r\n"
                                     "0.5,+2.5e0 ,\t3\r\n");
  const JointTrajectory traj = read_joint_trajectory_csv(path);
  EXPECT_EQ(traj.joint_names, (std::vector<std::string>{"joint_1", "joint_2"}));
  EXPECT_EQ(traj.times, (std::vector<double>{0.0, 0.5}));
  ASSERT_EQ(traj.positions.rows(), 2);
  ASSERT_EQ(traj.positions.cols(), 2);
  EXPECT_EQ(traj.positions(0, 0), 1.5);
  EXPECT_EQ(traj.positions(0, 1), -2.0);
  EXPECT_EQ(traj.positions(1, 0), 2.5);
  EXPECT_EQ(traj.positions(1, 1), 3.0);
}

struct BadCsv {
  const char* what;
  std::string text;
  std::vector<std::string> expected;  // parts of the message besides the file's path
};

TEST(IoJointTrajectoryCsv, ErrorsNameFileLineAndColumn) {
  const TempDir tmp;
  const std::vector<BadCsv> cases = {
      {"empty", "", {"empty file"}},
      {"only comments", "# nothing\n\n  # here\n", {"empty file"}},
      {"no time column", "t,a,b\n0,1,2\n", {"line 1, column 1 = t", "expected 'time'"}},
      {"joints before time", "a,time\n0,1\n", {"line 1, column 1 = a"}},
      {"no joints", "time\n0\n", {"line 1", "no joint columns"}},
      {"duplicate joint", "time,a,b,a\n0,1,2,3\n", {"line 1, column 4 = a", "duplicate joint name (also column 2)"}},
      {"empty joint name", "time,a,,b\n", {"line 1, column 3", "empty joint name"}},
      {"too few columns", "time,a,b\n0,1,2\n0.1,1\n", {"line 3", "expected 3 comma-separated fields", "found 2"}},
      {"too many columns", "time,a\n# c\n0,1,2\n", {"line 3", "found 3"}},
      {"non-numeric", "time,a,b\n0,1,2\n0.1,1,x2\n", {"line 3, column 3 (b) = x2", "expected a finite number"}},
      {"empty value", "time,a,b\n0,1,\n", {"line 2, column 3 (b)", "expected a finite number"}},
      {"nan", "time,a\n0,nan\n", {"line 2, column 2 (a) = nan"}},
      {"bad time", "time,a\n0s,1\n", {"line 2, column 1 (time) = 0s"}},
      {"decreasing times", "time,a\n0,1\n0.2,1\n\n0.1,1\n",
       {"line 5, column 1 (time) = 0.1", "increase strictly", "previous sample: 0.2 on line 3"}},
      {"repeated time", "time,a\n0,1\n0,2\n", {"line 3, column 1 (time) = 0", "increase strictly"}},
      {"no samples", "time,a,b\n# none\n", {"no samples"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].what);
    const std::string path = tmp.write("bad" + std::to_string(i) + ".csv", cases[i].text);
    const auto error = input_error_of([&] { read_joint_trajectory_csv(path); });
    ASSERT_TRUE(error);
    EXPECT_EQ(error->file(), path);
    EXPECT_TRUE(contains(error->what(), path + ": "));
    for (const std::string& part : cases[i].expected) EXPECT_TRUE(contains(error->what(), part));
  }
}

TEST(IoJointTrajectoryCsv, MissingFileIsNamed) {
  const TempDir tmp;
  const std::string path = tmp.path("missing.csv");
  const auto error = input_error_of([&] { read_joint_trajectory_csv(path); });
  ASSERT_TRUE(error);
  EXPECT_TRUE(contains(error->what(), path + ": cannot open file"));
}

TEST(IoJointTrajectoryCsv, WriteRejectsWhatWouldNotReadBack) {
  const TempDir tmp;
  const std::string path = tmp.path("q.csv");
  JointTrajectory comma = example_trajectory();
  comma.joint_names[1] = "a,b";
  JointTrajectory duplicate = example_trajectory();
  duplicate.joint_names[2] = "joint_1";
  JointTrajectory blank = example_trajectory();
  blank.joint_names[0] = " joint_1";
  JointTrajectory order = example_trajectory();
  order.times[2] = 0.1;
  JointTrajectory shape = example_trajectory();
  shape.positions.conservativeResize(3, 3);
  JointTrajectory infinite = example_trajectory();
  infinite.positions(1, 1) = INFINITY;
  const std::vector<std::pair<JointTrajectory, std::string>> cases = {
      {comma, "joint_names[1] = a,b"},     {duplicate, "joint_names[2] = joint_1"},
      {blank, "joint_names[0] =  joint_1"}, {order, "times[2] = 0.1"},
      {shape, "positions = 3x3"},          {infinite, "positions: must be finite"}};
  for (const auto& [traj, expected] : cases) {
    SCOPED_TRACE(expected);
    const auto error = input_error_of([&] { write_joint_trajectory_csv(path, traj); });
    ASSERT_TRUE(error);
    EXPECT_TRUE(contains(error->what(), path + ": " + expected));
  }
}

TEST(IoJointTrajectorySample, PiecewiseLinear) {
  JointTrajectory traj;
  traj.joint_names = {"a", "b"};
  traj.times = {0.0, 1.0, 3.0};
  traj.positions.resize(3, 2);
  traj.positions << 0.0, 10.0,  //
      2.0, 10.0,                //
      0.0, 4.0;
  const MatX q = sample_joint_trajectory(traj, {1.0, 0.0, 0.25, 2.0, 3.0, 2.5});
  ASSERT_EQ(q.rows(), 6);
  ASSERT_EQ(q.cols(), 2);
  MatX expected(6, 2);
  expected << 2.0, 10.0,  // knots are reproduced exactly, requests in any order
      0.0, 10.0,          //
      0.5, 10.0,          //
      1.0, 7.0,           //
      0.0, 4.0,           //
      0.5, 5.5;
  EXPECT_TRUE(q.isApprox(expected, 1e-15)) << q;
  EXPECT_EQ(q(0, 0), 2.0);
  EXPECT_EQ(q(4, 1), 4.0);
}

TEST(IoJointTrajectorySample, LinearMotionIsReproducedAtStepTimes) {
  // A trajectory that starts at t = h: the controls a rollout needs at t_1 … t_n.
  const double h = 0.1;
  const int n = 10;
  JointTrajectory traj;
  traj.joint_names = {"j"};
  traj.positions.resize(4, 1);
  traj.times = {h, 0.4, 0.7, n * h};
  for (int k = 0; k < 4; ++k) traj.positions(k, 0) = 2.0 * traj.times[k] - 1.0;
  std::vector<double> at;
  for (int i = 1; i <= n; ++i) at.push_back(i * h);
  const MatX q = sample_joint_trajectory(traj, at);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(q(i, 0), 2.0 * at[i] - 1.0, 1e-14) << "t = " << at[i];
}

TEST(IoJointTrajectorySample, OutsideTheRangeNamesFileAndTime) {
  const TempDir tmp;
  const std::string path = tmp.write("q.csv", "time,j\n0.1,0\n0.3,1\n");
  const JointTrajectory traj = read_joint_trajectory_csv(path);
  for (const double t : std::vector<double>{0.0, 0.30001, -INFINITY, NAN}) {
    SCOPED_TRACE(t);
    const auto error = input_error_of([&] { sample_joint_trajectory(traj, {0.2, t}); });
    ASSERT_TRUE(error);
    EXPECT_TRUE(contains(error->what(), path + ": time = "));
    EXPECT_TRUE(contains(error->what(), "outside the joint trajectory's time range [0.1, 0.3] s"));
  }
  // 3·0.1 = 0.30000000000000004 rounds past 0.3 and still counts as the last sample.
  const MatX last = sample_joint_trajectory(traj, {3 * 0.1});
  EXPECT_EQ(last(0, 0), 1.0);
}

TEST(IoJointTrajectorySample, SingleSample) {
  JointTrajectory traj;
  traj.joint_names = {"j", "k"};
  traj.times = {0.5};
  traj.positions = Eigen::RowVector2d(1.0, 2.0);
  const MatX q = sample_joint_trajectory(traj, {0.5, 0.5});
  EXPECT_EQ(q, (Eigen::Matrix2d() << 1.0, 2.0, 1.0, 2.0).finished());
  const auto error = input_error_of([&] { sample_joint_trajectory(traj, {0.6}); });
  ASSERT_TRUE(error);
  EXPECT_TRUE(contains(error->what(), "time = 0.6"));
}

}  // namespace
}  // namespace fling
