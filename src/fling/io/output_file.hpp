// SPDX-License-Identifier: MIT
#pragma once
/// Pieces shared by the writers: creating the output directory, writing a text file atomically with
/// full-precision number formatting, and reporting a failed write as an InputError naming the path.
#include <fstream>
#include <string>
#include <string_view>

namespace fling {

/// Creates `dir` and its parents if missing. Throws InputError naming `dir` when it cannot be created or
/// exists but is not a directory.
void ensure_directory(const std::string& dir);

/// `dir/name` as a string (no normalization).
std::string path_in(const std::string& dir, const std::string& name);

/// A text file being written, atomically: the text goes to a temporary beside `path` and is renamed onto it
/// by close(), so `path` holds either its earlier content or the whole new one, never a part (a crash, a
/// kill or a full disk leaves at most a stray temporary). Doubles go out with 17 significant digits (they
/// read back bit for bit), in the classic locale. Construction creates the parent directory if missing and
/// throws InputError naming the directory or the path when that or opening the file fails.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();  ///< without close(): removes the temporary, `path` stays as it was
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ofstream& stream() { return out_; }
  const std::string& path() const { return path_; }

  /// Flushes, closes and renames the text into place; throws InputError naming the path when any write or
  /// the rename failed. Call it before the destructor: a destructor cannot report the error.
  void close();

 private:
  std::string path_;
  std::string temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically (OutputFile).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace fling

namespace fling::detail {

/// `text` with the five XML special characters (& < > " ') replaced by entities, for attribute values.
std::string xml_escaped(std::string_view text);

/// Throws InputError(file, field, text) unless `text` is non-empty, has no leading or trailing whitespace and
/// contains none of the characters in `forbidden` nor control characters: names that must survive a round trip
/// through a CSV header or a file name.
void check_plain_name(std::string_view text, std::string_view forbidden, const std::string& file,
                      const std::string& field);

}  // namespace fling::detail
