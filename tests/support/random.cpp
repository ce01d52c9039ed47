// SPDX-License-Identifier: MIT
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>
#include <string>

namespace fling::testing {

std::mt19937& rng() {
  static std::mt19937 gen;
  static std::string seeded_for;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "";
  if (name != seeded_for) {
    gen.seed(static_cast<unsigned>(std::hash<std::string>{}(name)));
    seeded_for = name;
  }
  return gen;
}

double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng()); }

VecX uniform_vector(int n, double lo, double hi) {
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = uniform(lo, hi);
  return v;
}

Mat3 random_rotation() {
  Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  q.normalize();
  return q.toRotationMatrix();
}

}  // namespace fling::testing
