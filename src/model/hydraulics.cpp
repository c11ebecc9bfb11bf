// hydraulics.cpp - the drive characteristic (23), continuously extended and
// smoothed near s = 0 (docs/MODEL.md §6; §10, deviations 10-11); and the
// compressible two-chamber cylinder with its 4/3 valve, relief valves, friction
// and end stops (docs/MODEL.md Part II, §14-19).
#include "jibsim/model/hydraulics.hpp"

#include <algorithm>
#include <cmath>

#include "jibsim/model/load_sensing.hpp"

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

double metered_opening(double opening, double deadband, double* slope) {
  if (deadband == 0.0) {
    if (slope) *slope = 1.0;
    return opening;
  }
  // (23b): the edge opens at the end of the overlap, fully at |opening| = 1
  const double a = std::abs(opening);
  if (a <= deadband) {
    if (slope) *slope = 0.0;
    return 0.0;
  }
  const double k = 1.0 / (1.0 - deadband);
  if (slope) *slope = k;
  const double m = (a - deadband) * k;
  return opening > 0.0 ? m : -m;
}

double flow_fraction(const FlowCurve& curve, double deadband, double a, double* slope) {
  // the knots: (deadband, 0), the points, and (1, 1) unless the last point is at 1
  const std::vector<FlowPoint>& p = curve.points;
  const std::size_t n = p.size() + (p.back().opening < 1.0 ? 2 : 1);  // knots
  auto knot = [&](std::size_t k) -> FlowPoint {
    if (k == 0) return {deadband, 0.0};
    if (k <= p.size()) return p[k - 1];
    return {1.0, 1.0};
  };
  auto secant = [&](std::size_t k) {  // of interval k, from knot k to k + 1
    const FlowPoint l = knot(k), r = knot(k + 1);
    return (r.fraction - l.fraction) / (r.opening - l.opening);
  };
  // the slope at knot k: the secant at either end; inside, the weighted harmonic mean of
  // the two secants beside it, which keeps the interpolant monotone (Fritsch and Butland)
  auto tangent = [&](std::size_t k) {
    if (k == 0) return secant(0);
    if (k == n - 1) return secant(n - 2);
    const double h0 = knot(k).opening - knot(k - 1).opening, h1 = knot(k + 1).opening - knot(k).opening;
    const double d0 = secant(k - 1), d1 = secant(k);
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    return (w0 + w1) / (w0 / d0 + w1 / d1);
  };
  std::size_t k = 0;
  while (k + 2 < n && a > knot(k + 1).opening) ++k;
  const FlowPoint l = knot(k), r = knot(k + 1);
  const double h = r.opening - l.opening, t = (a - l.opening) / h;
  const double ml = tangent(k) * h, mr = tangent(k + 1) * h;
  // the cubic Hermite basis on [0, 1] and its derivative
  const double t2 = t * t, t3 = t2 * t;
  const double value = (2.0 * t3 - 3.0 * t2 + 1.0) * l.fraction + (t3 - 2.0 * t2 + t) * ml +
                       (-2.0 * t3 + 3.0 * t2) * r.fraction + (t3 - t2) * mr;
  if (slope)
    *slope = ((6.0 * t2 - 6.0 * t) * l.fraction + (3.0 * t2 - 4.0 * t + 1.0) * ml +
              (-6.0 * t2 + 6.0 * t) * r.fraction + (3.0 * t2 - 2.0 * t) * mr) / h;
  return value;
}

double metered_opening(double opening, const Cylinder& cyl, double* slope) {
  if (cyl.flow_curve.empty()) return metered_opening(opening, cyl.deadband, slope);
  // (23d): past the overlap the flow curve, odd in the opening; inside the overlap closed
  // with slope 0, as (23b). Without overlap the curve starts at (0, 0), so at opening 0 the
  // slope is the curve's towards an opening, as (23b) takes it there (the load signal and
  // the chambers' partials rely on it)
  if (cyl.deadband > 0.0 && inside_overlap(opening, cyl.deadband)) {
    if (slope) *slope = 0.0;
    return 0.0;
  }
  const double f = flow_fraction(cyl.flow_curve, cyl.deadband, std::abs(opening), slope);
  return opening < 0.0 ? -f : f;
}

double linear_metering_opening(double opening, const Cylinder& cyl) {
  if (cyl.flow_curve.empty() || inside_overlap(opening, cyl.deadband)) return opening;
  // (23f): the curve increases from (deadband, 0) to (1, 1), so bisection on [deadband, 1]
  // finds its one crossing of the linear metering m; 64 halvings reach the last bit
  const double m = std::min(std::abs(metered_opening(opening, cyl.deadband)), 1.0);
  double lo = cyl.deadband, hi = 1.0;
  for (int k = 0; k < 64 && hi > lo; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (flow_fraction(cyl.flow_curve, cyl.deadband, mid) < m ? lo : hi) = mid;
  }
  const double a = m - flow_fraction(cyl.flow_curve, cyl.deadband, lo) <=
                           flow_fraction(cyl.flow_curve, cyl.deadband, hi) - m ? lo : hi;
  return opening < 0.0 ? -a : a;
}

ReliefSettings paper_relief(const Cylinder& cyl, int sense) {
  // the working chamber drives the rod along +U: the cap side A; along -U: the rod side B
  const bool cap_side = cyl.drive_sign(sense) > 0.0;
  return cap_side ? ReliefSettings{cyl.relief_pressure_a, cyl.relief_pressure_b}
                  : ReliefSettings{cyl.relief_pressure_b, cyl.relief_pressure_a};
}

double relief_capped_pressure(double p, const ReliefSettings& relief, double band, double* slope) {
  // (23c): p - R(p - (p_r - band/2), band) with the C1 ramp R of smooth_ramp, which is
  // exactly p below the blend and exactly p_r beyond it; the braking side likewise
  const double h = 0.5 * band;
  double r = 0.0;
  // beyond the blend the setting itself, exactly (not p - (p - p_r) rounded)
  if (p >= relief.drive + h || p <= -relief.brake - h) {
    if (slope) *slope = 0.0;
    return p > 0.0 ? relief.drive : -relief.brake;
  }
  if (p > relief.drive - h) {
    const double v = p - smooth_ramp(p - (relief.drive - h), band, &r);
    if (slope) *slope = 1.0 - r;
    return v;
  }
  if (p < -relief.brake + h) {
    const double v = p + smooth_ramp(-relief.brake + h - p, band, &r);
    if (slope) *slope = 1.0 - r;
    return v;
  }
  if (slope) *slope = 1.0;
  return p;
}

CylinderForce open_cylinder_force(const Cylinder& cyl, const Hydraulics& hyd, double opening,
                                  int sense, double u_dot) {
  // a spool open the other way drives the rod the other way, with the other chamber's area
  const double d = cyl.drive_sign(sense);
  const double area = cyl.working_area(sense);
  // (24) replaced by Q = Qmax |opening| (metered past the overlap, (23b)), floored so
  // that s stays finite as a spool opens
  const double metered = metered_opening(opening, cyl);
  const double q = std::max(cyl.qmax * std::abs(metered), cyl.qmax * hyd.flow_floor_fraction);
  // rod speed in the commanded direction, and the flow ratio s of (23)
  const double w = d * u_dot;
  const double s = 1.0 - area * w / q;
  const double band = hyd.smoothing_pressure / hyd.pn;
  const DriveValue v = drive_characteristic(s, band * band);
  const double f0 = hyd.pn * area;
  // F along the commanded direction; ds/du_dot = -A d / Q
  CylinderForce out{d * f0 * v.phi, d * f0 * v.dphi_ds * (-area * d / q), q};
  // (23c): the working pressure Pn phi capped by the relief settings; below the blend
  // the force is (23)'s, bit for bit
  const ReliefSettings relief = paper_relief(cyl, sense);
  const double p = hyd.pn * v.phi, h = 0.5 * hyd.smoothing_pressure;
  if (p > relief.drive - h || p < -relief.brake + h) {
    double slope;
    const double pc = relief_capped_pressure(p, relief, hyd.smoothing_pressure, &slope);
    out.force = d * area * pc;
    out.dforce_dspeed *= slope;
  }
  return out;
}

double working_pressure(const Cylinder& cyl, double force, int sense) {
  return cyl.drive_sign(sense) * force / cyl.working_area(sense);
}

WorkingChamber working_chamber(const Cylinder& cyl, double force, int sense, double u_dot) {
  const double d = cyl.drive_sign(sense);
  return {working_pressure(cyl, force, sense), cyl.working_area(sense) * d * u_dot, d};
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

ChamberGeometry rotary_geometry(const Cylinder& drive) {
  ChamberGeometry g{};
  g.area_a = g.area_b = drive.area;
  g.rotary = true;
  return g;
}

double orifice_characteristic(double dp, double dp_nominal, double band, double* slope) {
  const double eps = band / dp_nominal;
  const DriveValue v = drive_characteristic(dp / dp_nominal, eps);
  if (slope) *slope = v.dphi_ds / dp_nominal;
  return v.phi;
}

double smooth_ramp(double d, double w, double* slope, double* curvature) {
  double v, dv, d2v;
  if (d <= 0.0) {
    v = 0.0, dv = 0.0, d2v = 0.0;
  } else if (d < w) {
    v = 0.5 * d * d / w, dv = d / w, d2v = 1.0 / w;
  } else {
    v = d - 0.5 * w, dv = 1.0, d2v = 0.0;
  }
  if (slope) *slope = dv;
  if (curvature) *curvature = d2v;
  return v;
}

void EnergyFlows::to_array(double* out) const {
  const double v[kTerms] = {supply,      tank,     throttling,   relief,      leakage,      compression,
                            friction,    stop_damping, stop_spring, work,   compensation, counterbalance};
  std::copy(v, v + kTerms, out);
}

EnergyFlows EnergyFlows::from_array(const double* in) {
  return {in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], in[8], in[9], in[10], in[11]};
}

EnergyFlows& EnergyFlows::operator+=(const EnergyFlows& o) {
  double a[kTerms], b[kTerms];
  to_array(a);
  o.to_array(b);
  for (int k = 0; k < kTerms; ++k) a[k] += b[k];
  return *this = from_array(a);
}

EnergyFlows total(const std::array<EnergyFlows, 3>& cylinders) {
  EnergyFlows sum{};
  for (const EnergyFlows& f : cylinders) sum += f;
  return sum;
}

double mixture_bulk_modulus(const Hydraulics& hyd, double p, double* slope) {
  const double kl = hyd.effective_bulk_modulus(), x0 = hyd.air_fraction;
  if (slope) *slope = 0.0;
  if (x0 == 0.0) return kl;
  constexpr double kFloor = 1.0;  // [Pa] absolute
  const double p0 = kAtmosphericPressure;
  const bool floored = p + p0 < kFloor;
  const double P = floored ? kFloor : p + p0;
  const double den = (1.0 - x0) * P + x0 * p0;
  const double phi = x0 * p0 / den;
  const double inv = (1.0 - phi) / kl + phi / P;
  const double k = 1.0 / inv;
  if (slope && !floored) {
    const double dphi = -x0 * p0 * (1.0 - x0) / (den * den);
    const double dinv = -dphi / kl + dphi / P - phi / (P * P);
    *slope = -k * k * dinv;
  }
  return k;
}

double friction_force(const Cylinder& cyl, const Hydraulics& hyd, double u_dot, double* slope) {
  // the sliding force: Coulomb, plus the Stribeck peak decaying with the speed
  double sliding = cyl.coulomb_friction, dsliding = 0.0;
  if (cyl.static_friction > 0.0) {
    const double r = u_dot / hyd.stribeck_velocity;
    const double peak = (cyl.static_friction - cyl.coulomb_friction) * std::exp(-r * r);
    sliding += peak;
    dsliding = -2.0 * r / hyd.stribeck_velocity * peak;
  }
  // smoothed by tanh through zero speed; d tanh(v) / dv = 1 / cosh(v)^2
  const double v = u_dot / hyd.friction_velocity;
  const double th = std::tanh(v);
  if (slope) {
    const double ch = std::cosh(v);
    *slope = cyl.viscous_friction + dsliding * th + sliding / (ch * ch * hyd.friction_velocity);
  }
  return cyl.viscous_friction * u_dot + sliding * th;
}

double counterbalance_opening(const Cylinder& cyl, const Hydraulics& hyd, double p_hold, double p_pilot,
                              double* d_hold, double* d_pilot) {
  // (19a.1): the poppet's stroke d, clamped to [0, 1] by two C1 ramps of width w
  // centred on its ends
  const double dp = cyl.cb_opening_pressure, w = hyd.laminar_pressure / dp;
  const double d = (p_hold + cyl.cb_pilot_ratio * p_pilot - cyl.cb_setting) / dp;
  // beyond the upper rounding fully open, exactly (not d - (d - 1) rounded)
  if (d >= 1.0 + 0.5 * w) {
    if (d_hold) *d_hold = 0.0;
    if (d_pilot) *d_pilot = 0.0;
    return 1.0;
  }
  double r0, r1;
  const double x = smooth_ramp(d + 0.5 * w, w, &r0) - smooth_ramp(d - 1.0 + 0.5 * w, w, &r1);
  if (d_hold) *d_hold = (r0 - r1) / dp;
  if (d_pilot) *d_pilot = cyl.cb_pilot_ratio * (r0 - r1) / dp;
  return x;
}

double series_opening(double g1, double g2, double* d1, double* d2) {
  // (19a.2): 1/g^2 = 1/g1^2 + 1/g2^2, the drops of one flow adding up
  if (g1 == 0.0 || g2 == 0.0) {
    // closed: the slope along the one that is shut is the other's opening over itself
    if (d1) *d1 = g1 == 0.0 && g2 != 0.0 ? 1.0 : 0.0;
    if (d2) *d2 = g2 == 0.0 && g1 != 0.0 ? 1.0 : 0.0;
    return 0.0;
  }
  const double r = std::hypot(g1, g2), r3 = r * r * r;
  if (d1) *d1 = g2 * g2 * g2 / r3;
  if (d2) *d2 = g1 * g1 * g1 / r3;
  return g1 * g2 / r;
}

namespace {

// chamber_state; with `d` also its partials (chamber_partials)
ChamberState chamber_model(const Cylinder& cyl, const Hydraulics& hyd, const ChamberGeometry& geo,
                           double opening, double u, double u_dot, double pa, double pb,
                           const SectionSupply* ls, ChamberPartials* d) {
  ChamberState out{};
  const double pn = hyd.pn, pt = hyd.tank_pressure;
  // the nominal drop: qmax passes a fully open edge from supply to tank pressure (the
  // load-sensing supply's highest, the main relief's setting, for the edges to tank)
  const double dpn = ls ? hyd.pump_max_pressure - pt : pn - pt;
  // the supply pressure at the P edges, pn or the pump line's
  const double ps = ls ? ls->pump_pressure : pn;
  const double band = hyd.laminar_pressure;
  // a fully open edge's flow, and its slope per pressure drop
  // the edges to tank pass qmax at their own drop when the drive gives one (24b)
  const double dpt = cyl.tank_edge_drop > 0.0 ? cyl.tank_edge_drop : dpn;
  auto edge_at = [&](double dp, double nominal, double& slope) {
    const double q = cyl.qmax * orifice_characteristic(dp, nominal, band, &slope);
    slope *= cyl.qmax;
    return q;
  };
  auto edge = [&](double dp, double& slope) { return edge_at(dp, dpn, slope); };

  // opening towards extension: positive connects P-A and B-T, negative P-B and A-T;
  // the slopes of its two parts per opening, at 0 those of an opening along `direction`
  // (the metering opening past the spool's overlap, (23b) of docs/MODEL.md; the opening
  // itself without overlap)
  const double sense = sign_of(cyl.direction);
  double metering_slope;
  const double e = sense * metered_opening(opening, cyl, &metering_slope);
  const double e_pos = e > 0.0 ? e : 0.0, e_neg = e < 0.0 ? -e : 0.0;
  const bool towards_a = e > 0.0 || (e == 0.0 && sense > 0.0);
  const double de_pos = towards_a ? sense * metering_slope : 0.0,
               de_neg = towards_a ? 0.0 : -sense * metering_slope;
  // the four metering edges fully open: supply to A and B, A and B to tank, with their
  // slopes per chamber pressure
  double f_pa, f_pb, s_pa, s_pb;
  // the P edges' slopes per p_P and p_LS, and their compensators' drops (load sensing)
  double f_pa_pump = 0.0, f_pb_pump = 0.0, f_pa_ls = 0.0, f_pb_ls = 0.0, c_pa = 0.0, c_pb = 0.0;
  if (ls) {
    // (32.3)-(32.6): each P edge fed through the section's compensator
    const SupplyEdge a = supply_edge(cyl, hyd, *ls, pa), b = supply_edge(cyl, hyd, *ls, pb);
    f_pa = a.flow, s_pa = a.d_chamber, f_pa_pump = a.d_pump, f_pa_ls = a.d_ls, c_pa = a.compensator_drop;
    f_pb = b.flow, s_pb = b.d_chamber, f_pb_pump = b.d_pump, f_pb_ls = b.d_ls, c_pb = b.compensator_drop;
  } else if (hyd.valve_law == ValveLaw::paper) {
    // (23) read as a flow law for the working chamber; the other chamber to tank
    auto paper = [&](double p, double& slope) {
      slope = -2.0 * cyl.qmax * std::abs(p) / (pn * pn);
      return cyl.qmax * (1.0 - p * std::abs(p) / (pn * pn));
    };
    f_pa = paper(pa, s_pa);
    f_pb = paper(pb, s_pb);
  } else {
    f_pa = edge(pn - pa, s_pa);
    f_pb = edge(pn - pb, s_pb);
    s_pa = -s_pa, s_pb = -s_pb;
  }
  double s_at, s_bt;
  const double f_at = edge_at(pa - pt, dpt, s_at), f_bt = edge_at(pb - pt, dpt, s_bt);
  // the openings of the paths A-T and B-T with their partials per opening, pA and pB:
  // the spool's edges, and on the holding chamber with a counterbalance valve the edge
  // and the poppet in series (19a.2), the poppet opened by both pressures (19a.1)
  double m_at = e_neg, m_bt = e_pos;
  double dm_at[3] = {de_neg, 0.0, 0.0}, dm_bt[3] = {de_pos, 0.0, 0.0};
  double cb_share = 0.0;  // the poppet's part of the path's drop (19a.3)
  if (cyl.counterbalance) {
    const bool on_a = cyl.cb_chamber == HoldingChamber::a;
    double x_h, x_p;
    out.cb_opening = on_a ? counterbalance_opening(cyl, hyd, pa, pb, &x_h, &x_p)
                          : counterbalance_opening(cyl, hyd, pb, pa, &x_h, &x_p);
    // the poppet's opening as a fraction of the spool's tank edge's qmax at that edge's drop
    const double scale = cyl.cb_qmax / cyl.qmax * std::sqrt(dpt / cyl.cb_nominal_drop);
    const double g_edge = on_a ? e_neg : e_pos, g_pop = scale * out.cb_opening;
    double s_edge, s_pop;
    const double g = series_opening(g_edge, g_pop, &s_edge, &s_pop);
    const double sum2 = g_edge * g_edge + g_pop * g_pop;
    cb_share = sum2 > 0.0 ? g_edge * g_edge / sum2 : 0.0;
    double* dm = on_a ? dm_at : dm_bt;
    dm[0] *= s_edge;
    dm[on_a ? 1 : 2] = s_pop * scale * x_h;
    dm[on_a ? 2 : 1] = s_pop * scale * x_p;
    (on_a ? m_at : m_bt) = g;
  }
  const double q_pa = e_pos * f_pa, q_pb = e_neg * f_pb;
  const double q_at = m_at * f_at, q_bt = m_bt * f_bt;
  out.qa = q_pa - q_at;
  out.qb = q_pb - q_bt;
  out.q_supply = q_pa + q_pb;
  out.compensator_drop = e_pos > 0.0 ? c_pa : e_neg > 0.0 ? c_pb : 0.0;

  // relief valves to tank, exactly shut below their settings
  const double g_relief = cyl.qmax / hyd.relief_override;
  double r_a, r_b;
  const double qra = g_relief * smooth_ramp(pa - cyl.relief_pressure_a, band, &r_a);
  const double qrb = g_relief * smooth_ramp(pb - cyl.relief_pressure_b, band, &r_b);
  out.q_relief = qra + qrb;
  out.q_leak = cyl.leakage * (pa - pb);

  // chamber volumes and the pressure build-up
  // (a rotary actuator's are constant, (S20))
  const double x = u - geo.u_retracted;
  const double va = geo.rotary ? cyl.dead_volume_a : cyl.dead_volume_a + geo.area_a * x;
  const double vb = geo.rotary ? cyl.dead_volume_b : cyl.dead_volume_b + geo.area_b * (geo.stroke - x);
  const double dva_du = geo.rotary ? 0.0 : geo.area_a, dvb_du = geo.rotary ? 0.0 : geo.area_b;
  double dk_a, dk_b;  // dK/dp of each chamber [-]
  const double k_a = mixture_bulk_modulus(hyd, pa, &dk_a), k_b = mixture_bulk_modulus(hyd, pb, &dk_b);
  out.pa_dot = k_a / va * (out.qa - qra - out.q_leak - geo.area_a * u_dot);
  out.pb_dot = k_b / vb * (out.qb - qrb + out.q_leak + geo.area_b * u_dot);

  // end stops at x = 0 and x = stroke: a spring-damper that ramps in over the width
  // (none on a rotary actuator, whose stops end the run)
  double s_lo = 0.0, s_hi = 0.0, c_lo = 0.0, c_hi = 0.0, d_lo = 0.0, d_hi = 0.0;
  if (!geo.rotary) {
    d_lo = smooth_ramp(-x, hyd.end_stop_width, &s_lo, &c_lo);
    d_hi = smooth_ramp(x - geo.stroke, hyd.end_stop_width, &s_hi, &c_hi);
  }
  const double f_spring = hyd.end_stop_stiffness * (d_lo - d_hi);
  const double f_damper = hyd.end_stop_damping * (s_lo + s_hi) * u_dot;
  out.f_stop = f_spring - f_damper;

  // force along U: chamber pressures, friction, end stops
  double friction_slope;
  const double friction = friction_force(cyl, hyd, u_dot, &friction_slope);
  out.force = pa * geo.area_a - pb * geo.area_b - friction + out.f_stop;

  EnergyFlows& w = out.power;
  w.supply = ps * (q_pa + q_pb);
  w.tank = pt * (q_at + q_bt + out.q_relief);
  w.throttling = (ps - pa - c_pa) * q_pa + (ps - pb - c_pb) * q_pb + (pa - pt) * q_at + (pb - pt) * q_bt;
  if (cyl.counterbalance) {
    // (19a.3): the poppet takes its share of the holding chamber's drop to tank
    const double held = cyl.cb_chamber == HoldingChamber::a ? (pa - pt) * q_at : (pb - pt) * q_bt;
    w.counterbalance = cb_share * held;
    w.throttling -= w.counterbalance;
  }
  w.compensation = c_pa * q_pa + c_pb * q_pb;
  w.relief = (pa - pt) * qra + (pb - pt) * qrb;
  w.leakage = (pa - pb) * out.q_leak;
  w.compression = pa * va / k_a * out.pa_dot + pb * vb / k_b * out.pb_dot;
  w.friction = friction * u_dot;
  w.stop_damping = f_damper * u_dot;
  w.stop_spring = -f_spring * u_dot;
  w.work = out.force * u_dot;
  if (!d) return out;

  // the force: dx/dU = 1; the stops' spring and damper slopes change with x
  const double ks = hyd.end_stop_stiffness, cs = hyd.end_stop_damping;
  d->force = {0.0, -ks * (s_lo + s_hi) - cs * (c_hi - c_lo) * u_dot,
              -friction_slope - cs * (s_lo + s_hi), geo.area_a, -geo.area_b};
  // the pressure rates K(p) / V (net flow): the valve flows per opening and per
  // pressure, the volumes dV_A/dU = A_A, dV_B/dU = -A_B, and K's own slope in p
  const double ka = k_a / va, kb = k_b / vb;
  // (a counterbalance valve's poppet couples a chamber's meter-out flow to the other's pressure)
  const double dqa_do = de_pos * f_pa - dm_at[0] * f_at, dqb_do = de_neg * f_pb - dm_bt[0] * f_bt;
  const double dqa_dpa = e_pos * s_pa - m_at * s_at - dm_at[1] * f_at, dqb_dpb = e_neg * s_pb - m_bt * s_bt - dm_bt[2] * f_bt;
  const double dqa_dpb = -dm_at[2] * f_at, dqb_dpa = -dm_bt[1] * f_bt;
  const double c = cyl.leakage;
  d->pa_dot = {ka * dqa_do, -out.pa_dot * dva_du / va, -ka * geo.area_a,
               ka * (dqa_dpa - g_relief * r_a - c) + dk_a / k_a * out.pa_dot, ka * (dqa_dpb + c)};
  d->pb_dot = {kb * dqb_do, out.pb_dot * dvb_du / vb, kb * geo.area_b, kb * (dqb_dpa + c),
               kb * (dqb_dpb - g_relief * r_b - c) + dk_b / k_b * out.pb_dot};
  // the supply's pressures reach the chambers through the P edges
  d->pa_dot.p_pump = ka * e_pos * f_pa_pump, d->pa_dot.p_ls = ka * e_pos * f_pa_ls;
  d->pb_dot.p_pump = kb * e_neg * f_pb_pump, d->pb_dot.p_ls = kb * e_neg * f_pb_ls;
  d->q_supply = {de_pos * f_pa + de_neg * f_pb, 0.0, 0.0, e_pos * s_pa, e_neg * s_pb,
                 e_pos * f_pa_pump + e_neg * f_pb_pump, e_pos * f_pa_ls + e_neg * f_pb_ls};
  return out;
}

}  // namespace

ChamberState chamber_state(const Cylinder& cyl, const Hydraulics& hyd, const ChamberGeometry& geo,
                           double opening, double u, double u_dot, double pa, double pb,
                           const SectionSupply* ls) {
  return chamber_model(cyl, hyd, geo, opening, u, u_dot, pa, pb, ls, nullptr);
}

ChamberPartials chamber_partials(const Cylinder& cyl, const Hydraulics& hyd,
                                 const ChamberGeometry& geo, double opening, double u,
                                 double u_dot, double pa, double pb, const SectionSupply* ls) {
  ChamberPartials d{};
  chamber_model(cyl, hyd, geo, opening, u, u_dot, pa, pb, ls, &d);
  return d;
}

ChamberPressures holding_pressures(const Hydraulics& hyd, const ChamberGeometry& geo,
                                   double holding_force) {
  // the unloaded chamber at tank pressure; the other balances the force
  const double pt = hyd.tank_pressure;
  if (holding_force >= 0.0) return {(holding_force + pt * geo.area_b) / geo.area_a, pt};
  return {pt, (pt * geo.area_a - holding_force) / geo.area_b};
}

}  // namespace jibsim
