// loads.hpp - the loads on the steel structure and the rope, by Newton-Euler from
// a solved state (q, q_dot, q_ddot and the cylinder forces of a Sample).
//
// The linkage is massless (as in the paper): the coupler F-G is a two-force
// member, and the rocker D-F carries the cylinder-2 force and the coupler force
// with no moment about D. Then
//   R_E = sum_{2,3,4} m_i (a_i - g) - F_G          (outer boom: sections 2, 3, cargo)
//   R_O = sum_{1..4}  m_i (a_i - g) - F_1 u_AB      (the whole boom)
//   T   = m4 (a_4 - g) . e_rope                    (cargo on its rope)
// with g = (0, -g) and a_i the accelerations of the centres of mass. The moment
// equations about E and O are not used here: tests check them against the
// Lagrange solution (tests/test_loads.cpp).
#pragma once

#include <Eigen/Core>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/linkage.hpp"

namespace jibsim {

struct Sample;

/// Accelerations of the points of the model [m/s^2], from q, q_dot, q_ddot.
struct PointAccelerations {
  Vec2 c1, knuckle, c2, c3, tip, cargo;
};
PointAccelerations point_accelerations(const Crane& crane, const Vec4& q, const Vec4& q_dot,
                                       const Vec4& q_ddot);

struct JointLoads {
  Vec2 reaction_O;       ///< force of the column on the first section at the pivot O [N]
  Vec2 reaction_E;       ///< force of the first section on the second at the knuckle E [N]
  Vec2 coupler_on_G;     ///< force of the coupler F-G on the second section at G [N]
  Vec2 cylinder1_on_B;   ///< force of cylinder 1 on the first section at B [N]
  double rope_tension;   ///< [N]; negative would mean a slack rope
};

/// Loads at one state. `q_ddot` and `force` must come from the same solution.
JointLoads joint_loads(const Crane& crane, const Vec4& q, const Vec4& q_dot, const Vec4& q_ddot,
                       const std::array<double, 3>& force);
/// The same with the linkage angles of the state known: `k2` is
/// cylinder2_kinematics(crane.linkage, beta - alpha), as an evaluation holds it. The same
/// loads to the bit, without solving the linkage again (the samples and the measures'
/// points of a run).
JointLoads joint_loads(const Crane& crane, const Vec4& q, const Vec4& q_dot, const Vec4& q_ddot,
                       const std::array<double, 3>& force, const Cylinder2Kinematics& k2);

}  // namespace jibsim
