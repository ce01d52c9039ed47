// SPDX-License-Identifier: MIT
// The browser viewer's data: the surface it draws, the JSON fields web/viewer/src reads, frame subsampling
// for big meshes, and a page that no data can break out of.
#include "fling/io/viewer_page.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fling/mesh/box_mesh.hpp"

namespace fling {
namespace {

using nlohmann::json;

ViewerData box_data(int frames) {
  const TetMesh mesh = box_mesh(3, 4, 5, Vec3(0.2, 0.3, 0.4));
  ViewerData d;
  d.name = "box";
  d.command = "solve";
  d.time_step = 0.025;
  d.surface = mesh.boundary;
  for (int k = 0; k < frames; ++k) {
    MatX3 x = mesh.rest;
    x.col(2).array() += 0.01 * k;
    d.states.push_back(VecX(Eigen::Map<const VecX>(x.data(), x.size())));
  }
  // A two-link arm: the root and a link 0.3 m above it, rotated about z by the frame index.
  d.link_names = {"base", "hand"};
  d.link_parents = {-1, 0};
  d.links_are_robot = true;
  for (int k = 0; k < frames; ++k) {
    Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
    hand.translate(Vec3(0, 0, 0.3)).rotate(Eigen::AngleAxisd(0.1 * k, Vec3::UnitZ()));
    d.link_frames.push_back({Eigen::Isometry3d::Identity(), hand});
  }
  d.planes = {{Vec3::UnitZ(), 0.0}};
  // A cable from the hand to node 59, its anchor rising with the hand's frame index.
  d.cables = {{59, 0.25, {}}};
  for (int k = 0; k < frames; ++k) d.cables[0].anchors.push_back(Vec3(0, 0, 0.3 + 0.01 * k));
  d.targets = {{"hit", "target", frames - 1, {0, 1}, {Vec3(0.1, 0.2, 0.3)}, Vec3::Zero()}};
  d.convergence = {{0, 10.0, 3.0}, {1, 0.5, 0.1}};
  d.predictions = {{"update at t = 0.05 s", 0.05, {Vec3(0.1, 0.2, 0.3), Vec3(0.1, 0.2, 0.31)}}};
  return d;
}

TEST(ViewerPage, SurfaceOfABoxIsItsBoundaryFacingOutwards) {
  const ViewerData d = box_data(2);
  // Two triangles per boundary square: 2·(2·3 + 2·4 + 3·4) for 3 × 4 × 5 nodes.
  ASSERT_EQ(d.surface.rows(), 2 * (2 * 3 + 2 * 4 + 3 * 4) * 2);
  const TetMesh mesh = box_mesh(3, 4, 5, Vec3(0.2, 0.3, 0.4));
  const Vec3 center(0.1, 0.15, 0.2);
  for (Eigen::Index f = 0; f < d.surface.rows(); ++f) {
    const Vec3 a = mesh.rest.row(d.surface(f, 0)), b = mesh.rest.row(d.surface(f, 1)), c = mesh.rest.row(d.surface(f, 2));
    const Vec3 normal = (b - a).cross(c - a);
    EXPECT_GT(normal.dot((a + b + c) / 3 - center), 0) << "triangle " << f << " faces inwards";
  }
}

TEST(ViewerPage, JsonHasWhatThePageReads) {
  const ViewerData d = box_data(3);
  const json j = json::parse(viewer_json(d));
  EXPECT_EQ(j["format"], "fling-viewer-1");
  EXPECT_EQ(j["name"], "box");
  EXPECT_EQ(j["frames"]["count"], 3);
  EXPECT_EQ(j["frames"]["stride"], 1);
  EXPECT_EQ(j["frames"]["steps"], json({0, 1, 2}));
  EXPECT_DOUBLE_EQ(j["frames"]["times"][2].get<double>(), 0.05);
  EXPECT_EQ(j["mesh"]["nodes"], 60);
  EXPECT_EQ(j["mesh"]["triangles"].size(), 3 * d.surface.rows());
  ASSERT_EQ(j["mesh"]["positions"].size(), 3u);
  EXPECT_EQ(j["mesh"]["positions"][2].size(), 180u);
  EXPECT_DOUBLE_EQ(j["mesh"]["positions"][2][2].get<double>(), 0.02);  // node 0's z in frame 2
  EXPECT_EQ(j["links"]["kind"], "robot");
  EXPECT_EQ(j["links"]["parents"], json({-1, 0}));
  ASSERT_EQ(j["links"]["frames"][1].size(), 14u);  // per link: origin and quaternion (x, y, z, w)
  EXPECT_DOUBLE_EQ(j["links"]["frames"][1][9].get<double>(), 0.3);  // the hand's z
  EXPECT_NEAR(j["links"]["frames"][1][12].get<double>(), std::sin(0.05), 1e-5);  // q.z of a 0.1 rad turn
  EXPECT_EQ(j["planes"][0]["normal"], json({0.0, 0.0, 1.0}));
  ASSERT_EQ(j["cables"].size(), 1u);
  EXPECT_EQ(j["cables"][0]["node"], 59);
  EXPECT_EQ(j["cables"][0]["rest_length"], 0.25);
  ASSERT_EQ(j["cables"][0]["anchors"].size(), 3u);  // one per frame
  EXPECT_EQ(j["cables"][0]["anchors"][2], json({0.0, 0.0, 0.32}));
  EXPECT_EQ(j["targets"][0]["name"], "hit");
  EXPECT_EQ(j["targets"][0]["step"], 2);
  EXPECT_EQ(j["targets"][0]["nodes"], json({0, 1}));
  EXPECT_EQ(j["convergence"].size(), 2u);
  EXPECT_EQ(j["convergence"][1]["objective"], 0.5);
  ASSERT_EQ(j["predictions"].size(), 1u);
  EXPECT_EQ(j["predictions"][0]["time"], 0.05);
  EXPECT_EQ(j["predictions"][0]["points"][1], json({0.1, 0.2, 0.31}));
}

TEST(ViewerPage, CoordinatesAreRoundedToTheResolution) {
  ViewerData d = box_data(1);
  d.states[0][0] = 0.123456789;
  const json j = json::parse(viewer_json(d));
  EXPECT_EQ(j["mesh"]["positions"][0][0].dump(), "0.12346");
}

TEST(ViewerPage, LargeResultsKeepEverySthFrameAndTheLast) {
  const ViewerData d = box_data(11);
  ViewerPageOptions options;
  options.max_position_values = 4 * 180;  // room for 4 frames of 60 nodes
  EXPECT_EQ(viewer_frame_stride(11, 180, options), 3);
  const json j = json::parse(viewer_json(d, options));
  EXPECT_EQ(j["frames"]["stride"], 3);
  EXPECT_EQ(j["frames"]["total"], 11);
  EXPECT_EQ(j["frames"]["steps"], json({0, 3, 6, 9, 10}));
  EXPECT_EQ(j["links"]["frames"].size(), 5u);
  EXPECT_EQ(j["cables"][0]["anchors"].size(), 5u);  // the cables' anchors follow the kept frames
}

TEST(ViewerPage, PageInlinesDataAndScriptAndCannotBeBrokenOutOf) {
  ViewerData d = box_data(2);
  d.description = "ends early </script><script>alert(1)</script>";
  const std::string page = viewer_page(d, "window.viewerRan = true;");
  EXPECT_NE(page.find("<script type=\"application/json\" id=\"fling-data\">"), std::string::npos);
  EXPECT_NE(page.find("<script>window.viewerRan = true;</script>"), std::string::npos);
  size_t closes = 0;
  for (size_t at = page.find("</script>"); at != std::string::npos; at = page.find("</script>", at + 1)) ++closes;
  EXPECT_EQ(closes, 2u);  // the data's and the viewer's, none from the description
  const size_t begin = page.find("id=\"fling-data\">") + 16;
  const json j = json::parse(page.substr(begin, page.find("</script>", begin) - begin));
  EXPECT_EQ(j["description"], d.description);  // \u003c reads back as '<'
  EXPECT_EQ(page.find("https://"), std::string::npos);  // nothing to fetch
}

}  // namespace
}  // namespace fling
