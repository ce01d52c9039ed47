// SPDX-License-Identifier: MIT
#pragma once
/// Compressible neo-Hookean material, the paper's Eq. 1:
///   Ψ(F) = μ/2 (tr(FᵀF) − 3) − μ ln J + κ/2 (ln J)²,  J = det F,
/// with shear modulus μ and κ (Pa). In the small-strain limit Ψ ≈ μ ε:ε + κ/2 (tr ε)², so κ plays the role of
/// Lamé's first parameter λ (not the bulk modulus): E = μ(3κ + 2μ)/(κ + μ), ν = κ / (2(κ + μ)).
/// Per-element kernels on fixed-size types; F is a 3×3 deformation gradient, vec(F) is column-major.
#include "fling/core/types.hpp"

namespace fling {

/// Ψ(F), J/m³. +inf when det F ≤ 0.
double neo_hookean_energy(const Mat3& F, double mu, double kappa);
/// First Piola–Kirchhoff stress P = ∂Ψ/∂F = μ(F − F⁻ᵀ) + κ ln J F⁻ᵀ, Pa. Requires det F > 0.
Mat3 neo_hookean_stress(const Mat3& F, double mu, double kappa);
/// ∂²Ψ/∂vec(F)², 9×9, Pa. Requires det F > 0.
Mat9 neo_hookean_hessian(const Mat3& F, double mu, double kappa);
/// d/dε ∂²Ψ/∂vec(F)²(F + ε dF) at ε = 0: the third derivative of Ψ contracted with dF, 9×9, symmetric, Pa.
/// Analytic (see the .cpp); requires det F > 0.
Mat9 neo_hookean_hessian_directional(const Mat3& F, const Mat3& dF, double mu, double kappa);

/// What a linear tetrahedron keeps from its rest shape.
struct TetRest {
  Eigen::Matrix<double, 4, 3> shape_gradients;  ///< G = [−1 −1 −1; I]·Dm⁻¹: F = [x0 x1 x2 x3]·G
  double volume;                                 ///< rest volume, m³ (> 0)
};

/// Rest data of the tet with rest corners x0..x3 (positively oriented).
TetRest make_tet_rest(const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& x3);

/// Deformation gradient from the 4 corner positions X (3×4, columns are corners).
Mat3 deformation_gradient(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest);

/// V·Ψ(F(X)), J. +inf when inverted.
double tet_energy(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa);
/// ∂(V·Ψ)/∂X as a 12-vector ordered corner by corner (x0, y0, z0, x1, …).
Vec12 tet_gradient(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa);
/// tet_energy, and where it is finite tet_gradient into `gradient`, from one deformation gradient.
double tet_energy_and_gradient(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa,
                               Vec12& gradient);
/// ∂²(V·Ψ)/∂X², 12×12, same ordering; with `project`, ∂²Ψ/∂F² is projected to PSD first (so is the result).
Mat12 tet_hessian(const Eigen::Matrix<double, 3, 4>& X, const TetRest& rest, double mu, double kappa, bool project);
/// d/dε ∂²(V·Ψ)/∂X²(X + ε dX) at ε = 0, 12×12, same ordering: the element's third derivative contracted with
/// the corner displacements dX (3×4). F is linear in X, so this is the 9×9 directional derivative of
/// ∂²Ψ/∂F² along dF = dX·G, mapped exactly as tet_hessian maps ∂²Ψ/∂F². Exact (never projected).
Mat12 tet_hessian_directional(const Eigen::Matrix<double, 3, 4>& X, const Eigen::Matrix<double, 3, 4>& dX,
                              const TetRest& rest, double mu, double kappa);

}  // namespace fling
