// SPDX-License-Identifier: MIT
#include "fling/io/motion_file.hpp"

#include <filesystem>

#include "fling/core/error.hpp"
#include "fling/io/c3d_reader.hpp"

namespace fling {

MotionData read_motion_file(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (extension == ".csv") return read_motion_csv(path);
  if (extension == ".c3d") return read_motion_c3d(path);
  throw InputError(path, "extension", extension, "expected a motion file .csv or .c3d");
}

}  // namespace fling
