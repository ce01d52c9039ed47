// SPDX-License-Identifier: MIT
#pragma once
/// Small mechanical systems whose anchors a robot carries (RobotPoints), for the control-derivative tests
/// and, later, the optimizers' tests: registering one here gets it tested.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/opt/problem.hpp"
#include "fling/physics/mechanical_system.hpp"
#include "fling/robot/robot_points.hpp"

namespace fling::testing {

struct CarriedSystem {
  std::string name;  ///< valid as a GoogleTest name
  MechanicalSystem system;
  std::shared_ptr<const RobotPoints> points;  ///< anchor j of the system is point j
  VecX u0;  ///< the configuration at which the points were attached (n_c)
  VecX x0;  ///< the initial state (#nodes·3, m): the gripped nodes coincide with their points at u0
  TetMesh mesh;  ///< the object's mesh (no tets for a point mass)
};

/// `p` with viscous material damping η (Pa·s) on `mesh`'s tets: the same system, scheme, h and options.
Problem with_viscosity(const Problem& p, const TetMesh& mesh, double eta);
/// The same problem with rotation-free strain-rate damping η on `mesh` (the model rebuilt).
Problem with_strain_rate_viscosity(const Problem& p, const TetMesh& mesh, double eta);

inline void PrintTo(const CarriedSystem& c, std::ostream* os) { *os << c.name; }

/// A trajectory problem on a carried system, without objective terms: `steps` steps of `scheme` at time
/// step h from rest at x0, the controls starting at u0.
Problem carried_problem(const CarriedSystem& c, const BdfScheme& scheme, double h, int steps);

/// An elastic bar (5×2×2 nodes, 0.2 m, the paper's material, gravity) centred on the YuMi's left TCP at the
/// neutral configuration, both end faces coupled (Eq. 3, w = 1e4 N/m) to points of yumi_tcp_l that coincide
/// with them there. The left arm's 7 joints are the controls.
CarriedSystem yumi_gripped_bar();

/// A 0.1 kg point mass on a taut cable (L = 0.3 m, k = 1e3 N/m) hanging from the YuMi's left TCP, with
/// gravity: the paper's pendulum carried by the arm. `cable_transition`: the cable's δ (0: C¹ quadratic).
CarriedSystem yumi_tcp_pendulum(double cable_transition);
inline CarriedSystem yumi_tcp_pendulum() { return yumi_tcp_pendulum(0.0); }

/// A short whip: a rod (2×2×5 nodes, 0.02 × 0.02 × 0.2 m, the paper's foam, gravity) hanging from the YuMi's
/// left TCP, its top face coupled (Eq. 3, w = 1e3 N/m) to points of yumi_tcp_l; x0 is the rest shape.
CarriedSystem yumi_hanging_rod();

/// The rod's bottom face (the tip), for objectives.
std::vector<int> hanging_rod_tip(const CarriedSystem& rod);

std::vector<CarriedSystem> all_carried_systems();

}  // namespace fling::testing
