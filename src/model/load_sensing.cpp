// load_sensing.cpp - the load-sensing supply (docs/MODEL.md Part V, §32-§35).
#include "jibsim/model/load_sensing.hpp"

#include <algorithm>
#include <cmath>

namespace jibsim {

LoadSignal load_signal(const Cylinder& cyl, const Hydraulics& hyd, double opening, double pa, double pb) {
  const double pt = hyd.tank_pressure;
  double metering_slope;
  const double sense = sign_of(cyl.direction);
  const double e = sense * metered_opening(opening, cyl, &metering_slope);
  if (e == 0.0) {
    // the slope towards an opening along `direction` (opening -> 0+), as chamber_partials
    // takes it at 0: the chamber that opening feeds, A for an extending cylinder
    const double pw = sense > 0.0 ? pa : pb;
    return {pt, 0.0, 0.0, (pw - pt) * metering_slope / kLoadPortOpening};
  }
  // (32.1): the working chamber of the open P edge, connected as the edge opens
  const bool to_a = e > 0.0;
  const double pw = to_a ? pa : pb, a = std::abs(e);
  const double w = a < kLoadPortOpening ? a / kLoadPortOpening : 1.0;
  // d|m|/d opening = sgn(opening) times the metering slope
  const double dw = a < kLoadPortOpening ? (opening > 0.0 ? 1.0 : -1.0) * metering_slope / kLoadPortOpening : 0.0;
  return {pt + (pw - pt) * w, to_a ? w : 0.0, to_a ? 0.0 : w, (pw - pt) * dw};
}

HighestLoad highest_load(const Hydraulics& hyd, std::span<const SectionState> sections) {
  // (32.2): the shuttle valves pass the highest signal; tank with every spool closed
  HighestLoad out{hyd.tank_pressure, -1, {hyd.tank_pressure, 0.0, 0.0, 0.0}};
  for (int i = 0; i < static_cast<int>(sections.size()); ++i) {
    const SectionState& x = sections[i];
    const LoadSignal s = load_signal(*x.valve, hyd, x.opening, x.pa, x.pb);
    // on a tie the signal that rises faster with its opening (a spool at 0 opening
    // towards `direction`, whose slope chamber_partials takes)
    if (s.pressure > out.pressure || (s.pressure == out.pressure && s.d_opening > out.signal.d_opening))
      out = {s.pressure, i, s};
  }
  return out;
}

SupplyEdge supply_edge(const Cylinder& cyl, const Hydraulics& hyd, const SectionSupply& supply,
                       double p_chamber) {
  const double band = hyd.laminar_pressure, pp = supply.pump_pressure;
  double slope;
  if (hyd.compensation == Compensation::pre) {
    // (32.3): the compensator passes p_P until the spool's drop reaches dp_C, then holds
    // it: p_in = p_P - R(p_P - p - dp_C + b/2, b)
    const double dpc = cyl.compensator_margin;
    double r_slope;
    const double r = smooth_ramp(pp - p_chamber - dpc + 0.5 * band, band, &r_slope);
    const double drop = pp - r - p_chamber;
    // (32.4): qmax passes the fully open spool at the drop dp_C
    const double q = cyl.qmax * orifice_characteristic(drop, dpc, band, &slope);
    const double g = cyl.qmax * slope;
    return {q, g * (r_slope - 1.0), g * (1.0 - r_slope), 0.0, r};
  }
  // (32.5): the compensator behind the spool holds the spool's outlet at the highest
  // load pressure (at the chamber's own when that is higher), p_S = max(p_LS, p)
  const bool sensed = supply.load_sensing >= p_chamber;
  const double ps = sensed ? supply.load_sensing : p_chamber;
  // (32.6): every spool sees p_P - p_S; qmax passes the fully open spool at dp_LS
  const double q = cyl.qmax * orifice_characteristic(pp - ps, hyd.ls_margin, band, &slope);
  const double g = cyl.qmax * slope;
  return {q, sensed ? 0.0 : -g, g, sensed ? -g : 0.0, ps - p_chamber};
}

double cutoff_pressure(const Hydraulics& hyd) {
  // 0: the default setting, kCutoffBelowRelief below the main relief (§33)
  return hyd.pump_cutoff_pressure != 0.0 ? hyd.pump_cutoff_pressure : hyd.pump_max_pressure - kCutoffBelowRelief;
}

PumpFlow pump_flow(const Hydraulics& hyd, double p_pump, double p_ls) {
  // (33.1): x = (p_LS + dp_LS - p_P) / dp_R, the LS controller's error; (33.5):
  // x_c = (p_c - p_P) / dp_R, the cut-off's
  const double dpr = hyd.pump_regulation_pressure, w = kPumpClampWidth;
  const double x = (p_ls + hyd.ls_margin - p_pump) / dpr;
  const double xc = (cutoff_pressure(hyd) - p_pump) / dpr;
  // (33.6): the smaller of the two, rounded by a C1 ramp of width w; exactly x while
  // x_c >= x + w/2
  double s_min;
  const double y = x - smooth_ramp(x - xc + 0.5 * w, w, &s_min);
  // (33.2): Q_P = Q_max c(y) with c the clamp to [0, 1] rounded by C1 ramps of width w
  double s_lo, s_hi;
  const double c = smooth_ramp(y + 0.5 * w, w, &s_lo) - smooth_ramp(y - 1.0 + 0.5 * w, w, &s_hi);
  // dy/dp_P = -1/dp_R along both errors; dy/dp_LS = (1 - s_min)/dp_R
  const double g = (s_lo - s_hi) * hyd.pump_max_flow;
  return {hyd.pump_max_flow * c, -(g / dpr), g * (1.0 - s_min) / dpr};
}

double main_relief_flow(const Hydraulics& hyd, double p_pump, double* slope) {
  // (34.1): as a cylinder's relief valve, passing pump_max_flow at relief_override above
  // its setting
  const double g = hyd.pump_max_flow / hyd.relief_override;
  double r;
  const double q = g * smooth_ramp(p_pump - hyd.pump_max_pressure, hyd.laminar_pressure, &r);
  if (slope) *slope = g * r;
  return q;
}

double standby_pressure(const Hydraulics& hyd, double p_ls) {
  // (33.4): x = -w/2, the lower end of the clamp's rounding
  return p_ls + hyd.ls_margin + 0.5 * kPumpClampWidth * hyd.pump_regulation_pressure;
}

double idle_pressure(const Hydraulics& hyd, double p_ls) {
  // (35.2): the LS controller's standby (33.4) or the cut-off's (33.7), the lower
  return std::min(standby_pressure(hyd, p_ls), cutoff_pressure(hyd) + 0.5 * kPumpClampWidth * hyd.pump_regulation_pressure);
}

}  // namespace jibsim
