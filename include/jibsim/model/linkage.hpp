// linkage.hpp - cylinder lengths of the two jib drives and their derivatives.
//
// U1(alpha) is the triangle A-O-B of (11). U2(gamma), gamma = beta - alpha, is
// the four-bar linkage E-D-F-G followed by the triangle C-D-F, (13)-(22) with
// the corrections of docs/MODEL.md §10, deviations 5-6: the diagonal DG takes a plus sign,
// and the angle EDG comes from atan2 so that it passes 90 degrees without a
// branch jump. U3 is the generalized coordinate u3 itself.
//
// Everything here is a pure function of the geometry and one angle; first and
// second derivatives are analytic (checked against finite differences in
// tests/test_linkage.cpp).
#pragma once

#include "jibsim/model/crane.hpp"

namespace jibsim {

/// Cylinder 1 of (11): length and derivatives with respect to alpha.
struct Cylinder1Kinematics {
  double U1;          ///< rod length A-B [m]
  double dU1_dalpha;  ///< [m/rad]
  double d2U1_dalpha2;  ///< [m/rad^2]
};

/// Cylinder 2 of (13)-(22): the linkage angles, the length and its derivatives
/// with respect to gamma = beta - alpha.
struct Cylinder2Kinematics {
  double DG;          ///< diagonal of the four-bar linkage, (13) with (14) [m]
  double angle_EDG;   ///< (17), by atan2 [rad]
  double angle_FDG;   ///< (19) [rad]
  double angle_EDF;   ///< (20) [rad]
  double U2;          ///< rod length C-F, (22) [m]
  double dU2_dgamma;  ///< [m/rad]; zero at the toggle position
  double d2U2_dgamma2;  ///< [m/rad^2]
  /// Closing margin of the triangle D-F-G: 1 - |cos(FDG)| [-]. Positive while the
  /// linkage can be assembled; zero when D, F and G fall on one line.
  double closing_margin;
};

/// (11): U1 = sqrt(AO^2 + OB^2 - 2 AO OB cos(theta2 + alpha - theta3)).
Cylinder1Kinematics cylinder1_kinematics(const LinkageGeometry& g, double alpha);

/// (13)-(22) as corrected. Returns closing_margin <= 0 (and the other fields
/// unspecified but finite) when the triangle D-F-G cannot close.
Cylinder2Kinematics cylinder2_kinematics(const LinkageGeometry& g, double gamma);

/// The relative angle gamma at which dU2/dgamma = 0 (the toggle position) nearest
/// above `gamma_from`, found by bracketing and bisection; NaN when there is none
/// below `gamma_to` [rad].
double find_toggle_gamma(const LinkageGeometry& g, double gamma_from, double gamma_to);

/// Closing margin of the four-bar linkage (1 - |cos FDG|) at which a run stops
/// [-]: nearer the flat position the lever arm dU2/dgamma grows without bound and
/// the drive's stiffness with it.
inline constexpr double kLinkageMarginStop = 1e-3;

}  // namespace jibsim
