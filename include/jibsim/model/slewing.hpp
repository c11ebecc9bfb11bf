// slewing.hpp - the slewing crane: the column turns the jib system about the vertical
// axis (slew angle phi) and the cargo swings out of the boom plane (psi) as well as in it
// (nu). Six generalized coordinates q = (alpha, beta, u3, nu, phi, psi); the planar
// model is its limit at phi fixed and psi = 0 (docs/MODEL.md, "The slewing crane").
//
// Frames: world Z up, origin on the slewing axis at the height of the pivot O. The boom
// plane at slew angle phi holds e_r = (cos phi, sin phi, 0) and Z, e_t = (-sin phi,
// cos phi, 0). O lies at radius `offset` on e_r; a point of the planar coordinates (x
// from O along the plane, y up) is at (offset + x) e_r + y Z. The cargo hangs from the
// tip at dr = l3 sin(nu) cos(psi) along e_r, dt = l3 sin(psi) along e_t, dz = -l3
// cos(nu) cos(psi).
//
// Kinetic energy: each section a slender rod in the boom plane, 1/2 m |v_c|^2 + 1/2 J_c
// (theta_dot^2 + phi_dot^2 cos^2 theta) with theta its angle (alpha or beta) and J_c its
// inertia about its centre (J1 - m1 (l1/2)^2 for the first, whose J1 is about O); the
// cargo a point mass; the column and what turns with it, booms excluded, 1/2 J0
// phi_dot^2. Potential energy as the planar model's. A J1 below m1 (l1/2)^2 gives a
// negative J_c and an indefinite mass matrix: J1 >= m1 (l1/2)^2 is a precondition of
// these functions, which the scenario's validation (validate, src/model/scenario.cpp)
// must hold to when slewing is enabled.
#pragma once

#include <limits>

#include <Eigen/Core>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/dynamics.hpp"  // Coordinate: the indices of the first four coordinates

namespace jibsim {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Indices of the slewing coordinates in q = (alpha, beta, u3, nu, phi, psi); the first
/// four are dynamics.hpp's Coordinate.
enum SlewCoordinate : int { kPhi = 4, kPsi = 5 };

/// The crane's valves: the three cylinders' (0, 1, 2), then the slew drive's, kSlewValve.
inline constexpr int kValves = 4, kSlewValve = 3;

/// The slewing column and its drive (the [slewing] table of a scenario).
struct Slewing {
  bool enabled = false;  ///< a [slewing] table was given: the six-coordinate model
  double j0 = 0.0;       ///< J0, the column and what turns with it about the slewing axis, booms excluded [kg m^2]
  double offset = 0.0;   ///< r0, radius of the pivot O from the slewing axis [m]
  /// The column and what slews with it, booms excluded [kg]; its centre of gravity on
  /// the slewing axis at P. Enters the stability against overturning only (stability.hpp):
  /// the column's weight acts on the vehicle, not on the jib's dynamics.
  double column_mass = 0.0;
  /// The slew drive as a fourth drive with the characteristic (23): `area` is the
  /// displacement D referred to the slew angle [m^3/rad], the rod speed is phi_dot, the
  /// force a torque [N m]; qmax, direction, spool, pressure_limit, relief, deadband,
  /// spool lag, leakage and friction keys as a cylinder's (friction as torque).
  Cylinder drive;
  /// The slewing bearing's static ratings: the largest |tilting moment| (BearingLoads::
  /// tilting_moment) and |axial force| (BearingLoads::axial_force) it carries [N m], [N];
  /// 0 = not rated. A rated bearing limits the load chart's capacity (docs/STUDIES.md §4).
  double bearing_moment_rating = 0.0;
  double bearing_axial_rating = 0.0;
  double phi_min = -std::numeric_limits<double>::infinity();  ///< end stop [rad]
  double phi_max = std::numeric_limits<double>::infinity();   ///< end stop [rad]
};

/// M, h and G of the six-coordinate Lagrangian at one state, as MechanicsTerms:
/// M q_ddot + h + G = Q (docs/MODEL.md (S6)-(S9)). Closed forms; at psi = psi_dot =
/// phi_dot = 0 the block over (alpha, beta, u3, nu) is mechanics_terms' to the bit.
struct SlewingTerms {
  Mat6 M;  ///< mass matrix [kg, kg m, kg m^2 by entry]
  Vec6 h;  ///< velocity-squared terms [N m | N]
  Vec6 G;  ///< gravity forces dV/dq [N m | N]
};
void slewing_terms(const Crane& crane, const Slewing& slewing, const Vec6& q, const Vec6& q_dot,
                   SlewingTerms& out);

/// The points of the model in the world frame [m], (S2): c3 the telescope's centre,
/// which does not swing with the cargo.
struct WorldPoints {
  Vec3 c1, knuckle, c2, c3, tip, cargo;
};
WorldPoints world_points(const Crane& crane, const Slewing& slewing, const Vec6& q);

/// Kinetic (S3) and potential (S4) energy of the slewing crane [J].
double slewing_kinetic_energy(const Crane& crane, const Slewing& slewing, const Vec6& q, const Vec6& q_dot);
double slewing_potential_energy(const Crane& crane, const Slewing& slewing, const Vec6& q);

/// The force and moment the jib system and the cargo exert on the column, about the
/// point P of the slewing axis at O's height, resolved in the boom plane's frame
/// (e_r, e_t, Z), from the accelerations of the run: Newton-Euler of the parts beyond
/// the column (the sections, the telescope and the cargo; the cylinders massless),
/// F = sum m_i (g - a_i), M_P = sum (r_i - P) x m_i (g - a_i) - sum dH_i/dt with H_i the
/// rods' angular momenta about their centres (docs/MODEL.md (S10)-(S12)). At rest the
/// axial force is the weight of the sections and the cargo and the tilting moment the
/// weights times their radii along e_r.
struct BearingLoads {
  double axial_force;      ///< -F.Z: positive pressing the column down [N]
  double radial_force;     ///< F.e_r: positive pulling the column outward, along the reach [N]
  double lateral_force;    ///< F.e_t: positive pulling the column toward +e_t, the sense of a positive slew [N]
  /// M_P.e_t, the moment in the boom plane: positive tipping the column's top outward,
  /// toward +e_r (the weight of an outreach) [N m]
  double tilting_moment;
  /// -M_P.e_r, the moment across the boom plane: positive tipping the column's top toward
  /// +e_t (a cargo at rest swung out of the plane by psi > 0 gives m4 g l3 sin psi) [N m]
  double lateral_moment;
  /// -M_P.Z: the torque about +Z (counterclockwise seen from above) that the column
  /// applies to the parts beyond it; equals (M q_ddot + h + G)[phi] - J0 phi_ddot, the
  /// slew drive's torque less what the column's own inertia takes [N m]
  double slewing_torque;
};
BearingLoads bearing_loads(const Crane& crane, const Slewing& slewing, const Vec6& q, const Vec6& q_dot,
                           const Vec6& q_ddot);

/// The rope's tension [N] from the cargo's world acceleration a_4 of the run, (S17):
/// T = m4 (g - a_4) . n, n the rope's unit vector from the tip to the cargo.
double slewing_rope_tension(const Crane& crane, const Slewing& slewing, const Vec6& q, const Vec6& q_dot,
                            const Vec6& q_ddot);

/// The rope's angle from the vertical, acos(cos nu cos psi), (S13): computed as an
/// atan2, exact to rounding near 0 as well, in [0, pi] [rad].
double rope_angle(double nu, double psi);

}  // namespace jibsim
