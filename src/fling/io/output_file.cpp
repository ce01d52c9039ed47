// SPDX-License-Identifier: MIT
#include "fling/io/output_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <locale>
#include <system_error>

#include "fling/core/error.hpp"

namespace fling {

void ensure_directory(const std::string& dir) {
  FLING_CHECK(!dir.empty(), "", "output directory", "", "is empty");
  std::error_code ec;
  const std::filesystem::path p(dir);
  if (std::filesystem::is_directory(p, ec)) return;
  std::filesystem::create_directories(p, ec);
  FLING_CHECK(!ec, dir, "", "", "cannot create output directory (", ec.message(), ")");
  FLING_CHECK(std::filesystem::is_directory(p, ec), dir, "", "", "output path exists but is not a directory");
}

std::string path_in(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

OutputFile::OutputFile(const std::string& path) : path_(path) {
  const std::filesystem::path p(path);
  const std::filesystem::path parent = p.parent_path();
  if (!parent.empty()) ensure_directory(parent.string());
  FLING_CHECK(!std::filesystem::is_directory(p), path, "", "", "is a directory, not a file to write");
  // Appended piece by piece: GCC 12's -Wrestrict misreads a chain of operator+ on temporaries here.
  std::string name = ".";
  name += p.filename().string();
  name += '.';
  name += std::to_string(::getpid());
  name += ".tmp";
  temporary_ = (parent / name).string();
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  FLING_CHECK(out_.is_open(), path, "", "", "cannot open file for writing (", temporary_, ")");
  out_.imbue(std::locale::classic());
  out_.precision(17);
}

OutputFile::~OutputFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
}

void OutputFile::close() {
  out_.flush();
  const bool ok = out_.good();
  out_.close();
  if (!(ok && !out_.fail())) {
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    throw InputError(path_, "", "", "writing the file failed (disk full or removed?)");
  }
  std::error_code ec;
  std::filesystem::rename(temporary_, path_, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    throw InputError(path_, "", "", "cannot move the written file into place (" + ec.message() + ")");
  }
  committed_ = true;
}

void write_text_file(const std::string& path, const std::string& text) {
  OutputFile file(path);
  file.stream() << text;
  file.close();
}

}  // namespace fling

namespace fling::detail {

std::string xml_escaped(std::string_view text) {
  std::string s;
  s.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&apos;"; break;
      default: s += c;
    }
  }
  return s;
}

void check_plain_name(std::string_view text, std::string_view forbidden, const std::string& file,
                      const std::string& field) {
  const std::string value(text);
  FLING_CHECK(!text.empty(), file, field, "", "is empty");
  const auto is_space = [](char c) { return c == ' ' || c == '\t'; };
  FLING_CHECK(!is_space(text.front()) && !is_space(text.back()), file, field, value,
              "has leading or trailing whitespace");
  for (char c : text) {
    FLING_CHECK(static_cast<unsigned char>(c) >= 32 && c != 127, file, field, value,
                "contains a control character");
    FLING_CHECK(forbidden.find(c) == std::string_view::npos, file, field, value, "must not contain '", c, "'");
  }
}

}  // namespace fling::detail
