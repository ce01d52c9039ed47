// SPDX-License-Identifier: MIT
// Fuzz target: URDF text through urdfdom and the conversion to a RobotModel, then forward kinematics at a
// configuration inside the limits (so that a model the loader accepts is also one the kinematics can use).
#include <algorithm>
#include <cmath>

#include "fling/robot/kinematics.hpp"
#include "fling/robot/urdf_loader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fling::fuzz::expect_only_input_errors([&] {
    const fling::RobotModel model = fling::load_urdf_string(fling::fuzz::text_of(data, size), "fuzz.urdf");
    const fling::ControlLimits limits = fling::controlled_limits(model);
    fling::VecX q(model.num_controlled());
    for (int i = 0; i < q.size(); ++i) {
      const double lo = limits.lower[i], hi = limits.upper[i];
      q[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : std::clamp(0.0, lo, hi);
    }
    fling::RobotData robot_data(model);
    fling::forward_kinematics(model, q, robot_data);
  });
  return 0;
}
