// SPDX-License-Identifier: MIT
// Link poses as CSV: one row per link per frame, quaternions that give back the rotation.
#include "fling/io/robot_frames_csv.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "fling/core/types.hpp"
#include "support/mesh_checks.hpp"
#include "support/xml_peek.hpp"

namespace fling {
namespace {

double number(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST(IoLinkFramesCsv, OneRowPerLinkPerFrame) {
  const testing::TempDir tmp;
  const std::vector<std::string> links = {"base", "arm"};
  std::vector<std::vector<Eigen::Isometry3d>> frames;
  for (int k = 0; k < 3; ++k) {
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d arm = Eigen::Isometry3d::Identity();
    arm.translate(Vec3(1.0 / 3.0, k, -0.5)).rotate(Eigen::AngleAxisd(2.0 + k, Vec3(1, 2, 3).normalized()));
    frames.push_back({base, arm});
  }
  const double h = 0.1;
  write_link_frames_csv(tmp.path("frames.csv"), links, frames, h);
  const auto rows = testing::csv_rows(testing::read_text(tmp.path("frames.csv")));
  ASSERT_EQ(rows.size(), 1u + 3u * 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "link", "px", "py", "pz", "qw", "qx", "qy", "qz"}));
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 2; ++l) {
      SCOPED_TRACE("frame " + std::to_string(k) + ", link " + links[l]);
      const std::vector<std::string>& row = rows[1 + 2 * k + l];
      ASSERT_EQ(row.size(), 9u);
      EXPECT_EQ(number(row[0]), k * h);
      EXPECT_EQ(row[1], links[l]);
      const Eigen::Isometry3d& f = frames[k][l];
      for (int c = 0; c < 3; ++c) EXPECT_EQ(number(row[2 + c]), f.translation()[c]);
      const Eigen::Quaterniond q(number(row[5]), number(row[6]), number(row[7]), number(row[8]));
      EXPECT_GE(q.w(), 0.0);
      EXPECT_NEAR(q.norm(), 1.0, 1e-15);
      EXPECT_TRUE(q.toRotationMatrix().isApprox(f.linear(), 1e-15));
    }
}

TEST(IoLinkFramesCsv, BadInputIsNamed) {
  const testing::TempDir tmp;
  const std::string path = tmp.path("frames.csv");
  const std::vector<std::vector<Eigen::Isometry3d>> frames(1, std::vector<Eigen::Isometry3d>(2));
  const auto count = testing::input_error_of([&] { write_link_frames_csv(path, {"a"}, frames, 0.1); });
  ASSERT_TRUE(count);
  EXPECT_TRUE(testing::contains(count->what(), path + ": frames_per_step[0] = 2"));
  const auto name = testing::input_error_of([&] { write_link_frames_csv(path, {"a", "b,c"}, frames, 0.1); });
  ASSERT_TRUE(name);
  EXPECT_TRUE(testing::contains(name->what(), path + ": link_names[1] = b,c"));
}

}  // namespace
}  // namespace fling
