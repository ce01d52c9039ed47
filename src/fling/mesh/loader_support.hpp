// SPDX-License-Identifier: MIT
#pragma once
/// Pieces shared by the text mesh loaders (msh_reader, tetgen_reader): a reader that counts lines, number
/// parsing whose errors name file, field and value, and mesh assembly/validation that maps a rejected tet back
/// to the line it came from. Internal to mesh/: not part of the public API.
#include <array>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"

namespace fling::detail {

/// Reads a text line by line and counts lines (1-based) for error messages.
class LineReader {
 public:
  /// Reads `path` whole (read_input_file: a regular file of at most kMaxMeshInputBytes); throws InputError naming
  /// it when it cannot. Text from `comment` to the end of a line is dropped ('\0': no comments).
  explicit LineReader(const std::string& path, char comment = '\0');
  /// The lines of `text`; `path` names it in errors.
  LineReader(std::string text, const std::string& path, char comment);

  /// The next line that is not blank, trimmed (a trailing '\r' is whitespace). False at the end of the file.
  bool next(std::string& line);

  /// Number of the line last returned by next() (or of the last line read, at the end), 1-based.
  int line_number() const { return line_number_; }
  const std::string& path() const { return path_; }
  /// Size of the whole text, bytes: a bound on how many records it can hold.
  std::size_t size() const { return size_; }

 private:
  std::string path_;
  std::size_t size_;
  std::istringstream in_;
  char comment_;
  int line_number_ = 0;
};

/// Whitespace-separated tokens of `line`; the views point into `line`.
std::vector<std::string_view> split_tokens(std::string_view line);

/// `text` made safe to quote in a one-line message: at most 40 characters, non-printable bytes as '?'.
std::string shown(std::string_view text);

/// The whole of `token` as an integer; otherwise throws InputError(file, field, token, "expected <what>").
long long parse_integer(std::string_view token, const std::string& file, const std::string& field,
                        std::string_view what);

/// The whole of `token` as a finite real; otherwise throws InputError(file, field, token, "expected <what>").
double parse_real(std::string_view token, const std::string& file, const std::string& field, std::string_view what);

/// A mesh from `points` and `tets` (indices into `points`) that keeps only the points some tet uses, in their
/// original order, renumbered 0…n−1. Requires every index to be in range.
TetMesh assemble_used_nodes(const std::vector<Vec3>& points, const std::vector<std::array<int, 4>>& tets);

/// validate_tet_mesh(mesh, file); when it rejects tet t, the error is rethrown with field `tet_fields[t]`
/// (e.g. "$Elements line 37"), so the message points at the line of the file instead of the tet's index.
void validate_loaded_mesh(TetMesh& mesh, const std::string& file, const std::vector<std::string>& tet_fields);

}  // namespace fling::detail
