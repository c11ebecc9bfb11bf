// scenario.cpp - the paper's default scenario and the checks a scenario must pass
// before it is integrated.
#include "jibsim/model/scenario.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "jibsim/model/control_settings.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/model/plausible_ranges.hpp"
#include "jibsim/model/scenario_keys.hpp"
#include "model/segments.hpp"

namespace jibsim {

Scenario paper_scenario() { return Scenario{}; }

Slewing paper_slewing() {
  // for the paper's crane (docs/SCENARIO.md, "[slewing]"): a rack-and-pinion slewing
  // gear as loader cranes of its 2-3 t m class have
  Slewing w;
  w.j0 = 100.0;     // the column and its housing, ~400 kg at a radius of gyration of 0.5 m
  w.offset = 0.3;   // the pivot O sits on the column's top, 0.3 m off the slewing axis
  Cylinder& d = w.drive;
  d.area = 7.5e-4;  // D: 15 kN m at pn = 20 MPa, 0.6 rad/s^2 on the ~25000 kg m^2 of the extended crane
  d.qmax = 1.875e-4;  // 11 L/min: qmax / D = 0.25 rad/s (14 deg/s) fully open
  d.direction = Direction::extend;  // positive: phi grows, counterclockwise seen from above
  d.spool.points = {{0.0, 0.0}};    // shut: the slew locked
  // the relief settings follow pn as a cylinder's (resolve_followers); the rating is pn
  d.pressure_limit = 20e6;
  // a rack and pinion turns the column about 400 degrees, 200 each way from the middle
  w.phi_max = 200.0 / 180.0 * M_PI;
  w.phi_min = -w.phi_max;
  return w;
}

Vehicle paper_vehicle() {
  // for the paper's crane (docs/SCENARIO.md, "[vehicle]"): a light two-axle truck with the
  // crane behind the cab, phi = 0 pointing to the rear; the outriggers beside the column
  // lift the front axle, the rear wheels stand
  Vehicle v;
  v.mass = 5000.0;               // the empty truck with the crane's base, its 7.5 t gross less the payload
  v.cg = Vec3(0.8, 0.0, -1.1);   // between the axles, 0.8 m behind the axis, 0.9 m above the ground
  v.ground = -2.0;               // O on the column's top: a 0.9 m frame and a 1.1 m base and column
  v.supports = {{-0.3, -2.0}, {3.0, -0.9}, {3.0, 0.9}, {-0.3, 2.0}};  // pads 4.0 m apart, the rear axle's 1.8 m track
  return v;                      // stability_factor: Vehicle's (an example value, stability.hpp)
}

namespace {

// smallest lever arm dU/d(angle) accepted at the start pose [m/rad]
constexpr double kMinLeverArm = 1e-6;

std::string num(double v) { return fmt::format("{}", v); }

// the checks of one source: every number in its plausible range (plausible_ranges.hpp),
// then the relations between keys
struct Checker {
  const std::string& source;

  // `v` within the range of `key`
  void range(const std::string& key, double v) const { check_plausible(source, key, v); }
  // a relation between keys that does not hold
  [[noreturn]] void refuse(const std::string& key, double v, const std::string& problem) const {
    throw InputError(source, key, num(v), problem);
  }
};

// the supply and the fluid (the compressible model's numbers are range-checked whichever
// model is chosen, so that a file stays valid when only the model changes)
void check_hydraulics(const Checker& ck, const Hydraulics& h) {
  // the smoothing bands are small beside the pressures they smooth
  if (h.smoothing_pressure >= 0.1 * h.pn)
    ck.refuse("hydraulics.smoothing_pressure", h.smoothing_pressure,
              fmt::format("must be below a tenth of hydraulics.pn = {} Pa", h.pn));
  if (h.tank_pressure >= h.pn)
    ck.refuse("hydraulics.tank_pressure", h.tank_pressure, fmt::format("must be below hydraulics.pn = {} Pa", h.pn));
  if (h.laminar_pressure >= 0.1 * (h.pn - h.tank_pressure))
    ck.refuse("hydraulics.laminar_pressure", h.laminar_pressure,
              "must be below a tenth of hydraulics.pn - hydraulics.tank_pressure");
}

// the load-sensing supply (docs/MODEL.md Part V): the compressible model's, a pump whose
// relief lies above its margin, sections whose compensators the margin can feed
void check_load_sensing(const Checker& ck, const Scenario& s) {
  const Crane& c = s.crane;
  const Hydraulics& h = c.hydraulics;
  if (h.supply != Supply::load_sensing) return;
  if (!h.compressible())
    throw InputError(ck.source, "hydraulics.supply", "load_sensing",
                     "needs hydraulics.model = \"compressible\" (the paper's drive has no load-sensing supply)");
  if (h.valve_law != ValveLaw::orifice)
    throw InputError(ck.source, "hydraulics.valve_law", to_string(h.valve_law),
                     "must be \"orifice\" with hydraulics.supply = \"load_sensing\" (the sections meter by orifice)");
  if (h.pump_max_pressure <= h.ls_margin + h.tank_pressure)
    ck.refuse("hydraulics.pump_max_pressure", h.pump_max_pressure,
              fmt::format("must be above hydraulics.ls_margin + hydraulics.tank_pressure = {} Pa",
                          h.ls_margin + h.tank_pressure));
  if (h.pump_regulation_pressure >= 0.5 * h.ls_margin)
    ck.refuse("hydraulics.pump_regulation_pressure", h.pump_regulation_pressure,
              fmt::format("must be below half of hydraulics.ls_margin = {} Pa", h.ls_margin));
  if (h.laminar_pressure >= 0.1 * h.ls_margin)
    ck.refuse("hydraulics.laminar_pressure", h.laminar_pressure,
              fmt::format("must be below a tenth of hydraulics.ls_margin = {} Pa with the load-sensing supply",
                          h.ls_margin));
  // (33.5): the cut-off lies between the pump's standby over tank (33.4) and the main
  // relief, or it would stop the idle pump or never act before the relief
  const double cutoff = cutoff_pressure(h), standby = standby_pressure(h, h.tank_pressure);
  const std::string cutoff_is =
      h.pump_cutoff_pressure != 0.0 ? "" : fmt::format(" (0: pump_max_pressure - {} Pa)", kCutoffBelowRelief);
  if (cutoff >= h.pump_max_pressure)
    ck.refuse("hydraulics.pump_cutoff_pressure", cutoff,
              fmt::format("must be below hydraulics.pump_max_pressure = {} Pa{}", h.pump_max_pressure, cutoff_is));
  if (cutoff <= standby)
    ck.refuse("hydraulics.pump_cutoff_pressure", cutoff,
              fmt::format("must be above the pump's standby pressure over tank, tank_pressure + ls_margin + "
                          "{} pump_regulation_pressure = {} Pa{}",
                          0.5 * kPumpClampWidth, standby, cutoff_is));
  if (h.compensation != Compensation::pre) return;
  // (32.3): the pump's margin, less its regulation and the compensator's rounding, must
  // exceed each compensator's drop, or no section is ever compensated; the slew's the
  // fourth section (§36a)
  const auto check_margin = [&](const std::string& key, double dpc) {
    const double room = h.ls_margin - h.pump_regulation_pressure - h.laminar_pressure;
    if (dpc >= room)
      ck.refuse(key, dpc,
                fmt::format("must be below hydraulics.ls_margin - pump_regulation_pressure - laminar_pressure = {} Pa",
                            room));
  };
  for (int i = 0; i < 3; ++i)
    check_margin(fmt::format("cylinder{}.compensator_margin", i + 1), c.cylinders[i].compensator_margin);
  if (s.slewing.enabled) check_margin("slewing.compensator_margin", s.slewing.drive.compensator_margin);
}

// a spool schedule: at least one point, times strictly increasing
void check_spool(const Checker& ck, const std::string& key, const SpoolSchedule& sp) {
  if (sp.points.empty()) throw InputError(ck.source, key, "[]", "needs at least one [t, opening] point");
  for (std::size_t k = 0; k < sp.points.size(); ++k) {
    const SpoolPoint& p = sp.points[k];
    const std::string pk = fmt::format("{}[{}]", key, k);
    if (k > 0 && !(p.t > sp.points[k - 1].t))
      throw InputError(ck.source, pk, fmt::format("[{}, {}]", p.t, p.opening), "times must be strictly increasing");
  }
}

// a spool's flow curve (docs/MODEL.md (23d)): openings past the overlap and fractions in
// (0, 1], both strictly increasing, so that the flow rises with the opening; a point at
// full opening passes qmax
void check_flow_curve(const Checker& ck, const std::string& key, const FlowCurve& curve, double deadband) {
  for (std::size_t k = 0; k < curve.points.size(); ++k) {
    const FlowPoint& p = curve.points[k];
    const std::string pk = fmt::format("{}[{}]", key, k);
    const std::string text = fmt::format("[{}, {}]", num(p.opening), num(p.fraction));
    const FlowPoint before = k ? curve.points[k - 1] : FlowPoint{deadband, 0.0};
    if (!(p.opening > before.opening) || p.opening > 1.0)
      throw InputError(ck.source, pk, text,
                       k ? fmt::format("openings must increase, up to 1: the point before is at {}", num(before.opening))
                         : fmt::format("the first opening must lie past the overlap (deadband = {}), up to 1",
                                       num(deadband)));
    if (!(p.fraction > before.fraction) || p.fraction > 1.0)
      throw InputError(ck.source, pk, text,
                       fmt::format("fractions must increase with the opening, from above {} up to 1: the flow "
                                   "rises as the spool opens",
                                   num(before.fraction)));
    if (p.opening == 1.0 && p.fraction != 1.0)
      throw InputError(ck.source, pk, text, "at full opening the valve passes qmax: the fraction there is 1");
  }
}

// a counterbalance valve (docs/MODEL.md §19a): the compressible model's, its opening's
// rounding small beside its travel
void check_counterbalance(const Checker& ck, const std::string& t, const Cylinder& cy, const Hydraulics& h) {
  if (!cy.counterbalance) return;
  if (!h.compressible())
    throw InputError(ck.source, t + "counterbalance", "true",
                     "needs hydraulics.model = \"compressible\" (the valve acts on the chamber pressures, which the "
                     "paper's one-pressure drive does not have)");
  if (cy.cb_opening_pressure <= 10.0 * h.laminar_pressure)
    ck.refuse(t + "cb_opening_pressure", cy.cb_opening_pressure,
              fmt::format("must be above ten times hydraulics.laminar_pressure = {} Pa (the poppet's rounding)",
                          h.laminar_pressure));
}

// one cylinder and its valve: its friction law and schedule
void check_cylinder(const Checker& ck, int i, const Cylinder& cy, const Hydraulics& h) {
  const std::string t = fmt::format("cylinder{}.", i + 1);
  check_counterbalance(ck, t, cy, h);
  if (cy.static_friction > 0.0 && cy.static_friction < cy.coulomb_friction)
    ck.refuse(t + "static_friction", cy.static_friction,
              fmt::format("must be 0 (no Stribeck peak) or at least {}coulomb_friction = {} N", t,
                          cy.coulomb_friction));
  check_spool(ck, t + "spool", cy.spool);
  check_flow_curve(ck, t + "flow_curve", cy.flow_curve, cy.deadband);
}

// the range a target coordinate can take with this crane [rad or m]
struct Range {
  double lo, hi;
};
Range reachable(const Crane& c, TargetCoordinate coordinate) {
  const LinkageGeometry& g = c.linkage;
  const double lever_lost = g.theta3 - g.theta2;  // angle A-O-B = 0
  if (coordinate == TargetCoordinate::alpha) return {lever_lost, lever_lost + M_PI};
  if (coordinate == TargetCoordinate::u1) return {std::abs(g.AO - g.OB), g.AO + g.OB};
  if (coordinate == TargetCoordinate::u3) return {-0.5 * c.l2, std::numeric_limits<double>::infinity()};
  if (coordinate == TargetCoordinate::beta)
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  // u2: between the toggle length and the length where the linkage stops closing
  return {0.0, g.CD + g.DF};
}

// a target-based close: reachable with this crane, and ahead of the start
void check_target_close(const Checker& ck, const std::string& table, const Crane& c, const InitialState& x,
                        const TargetClose& tc) {
  if (!tc.enabled()) return;
  const char* name = to_string(tc.coordinate);
  const Range r = reachable(c, tc.coordinate);
  if (!(tc.value > r.lo && tc.value < r.hi))
    ck.refuse(table + ".close_at", tc.value,
              fmt::format("{} cannot reach this value with this crane (it stays within ({}, {}))", name, r.lo, r.hi));
  const TargetCoordinate k = tc.coordinate;
  const double start = k == TargetCoordinate::alpha ? x.alpha
                       : k == TargetCoordinate::beta ? x.beta
                       : k == TargetCoordinate::u3   ? x.u3
                       : k == TargetCoordinate::u1   ? cylinder1_kinematics(c.linkage, x.alpha).U1
                                                     : cylinder2_kinematics(c.linkage, x.beta - x.alpha).U2;
  if (tc.value == start)
    ck.refuse(table + ".close_at", tc.value, fmt::format("equals the initial {}: the valve would close at once", name));
}

// the initial state: the telescope in its section, the rope below the tip
void check_initial(const Checker& ck, const Crane& c, const InitialState& x) {
  if (std::abs(x.nu) >= 0.5 * M_PI)
    ck.refuse("initial.nu", x.nu, "the rope must hang below the tip (|nu| < pi/2)");
  if (x.u3 <= -0.5 * c.l2)
    ck.refuse("initial.u3", x.u3, "puts the telescope's centre behind the knuckle (needs u3 > -l2/2)");
}

// the slewing crane: its table's relations and the model it needs; without a [slewing]
// table the slewing initial keys keep their zeros
void check_slewing(const Checker& ck, const Scenario& s) {
  const InitialState& x = s.initial;
  const Slewing& w = s.slewing;
  if (!w.enabled) {
    const std::pair<const char*, double> planar[] = {
        {"initial.phi", x.phi}, {"initial.psi", x.psi}, {"initial.phi_dot", x.phi_dot}, {"initial.psi_dot", x.psi_dot}};
    for (const auto& [key, v] : planar)
      if (v != 0.0) ck.refuse(key, v, "is a coordinate of the slewing crane: give a [slewing] table, or 0");
    return;
  }
  if (!(w.phi_min < w.phi_max))
    ck.refuse("slewing.phi_min", w.phi_min, fmt::format("must be below slewing.phi_max = {} rad", w.phi_max));
  if (x.phi < w.phi_min || x.phi > w.phi_max)
    ck.refuse("initial.phi", x.phi,
              fmt::format("lies outside the slew's end stops [slewing.phi_min, slewing.phi_max] = [{}, {}] rad",
                          w.phi_min, w.phi_max));
  if (std::abs(x.psi) >= 0.5 * M_PI)
    ck.refuse("initial.psi", x.psi, "the rope must hang below the tip (|psi| < pi/2)");
  // J1 is about O: the first section's inertia about its centre, which it turns with the
  // slew, is J1 - m1 (l1/2)^2 and cannot be negative
  const Crane& c = s.crane;
  const double rod = c.m1 * 0.25 * c.l1 * c.l1;
  if (c.J1 < rod)
    ck.refuse("crane.J1", c.J1,
              fmt::format("is below m1 (l1/2)^2 = {} kg m^2: with a [slewing] table J1 - m1 (l1/2)^2 is the first "
                          "section's inertia about its centre",
                          rod));
  check_spool(ck, "slewing.spool", w.drive.spool);
  check_flow_curve(ck, "slewing.flow_curve", w.drive.flow_curve, w.drive.deadband);
  // a slew valve shut at the start holds the slew, as a cylinder's holds its rod
  if (inside_overlap(w.drive.spool.opening(0.0), w.drive.deadband) && x.phi_dot != 0.0)
    ck.refuse("initial.phi_dot", x.phi_dot, "the slew valve is closed at t = 0, so the slew is held and this rate must be 0");

  // the compressible slew drive's friction law, as a cylinder's
  if (w.drive.static_friction > 0.0 && w.drive.static_friction < w.drive.coulomb_friction)
    ck.refuse("slewing.static_friction", w.drive.static_friction,
              fmt::format("must be 0 (no Stribeck peak) or at least slewing.coulomb_friction = {} N m",
                          w.drive.coulomb_friction));
}

// the vehicle (stability.hpp): in the world frame of the slewing crane
void check_vehicle_table(const Checker& ck, const Scenario& s) {
  if (!s.vehicle.enabled) return;
  if (!s.slewing.enabled)
    throw InputError(ck.source, "vehicle", "",
                     "a [vehicle] table needs a [slewing] table: its world frame and the slew angle are the slewing "
                     "crane's");
  check_vehicle(s.vehicle, ck.source);
}

// solver settings and the size of the output
void check_solver(const Checker& ck, const SolverSettings& v) {
  if (v.output_dt > v.t_end)
    ck.refuse("solver.output_dt", v.output_dt, fmt::format("must not exceed solver.t_end = {} s", v.t_end));
  const double rows = std::floor(v.t_end / v.output_dt) + 1.0;
  if (rows > double(v.max_samples))
    ck.refuse("solver.output_dt", v.output_dt,
              fmt::format("gives {:.0f} trajectory rows over t_end = {} s, above solver.max_samples = {}", rows,
                          v.t_end, v.max_samples));
}

// the start pose: both drives have a lever arm, the linkage closes, and cylinder 2 is on
// the working side of its toggle
void check_start_pose(const Checker& ck, const LinkageGeometry& g, const InitialState& x) {
  const Cylinder1Kinematics k1 = cylinder1_kinematics(g, x.alpha);
  if (!std::isfinite(k1.dU1_dalpha) || std::abs(k1.dU1_dalpha) < kMinLeverArm)
    ck.refuse("initial.alpha", x.alpha, "cylinder 1 has no lever arm at this pose (dU1/dalpha = 0)");
  const double gamma = x.beta - x.alpha;
  const Cylinder2Kinematics k2 = cylinder2_kinematics(g, gamma);
  if (!(k2.closing_margin > kLinkageMarginStop))
    ck.refuse("initial.beta", x.beta,
              fmt::format("the four-bar linkage E-D-F-G cannot close at beta - alpha = {} rad", gamma));
  if (std::abs(k2.dU2_dgamma) < kMinLeverArm)
    ck.refuse("initial.beta", x.beta,
              fmt::format("cylinder 2 is at its toggle position at beta - alpha = {} rad", gamma));
  // past the toggle U2 grows with beta - alpha: the linkage works the other way round and
  // the commanded motion drives the jib back into the toggle
  if (k2.dU2_dgamma > 0.0)
    ck.refuse("initial.beta", x.beta,
              fmt::format("the pose is past cylinder 2's toggle position: at beta - alpha = {} rad, "
                          "dU2/d(beta - alpha) = {:.4g} m/rad > 0, so the linkage works the other "
                          "way round (it works where U2 shortens as beta - alpha grows)",
                          gamma, k2.dU2_dgamma));
}

// a valve closed at the start holds its rod: the held coordinate cannot move (in the
// compressible model the trapped oil is a spring, so the rod may start moving)
void check_held_rates(const Checker& ck, const Scenario& s) {
  if (s.crane.hydraulics.compressible()) return;
  const InitialState& x = s.initial;
  const Segment first = segment_at(s, 0.0);
  const double held_rate[3] = {x.alpha_dot, x.beta_dot - x.alpha_dot, x.u3_dot};
  const char* rate_key[3] = {"initial.alpha_dot", "initial.beta_dot", "initial.u3_dot"};
  for (int i = 0; i < 3; ++i)
    if (!first.open[i] && held_rate[i] != 0.0)
      ck.refuse(rate_key[i], i == 1 ? x.beta_dot : held_rate[i],
                fmt::format("cylinder {}'s valve is closed at t = 0, so its rod is held and this rate must be {}",
                            i + 1, i == 1 ? "equal to initial.alpha_dot" : "0"));
}

// the start lies inside every stroke, under either model: one set of keys for the
// compressible model's end stops and the charts' working range (docs/STUDIES.md §4.1)
void check_strokes(const Checker& ck, const Scenario& s) {
  const LinkageGeometry& g = s.crane.linkage;
  const InitialState& x = s.initial;
  const double u0[3] = {cylinder1_kinematics(g, x.alpha).U1, cylinder2_kinematics(g, x.beta - x.alpha).U2, x.u3};
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cy = s.crane.cylinders[i];
    if (cy.stroke == 0.0 && !(u0[i] > 0.0))
      ck.refuse(fmt::format("cylinder{}.stroke", i + 1), cy.stroke,
                fmt::format("cannot be derived from the start length U{} = {} m: give stroke and retracted_length",
                            i + 1, u0[i]));
    // below the retracted end retracted_length is wrong, beyond the extended end the stroke
    const bool below = !(u0[i] > cy.retracted_length);
    if (cy.stroke > 0.0 && (below || !(u0[i] < cy.retracted_length + cy.stroke)))
      ck.refuse(fmt::format("cylinder{}.{}", i + 1, below ? "retracted_length" : "stroke"),
                below ? cy.retracted_length : cy.stroke,
                fmt::format("the start length U{} = {} m lies outside [retracted_length, retracted_length + "
                            "stroke] = [{}, {}] m",
                            i + 1, u0[i], cy.retracted_length, cy.retracted_length + cy.stroke));
  }
}

}  // namespace

void validate(const Scenario& s, const std::string& source) {
  const Checker ck{source};
  const Crane& c = s.crane;

  // every number in its plausible range (docs/SCENARIO.md, "Plausible ranges"), in the
  // order of the format
  for_each_number(s, [&](const std::string& key, double v) { ck.range(key, v); });

  // each table's relations, in the order of the format
  check_hydraulics(ck, c.hydraulics);
  check_load_sensing(ck, s);
  for (int i = 0; i < 3; ++i) check_cylinder(ck, i, c.cylinders[i], c.hydraulics);
  check_initial(ck, c, s.initial);
  check_slewing(ck, s);
  check_vehicle_table(ck, s);
  check_solver(ck, s.solver);

  // what needs several tables: the start pose, the targets, the held rods, the strokes
  check_start_pose(ck, c.linkage, s.initial);
  for (int i = 0; i < 3; ++i)
    check_target_close(ck, fmt::format("cylinder{}", i + 1), c, s.initial, c.cylinders[i].close_at);
  check_held_rates(ck, s);
  check_strokes(ck, s);

  validate_control(s, source);
}

}  // namespace jibsim
