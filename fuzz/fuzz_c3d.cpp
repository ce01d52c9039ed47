// SPDX-License-Identifier: MIT
// Fuzz target: a C3D motion-capture file (binary) through the header, the parameter chain and the frames, and
// the invariants MotionData promises: one row per time, times strictly increasing, 3 columns per marker.
#include "fling/io/c3d_reader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fling::fuzz::expect_only_input_errors([&] {
    const fling::MotionData d = fling::read_motion_c3d_bytes(fling::fuzz::text_of(data, size), "fuzz.c3d");
    if (d.values.rows() != d.times.size() || d.values.cols() != 3 * d.num_markers()) __builtin_trap();
    for (Eigen::Index k = 1; k < d.times.size(); ++k)
      if (!(d.times[k] > d.times[k - 1])) __builtin_trap();
    d.num_observed();
  });
  return 0;
}
