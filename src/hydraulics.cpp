// hydraulics.cpp - the drive characteristic (23), continuously extended and
// smoothed near s = 0 (MODEL-NOTES item 7).
#include "jibsim/hydraulics.hpp"

#include <algorithm>
#include <cmath>

namespace jibsim {

DriveValue drive_characteristic(double s, double eps) {
  // outside the band: sgn(s) sqrt(|s|)
  const double a = std::abs(s);
  if (a >= eps) {
    const double r = std::sqrt(a);
    return {s > 0.0 ? r : -r, 0.5 / r};
  }
  // inside: the odd cubic phi = (s / sqrt(eps)) (5/4 - s^2 / (4 eps^2)), which meets
  // sqrt in value and slope at |s| = eps
  const double re = std::sqrt(eps);
  const double x2 = (s * s) / (eps * eps);
  return {(s / re) * (1.25 - 0.25 * x2), (1.25 - 0.75 * x2) / re};
}

CylinderForce open_cylinder_force(const Cylinder& cyl, const Hydraulics& hyd, double opening,
                                  int sense, double u_dot) {
  // a spool open the other way drives the rod the other way, with the other chamber's area
  const double d = cyl.drive_sign(sense);
  const double area = cyl.working_area(sense);
  // (24) replaced by Q = Qmax |opening|, floored so that s stays finite as a spool opens
  const double q = std::max(cyl.qmax * std::abs(opening), cyl.qmax * hyd.flow_floor_fraction);
  // rod speed in the commanded direction, and the flow ratio s of (23)
  const double w = d * u_dot;
  const double s = 1.0 - area * w / q;
  const double band = hyd.smoothing_pressure / hyd.pn;
  const DriveValue v = drive_characteristic(s, band * band);
  const double f0 = hyd.pn * area;
  // F along the commanded direction; ds/du_dot = -A d / Q
  return {d * f0 * v.phi, d * f0 * v.dphi_ds * (-area * d / q), q};
}

double working_pressure(const Cylinder& cyl, double force, int sense) {
  return cyl.drive_sign(sense) * force / cyl.working_area(sense);
}

}  // namespace jibsim
