// SPDX-License-Identifier: MIT
#pragma once
/// Captured motion from whichever file a lab hands over: the one entry point for recorded data, so every
/// format takes the same path into identification.
#include <string>

#include "fling/ident/motion_data.hpp"

namespace fling {

/// The motion in `path`, by its extension (case-insensitive): .csv by read_motion_csv, .c3d by read_motion_c3d.
/// @throws InputError naming the file and its extension for any other, and whatever the reader throws.
MotionData read_motion_file(const std::string& path);

}  // namespace fling
