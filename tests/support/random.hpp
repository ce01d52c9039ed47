// SPDX-License-Identifier: MIT
#pragma once
/// Reproducible random inputs for derivative tests.
#include <random>

#include "fling/core/types.hpp"

namespace fling::testing {

/// A generator seeded from the test's name, so every test sees the same numbers on every run.
std::mt19937& rng();
double uniform(double lo, double hi);
VecX uniform_vector(int n, double lo, double hi);
Mat3 random_rotation();

}  // namespace fling::testing
