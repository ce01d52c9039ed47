// SPDX-License-Identifier: MIT
#pragma once
/// A one-sided penalty on an excess p ≥ 0 (contact penetration, joint-limit excess) whose curvature rises
/// smoothly from 0 to k over the transition δ, then stays k:
///
///   e(p) = 0                                          for p ≤ 0,
///   e(p) = k δ² (s⁴/4 − s⁵/10), s = p/δ,              for 0 ≤ p ≤ δ   (e'' = k (3s² − 2s³), smoothstep),
///   e(p) = 0.15 k δ² + k δ/2 (p − δ) + k/2 (p − δ)²   for p > δ       (the quadratic penalty, shifted).
///
/// It is C³: a step's solution x(u) has x'' through e''', and the optimizer's objective O(u) has a continuous
/// Hessian (what Newton's local convergence needs) only if e''' is continuous. δ = 0 gives k/2 p² (C¹).

namespace fling {

struct PenaltyValue {
  double e, de, d2e, d3e;  ///< e(p) and its first three derivatives, all continuous for δ > 0
};

/// @param p excess (≤ 0: inactive)   @param k curvature beyond δ (> 0)   @param delta transition δ ≥ 0
PenaltyValue smooth_penalty(double p, double k, double delta);

}  // namespace fling
