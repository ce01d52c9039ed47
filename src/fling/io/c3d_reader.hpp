// SPDX-License-Identifier: MIT
#pragma once
/// Motion-capture data from a C3D file (https://www.c3d.org), the biomechanics labs' binary standard, as the
/// same MotionData a motion CSV gives, so recorded trials take the CSV's path through identification.
/// What is read: the 3-D points of every frame (int16 × POINT:SCALE or float, Intel, DEC or MIPS), their
/// labels and units; analog channels interleaved in the frames are skipped. docs/identification.md.
#include <cstddef>
#include <string>
#include <string_view>

#include "fling/ident/motion_data.hpp"

namespace fling {

/// Upper bound on a C3D file, bytes: analog channels at kHz make lab trials of hundreds of MB.
inline constexpr std::size_t kMaxC3dInputBytes = std::size_t{1} << 30;  ///< 1 GiB

/// Reads the C3D file at `path` (at most kMaxC3dInputBytes). The markers are POINT:LABELS, LABELS2, … in
/// order (a missing or empty label becomes "M<k>", k from 1); values are in m (POINT:UNITS mm, cm or m); a
/// sample whose 4th word (residual) is negative is missing (NaN). Times are k / POINT:RATE for the k-th
/// stored frame, k from 0: the first stored frame is t = 0 whatever its frame number in the trial, as
/// the scene's t = 0 is the start of the motion it is compared with.
/// @throws InputError(path, field, value, message) naming the header word ("header/key", …) or parameter
///         ("POINT:RATE", …) at fault: not a C3D file, a pointer or count past the end of the file, a rate
///         ≤ 0, unknown units, a non-finite float, no points or no frames.
MotionData read_motion_c3d(const std::string& path);

/// read_motion_c3d on the bytes of a file already in memory; `file` names it in errors (the fuzz target).
MotionData read_motion_c3d_bytes(std::string_view bytes, const std::string& file);

}  // namespace fling
