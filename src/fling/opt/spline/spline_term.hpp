// SPDX-License-Identifier: MIT
#pragma once
/// An objective term evaluated on the control spline itself (its exact derivatives at a fixed set of
/// times), so its value does not depend on the simulation's time step: the triplet of value, gradient and
/// Hessian over the flattened knots k = vec(K) (row-major, m·n_c; control_spline.hpp).
#include <string_view>

#include "fling/core/types.hpp"

namespace fling {

class SplineTerm {
 public:
  virtual ~SplineTerm() = default;
  virtual std::string_view name() const = 0;
  /// @param K knots, m × n_c (rad or m)
  virtual double value(const MatX& K) const = 0;
  /// Accumulates ∂value/∂k into g (m·n_c).
  virtual void add_gradient(const MatX& K, VecX& g) const = 0;
  /// Appends ∂²value/∂k² (both triangles, flattened indices); the pattern does not depend on K.
  virtual void add_hessian(const MatX& K, Triplets& H) const = 0;
};

}  // namespace fling
