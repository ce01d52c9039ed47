// SPDX-License-Identifier: MIT
// ParaView output of a mesh: the .vtu frames and .pvd collection parse back to what was written, bit for bit.
#include "fling/io/vtk_series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "fling/mesh/box_mesh.hpp"
#include "support/mesh_checks.hpp"
#include "support/xml_peek.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::data_array;
using testing::elements;
using testing::input_error_of;
using testing::read_text;
using testing::TempDir;

VecX rest_state(const TetMesh& mesh) { return Eigen::Map<const VecX>(mesh.rest.data(), 3 * mesh.num_nodes()); }

// States with digits that a 6- or 15-digit printout would lose.
std::vector<VecX> wobbling_states(const TetMesh& mesh, int count) {
  std::vector<VecX> states;
  const VecX rest = rest_state(mesh);
  for (int k = 0; k < count; ++k) {
    VecX x = rest;
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += std::sin(0.7 * k + 1.3 * i) / 3.0;
    states.push_back(x);
  }
  return states;
}

std::vector<double> as_vector(const VecX& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

TEST(IoVtkSeries, FramesAndCollectionParseBack) {
  const TempDir tmp;
  const TetMesh mesh = box_mesh(3, 2, 2, Vec3(1.0, 0.2, 0.2));
  const double h = 0.1;
  const std::vector<VecX> states = wobbling_states(mesh, 4);
  const std::string dir = tmp.path("out");
  const std::string pvd = write_vtk_series(dir, "rod", mesh, states, h);
  EXPECT_EQ(pvd, dir + "/rod.pvd");

  const std::string collection = read_text(pvd);
  EXPECT_EQ(testing::xml_structure_error(collection), "");
  const std::vector<testing::Attributes> datasets = elements(collection, "DataSet");
  ASSERT_EQ(datasets.size(), states.size());
  for (std::size_t k = 0; k < states.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const testing::Attributes& dataset = datasets[k];
    EXPECT_EQ(dataset.at("file"), vtk_frame_name("rod", static_cast<int>(k), ".vtu"));
    EXPECT_EQ(std::strtod(dataset.at("timestep").c_str(), nullptr), static_cast<double>(k) * h);

    const std::string vtu = read_text(dir + "/" + dataset.at("file"));
    EXPECT_EQ(testing::xml_structure_error(vtu), "");
    ASSERT_EQ(elements(vtu, "VTKFile").at(0).at("type"), "UnstructuredGrid");
    const testing::Attributes piece = elements(vtu, "Piece").at(0);
    EXPECT_EQ(piece.at("NumberOfPoints"), std::to_string(mesh.num_nodes()));
    EXPECT_EQ(piece.at("NumberOfCells"), std::to_string(mesh.num_tets()));
    EXPECT_EQ(data_array(vtu, "TimeValue"), std::vector<double>{static_cast<double>(k) * h});

    // Exact equality: the values must survive the text bit for bit.
    EXPECT_EQ(data_array(vtu, "Points", "Points"), as_vector(states[k]));
    const VecX displacement = states[k] - rest_state(mesh);
    EXPECT_EQ(data_array(vtu, "displacement"), as_vector(displacement));
    const VecX velocity = k == 0 ? VecX(VecX::Zero(states[0].size())) : VecX((states[k] - states[k - 1]) / h);
    EXPECT_EQ(data_array(vtu, "velocity"), as_vector(velocity));

    const std::vector<double> connectivity = data_array(vtu, "connectivity");
    const std::vector<double> offsets = data_array(vtu, "offsets");
    const std::vector<double> types = data_array(vtu, "types");
    ASSERT_EQ(connectivity.size(), 4u * mesh.num_tets());
    ASSERT_EQ(offsets.size(), static_cast<std::size_t>(mesh.num_tets()));
    ASSERT_EQ(types.size(), static_cast<std::size_t>(mesh.num_tets()));
    for (int t = 0; t < mesh.num_tets(); ++t) {
      for (int c = 0; c < 4; ++c) EXPECT_EQ(connectivity[4 * t + c], mesh.tets(t, c));
      EXPECT_EQ(offsets[t], 4 * (t + 1));
      EXPECT_EQ(types[t], 10);  // VTK_TETRA
    }
  }
}

TEST(IoVtkSeries, StateBeforeFirstGivesTheFirstVelocity) {
  const TempDir tmp;
  const TetMesh mesh = box_mesh(2, 2, 2, Vec3::Ones());
  const std::vector<VecX> states = wobbling_states(mesh, 2);
  const VecX before = states[0] - VecX::Constant(states[0].size(), 0.125);
  write_vtk_series(tmp.path("out"), "box", mesh, states, 0.5, before);
  const std::string vtu = read_text(tmp.path("out/box_0000.vtu"));
  const VecX velocity = (states[0] - before) / 0.5;
  EXPECT_EQ(data_array(vtu, "velocity"), as_vector(velocity));
}

TEST(IoVtkSeries, FullPrecisionNumbers) {
  const TempDir tmp;
  TetMesh point;
  point.rest = MatX3::Zero(2, 3);
  const double tricky[6] = {0.1 + 0.2, 1.0 / 3.0, 1e-300, -2.5e17, std::nextafter(1.0, 2.0),
                            std::numeric_limits<double>::denorm_min()};
  const VecX x = Eigen::Map<const VecX>(tricky, 6);
  write_vtk_series(tmp.path("out"), "p", point, {x}, 1.0);
  const std::vector<double> back = data_array(read_text(tmp.path("out/p_0000.vtu")), "Points", "Points");
  ASSERT_EQ(back.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(std::memcmp(&back[i], &tricky[i], sizeof(double)), 0) << tricky[i];
}

TEST(IoVtkSeries, PointMassesAreVertexCells) {
  const TempDir tmp;
  TetMesh masses;  // no tets: two point masses
  masses.rest.resize(2, 3);
  masses.rest << 0, 0, 0, 1, 0, 0;
  const VecX x = Eigen::Map<const VecX>(masses.rest.data(), 6);
  write_vtk_series(tmp.path("out"), "masses", masses, {x, x}, 0.01);
  const std::string vtu = read_text(tmp.path("out/masses_0001.vtu"));
  EXPECT_EQ(testing::xml_structure_error(vtu), "");
  const testing::Attributes piece = elements(vtu, "Piece").at(0);
  EXPECT_EQ(piece.at("NumberOfPoints"), "2");
  EXPECT_EQ(piece.at("NumberOfCells"), "2");
  EXPECT_EQ(data_array(vtu, "connectivity"), (std::vector<double>{0, 1}));
  EXPECT_EQ(data_array(vtu, "offsets"), (std::vector<double>{1, 2}));
  EXPECT_EQ(data_array(vtu, "types"), (std::vector<double>{1, 1}));  // VTK_VERTEX
  EXPECT_EQ(elements(read_text(tmp.path("out/masses.pvd")), "DataSet").size(), 2u);
}

TEST(IoVtkSeries, CreatesMissingDirectories) {
  const TempDir tmp;
  const TetMesh mesh = box_mesh(2, 2, 2, Vec3::Ones());
  const std::string dir = tmp.path("a/b/c");
  write_vtk_series(dir, "box", mesh, {rest_state(mesh)}, 0.1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/box_0000.vtu"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/box.pvd"));
}

TEST(IoVtkSeries, UnwritableDirectoryNamesThePath) {
  const TempDir tmp;
  const TetMesh mesh = box_mesh(2, 2, 2, Vec3::Ones());
  // A directory below a regular file cannot be created (even by root, unlike a permission check).
  const std::string file = tmp.write("not_a_dir", "x");
  const std::string dir = file + "/out";
  const auto error = input_error_of([&] { write_vtk_series(dir, "box", mesh, {rest_state(mesh)}, 0.1); });
  ASSERT_TRUE(error);
  EXPECT_TRUE(contains(error->what(), dir));
  EXPECT_TRUE(contains(error->what(), "cannot create output directory"));

  const auto on_file = input_error_of([&] { write_vtk_series(file, "box", mesh, {rest_state(mesh)}, 0.1); });
  ASSERT_TRUE(on_file);
  EXPECT_TRUE(contains(on_file->what(), file));
}

TEST(IoVtkSeries, BadInputNamesTheField) {
  const TempDir tmp;
  const TetMesh mesh = box_mesh(2, 2, 2, Vec3::Ones());
  const VecX x = rest_state(mesh);
  const VecX short_state = x.head(x.size() - 3);
  const auto size = input_error_of([&] { write_vtk_series(tmp.path("o"), "box", mesh, {x, short_state}, 0.1); });
  ASSERT_TRUE(size);
  EXPECT_TRUE(contains(size->what(), "states[1] = 21"));
  const auto h = input_error_of([&] { write_vtk_series(tmp.path("o"), "box", mesh, {x}, 0.0); });
  ASSERT_TRUE(h);
  EXPECT_TRUE(contains(h->what(), "time_step"));
  const auto name = input_error_of([&] { write_vtk_series(tmp.path("o"), "a/b", mesh, {x}, 0.1); });
  ASSERT_TRUE(name);
  EXPECT_TRUE(contains(name->what(), "series name = a/b"));
}

}  // namespace
}  // namespace fling
