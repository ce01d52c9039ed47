// SPDX-License-Identifier: MIT
#pragma once
/// scenes/pendulum_hit_1.json and its plan on the nominal model (Newton, default options), each built once per
/// test executable: the small robot scene the plant, correction and real-robot tests run on.
#include "fling/scene/scene.hpp"

namespace fling::testing {

const Scene& pendulum_hit_1();
/// #steps × n_c.
const MatX& pendulum_hit_1_plan();

}  // namespace fling::testing
