// hydraulics.hpp - the paper's drive characteristic (23) with valve flow (24).
//
// With w the rod speed in the commanded direction and Q the valve flow,
// s = 1 - A w / Q and the force along the commanded direction is
//     F = Pn A phi(s),   phi(s) = sgn(s) sqrt(|s|)            (MODEL-NOTES item 7)
// A negative phi is the braking force of the meter-out side. Near s = 0, where
// sqrt has an infinite slope, phi is replaced by the odd cubic that meets
// sqrt in value and slope at |s| = eps, with eps = (p_band / Pn)^2 so that the
// band is |p| < p_band in working-chamber pressure. Q = Qmax * opening(t)
// replaces (24), whose orifice data the paper does not give (item 8).
#pragma once

#include "jibsim/crane.hpp"

namespace jibsim {

/// phi(s) and its derivative, smoothed on |s| < eps (eps > 0).
struct DriveValue {
  double phi;      ///< [-]
  double dphi_ds;  ///< [-]
};
DriveValue drive_characteristic(double s, double eps);

/// Force of one open cylinder along its two ends (positive pushing them apart) [N],
/// and its derivative with respect to the rod speed dU/dt [N s/m].
struct CylinderForce {
  double force;          ///< F_i [N]
  double dforce_dspeed;  ///< dF_i / dU_i_dot [N s/m]
  double flow;           ///< Q_i, the valve flow used [m^3/s]
};

/// (23) for cylinder `cyl` with valve opening `opening` in [-1, 1], open in `sense`
/// (+1 along `direction`, -1 the other way, with `reverse_area`; the sign of the
/// segment, so that it is known while the opening is still 0 at a ramp's start),
/// and rod speed `u_dot` [m/s].
CylinderForce open_cylinder_force(const Cylinder& cyl, const Hydraulics& hyd, double opening,
                                  int sense, double u_dot);

/// The working-chamber pressure of (23) for a cylinder force [Pa]: p = d F / A,
/// with d = +1 (extend) or -1 (retract) for sense +1 (or a closed valve), reversed
/// with the reverse area for sense -1. It equals Pn while an open rod is at rest.
double working_pressure(const Cylinder& cyl, double force, int sense = 1);

}  // namespace jibsim
