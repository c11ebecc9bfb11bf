// hydraulics.cpp - the drive characteristic (23), continuously extended and
// smoothed near s = 0 (MODEL-NOTES item 7); and the compressible two-chamber
// cylinder with its 4/3 valve, relief valves, friction and end stops
// (docs/HYDRAULICS.md).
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

ChamberGeometry chamber_geometry(const Cylinder& cyl, double u_start) {
  ChamberGeometry g{};
  // `area` is the working chamber of the commanded direction: the cap side of an
  // extending cylinder, the rod side of a retracting one; the other chamber has the
  // reverse area, or the area ratio's share
  const double other = cyl.reverse_area > 0.0 ? cyl.reverse_area : 0.0;
  if (cyl.direction == Direction::extend) {
    g.area_a = cyl.area;
    g.area_b = other > 0.0 ? other : cyl.rod_area_ratio * cyl.area;
  } else {
    g.area_b = cyl.area;
    g.area_a = other > 0.0 ? other : cyl.area / cyl.rod_area_ratio;
  }
  // the stroke: given, or derived so that the start lies a third of the way out
  if (cyl.stroke > 0.0) {
    g.u_retracted = cyl.retracted_length;
    g.stroke = cyl.stroke;
  } else {
    g.u_retracted = 0.5 * u_start;
    g.stroke = 1.5 * u_start;
  }
  return g;
}

double orifice_characteristic(double dp, double dp_nominal, double band) {
  const double eps = band / dp_nominal;
  return drive_characteristic(dp / dp_nominal, eps).phi;
}

double smooth_ramp(double d, double w, double* slope) {
  double v, dv;
  if (d <= 0.0) {
    v = 0.0, dv = 0.0;
  } else if (d < w) {
    v = 0.5 * d * d / w, dv = d / w;
  } else {
    v = d - 0.5 * w, dv = 1.0;
  }
  if (slope) *slope = dv;
  return v;
}

void EnergyFlows::to_array(double* out) const {
  const double v[kTerms] = {supply,   tank,         throttling,  relief, leakage,
                            compression, friction, stop_damping, stop_spring, work};
  std::copy(v, v + kTerms, out);
}

EnergyFlows EnergyFlows::from_array(const double* in) {
  return {in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], in[8], in[9]};
}

EnergyFlows& EnergyFlows::operator+=(const EnergyFlows& o) {
  double a[kTerms], b[kTerms];
  to_array(a);
  o.to_array(b);
  for (int k = 0; k < kTerms; ++k) a[k] += b[k];
  return *this = from_array(a);
}

double friction_force(const Cylinder& cyl, const Hydraulics& hyd, double u_dot) {
  double sliding = cyl.coulomb_friction;
  if (cyl.static_friction > 0.0) {
    const double r = u_dot / hyd.stribeck_velocity;
    sliding += (cyl.static_friction - cyl.coulomb_friction) * std::exp(-r * r);
  }
  return cyl.viscous_friction * u_dot + sliding * std::tanh(u_dot / hyd.friction_velocity);
}

ChamberState chamber_state(const Cylinder& cyl, const Hydraulics& hyd, const ChamberGeometry& geo,
                           double opening, double u, double u_dot, double pa, double pb) {
  ChamberState out{};
  const double pn = hyd.pn, pt = hyd.tank_pressure;
  // the nominal drop: qmax passes a fully open edge from supply to tank pressure
  const double dpn = pn - pt;
  const double band = hyd.laminar_pressure;
  auto edge = [&](double dp) { return cyl.qmax * orifice_characteristic(dp, dpn, band); };

  // opening towards extension: positive connects P-A and B-T, negative P-B and A-T
  const double e = sign_of(cyl.direction) * opening;
  const double e_pos = e > 0.0 ? e : 0.0, e_neg = e < 0.0 ? -e : 0.0;
  // the four metering edges: supply to A and B, A and B to tank
  double q_pa, q_pb;
  if (hyd.valve_law == "paper") {
    // (23) read as a flow law for the working chamber; the other chamber to tank
    auto paper = [&](double p) { return cyl.qmax * (1.0 - p * std::abs(p) / (pn * pn)); };
    q_pa = e_pos * paper(pa);
    q_pb = e_neg * paper(pb);
  } else {
    q_pa = e_pos * edge(pn - pa);
    q_pb = e_neg * edge(pn - pb);
  }
  const double q_at = e_neg * edge(pa - pt), q_bt = e_pos * edge(pb - pt);
  out.qa = q_pa - q_at;
  out.qb = q_pb - q_bt;

  // relief valves to tank, exactly shut below their settings
  const double g_relief = cyl.qmax / hyd.relief_override;
  const double qra = g_relief * smooth_ramp(pa - cyl.relief_pressure_a, band);
  const double qrb = g_relief * smooth_ramp(pb - cyl.relief_pressure_b, band);
  out.q_relief = qra + qrb;
  out.q_leak = cyl.leakage * (pa - pb);

  // chamber volumes and the pressure build-up
  const double x = u - geo.u_retracted;
  const double va = cyl.dead_volume_a + geo.area_a * x;
  const double vb = cyl.dead_volume_b + geo.area_b * (geo.stroke - x);
  const double k = hyd.effective_bulk_modulus();
  out.pa_dot = k / va * (out.qa - qra - out.q_leak - geo.area_a * u_dot);
  out.pb_dot = k / vb * (out.qb - qrb + out.q_leak + geo.area_b * u_dot);

  // end stops at x = 0 and x = stroke: a spring-damper that ramps in over the width
  double s_lo, s_hi;
  const double d_lo = smooth_ramp(-x, hyd.end_stop_width, &s_lo);
  const double d_hi = smooth_ramp(x - geo.stroke, hyd.end_stop_width, &s_hi);
  const double f_spring = hyd.end_stop_stiffness * (d_lo - d_hi);
  const double f_damper = hyd.end_stop_damping * (s_lo + s_hi) * u_dot;
  out.f_stop = f_spring - f_damper;

  // force along U: chamber pressures, friction, end stops
  const double friction = friction_force(cyl, hyd, u_dot);
  out.force = pa * geo.area_a - pb * geo.area_b - friction + out.f_stop;

  EnergyFlows& w = out.power;
  w.supply = pn * (q_pa + q_pb);
  w.tank = pt * (q_at + q_bt + out.q_relief);
  w.throttling = (pn - pa) * q_pa + (pn - pb) * q_pb + (pa - pt) * q_at + (pb - pt) * q_bt;
  w.relief = (pa - pt) * qra + (pb - pt) * qrb;
  w.leakage = (pa - pb) * out.q_leak;
  w.compression = pa * va / k * out.pa_dot + pb * vb / k * out.pb_dot;
  w.friction = friction * u_dot;
  w.stop_damping = f_damper * u_dot;
  w.stop_spring = -f_spring * u_dot;
  w.work = out.force * u_dot;
  return out;
}

ChamberPressures holding_pressures(const Hydraulics& hyd, const ChamberGeometry& geo,
                                   double holding_force) {
  // the unloaded chamber at tank pressure; the other balances the force
  const double pt = hyd.tank_pressure;
  if (holding_force >= 0.0) return {(holding_force + pt * geo.area_b) / geo.area_a, pt};
  return {pt, (pt * geo.area_a - holding_force) / geo.area_b};
}

}  // namespace jibsim
