// SPDX-License-Identifier: MIT
#pragma once
/// The objective O(X, U) of trajectory optimization (Eq. 7a, 23a): a named collection of terms, in the
/// manner of Crocoddyl's cost sum (addCost). Each term carries its own weight, so the sum is unweighted:
/// a solver adds the terms' gradients and Hessians as they are. No solver code here.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fling/opt/objective_term.hpp"

namespace fling {

class Objective {
 public:
  struct Entry {
    std::string name;  ///< e.g. "target", "joint_acceleration"; several entries may share a name
    std::shared_ptr<const ObjectiveTerm> term;
  };

  /// Appends a term under `name` (requires a non-null term).
  void add(std::string name, std::shared_ptr<const ObjectiveTerm> term);

  /// Every term, in the order added: what solvers iterate over (each term's stencil says which stage
  /// and which lags it touches).
  const std::vector<Entry>& terms() const { return terms_; }
  int size() const { return static_cast<int>(terms_.size()); }
  bool empty() const { return terms_.empty(); }

  /// Σ of every term's value.
  double value(const TrajectoryRef& t) const;
  /// Per name, the sum of its terms' values, names in order of first appearance (a report).
  std::vector<std::pair<std::string, double>> values_by_name(const TrajectoryRef& t) const;

  /// The largest state step and control step any term reads as a decision variable (−1 when none): a
  /// trajectory must have at least this many steps.
  int max_state_step() const;
  int max_control_step() const;

 private:
  std::vector<Entry> terms_;
};

}  // namespace fling
