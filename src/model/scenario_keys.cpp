// scenario_keys.cpp - the table of scenario keys (scenario_keys.hpp): every key of the
// format bound to its field, the keys that follow others, and the numbers by key.
#include "jibsim/model/scenario_keys.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "jibsim/util/error.hpp"

namespace jibsim {

namespace {

constexpr std::array<ScenarioTable, 11> kTables{{
    {"crane", "the rigid links and the cargo"},
    {"linkage", "dimensions of Fig. 1-2 of the paper used by (11)-(22): the two drive mechanisms"},
    {"hydraulics", "the supply and, for the compressible model, the oil, the valves and the end stops"},
    {"cylinder1", "lifts the first jib section (triangle A-O-B, (11))"},
    {"cylinder2", "drives the second jib section through the four-bar linkage, (13)-(22)"},
    {"cylinder3", "the telescope: U3 is the coordinate u3 itself"},
    {"slewing", "the column slewing the jib system about the vertical axis, and its drive (docs/MODEL.md, "
                "\"The slewing crane\"); the table present: the six-coordinate model"},
    {"vehicle", "the vehicle the slewing crane stands on, its supports and the ground (docs/MODEL.md Part IV); "
                "the table present: the stability against overturning, which needs a [slewing] table"},
    {"initial", "the state at t = 0"},
    {"solver", "CVODE's settings and the size of the output"},
    {"control", "closed-loop control (docs/CONTROL.md); law = \"none\" is open loop and ignores the rest"},
}};

}  // namespace

const std::array<ScenarioTable, 11>& scenario_tables() { return kTables; }

namespace {

// the slew drive turns phi: its directions are the senses of phi
bool rotary(const ScenarioKey& key) { return key.table == "slewing"; }

}  // namespace

const char* direction_name(const ScenarioKey& key, Direction d) {
  if (rotary(key)) return d == Direction::extend ? "positive" : "negative";
  return d == Direction::extend ? "extend" : "retract";
}

bool direction_from_name(const ScenarioKey& key, std::string_view name, Direction& d) {
  for (const Direction x : {Direction::extend, Direction::retract})
    if (name == direction_name(key, x)) {
      d = x;
      return true;
    }
  return false;
}

std::string direction_choices(const ScenarioKey& key) {
  return fmt::format("\"{}\" or \"{}\"", direction_name(key, Direction::extend),
                     direction_name(key, Direction::retract));
}

std::vector<ScenarioKey> bind_keys(Scenario& s) {
  Crane& c = s.crane;
  LinkageGeometry& g = c.linkage;
  Hydraulics& h = c.hydraulics;
  InitialState& i = s.initial;
  SolverSettings& o = s.solver;
  std::vector<ScenarioKey> b{
      {"", "name", &s.name, "shown in outputs and plot titles"},
      {"crane", "l1", &c.l1, "length of the first jib section"},
      {"crane", "l2", &c.l2, "length of the second jib section"},
      {"crane", "l3", &c.l3, "rope length, boom tip to cargo"},
      {"crane", "m1", &c.m1, "mass of the first jib section"},
      {"crane", "m2", &c.m2, "mass of the second jib section"},
      {"crane", "m3", &c.m3, "mass of the telescopic section"},
      {"crane", "m4", &c.m4, "mass of the cargo, a point mass"},
      {"crane", "J1", &c.J1, "inertia of the first section about the pivot O; left out, m1 l1^2 / 3", true},
      {"crane", "J2", &c.J2,
          "inertia of the second section about its centre of mass; left out, m2 l2^2 / 12", true},
      {"crane", "J3", &c.J3,
          "inertia of the telescope about its centre of mass; left out, m3 l2^2 / 12", true},
      {"crane", "g", &c.g, "gravitational acceleration"},
      {"linkage", "AO", &g.AO, "column anchor A of cylinder 1 to the pivot O"},
      {"linkage", "OB", &g.OB, "pivot O to the rod eye B on the first section"},
      {"linkage", "CD", &g.CD, "cylinder-2 anchor C to the linkage pivot D on the first section"},
      {"linkage", "DF", &g.DF, "rocker D-F; F carries the rod eye of cylinder 2"},
      {"linkage", "FG", &g.FG, "coupler F-G"},
      {"linkage", "EG", &g.EG, "knuckle E to G on the second section"},
      {"linkage", "DE", &g.DE, "D to the knuckle E along the first section"},
      {"linkage", "theta1", &g.theta1, "angle of the paper's Fig. 1, not used by (11)-(22)"},
      {"linkage", "theta2", &g.theta2, "angle in (11)"},
      {"linkage", "theta3", &g.theta3, "angle in (11)"},
      {"linkage", "theta4", &g.theta4, "angle between D-C and the first section, (21)-(22)"},
      {"linkage", "theta5", &g.theta5, "angle of E-G to the second section, (14)"},
      {"hydraulics", "pn", &h.pn, "P_n, supply pressure of the working fluid, (23)"},
      {"hydraulics", "rho", &h.rho, "oil density, (24); kept for reference, qmax replaces (24)"},
      {"hydraulics", "smoothing_pressure", &h.smoothing_pressure,
          "half-width of the smoothing band of sqrt in (23), as a working-chamber pressure"},
      {"hydraulics", "flow_floor_fraction", &h.flow_floor_fraction,
          "flow floor while a valve is open, as a fraction of qmax"},
      {"hydraulics", "model", &h.model,
          "model of the drives: one pressure per cylinder, (23), or two chamber pressures "
          "(docs/MODEL.md Part II)"},
      {"hydraulics", "valve_law", &h.valve_law,
          "compressible model: orifice edges P-A, B-T, or (23) as a flow law"},
      {"hydraulics", "oil_bulk_modulus", &h.oil_bulk_modulus, "compressible model: K_oil"},
      {"hydraulics", "hose_bulk_modulus", &h.hose_bulk_modulus,
          "compressible model: K_hose; 1/K_eff = 1/K_oil + 1/K_hose + 1/K_steel"},
      {"hydraulics", "steel_bulk_modulus", &h.steel_bulk_modulus,
          "compressible model: K_steel of tubes and barrels"},
      {"hydraulics", "tank_pressure", &h.tank_pressure,
          "compressible model: p_T, return line, gauge like pn"},
      {"hydraulics", "laminar_pressure", &h.laminar_pressure,
          "compressible model: half-width of the laminar band of the orifice law"},
      {"hydraulics", "relief_override", &h.relief_override,
          "compressible model: rise above a relief setting at which it passes qmax"},
      {"hydraulics", "end_stop_stiffness", &h.end_stop_stiffness,
          "compressible model: stiffness k_s of the end stops"},
      {"hydraulics", "end_stop_damping", &h.end_stop_damping,
          "compressible model: damping c_s of the end stops"},
      {"hydraulics", "end_stop_width", &h.end_stop_width,
          "compressible model: penetration over which an end stop ramps in"},
      {"hydraulics", "friction_velocity", &h.friction_velocity,
          "compressible model: v_s of the Coulomb law F_c tanh(U_dot / v_s)"},
      {"hydraulics", "stribeck_velocity", &h.stribeck_velocity,
          "compressible model: v_st, decay of the Stribeck peak exp(-(U_dot / v_st)^2)"},
      {"hydraulics", "air_fraction", &h.air_fraction,
          "compressible model: undissolved air at atmospheric pressure, isothermal"},
      {"hydraulics", "supply", &h.supply,
          "compressible model: what feeds the valves, the constant pressure pn or a load-sensing pump "
          "(docs/MODEL.md Part V)"},
      {"hydraulics", "pump_max_flow", &h.pump_max_flow, "load-sensing supply: Q_max, the pump's full flow"},
      {"hydraulics", "pump_max_pressure", &h.pump_max_pressure,
          "load-sensing supply: p_max, setting of the main relief on the pump line"},
      {"hydraulics", "ls_margin", &h.ls_margin,
          "load-sensing supply: dp_LS, pump pressure held above the highest load pressure"},
      {"hydraulics", "compensation", &h.compensation,
          "load-sensing supply: compensators before the spools (pre) or after them, flow sharing (post)"},
      {"hydraulics", "pump_volume", &h.pump_volume, "load-sensing supply: V_P, oil volume of the pump line"},
      {"hydraulics", "pump_regulation_pressure", &h.pump_regulation_pressure,
          "load-sensing supply: dp_R, pressure error over which the pump swings from zero to full flow"},
      {"hydraulics", "pump_cutoff_pressure", &h.pump_cutoff_pressure,
          "load-sensing supply: p_c, pump pressure at which the pump destrokes (pressure cut-off); "
          "0: pump_max_pressure - 2 MPa"},
  };
  // the three cylinders share one set of keys
  for (std::size_t k = 0; k < c.cylinders.size(); ++k) {
    Cylinder& cyl = c.cylinders[k];
    const std::string t = "cylinder" + std::to_string(k + 1);
    b.push_back({t, "area", &cyl.area, "A_i, piston area of the working chamber"});
    b.push_back({t, "direction", &cyl.direction, "commanded sense of the rod when the spool opens"});
    b.push_back({t, "qmax", &cyl.qmax,
        "valve flow at full opening, replacing (24); `jibsim calibrate` finds it from target speeds"});
    b.push_back({t, "spool", &cyl.spool,
        "relative spool opening over time, [[t, opening], ...], linear between points, held after the "
        "last; [[0.0, 0.0]] keeps the valve shut"});
    b.push_back({t, "reverse_area", &cyl.reverse_area,
        "working area for a spool open the other way (negative opening); 0: the same as area"});
    b.push_back({t, "close_when", &cyl.close_at.coordinate,
        "coordinate whose target closes the valve (a target-based close)"});
    b.push_back({t, "close_at", &cyl.close_at.value,
        "target of close_when: from the instant it is crossed the spool ramps to 0"});
    b.push_back({t, "close_ramp", &cyl.close_at.ramp, "closing time of the spool at the target"});
    b.push_back({t, "rod_area_ratio", &cyl.rod_area_ratio,
        "area of the other chamber over the working area (or its inverse for a retracting cylinder)"});
    b.push_back({t, "retracted_length", &cyl.retracted_length,
        "U_i of the fully retracted rod; used when stroke > 0"});
    b.push_back({t, "stroke", &cyl.stroke,
        "stroke; 0: retracted_length = U_i(0) / 2, stroke = 1.5 U_i(0); both also bound the load charts"});
    b.push_back({t, "dead_volume_a", &cyl.dead_volume_a,
        "compressible model: cap-side volume at x = 0, with hoses and ports"});
    b.push_back({t, "dead_volume_b", &cyl.dead_volume_b,
        "compressible model: rod-side volume at x = stroke, with hoses"});
    b.push_back({t, "relief_pressure_a", &cyl.relief_pressure_a,
        "cap-side relief setting (both models; the paper's drive is capped at it); left out, 1.25 hydraulics.pn", true});
    b.push_back({t, "relief_pressure_b", &cyl.relief_pressure_b,
        "rod-side relief setting (both models; the paper's drive is capped at it); left out, 1.25 hydraulics.pn", true});
    b.push_back({t, "pressure_limit", &cyl.pressure_limit,
        "largest |working pressure| the cylinder may hold statically, the rating of the load charts"});
    b.push_back({t, "leakage", &cyl.leakage,
        "compressible model: internal leakage A -> B per pressure difference"});
    b.push_back({t, "spool_time_constant", &cyl.spool_time_constant,
        "compressible model: first-order lag of the spool, 0 = none"});
    b.push_back({t, "deadband", &cyl.deadband,
        "overlap of the spool, a fraction of its travel in [0, 1): an opening with |opening| <= deadband "
        "is closed; 0 = none"});
    b.push_back({t, "flow_curve", &cyl.flow_curve,
        "the spool's characteristic past the overlap, [[opening, fraction], ...]: the fraction of qmax "
        "passed at each |opening|, a monotone cubic through (deadband, 0), the points and (1, 1); [] = linear"});
    b.push_back({t, "viscous_friction", &cyl.viscous_friction,
        "compressible model: c_v, friction per rod speed"});
    b.push_back({t, "coulomb_friction", &cyl.coulomb_friction, "compressible model: F_c, Coulomb friction"});
    b.push_back({t, "static_friction", &cyl.static_friction,
        "compressible model: F_s, breakaway force of the Stribeck law, 0 = no peak"});
    b.push_back({t, "compensator_margin", &cyl.compensator_margin,
        "load-sensing supply: dp_C, the drop a pre-compensated section's compensator holds across the spool, "
        "at which qmax passes it fully open"});
    b.push_back({t, "tank_edge_drop", &cyl.tank_edge_drop,
        "compressible model: the drop at which a fully open edge to tank (A-T, B-T) passes qmax; 0 = the P "
        "edges' nominal drop (pn - tank_pressure, on the load-sensing supply pump_max_pressure - tank_pressure)"});
    b.push_back({t, "counterbalance", &cyl.counterbalance,
        "compressible model: a counterbalance valve between the valve and the holding chamber, which holds the "
        "load with the spool closed and meters its lowering by the other chamber's pressure"});
    b.push_back({t, "cb_chamber", &cyl.cb_chamber,
        "compressible model: the load-holding chamber the counterbalance valve sits on, a (cap side) or b"});
    b.push_back({t, "cb_setting", &cyl.cb_setting,
        "compressible model: p_crack, the counterbalance valve's crack pressure without pilot"});
    b.push_back({t, "cb_pilot_ratio", &cyl.cb_pilot_ratio,
        "compressible model: psi, the counterbalance valve's pilot area over its seat area"});
    b.push_back({t, "cb_opening_pressure", &cyl.cb_opening_pressure,
        "compressible model: dp_open, the rise of p_H + psi p_pilot above cb_setting to the full opening"});
    b.push_back({t, "cb_qmax", &cyl.cb_qmax,
        "compressible model: flow of the fully open counterbalance poppet at cb_nominal_drop"});
    b.push_back({t, "cb_nominal_drop", &cyl.cb_nominal_drop,
        "compressible model: the pressure drop across the fully open poppet at which it passes cb_qmax"});
  }
  // the slewing crane ([slewing]; written only when enabled): the slew drive is a
  // fourth drive with the characteristic (23), a displacement for the area
  Slewing& w = s.slewing;
  Cylinder& sd = w.drive;
  const std::vector<ScenarioKey> slewing{
      {"slewing", "j0", &w.j0, "J0, inertia of the column and what turns with it about the slewing axis, booms excluded"},
      {"slewing", "offset", &w.offset, "r0, radius of the pivot O from the slewing axis"},
      {"slewing", "column_mass", &w.column_mass,
          "the column and what slews with it, booms excluded, its centre of gravity on the slewing axis at O's "
          "height; its weight enters the stability against overturning ([vehicle]) only"},
      {"slewing", "displacement", &sd.area,
          "D, the slew drive's displacement per radian of phi, its area in (23): a rack and pinion's piston "
          "area times the pinion's pitch radius, a motor's displacement per radian over the gear ratio"},
      {"slewing", "qmax", &sd.qmax, "valve flow of the slew drive at full opening"},
      {"slewing", "direction", &sd.direction,
          "sense of phi the drive turns the column in when the spool opens (positive: counterclockwise seen "
          "from above)"},
      {"slewing", "spool", &sd.spool,
          "relative spool opening of the slew valve over time, [[t, opening], ...], as a cylinder's; "
          "[[0.0, 0.0]] keeps the slew locked"},
      {"slewing", "relief_pressure_a", &sd.relief_pressure_a,
          "relief setting of the chamber that turns phi in `direction`, capping the drive as a cylinder's; "
          "left out, 1.25 hydraulics.pn", true},
      {"slewing", "relief_pressure_b", &sd.relief_pressure_b,
          "relief setting of the other chamber; left out, 1.25 hydraulics.pn", true},
      {"slewing", "pressure_limit", &sd.pressure_limit,
          "largest |working pressure| the slew drive may hold statically, its rating"},
      {"slewing", "deadband", &sd.deadband,
          "overlap of the slew valve's spool, a fraction of its travel in [0, 1), as a cylinder's; 0 = none"},
      {"slewing", "flow_curve", &sd.flow_curve,
          "the slew valve's characteristic past the overlap, [[opening, fraction], ...], as a cylinder's; [] = linear"},
      {"slewing", "dead_volume_a", &sd.dead_volume_a,
          "compressible model: V_A, the constant volume of the chamber that turns phi positive, with its hoses"},
      {"slewing", "dead_volume_b", &sd.dead_volume_b,
          "compressible model: V_B, the constant volume of the chamber that turns phi negative, with its hoses"},
      {"slewing", "leakage", &sd.leakage, "compressible model: internal leakage A -> B per pressure difference"},
      {"slewing", "spool_time_constant", &sd.spool_time_constant,
          "compressible model: first-order lag of the slew valve's spool, 0 = none"},
      {"slewing", "viscous_friction", &sd.viscous_friction,
          "compressible model: c_v, friction torque of the bearing and gear per phi_dot"},
      {"slewing", "coulomb_friction", &sd.coulomb_friction,
          "compressible model: T_c, Coulomb friction torque, smoothed by tanh(phi_dot / friction_velocity)"},
      {"slewing", "static_friction", &sd.static_friction,
          "compressible model: T_s, breakaway torque of the Stribeck law, 0 = no peak"},
      {"slewing", "phi_min", &w.phi_min, "end stop of the slew at the smallest phi"},
      {"slewing", "phi_max", &w.phi_max, "end stop of the slew at the largest phi"},
      {"slewing", "compensator_margin", &sd.compensator_margin,
          "load-sensing supply: dp_C of the slew valve, the fourth section, as a cylinder's"},
      {"slewing", "tank_edge_drop", &sd.tank_edge_drop,
          "compressible model: the drop at which the slew valve's fully open edges to tank pass qmax; 0 = the P "
          "edges' nominal drop, as a cylinder's"},
      {"slewing", "bearing_moment_rating", &w.bearing_moment_rating,
          "the slewing bearing's rated |tilting moment|, which limits the load chart's capacity; 0 = not rated"},
      {"slewing", "bearing_axial_rating", &w.bearing_axial_rating,
          "the slewing bearing's rated |axial force|, which limits the load chart's capacity; 0 = not rated"},
  };
  b.insert(b.end(), slewing.begin(), slewing.end());
  // the vehicle ([vehicle]; written only when enabled): the world frame of [slewing]
  Vehicle& v = s.vehicle;
  const std::vector<ScenarioKey> vehicle{
      {"vehicle", "mass", &v.mass, "everything that does not slew: the truck, the crane's base and the ballast"},
      {"vehicle", "cg", &v.cg,
          "the centre of gravity of that mass, x, y and z in the world frame of the slewing crane (origin on "
          "the slewing axis at O's height, x along the boom plane at phi = 0, z up)"},
      {"vehicle", "supports", &v.supports,
          "the ground contacts (outrigger pads, wheels), x and y of each in the world frame, at least 3 and at most 8, "
          "corners of a convex polygon counterclockwise seen from above; edge k runs from support k to k + 1"},
      {"vehicle", "ground", &v.ground, "height of the ground plane in the world frame, below O: negative"},
      {"vehicle", "stability_factor", &v.stability_factor,
          "the factor on the cargo's weight in the stability capacity: take it, and whatever else the test load "
          "includes, from the standard that applies (EN 12999 for loader cranes)"},
  };
  b.insert(b.end(), vehicle.begin(), vehicle.end());
  const std::vector<ScenarioKey> rest{
      {"initial", "alpha", &i.alpha, "angle of the first section from the x axis"},
      {"initial", "beta", &i.beta, "angle of the second section from the x axis"},
      {"initial", "u3", &i.u3, "telescope extension U3"},
      {"initial", "nu", &i.nu, "rope angle from the vertical"},
      {"initial", "alpha_dot", &i.alpha_dot, "rate of alpha"},
      {"initial", "beta_dot", &i.beta_dot, "rate of beta"},
      {"initial", "u3_dot", &i.u3_dot, "rate of u3"},
      {"initial", "nu_dot", &i.nu_dot, "rate of nu"},
      {"initial", "phi", &i.phi, "slew angle about the vertical axis, counterclockwise seen from above ([slewing])",
          false, true},
      {"initial", "psi", &i.psi, "cargo's swing out of the boom plane ([slewing])", false, true},
      {"initial", "phi_dot", &i.phi_dot, "rate of phi ([slewing])", false, true},
      {"initial", "psi_dot", &i.psi_dot, "rate of psi ([slewing])", false, true},
      {"solver", "t_end", &o.t_end, "end of the run"},
      {"solver", "rtol", &o.rtol, "CVODE relative tolerance"},
      {"solver", "atol", &o.atol, "CVODE absolute tolerance, every state"},
      {"solver", "output_dt", &o.output_dt, "spacing of the trajectory samples"},
      {"solver", "max_steps", &o.max_steps, "CVODE steps allowed between two outputs"},
      {"solver", "max_samples", &o.max_samples, "largest number of trajectory rows a run may produce"},
  };
  b.insert(b.end(), rest.begin(), rest.end());
  // closed-loop control, docs/CONTROL.md §5 (written only when a law is set)
  ControlSettings& k = s.control;
  const std::vector<ScenarioKey> control{
      {"control", "law", &k.law,
          "closed-loop law driving the valves; \"none\" leaves them to their spool schedules "
          "(docs/CONTROL.md)"},
      {"control", "period", &k.period, "T, control period: the law is called at t = k T"},
      {"control", "ramp", &k.ramp,
          "ramp of each command from the present opening, 0 = a step; at most period"},
      {"control", "target", &k.target, "law joint: alpha, beta, u3 to reach, and on the slewing crane phi (left out: the slew held)"},
      {"control", "kp", &k.kp, "law joint: proportional gains on alpha, gamma, u3"},
      {"control", "ki", &k.ki, "law joint: integral gains"},
      {"control", "anti_windup", &k.anti_windup,
          "law joint: true stops an integral while its valve saturates"},
      {"control", "setpoint_speed", &k.setpoint_speed,
          "law joint: the set-point's peak rate, a fraction of the drive's full-opening rate at the start; 0 = a step"},
      {"control", "path", &k.path,
          "law tip: the tip path [[t, x, y], ...] or [[t, x, y, phi], ...] (phi the slew angle), linear between points, held after the last"},
      {"control", "tip_kp", &k.tip_kp, "law tip: K, feedback on the tip error"},
      {"control", "weights", &k.weights, "law tip: w_alpha, w_beta, w_u3, relative cost of each joint rate"},
      {"control", "damping", &k.damping, "law tip: lambda of the damped inverse"},
      {"control", "sway_damping", &k.sway_damping,
          "either law: true adds sway damping through the tip speed"},
      {"control", "sway_gain", &k.sway_gain, "either law: k_nu, tip speed l3 k_nu sin(nu) along x"},
      {"control", "sway_rate_gain", &k.sway_rate_gain,
          "either law: k_nu_dot, tip speed l3 k_nu_dot nu_dot along x"},
      {"control", "load_compensation", &k.load_compensation,
          "either law: true divides each feed-forward opening by the drive's gain at the holding load"},
      {"control", "settle_tolerance", &k.settle_tolerance,
          "band of the settling_time measure: tip distance (tip) or each coordinate's (joint)"},
  };
  b.insert(b.end(), control.begin(), control.end());
  for (ScenarioKey& key : b) {
    if (key.table == "slewing") key.slewing = true;
    if (key.table == "vehicle") key.vehicle = true;
    // the load-sensing supply's keys (after `supply`, and each cylinder's margin)
    static constexpr const char* kLoadSensingKeys[] = {"supply", "pump_max_flow", "pump_max_pressure", "ls_margin",
                                                       "compensation",  "pump_volume", "pump_regulation_pressure",
                                                       "pump_cutoff_pressure",
                                                       "compensator_margin"};
    for (const char* k : kLoadSensingKeys)
      if (key.key == k && (key.table == "hydraulics" || key.table == "slewing" || key.table.rfind("cylinder", 0) == 0))
        key.load_sensing = true;
  }
  return b;
}

const ScenarioKey* find_key(const std::vector<ScenarioKey>& all, std::string_view table, std::string_view key) {
  for (const ScenarioKey& b : all)
    if (b.table == table && b.key == key) return &b;
  return nullptr;
}

std::string known_keys(const std::vector<ScenarioKey>& all, const std::string& table) {
  std::string list;
  for (const ScenarioKey& b : all) {
    if (b.table != table) continue;
    if (!list.empty()) list += ", ";
    list += b.key;
  }
  if (table.empty()) {
    list = "format_version, " + list;
    for (const ScenarioTable& t : kTables) list += ", [" + std::string(t.name) + "]";
  }
  return list;
}

void resolve_followers(Scenario& s, const std::set<std::string>& given) {
  // inertias not given follow the slender-rod formulas of the resolved values
  Crane& c = s.crane;
  const SlenderRodInertias rod = slender_rod_inertias(c.l1, c.l2, c.m1, c.m2, c.m3);
  if (!given.count("crane.J1")) c.J1 = rod.J1;
  if (!given.count("crane.J2")) c.J2 = rod.J2;
  if (!given.count("crane.J3")) c.J3 = rod.J3;
  // relief settings not given follow the supply pressure in use
  for (std::size_t k = 0; k < c.cylinders.size(); ++k) {
    const std::string t = "cylinder" + std::to_string(k + 1);
    if (!given.count(t + ".relief_pressure_a")) c.cylinders[k].relief_pressure_a = kReliefFactor * c.hydraulics.pn;
    if (!given.count(t + ".relief_pressure_b")) c.cylinders[k].relief_pressure_b = kReliefFactor * c.hydraulics.pn;
  }
  Cylinder& slew = s.slewing.drive;
  if (!given.count("slewing.relief_pressure_a")) slew.relief_pressure_a = kReliefFactor * c.hydraulics.pn;
  if (!given.count("slewing.relief_pressure_b")) slew.relief_pressure_b = kReliefFactor * c.hydraulics.pn;
}

namespace {

// two keys that follow others hold the same number (to the bit: the one value a file
// writes the same way)
bool same_number(const ScenarioKey& a, const ScenarioKey& b) {
  const double* const* x = std::get_if<double*>(&a.target);
  const double* const* y = std::get_if<double*>(&b.target);
  return x && y && std::memcmp(*x, *y, sizeof(double)) == 0;
}

}  // namespace

void for_each_number(const Scenario& s, const std::function<void(const std::string& key, double value)>& f) {
  // the keys only read here: they point into a Scenario they never write
  for (const ScenarioKey& b : bind_keys(const_cast<Scenario&>(s))) {
    const std::string d = b.dotted();
    std::visit(
        [&](auto* field) {
          using Field = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<Field, double>) {
            f(d, *field);
          } else if constexpr (std::is_same_v<Field, long>) {
            f(d, static_cast<double>(*field));
          } else if constexpr (std::is_same_v<Field, std::array<double, 3>>) {
            for (int i = 0; i < 3; ++i) f(fmt::format("{}[{}]", d, i), (*field)[i]);
          } else if constexpr (std::is_same_v<Field, JointTarget>) {
            for (std::size_t i = 0; i < field->size(); ++i) f(fmt::format("{}[{}]", d, i), (*field)[i]);
          } else if constexpr (std::is_same_v<Field, Vec3>) {
            for (int i = 0; i < 3; ++i) f(fmt::format("{}[{}]", d, i), (*field)[i]);
          } else if constexpr (std::is_same_v<Field, std::vector<Vec2>>) {
            for (std::size_t k = 0; k < field->size(); ++k)
              for (int i = 0; i < 2; ++i) f(fmt::format("{}[{}].{}", d, k, i ? "y" : "x"), (*field)[k][i]);
          } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
            for (std::size_t k = 0; k < field->size(); ++k) {
              const PathPoint& p = (*field)[k];
              for (const auto& [name, v] : {std::pair{"t", p.t}, {"x", p.x}, {"y", p.y}})
                f(fmt::format("{}[{}].{}", d, k, name), v);
              if (p.has_phi()) f(fmt::format("{}[{}].phi", d, k), p.phi);
            }
          } else if constexpr (std::is_same_v<Field, SpoolSchedule>) {
            for (std::size_t k = 0; k < field->points.size(); ++k) {
              const SpoolPoint& p = field->points[k];
              for (const auto& [name, v] : {std::pair{"t", p.t}, {"opening", p.opening}})
                f(fmt::format("{}[{}].{}", d, k, name), v);
            }
          } else if constexpr (std::is_same_v<Field, FlowCurve>) {
            for (std::size_t k = 0; k < field->points.size(); ++k) {
              const FlowPoint& p = field->points[k];
              for (const auto& [name, v] : {std::pair{"opening", p.opening}, {"fraction", p.fraction}})
                f(fmt::format("{}[{}].{}", d, k, name), v);
            }
          }
        },
        b.target);
  }
}

Scenario with_numbers(const Scenario& s, const std::vector<std::pair<std::string, double>>& values,
                      const std::string& source) {
  // a follower is given when the file gave it, or when it holds another value than the
  // one it follows to in `s`
  Scenario followed = s;
  resolve_followers(followed, {});
  Scenario out = s;
  const std::vector<ScenarioKey> all = bind_keys(out);
  const std::vector<ScenarioKey> derived = bind_keys(followed);
  std::set<std::string> given = s.given_followers;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k].follows && !same_number(all[k], derived[k])) given.insert(all[k].dotted());

  // each number through its key: a float, or an integer given by an integral value
  for (const auto& [key, value] : values) {
    const auto dot = key.find('.');
    const ScenarioKey* b = dot == std::string::npos ? nullptr : find_key(all, key.substr(0, dot), key.substr(dot + 1));
    const std::string text = fmt::format("{}", value);
    if (double* const* number = b ? std::get_if<double*>(&b->target) : nullptr) {
      **number = value;
    } else if (long* const* integer = b ? std::get_if<long*>(&b->target) : nullptr) {
      if (!(std::isfinite(value) && value == std::trunc(value) && std::abs(value) < 9.0e18))
        throw InputError(source, key, text, "expected an integer");
      **integer = static_cast<long>(value);
    } else {
      throw InputError(source, key, text, "not a number of the scenario format");
    }
    if (b->follows) given.insert(key);
    if (b->table == "slewing") out.slewing.enabled = true;  // as a [slewing] table in a file
    if (b->table == "vehicle") out.vehicle.enabled = true;  // as a [vehicle] table in a file
  }
  resolve_followers(out, given);
  for (const ScenarioKey& b : all)
    if (b.follows && given.count(b.dotted())) out.given_followers.insert(b.dotted());
  validate(out, source);
  return out;
}

std::vector<std::string> numeric_keys() {
  // a scenario whose every list has one point: each of its numbers once
  Scenario one;
  one.control.path.assign(1, PathPoint{0.0, 0.0, 0.0, 0.0});
  one.control.target.phi = 0.0;  // the optional slew angles, given
  for (Cylinder& c : one.crane.cylinders) c.spool.points.resize(1), c.flow_curve.points.resize(1);
  one.slewing.drive.spool.points.resize(1);
  one.slewing.drive.flow_curve.points.resize(1);
  one.vehicle.supports.resize(1, Vec2::Zero());
  std::vector<std::string> keys;
  for_each_number(one, [&](const std::string& key, double) { keys.push_back(key); });
  return keys;
}

std::vector<std::string> scenario_keys() {
  Scenario scratch;
  std::vector<std::string> keys;
  for (const ScenarioKey& b : bind_keys(scratch)) keys.push_back(b.dotted());
  return keys;
}

}  // namespace jibsim
