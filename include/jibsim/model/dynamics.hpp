// dynamics.hpp - the crane's rigid-body mechanics from the Lagrangian (1)-(6).
//
// Generalized coordinates q = (alpha, beta, u3, nu): absolute angles of the
// first and second jib sections from the x axis [rad], telescope extension [m],
// rope angle from the vertical [rad]. The Lagrange equations (4) are written as
//
//     M(q) q_ddot + h(q, q_dot) + G(q) = Q
//
// with M the mass matrix, h the velocity-squared (Coriolis and centripetal)
// terms that the printed (10) hides inside x_ddot, y_ddot (docs/MODEL.md §10, deviation 4),
// G = dV/dq the gravity forces and Q the generalized cylinder forces. The
// telescope's centre of mass does not swing with the cargo (docs/MODEL.md §10, deviation 1).
// M, h and G are hand-derived closed forms (docs/MODEL.md, "Equations of
// motion"), tested against an assembly from body-point Jacobians and against
// complex-step derivatives of the Lagrangian (tests/test_dynamics.cpp).
#pragma once

#include <Eigen/Core>

#include "jibsim/model/crane.hpp"

namespace jibsim {

using Vec2 = Eigen::Vector2d;
/// The 2-D cross product a.x b.y - a.y b.x: the z component of (a, 0) x (b, 0).
inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

/// Indices into q.
enum Coordinate : int { kAlpha = 0, kBeta = 1, kU3 = 2, kNu = 3 };

/// M, h and G at one state.
struct MechanicsTerms {
  Mat4 M;  ///< mass matrix [kg, kg m, kg m^2 by entry]
  Vec4 h;  ///< velocity-squared terms [N m | N]
  Vec4 G;  ///< gravity forces dV/dq [N m | N]
};

/// Closed-form M, h, G of (4)-(6).
void mechanics_terms(const Crane& crane, const Vec4& q, const Vec4& q_dot, MechanicsTerms& out);

/// Positions of the points of the model in the plane of reach, origin at the pivot O [m].
struct BodyPoints {
  Vec2 c1;     ///< centre of mass of the first section, (1)
  Vec2 knuckle;  ///< knuckle E, tip of the first section
  Vec2 c2;     ///< centre of mass of the second section, (2)
  Vec2 c3;     ///< centre of mass of the telescope, (3) as corrected
  Vec2 tip;    ///< boom tip, where the rope hangs
  Vec2 cargo;  ///< the cargo, (3)
};
BodyPoints body_points(const Crane& crane, const Vec4& q);

/// Kinetic energy (5) [J].
double kinetic_energy(const Crane& crane, const Vec4& q, const Vec4& q_dot);
/// Potential energy (6) [J].
double potential_energy(const Crane& crane, const Vec4& q);

}  // namespace jibsim
