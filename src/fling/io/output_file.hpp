// SPDX-License-Identifier: MIT
#pragma once
/// Pieces shared by the io writers: creating the output directory, opening a text file with full-precision
/// number formatting, and reporting a failed write as an InputError naming the path. Internal to io/: not part
/// of the public API.
#include <fstream>
#include <string>
#include <string_view>

namespace fling::detail {

/// Creates `dir` and its parents if missing. Throws InputError naming `dir` when it cannot be created or
/// exists but is not a directory.
void ensure_directory(const std::string& dir);

/// `dir/name` as a string (no normalization).
std::string path_in(const std::string& dir, const std::string& name);

/// A text file being written. Doubles go out with 17 significant digits (they read back bit for bit), in the
/// classic locale. Construction creates the parent directory if missing and throws InputError naming the
/// directory or the path when that or opening the file fails.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);

  std::ofstream& stream() { return out_; }
  const std::string& path() const { return path_; }

  /// Flushes and closes; throws InputError naming the path when any write failed. Call it before the
  /// destructor: a destructor cannot report the error.
  void close();

 private:
  std::string path_;
  std::ofstream out_;
};

/// `text` with the five XML special characters (& < > " ') replaced by entities, for attribute values.
std::string xml_escaped(std::string_view text);

/// Throws InputError(file, field, text) unless `text` is non-empty, has no leading or trailing whitespace and
/// contains none of the characters in `forbidden` nor control characters: names that must survive a round trip
/// through a CSV header or a file name.
void check_plain_name(std::string_view text, std::string_view forbidden, const std::string& file,
                      const std::string& field);

}  // namespace fling::detail
