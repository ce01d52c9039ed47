// SPDX-License-Identifier: MIT
#pragma once
/// Objective terms of trajectory optimization (Section III): each a function of a few states and controls
/// of one trajectory, with analytic value, gradient and Hessian.
///
/// Steps: x_k is the state at t_k = k·h (k = 0…n; x_0 and the history before it are fixed, not decision
/// dependent); u_k drives the step x_k → x_{k+1} and is the robot's configuration at t_{k+1} (k = 0…n−1);
/// u_{−1} is the initial configuration (fixed; the robot is at rest before t = 0, so u_{−2} = u_{−1}, …).
#include <string_view>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

/// What a term reads of one trajectory. Requires k within the ranges above.
struct TrajectoryRef {
  const std::vector<VecX>* states = nullptr;  ///< x_0 … x_n
  const VecX* state_before_start = nullptr;   ///< x_{−1} (= x_0 when starting at rest)
  const MatX* controls = nullptr;             ///< row k = u_k, k = 0…n−1 (n × n_c)
  const VecX* initial_controls = nullptr;     ///< u_{−1}
  double time_step = 0;                       ///< h, s
  const VecX* control_before_start = nullptr;  ///< u_{−2}; null or empty: at rest, = u_{−1}

  int num_steps() const { return static_cast<int>(controls->rows()); }
  int num_controls() const { return static_cast<int>(controls->cols()); }
  /// x_k for k ≥ −1.
  const VecX& x(int k) const { return k >= 0 ? (*states)[k] : *state_before_start; }
  /// u_k for any k ≤ n−1 (k = −2: control_before_start when given; other k < 0: the initial configuration).
  VecX u(int k) const {
    if (k >= 0) return controls->row(k).transpose();
    if (k == -2 && control_before_start && control_before_start->size() > 0) return *control_before_start;
    return *initial_controls;
  }
};

/// The decision-dependent variables a term reads, by step, ascending: states x_k with k ≥ 1 and controls
/// u_k with k ≥ 0. A term may also read fixed ones (x_0, u_{−1}); those are not listed.
struct Stencil {
  std::vector<int> states;
  std::vector<int> controls;
};

class ObjectiveTerm {
 public:
  virtual ~ObjectiveTerm() = default;
  virtual std::string_view name() const = 0;
  virtual Stencil stencil() const = 0;
  virtual double value(const TrajectoryRef& t) const = 0;
  /// ∂value/∂z for the stencil's variables stacked in stencil order, z = [x_{s_1}; …; x_{s_p}; u_{c_1}; …]
  /// (size 3·#nodes·p + n_c·q); overwrites g.
  virtual void gradient(const TrajectoryRef& t, VecX& g) const = 0;
  /// ∂²value/∂z² in the same stacking, appended as triplets (local indices; both triangles).
  virtual void hessian(const TrajectoryRef& t, Triplets& H) const = 0;
};

}  // namespace fling
