// plausible_ranges.cpp - the table of plausible magnitudes of every scenario number
// (plausible_ranges.hpp) and its lookup, check and Markdown form.
#include "jibsim/model/plausible_ranges.hpp"

#include <array>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "jibsim/util/error.hpp"

namespace jibsim {

namespace {

constexpr double kTurn = 2.0 * M_PI;  // one turn [rad]

// the table: the scenario format's order (crane, linkage, hydraulics, cylinders, slewing, vehicle, initial,
// solver, control); docs/SCENARIO.md ("Plausible ranges") holds it as
// plausible_ranges_markdown() writes it
constexpr std::array kRanges{
    // [crane]
    PlausibleRange{"crane.l1", 0.1, 50.0, "m", "a jib section: from a bench model to beyond the longest loader-crane boom"},
    PlausibleRange{"crane.l2", 0.1, 50.0, "m", "as l1"},
    PlausibleRange{"crane.l3", 0.1, 50.0, "m",
                   "rope from tip to cargo: below 0.1 m the cargo sits on the hook and its swing period "
                   "2 pi sqrt(l3 / g) falls under 0.63 s, which sets the step size of the whole run"},
    PlausibleRange{"crane.m1", 10.0, 1e5, "kg",
                   "a jib section: the lightest of the smallest loader cranes to 100 t; lighter sections with "
                   "the drives of this range make the drive characteristic (23) too stiff to integrate"},
    PlausibleRange{"crane.m2", 10.0, 1e5, "kg", "as m1"},
    PlausibleRange{"crane.m3", 10.0, 1e5, "kg", "as m1 (the telescope)"},
    PlausibleRange{"crane.m4", 1.0, 1e5, "kg", "the cargo: an empty hook to 100 t, above any loader crane's rating"},
    PlausibleRange{"crane.J1", 1e-3, 1e8, "kg m^2",
                   "holds the slender-rod value m1 l1^2 / 3 of every mass and length in range"},
    PlausibleRange{"crane.J2", 1e-3, 1e8, "kg m^2", "holds m2 l2^2 / 12 of every mass and length in range"},
    PlausibleRange{"crane.J3", 1e-3, 1e8, "kg m^2", "holds m3 l2^2 / 12 of every mass and length in range"},
    PlausibleRange{"crane.g", 0.0, 30.0, "m/s^2", "none (a test without weight) to three times the Earth's"},
    // [linkage]
    PlausibleRange{"linkage.AO", 0.01, 10.0, "m", "a link of the drive mechanisms: centimetres to metres (paper: 0.255-1.6 m)"},
    PlausibleRange{"linkage.OB", 0.01, 10.0, "m", "as AO"},
    PlausibleRange{"linkage.CD", 0.01, 10.0, "m", "as AO"},
    PlausibleRange{"linkage.DF", 0.01, 10.0, "m", "as AO"},
    PlausibleRange{"linkage.FG", 0.01, 10.0, "m", "as AO"},
    PlausibleRange{"linkage.EG", 0.01, 10.0, "m", "as AO"},
    PlausibleRange{"linkage.DE", 0.01, 10.0, "m", "as AO"},
    PlausibleRange{"linkage.theta1", -kTurn, kTurn, "rad", "an angle: more than a turn is a value in degrees"},
    PlausibleRange{"linkage.theta2", -kTurn, kTurn, "rad", "as theta1"},
    PlausibleRange{"linkage.theta3", -kTurn, kTurn, "rad", "as theta1"},
    PlausibleRange{"linkage.theta4", -kTurn, kTurn, "rad", "as theta1"},
    PlausibleRange{"linkage.theta5", -kTurn, kTurn, "rad", "as theta1"},
    // [hydraulics]
    PlausibleRange{"hydraulics.pn", 2e6, 1e8, "Pa",
                   "20 to 1000 bar; loader cranes work at 150-420 bar (paper: 200 bar)"},
    PlausibleRange{"hydraulics.rho", 500.0, 2000.0, "kg/m^3", "any hydraulic fluid, mineral oil to water glycol"},
    PlausibleRange{"hydraulics.smoothing_pressure", 1e3, 1e6, "Pa",
                   "0.01 to 10 bar: narrower makes sqrt in (23) as steep as the solver's step allows"},
    PlausibleRange{"hydraulics.flow_floor_fraction", 1e-12, 1e-3, "-",
                   "a floor that keeps (23) finite as a valve opens, never a flow of its own"},
    PlausibleRange{"hydraulics.oil_bulk_modulus", 1e8, 3e9, "Pa",
                   "foaming oil (0.1 GPa) to the stiffest fluid (water glycol 3.5 GPa is rare)"},
    PlausibleRange{"hydraulics.hose_bulk_modulus", 1e7, 2e11, "Pa", "a soft rubber hose to a steel pipe"},
    PlausibleRange{"hydraulics.steel_bulk_modulus", 1e9, 2e11, "Pa", "thin-walled tubes to solid steel (Young's modulus)"},
    PlausibleRange{"hydraulics.air_fraction", 0.0, 0.2, "-", "undissolved air; above 0.2 the oil is foam"},
    PlausibleRange{"hydraulics.tank_pressure", 0.0, 1e7, "Pa", "an open tank to a 100 bar charged return"},
    PlausibleRange{"hydraulics.laminar_pressure", 1e3, 1e6, "Pa",
                   "0.01 to 10 bar: narrower makes the orifice law as steep as the solver's step allows"},
    PlausibleRange{"hydraulics.relief_override", 1e4, 1e8, "Pa", "0.1 to 1000 bar rise to full relief flow"},
    PlausibleRange{"hydraulics.end_stop_stiffness", 0.0, 1e10, "N/m",
                   "none to steel on steel; stiffer stops give no other motion, only smaller steps"},
    PlausibleRange{"hydraulics.end_stop_damping", 0.0, 1e8, "N s/m", "none to a stop that absorbs any rod speed in range"},
    PlausibleRange{"hydraulics.end_stop_width", 1e-5, 0.1, "m", "the penetration over which a stop takes hold"},
    PlausibleRange{"hydraulics.friction_velocity", 1e-5, 1.0, "m/s", "the speed over which Coulomb friction reverses"},
    PlausibleRange{"hydraulics.stribeck_velocity", 1e-5, 1.0, "m/s", "the speed over which the Stribeck peak decays"},
    PlausibleRange{"hydraulics.pump_max_flow", 1e-5, 1e-2, "m^3/s", "0.6 to 600 L/min (loader-crane pumps give 40-200 L/min)"},
    PlausibleRange{"hydraulics.pump_max_pressure", 1e6, 1e8, "Pa", "10 to 1000 bar (loader cranes: 250-350 bar)"},
    PlausibleRange{"hydraulics.ls_margin", 1e5, 1e7, "Pa", "1 to 100 bar (load-sensing pumps hold 14-30 bar)"},
    PlausibleRange{"hydraulics.pump_volume", 1e-5, 1.0, "m^3", "10 mL of pipe to 1 m^3; a pump line with its hoses holds 0.5-5 L"},
    PlausibleRange{"hydraulics.pump_regulation_pressure", 1e3, 1e7, "Pa",
                   "0.01 to 100 bar from zero to full flow: narrower makes the pump line as stiff as the solver's step allows"},
    PlausibleRange{"hydraulics.pump_cutoff_pressure", 0.0, 1e8, "Pa",
                   "0 (pump_max_pressure - 20 bar) or 10 to 1000 bar, some 20-30 bar below the main relief"},
    // [cylinderN]
    PlausibleRange{"cylinderN.area", 1e-4, 0.05, "m^2",
                   "bores of 11 to 252 mm (paper: 49-125 mm; the largest loader cranes stay below 250 mm)"},
    PlausibleRange{"cylinderN.qmax", 1e-6, 1e-2, "m^3/s", "0.06 to 600 L/min (loader-crane valves pass 20-300 L/min)"},
    PlausibleRange{"cylinderN.reverse_area", 0.0, 0.05, "m^2", "0 (same as area) or an annulus within the bores of area"},
    PlausibleRange{"cylinderN.close_at", -50.0, 50.0, "rad or m", "an angle or a length of this crane"},
    PlausibleRange{"cylinderN.close_ramp", 1e-3, 100.0, "s", "a spool closing in 1 ms to 100 s"},
    PlausibleRange{"cylinderN.rod_area_ratio", 0.05, 0.95, "-", "the annulus of a rod as thick as 97 % of the bore to that of a thin rod"},
    PlausibleRange{"cylinderN.retracted_length", 0.0, 50.0, "m", "a cylinder no longer than a jib section"},
    PlausibleRange{"cylinderN.stroke", 0.0, 50.0, "m", "as retracted_length"},
    PlausibleRange{"cylinderN.dead_volume_a", 1e-5, 1.0, "m^3",
                   "10 mL (a short port; 1 m of 1/2 inch hose holds 130 mL) to 1 m^3"},
    PlausibleRange{"cylinderN.dead_volume_b", 1e-5, 1.0, "m^3", "as dead_volume_a"},
    PlausibleRange{"cylinderN.relief_pressure_a", 1e6, 1.25e8, "Pa", "10 to 1250 bar (1.25 times the largest hydraulics.pn)"},
    PlausibleRange{"cylinderN.relief_pressure_b", 1e6, 1.25e8, "Pa", "as relief_pressure_a"},
    PlausibleRange{"cylinderN.pressure_limit", 1e6, 1e8, "Pa",
                   "10 to 1000 bar, as the relief settings: the rating of the load charts (paper: pn, 200 bar)"},
    PlausibleRange{"cylinderN.leakage", 0.0, 1e-9, "m^3/(s Pa)", "none to 6 L/min per bar, a cylinder with no seals"},
    PlausibleRange{"cylinderN.spool_time_constant", 0.0, 10.0, "s", "none to a spool ten seconds slow"},
    PlausibleRange{"cylinderN.deadband", 0.0, 0.5, "-",
                   "no overlap to half the spool's travel (proportional valves: 5-20 %); at 1 the valve never opens"},
    PlausibleRange{"cylinderN.viscous_friction", 0.0, 1e8, "N s/m",
                   "none to a friction at 5 cm/s as large as the largest piston force (5 MN)"},
    PlausibleRange{"cylinderN.coulomb_friction", 0.0, 5e6, "N", "none to the force of the largest piston at the highest pressure"},
    PlausibleRange{"cylinderN.static_friction", 0.0, 5e6, "N", "as coulomb_friction"},
    PlausibleRange{"cylinderN.compensator_margin", 1e5, 1e7, "Pa", "1 to 100 bar (section compensators hold 5-20 bar)"},
    PlausibleRange{"cylinderN.tank_edge_drop", 0.0, 5e7, "Pa", "the P edges' (0) or a drop up to 500 bar at rated flow"},
    PlausibleRange{"cylinderN.cb_setting", 1e6, 1e8, "Pa",
                   "10 to 1000 bar (set about 1.3 times the largest holding pressure)"},
    PlausibleRange{"cylinderN.cb_pilot_ratio", 1.0, 20.0, "-", "1:1 to 20:1 (luffing cylinders: 3-10)"},
    PlausibleRange{"cylinderN.cb_opening_pressure", 1e5, 5e7, "Pa", "1 to 500 bar from crack to full opening"},
    PlausibleRange{"cylinderN.cb_qmax", 1e-6, 1e-1, "m^3/s", "0.06 to 6000 L/min"},
    PlausibleRange{"cylinderN.cb_nominal_drop", 1e4, 1e7, "Pa", "0.1 to 100 bar (catalogues: 5-20 bar)"},
    PlausibleRange{"cylinderN.spool[k].t", 0.0, 1e5, "s", "a time of the run (solver.t_end)"},
    PlausibleRange{"cylinderN.spool[k].opening", -1.0, 1.0, "-", "fully open the other way to fully open"},
    PlausibleRange{"cylinderN.flow_curve[k].opening", 0.0, 1.0, "-", "a spool opening past the overlap"},
    PlausibleRange{"cylinderN.flow_curve[k].fraction", 0.0, 1.0, "-", "none to the flow at full opening, qmax"},
    // [slewing]
    PlausibleRange{"slewing.j0", 0.0, 1e7, "kg m^2",
                   "none (a column light beside its jib) to the slewing parts of the largest cranes"},
    PlausibleRange{"slewing.offset", 0.0, 10.0, "m", "the pivot O on the slewing axis to 10 m beside it"},
    PlausibleRange{"slewing.column_mass", 0.0, 1e5, "kg", "none to the column of a 100 t crane"},
    PlausibleRange{"slewing.displacement", 1e-6, 0.1, "m^3/rad",
                   "20 N m to 2 MN m at 20 MPa: a bench model to the slewing gear of the largest loader crane"},
    PlausibleRange{"slewing.qmax", 1e-6, 1e-2, "m^3/s", "as cylinderN.qmax"},
    PlausibleRange{"slewing.relief_pressure_a", 1e6, 1.25e8, "Pa", "as cylinderN.relief_pressure_a"},
    PlausibleRange{"slewing.relief_pressure_b", 1e6, 1.25e8, "Pa", "as cylinderN.relief_pressure_a"},
    PlausibleRange{"slewing.pressure_limit", 1e6, 1e8, "Pa", "as cylinderN.pressure_limit"},
    PlausibleRange{"slewing.deadband", 0.0, 0.5, "-", "as cylinderN.deadband"},
    PlausibleRange{"slewing.dead_volume_a", 1e-5, 1.0, "m^3",
                   "the compressible model's chamber A of the slew drive with its hoses, as cylinderN.dead_volume_a"},
    PlausibleRange{"slewing.dead_volume_b", 1e-5, 1.0, "m^3", "as dead_volume_a"},
    PlausibleRange{"slewing.leakage", 0.0, 1e-9, "m^3/(s Pa)", "as cylinderN.leakage (a motor's internal leakage)"},
    PlausibleRange{"slewing.spool_time_constant", 0.0, 10.0, "s", "as cylinderN.spool_time_constant"},
    PlausibleRange{"slewing.viscous_friction", 0.0, 1e8, "N m s/rad",
                   "the bearing's and gear's friction per rad/s: none to 2 MN m, the largest slewing torque, at 0.02 rad/s"},
    PlausibleRange{"slewing.coulomb_friction", 0.0, 2e6, "N m",
                   "the bearing's Coulomb torque: none to the largest slewing torque (displacement 0.1 m^3/rad at 20 MPa)"},
    PlausibleRange{"slewing.static_friction", 0.0, 2e6, "N m", "as coulomb_friction"},
    PlausibleRange{"slewing.phi_min", -50.0, 50.0, "rad",
                   "eight turns each way: an endless slewing gear gives stops it never reaches"},
    PlausibleRange{"slewing.phi_max", -50.0, 50.0, "rad", "as phi_min"},
    PlausibleRange{"slewing.bearing_moment_rating", 0.0, 1e8, "N m",
                   "not rated to the slewing bearings of the largest cranes"},
    PlausibleRange{"slewing.bearing_axial_rating", 0.0, 1e8, "N", "not rated to 10000 t"},
    PlausibleRange{"slewing.spool[k].t", 0.0, 1e5, "s", "a time of the run (solver.t_end)"},
    PlausibleRange{"slewing.spool[k].opening", -1.0, 1.0, "-", "fully open the other way to fully open"},
    PlausibleRange{"slewing.flow_curve[k].opening", 0.0, 1.0, "-", "as cylinderN.flow_curve"},
    PlausibleRange{"slewing.flow_curve[k].fraction", 0.0, 1.0, "-", "as cylinderN.flow_curve"},
    PlausibleRange{"slewing.compensator_margin", 1e5, 1e7, "Pa", "as cylinderN.compensator_margin"},
    PlausibleRange{"slewing.tank_edge_drop", 0.0, 5e7, "Pa", "as cylinderN.tank_edge_drop"},
    // [vehicle]
    PlausibleRange{"vehicle.mass", 100.0, 1e6, "kg",
                   "a trailer's chassis under a bench crane to a heavy truck with ballast"},
    PlausibleRange{"vehicle.cg[i]", -50.0, 50.0, "m", "within a vehicle of up to 50 m about the slewing axis"},
    PlausibleRange{"vehicle.supports[k].x", -50.0, 50.0, "m", "as cg"},
    PlausibleRange{"vehicle.supports[k].y", -50.0, 50.0, "m", "as cg"},
    PlausibleRange{"vehicle.ground", -50.0, 0.0, "m", "the ground below O, up to 50 m"},
    PlausibleRange{"vehicle.stability_factor", 1.0, 10.0, "-",
                   "the cargo's weight as it is to ten times it; the standards' factors lie near 1.25"},
    // [initial]
    PlausibleRange{"initial.alpha", -kTurn, kTurn, "rad", "an angle: more than a turn is a value in degrees"},
    PlausibleRange{"initial.beta", -kTurn, kTurn, "rad", "as alpha"},
    PlausibleRange{"initial.u3", -25.0, 50.0, "m", "the telescope inside a section of up to 50 m"},
    PlausibleRange{"initial.nu", -M_PI / 2, M_PI / 2, "rad", "the rope hangs below the tip"},
    PlausibleRange{"initial.alpha_dot", -10.0, 10.0, "rad/s", "a jib turning at up to 1.6 turns a second"},
    PlausibleRange{"initial.beta_dot", -10.0, 10.0, "rad/s", "as alpha_dot"},
    PlausibleRange{"initial.u3_dot", -10.0, 10.0, "m/s", "a telescope at up to 10 m/s"},
    PlausibleRange{"initial.nu_dot", -50.0, 50.0, "rad/s",
                   "above a cargo swinging up from the lowest point of the shortest rope, sqrt(2 g / l3)"},
    PlausibleRange{"initial.phi", -50.0, 50.0, "rad", "as slewing.phi_min"},
    PlausibleRange{"initial.psi", -M_PI / 2, M_PI / 2, "rad", "as nu"},
    PlausibleRange{"initial.phi_dot", -10.0, 10.0, "rad/s", "as alpha_dot"},
    PlausibleRange{"initial.psi_dot", -50.0, 50.0, "rad/s", "as nu_dot"},
    // [solver]
    PlausibleRange{"solver.t_end", 1e-3, 1e5, "s", "a millisecond to a day of crane motion"},
    PlausibleRange{"solver.rtol", 1e-12, 1e-2, "-", "from 1 % to near the precision of a double"},
    PlausibleRange{"solver.atol", 1e-14, 1e-2, "SI",
                   "the smallest and largest useful absolute error of every state (rad, m, Pa)"},
    PlausibleRange{"solver.output_dt", 1e-6, 1e5, "s",
                   "a microsecond (times of the run stay distinct in a double) to t_end"},
    PlausibleRange{"solver.max_steps", 1.0, 1e6, "-",
                   "CVODE steps between two outputs: a run that needs more ends (exit 4) within about a minute"},
    PlausibleRange{"solver.max_samples", 1.0, 2e7, "-",
                   "trajectory rows a run may keep in memory (472 bytes each: 9.4 GB at the bound)"},
    // [control]
    PlausibleRange{"control.period", 1e-4, 10.0, "s", "a 10 kHz to a 0.1 Hz controller"},
    PlausibleRange{"control.ramp", 0.0, 10.0, "s", "a step to the longest period"},
    PlausibleRange{"control.target[0]", -kTurn, kTurn, "rad", "alpha, an angle"},
    PlausibleRange{"control.target[1]", -kTurn, kTurn, "rad", "beta, an angle"},
    PlausibleRange{"control.target[2]", -25.0, 50.0, "m", "u3, as initial.u3"},
    PlausibleRange{"control.target[3]", -50.0, 50.0, "rad", "phi, the slew angle, as slewing.phi_min"},
    PlausibleRange{"control.kp[i]", 0.0, 1e3, "1/s", "none to a loop 100 times faster than the valve's 0.1 s"},
    PlausibleRange{"control.ki[i]", 0.0, 1e4, "1/s^2", "the square of kp's bound over ten"},
    PlausibleRange{"control.setpoint_speed", 0.0, 1.0, "-", "a step to the drive's full rate"},
    PlausibleRange{"control.tip_kp", 0.0, 1e3, "1/s", "as kp"},
    PlausibleRange{"control.weights[i]", 1e-6, 1e6, "s^2/rad^2 or s^2/m^2", "relative weights within twelve decades"},
    PlausibleRange{"control.damping", 0.0, 100.0, "m/rad", "none to a damping that swamps a 50 m jib's Jacobian"},
    PlausibleRange{"control.sway_gain", 0.0, 1e3, "1/s", "as kp"},
    PlausibleRange{"control.sway_rate_gain", 0.0, 1e3, "-", "as kp, per rad/s"},
    PlausibleRange{"control.settle_tolerance", 1e-6, 10.0, "m or rad", "a micrometre to a band wider than any move"},
    PlausibleRange{"control.path[k].t", 0.0, 1e5, "s", "a time of the run (solver.t_end)"},
    PlausibleRange{"control.path[k].x", -100.0, 100.0, "m", "a tip within twice the longest jib"},
    PlausibleRange{"control.path[k].y", -100.0, 100.0, "m", "as x"},
    PlausibleRange{"control.path[k].phi", -50.0, 50.0, "rad", "the slew angle, as slewing.phi_min"},
};

// "cylinder2.area" -> "cylinderN.area", "control.kp[1]" -> "control.kp[i]",
// "cylinder1.spool[3].t" -> "cylinderN.spool[k].t"
std::string generic_key(std::string_view key) {
  std::string k(key);
  if (k.rfind("cylinder", 0) == 0 && k.size() > 9 && std::isdigit(static_cast<unsigned char>(k[8])) && k[9] == '.')
    k[8] = 'N';
  const auto open = k.find('[');
  const auto close = k.find(']', open);
  if (open == std::string::npos || close == std::string::npos) return k;
  return k.substr(0, open) + (close + 1 < k.size() ? "[k]" : "[i]") + k.substr(close + 1);
}

}  // namespace

std::string bound_text(double x) {
  if (x == 0.0) return "0";
  const int e = static_cast<int>(std::floor(std::log10(std::abs(x)) + 1e-12));
  if (e >= -3 && e < 4) return fmt::format("{:.7g}", x);
  return fmt::format("{:.7g}e{}", x / std::pow(10.0, e), e);
}

std::span<const PlausibleRange> plausible_ranges() { return kRanges; }

const PlausibleRange* plausible_range(std::string_view key) {
  // an element with a row of its own ("control.target[2]") before the generic one
  for (const std::string& k : {std::string(key), generic_key(key)}) {
    std::string exact = k;
    if (exact.rfind("cylinder", 0) == 0 && exact.size() > 9 && exact[9] == '.') exact[8] = 'N';
    for (const PlausibleRange& r : kRanges)
      if (r.key == exact) return &r;
  }
  return nullptr;
}

std::string key_unit(std::string_view key, std::string_view otherwise) {
  const PlausibleRange* r = plausible_range(key);
  if (r == nullptr) return std::string(otherwise);
  return r->unit == "-" ? "1" : std::string(r->unit);
}

void check_plausible(const std::string& source, std::string_view range_key, double v, const std::string& key,
                     const std::string& value) {
  const PlausibleRange* r = plausible_range(range_key);
  if (!r) throw std::logic_error("no plausible range for " + std::string(range_key));
  if (std::isfinite(v) && v >= r->lo && v <= r->hi) return;
  throw InputError(source, key.empty() ? std::string(range_key) : key,
                   value.empty() ? fmt::format("{}", v) : value,
                   fmt::format("must be in [{}, {}] {} ({})", bound_text(r->lo), bound_text(r->hi), r->unit, r->why));
}

std::string plausible_ranges_markdown() {
  std::string out = "| key | lower | upper | unit | why |\n|---|---|---|---|---|\n";
  for (const PlausibleRange& r : kRanges)
    out += fmt::format("| `{}` | {} | {} | {} | {} |\n", r.key, bound_text(r.lo), bound_text(r.hi), r.unit, r.why);
  return out;
}

}  // namespace jibsim
