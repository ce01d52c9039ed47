// SPDX-License-Identifier: MIT
#pragma once
/// Helpers for mesh tests: temporary files, InputError capture, and geometric checks on a TetMesh.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "fling/core/error.hpp"
#include "fling/mesh/tet_mesh.hpp"

namespace fling::testing {

/// A fresh directory under the system temp directory, named after the running test; removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Writes `text` (bytes as given) to `name` inside the directory; returns the file's path.
  std::string write(const std::string& name, const std::string& text) const;
  /// Path of `name` inside the directory (the file need not exist).
  std::string path(const std::string& name) const;

 private:
  std::filesystem::path dir_;
};

/// The InputError `f` throws; a test failure and std::nullopt when it throws nothing or something else.
std::optional<InputError> input_error_of(const std::function<void()>& f);

/// Whether `text` contains `part` (with both shown on failure).
::testing::AssertionResult contains(const std::string& text, const std::string& part);

/// 1-based number of the first line of `text` that contains `needle` (0 when none does).
int line_of(const std::string& text, const std::string& needle);

/// `text` with its first occurrence of `from` replaced by `to`; a test failure when `from` does not occur.
std::string replaced(const std::string& text, const std::string& from, const std::string& to);

/// Sum of the tets' signed volumes, m³.
double total_volume(const TetMesh& mesh);
/// Smallest signed tet volume, m³ (positive when every tet is positively oriented).
double min_tet_volume(const TetMesh& mesh);
/// Total area of the boundary triangles, m².
double boundary_area(const TetMesh& mesh);
/// (1/3)∮ x·n dA over the boundary triangles: equals the volume exactly when they are closed and outward.
double enclosed_volume(const TetMesh& mesh);

/// How many tets share each triangle, summarized.
struct FaceSharing {
  int boundary = 0;  ///< triangles of exactly one tet
  int interior = 0;  ///< triangles of exactly two tets
  int other = 0;     ///< triangles of more than two tets (a non-manifold, non-conforming mesh)
};
FaceSharing face_sharing(const TetMesh& mesh);

}  // namespace fling::testing
