// SPDX-License-Identifier: MIT
// Fuzz target: a joint trajectory CSV (a scene's "controls"), read and then sampled at its ends and between.
#include <vector>

#include "fling/io/csv.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fling::fuzz::expect_only_input_errors([&] {
    const fling::JointTrajectory traj =
        fling::read_joint_trajectory_csv_text(fling::fuzz::text_of(data, size), "fuzz.csv");
    const double a = traj.times.front(), b = traj.times.back();
    fling::sample_joint_trajectory(traj, {a, b, 0.5 * (a + b), 0.25 * a + 0.75 * b});
  });
  return 0;
}
