// SPDX-License-Identifier: MIT
#pragma once
/// Backward-difference accelerations, the paper's BDF1 and BDF2 (Section II-A):
///   ẍ_i = (Σ_{j=0..k} c_j x_{i−j}) / h²,
///   BDF1: c = (1, −2, 1)        — implicit Euler;
///   BDF2: c = (2, −5, 4, −1)    — second-order accurate.
/// Each implicit step solves g = M ẍ_i + ∇W(x_i) = 0 as the minimization of the incremental potential
///   U(x) = h²/(2c₀) ẍᵀ M ẍ + W(x),
/// whose gradient is exactly g (the 1/c₀ matters for BDF2, where c₀ = 2) and Hessian (c₀/h²) M + ∇²W.
///
/// Mass-proportional (Rayleigh α) damping, the force −ζ M ẋ (a light sheet's air drag), uses the scheme's
/// own velocity ẋ_i = (Σ_j b_j x_{i−j}) / h — BDF1: b = (1, −1), BDF2: b = (3/2, −2, 1/2) — and folds
/// into the same stencil: g = M (ẍ + ζ ẋ) + ∇W has c_j + ζ h b_j in place of c_j, so every consumer of c
/// (the step, its derivatives, DDP, collocation) sees the damped dynamics and the step stays a minimization.
#include <string>
#include <vector>

namespace fling {

struct BdfScheme {
  std::string name;
  std::vector<double> c;  ///< c₀ … c_k (damping included); undamped: Σ c_j = 0 and Σ j c_j = 0 (consistency)
  std::vector<double> b;  ///< the velocity stencil b₀ … (at most k + 1 entries); Σ b_j = 0
  double damping = 0.0;   ///< ζ, 1/s, already folded into c

  /// k: how many previous states a step reads (x_{i−1} … x_{i−k}).
  int history_size() const { return static_cast<int>(c.size()) - 1; }
  /// Weight of M in ∂g/∂x_i: c₀/h².
  double inertia_weight(double h) const { return c[0] / (h * h); }

  /// This scheme with damping ζ ≥ 0 (1/s) at time step h: c_j += ζ h b_j. Throws if already damped.
  BdfScheme with_damping(double zeta, double h) const;

  static BdfScheme bdf1();
  static BdfScheme bdf2();
};

/// "bdf1" or "bdf2"; throws InputError naming `field`.
BdfScheme parse_bdf_scheme(const std::string& name, const std::string& field);

}  // namespace fling
