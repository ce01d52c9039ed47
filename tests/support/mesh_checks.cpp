// SPDX-License-Identifier: MIT
#include "support/mesh_checks.hpp"

#include <Eigen/Geometry>  // cross
#include <algorithm>
#include <string>
#include <unistd.h>
#include <array>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace fling::testing {

TempDir::TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "_" + info->name() : "no_test";
  std::replace(name.begin(), name.end(), '/', '_');
  dir_ = std::filesystem::temp_directory_path() / ("fling_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string TempDir::write(const std::string& name, const std::string& text) const {
  const std::string p = path(name);
  std::ofstream out(p, std::ios::binary);
  out << text;
  EXPECT_TRUE(out.good()) << "cannot write " << p;
  return p;
}

std::string TempDir::path(const std::string& name) const { return (dir_ / name).string(); }

std::optional<InputError> input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return std::nullopt;
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) return n;
  return 0;
}

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' does not occur in the text";
    return text;
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

double total_volume(const TetMesh& mesh) {
  double v = 0.0;
  for (int t = 0; t < mesh.num_tets(); ++t) v += tet_volume(mesh.rest, mesh.tets, t);
  return v;
}

double min_tet_volume(const TetMesh& mesh) {
  double v = std::numeric_limits<double>::infinity();
  for (int t = 0; t < mesh.num_tets(); ++t) v = std::min(v, tet_volume(mesh.rest, mesh.tets, t));
  return v;
}

namespace {
Vec3 corner(const TetMesh& mesh, int f, int k) { return mesh.rest.row(mesh.boundary(f, k)).transpose(); }
}  // namespace

double boundary_area(const TetMesh& mesh) {
  double a = 0.0;
  for (int f = 0; f < mesh.boundary.rows(); ++f) {
    const Vec3 e1 = corner(mesh, f, 1) - corner(mesh, f, 0);
    const Vec3 e2 = corner(mesh, f, 2) - corner(mesh, f, 0);
    a += 0.5 * e1.cross(e2).norm();
  }
  return a;
}

double enclosed_volume(const TetMesh& mesh) {
  // For a flat triangle, ∫ x·n dA = (centroid · area-weighted normal); summed and divided by 3.
  double v = 0.0;
  for (int f = 0; f < mesh.boundary.rows(); ++f) {
    const Vec3 a = corner(mesh, f, 0);
    const Vec3 b = corner(mesh, f, 1);
    const Vec3 c = corner(mesh, f, 2);
    const Vec3 area_normal = 0.5 * (b - a).cross(c - a);
    const Vec3 centre = (a + b + c) / 3.0;
    v += centre.dot(area_normal) / 3.0;
  }
  return v;
}

FaceSharing face_sharing(const TetMesh& mesh) {
  std::map<std::array<int, 3>, int> count;
  static constexpr int kFaces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (int t = 0; t < mesh.num_tets(); ++t)
    for (const auto& f : kFaces) {
      std::array<int, 3> key{mesh.tets(t, f[0]), mesh.tets(t, f[1]), mesh.tets(t, f[2])};
      std::sort(key.begin(), key.end());
      ++count[key];
    }
  FaceSharing s;
  for (const auto& [face, n] : count) (n == 1 ? s.boundary : n == 2 ? s.interior : s.other) += 1;
  return s;
}

}  // namespace fling::testing
