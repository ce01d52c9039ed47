// SPDX-License-Identifier: MIT
#pragma once
/// An append-only CSV file whose header is written once, when it is created.
#include <fstream>
#include <string>

namespace fling {

class CsvTable {
 public:
  CsvTable(const std::string& path, const std::string& header) : out_(path) {
    if (!out_) throw std::runtime_error("cannot write " + path);
    out_ << header << '\n';
  }
  void row(const std::string& line) { out_ << line << '\n' << std::flush; }

 private:
  std::ofstream out_;
};

/// A text field for CSV: quoted when it holds a comma or a quote.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace fling
