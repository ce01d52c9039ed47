// SPDX-License-Identifier: MIT
#pragma once
/// What fling's CSV readers (joint trajectories, markers, captured motion) share: the lines that count,
/// their comma-separated fields, and finite numbers. Each reader reads its file with read_input_file
/// (core/input_file.hpp) and names its own fields in its messages.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fling {

/// A line of a CSV text that is neither blank nor a comment (first character '#'), trimmed of blanks.
struct CsvLine {
  std::string_view text;  ///< points into the text given to csv_lines
  int number = 0;         ///< 1-based line number in the file
};

/// The lines of `text` that count, in order; a UTF-8 byte-order mark before the first is dropped.
std::vector<CsvLine> csv_lines(std::string_view text);

/// The comma-separated fields of `line`, each trimmed of blanks (a trailing comma gives an empty last
/// field); the views point into `line`.
std::vector<std::string_view> csv_fields(std::string_view line);

/// `token` as a finite number (decimal or scientific; a leading '+' allowed), or nothing: empty text,
/// trailing characters, inf and nan are not numbers here.
std::optional<double> finite_number(std::string_view token);

/// finite_number(token), or an InputError(file, field, the token shown, "expected a finite number").
double csv_number(std::string_view token, const std::string& file, const std::string& field);

/// `text` made safe to quote in a one-line message: control characters as '?', at most 40 characters.
std::string shown_token(std::string_view text);

}  // namespace fling
