// SPDX-License-Identifier: MIT
#pragma once
/// The decision variables a single-shooting solver iterates on: the per-step controls U, or with spline
/// controls (Problem::spline) the knots K, both flattened row by row, and the chain rule between them
/// (knot_objective.hpp). With per-step controls every map is the identity and nothing is added.
#include <optional>
#include <vector>

#include "fling/opt/problem.hpp"
#include "fling/opt/spline/spline_samples.hpp"

namespace fling {

class DecisionMap {
 public:
  /// Keeps a reference to `problem`, which must outlive the map.
  explicit DecisionMap(const Problem& problem);

  bool is_spline() const { return samples_.has_value(); }
  /// The shape of the decision matrix: n × n_c, or m × n_c for a spline.
  int rows() const;
  int cols() const { return problem_.num_controls(); }

  VecX flatten(const MatX& decision) const;
  MatX unflatten(const VecX& v) const;
  /// U(v) (n × n_c): v itself, or B K + F.
  MatX controls(const VecX& v) const;
  /// dO/dv from dO/dU (flattened) at v: dO/dU itself, or Bᵀ dO/dU + the spline terms' gradient.
  VecX gradient(const VecX& v, const VecX& dO_dU) const;
  /// The Hessian in v from one in U: H_U itself, or (B⊗I)ᵀ H_U (B⊗I) + the spline terms' Hessian.
  /// (Forms H_U, (n·n_c)²: Newton pulls the sensitivities back first, knot_hessian.hpp.)
  MatX hessian(const VecX& v, const MatX& H_U) const;
  /// Adds the spline terms' Hessian at v to a Hessian in the knots (nothing without a spline).
  void add_spline_terms_hessian(const VecX& v, MatX& H) const;
  /// The step map U = B K + F (requires is_spline()).
  const SplineSamples& samples() const { return *samples_; }
  /// Σ of the spline terms at v (0 without a spline); each one's value appended to `per_term` if given.
  double spline_terms(const VecX& v, std::vector<double>* per_term = nullptr) const;

 private:
  const Problem& problem_;
  std::optional<SplineSamples> samples_;
};

}  // namespace fling
