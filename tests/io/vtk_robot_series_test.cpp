// SPDX-License-Identifier: MIT
// ParaView output of a robot: a stick figure of link origins and parent → child lines, with the link axes.
#include "fling/io/vtk_robot_series.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "fling/robot/kinematics.hpp"
#include "fling/robot/urdf_loader.hpp"
#include "support/mesh_checks.hpp"
#include "support/robot_cases.hpp"
#include "support/xml_peek.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::data_array;
using testing::elements;
using testing::read_text;

TEST(IoRobotSeries, ParentLinksFollowTheJoints) {
  const RobotModel model = load_urdf(testing::planar3_urdf());
  const std::vector<int> parents = parent_links(model);
  ASSERT_EQ(parents.size(), model.links.size());
  EXPECT_EQ(parents[0], -1);
  for (const Joint& joint : model.joints) EXPECT_EQ(parents[joint.child_link], joint.parent_link) << joint.name;
}

TEST(IoRobotSeries, StickFigureParsesBack) {
  const testing::TempDir tmp;
  const RobotModel model = load_urdf(testing::planar3_urdf());
  const std::vector<int> parents = parent_links(model);
  RobotData data(model);
  std::vector<std::vector<Eigen::Isometry3d>> frames;
  for (int k = 0; k < 3; ++k) {
    const VecX u = VecX::Constant(model.num_controlled(), 0.3 * k + 0.1);
    forward_kinematics(model, u, data);
    frames.push_back(data.link_frames);
  }
  const double h = 0.02;
  const std::string pvd = write_robot_series(tmp.path("out"), "robot", frames, parents, h);

  const std::vector<testing::Attributes> datasets = elements(read_text(pvd), "DataSet");
  ASSERT_EQ(datasets.size(), frames.size());
  const int num_links = static_cast<int>(model.links.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(std::strtod(datasets[k].at("timestep").c_str(), nullptr), static_cast<double>(k) * h);
    EXPECT_EQ(datasets[k].at("file"), "robot_000" + std::to_string(k) + ".vtp");
    const std::string vtp = read_text(tmp.path("out/" + datasets[k].at("file")));
    EXPECT_EQ(testing::xml_structure_error(vtp), "");
    const testing::Attributes piece = elements(vtp, "Piece").at(0);
    EXPECT_EQ(piece.at("NumberOfPoints"), std::to_string(num_links));
    EXPECT_EQ(piece.at("NumberOfLines"), std::to_string(num_links - 1));  // a tree: every link but the root

    const std::vector<double> points = data_array(vtp, "Points", "Points");
    const std::vector<double> z_axes = data_array(vtp, "z_axis");
    const std::vector<double> x_axes = data_array(vtp, "x_axis");
    ASSERT_EQ(points.size(), 3u * num_links);
    ASSERT_EQ(z_axes.size(), 3u * num_links);
    for (int l = 0; l < num_links; ++l)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(points[3 * l + c], frames[k][l].translation()[c]);
        EXPECT_EQ(x_axes[3 * l + c], frames[k][l].linear()(c, 0));
        EXPECT_EQ(z_axes[3 * l + c], frames[k][l].linear()(c, 2));
      }

    const std::vector<double> lines = data_array(vtp, "connectivity", "Lines");
    ASSERT_EQ(lines.size(), 2u * (num_links - 1));
    for (std::size_t i = 0; i < lines.size(); i += 2)
      EXPECT_EQ(parents[static_cast<int>(lines[i + 1])], lines[i]) << "line " << i / 2 << " is not parent → child";
    EXPECT_EQ(data_array(vtp, "offsets", "Lines").back(), lines.size());
  }
}

TEST(IoRobotSeries, BadParentsAndLinkCountsAreNamed) {
  const testing::TempDir tmp;
  const std::vector<std::vector<Eigen::Isometry3d>> frames(2, std::vector<Eigen::Isometry3d>(2));
  const auto self = testing::input_error_of([&] { write_robot_series(tmp.path("o"), "r", frames, {-1, 1}, 0.1); });
  ASSERT_TRUE(self);
  EXPECT_TRUE(contains(self->what(), "parent_of_link[1] = 1"));
  const auto count = testing::input_error_of([&] { write_robot_series(tmp.path("o"), "r", frames, {-1}, 0.1); });
  ASSERT_TRUE(count);
  EXPECT_TRUE(contains(count->what(), "link_frames_per_frame[0] = 2"));
}

}  // namespace
}  // namespace fling
