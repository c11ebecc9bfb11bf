// scenario.cpp - the paper's default scenario and the checks a scenario must pass
// before it is integrated.
#include "jibsim/scenario.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "jibsim/control_settings.hpp"
#include "jibsim/error.hpp"
#include "jibsim/linkage.hpp"
#include "jibsim/plausible_ranges.hpp"
#include "jibsim/simulate.hpp"
#include "segments.hpp"

namespace jibsim {

Scenario paper_scenario() { return Scenario{}; }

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
  // the three elements of an array key "control.kp" as "control.kp[i]"
  void range3(const std::string& key, const std::array<double, 3>& v) const {
    for (int i = 0; i < 3; ++i) range(fmt::format("{}[{}]", key, i), v[i]);
  }
  // a relation between keys that does not hold
  [[noreturn]] void refuse(const std::string& key, double v, const std::string& problem) const {
    throw InputError(source, key, num(v), problem);
  }
};

// masses, lengths, inertias and gravity
void check_crane(const Checker& ck, const Crane& c) {
  for (const auto& [key, v] : {std::pair{"crane.l1", c.l1}, {"crane.l2", c.l2}, {"crane.l3", c.l3},
                               {"crane.m1", c.m1}, {"crane.m2", c.m2}, {"crane.m3", c.m3},
                               {"crane.m4", c.m4}, {"crane.J1", c.J1}, {"crane.J2", c.J2},
                               {"crane.J3", c.J3}, {"crane.g", c.g}})
    ck.range(key, v);
}

// the dimensions of the two drive mechanisms
void check_linkage(const Checker& ck, const LinkageGeometry& g) {
  for (const auto& [key, v] : {std::pair{"linkage.AO", g.AO}, {"linkage.OB", g.OB}, {"linkage.CD", g.CD},
                               {"linkage.DF", g.DF}, {"linkage.FG", g.FG}, {"linkage.EG", g.EG},
                               {"linkage.DE", g.DE}, {"linkage.theta1", g.theta1},
                               {"linkage.theta2", g.theta2}, {"linkage.theta3", g.theta3},
                               {"linkage.theta4", g.theta4}, {"linkage.theta5", g.theta5}})
    ck.range(key, v);
}

// the supply and the fluid; the compressible model's keys are checked whichever model
// is chosen, so that a file stays valid when only the model changes
void check_hydraulics(const Checker& ck, const Hydraulics& h) {
  for (const auto& [key, v] :
       {std::pair{"hydraulics.pn", h.pn}, {"hydraulics.rho", h.rho},
        {"hydraulics.smoothing_pressure", h.smoothing_pressure},
        {"hydraulics.flow_floor_fraction", h.flow_floor_fraction},
        {"hydraulics.oil_bulk_modulus", h.oil_bulk_modulus}, {"hydraulics.hose_bulk_modulus", h.hose_bulk_modulus},
        {"hydraulics.steel_bulk_modulus", h.steel_bulk_modulus}, {"hydraulics.air_fraction", h.air_fraction},
        {"hydraulics.tank_pressure", h.tank_pressure}, {"hydraulics.laminar_pressure", h.laminar_pressure},
        {"hydraulics.relief_override", h.relief_override},
        {"hydraulics.end_stop_stiffness", h.end_stop_stiffness},
        {"hydraulics.end_stop_damping", h.end_stop_damping}, {"hydraulics.end_stop_width", h.end_stop_width},
        {"hydraulics.friction_velocity", h.friction_velocity},
        {"hydraulics.stribeck_velocity", h.stribeck_velocity}})
    ck.range(key, v);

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

// a spool schedule: points in range, times strictly increasing
void check_spool(const Checker& ck, const std::string& key, const SpoolSchedule& sp) {
  if (sp.points.empty()) throw InputError(ck.source, key, "[]", "needs at least one [t, opening] point");
  for (std::size_t k = 0; k < sp.points.size(); ++k) {
    const SpoolPoint& p = sp.points[k];
    const std::string pk = fmt::format("{}[{}]", key, k);
    ck.range(pk + ".t", p.t);
    ck.range(pk + ".opening", p.opening);
    if (k > 0 && !(p.t > sp.points[k - 1].t))
      throw InputError(ck.source, pk, fmt::format("[{}, {}]", p.t, p.opening), "times must be strictly increasing");
  }
}

// one cylinder and its valve: every number in range, its friction law and schedule
void check_cylinder(const Checker& ck, int i, const Cylinder& cy) {
  const std::string t = fmt::format("cylinder{}.", i + 1);
  for (const auto& [key, v] :
       {std::pair{"area", cy.area}, {"qmax", cy.qmax}, {"reverse_area", cy.reverse_area},
        {"close_at", cy.close_at.value}, {"close_ramp", cy.close_at.ramp}, {"rod_area_ratio", cy.rod_area_ratio},
        {"retracted_length", cy.retracted_length}, {"stroke", cy.stroke}, {"dead_volume_a", cy.dead_volume_a},
        {"dead_volume_b", cy.dead_volume_b}, {"relief_pressure_a", cy.relief_pressure_a},
        {"relief_pressure_b", cy.relief_pressure_b}, {"pressure_limit", cy.pressure_limit}, {"leakage", cy.leakage},
        {"spool_time_constant", cy.spool_time_constant}, {"viscous_friction", cy.viscous_friction},
        {"coulomb_friction", cy.coulomb_friction}, {"static_friction", cy.static_friction}})
    ck.range(t + key, v);
  if (cy.static_friction > 0.0 && cy.static_friction < cy.coulomb_friction)
    ck.refuse(t + "static_friction", cy.static_friction,
              fmt::format("must be 0 (no Stribeck peak) or at least {}coulomb_friction = {} N", t,
                          cy.coulomb_friction));
  check_spool(ck, t + "spool", cy.spool);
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

// the initial state: in range, the telescope in its section, the rope below the tip
void check_initial(const Checker& ck, const Crane& c, const InitialState& x) {
  for (const auto& [key, v] : {std::pair{"initial.alpha", x.alpha}, {"initial.beta", x.beta}, {"initial.u3", x.u3},
                               {"initial.nu", x.nu}, {"initial.alpha_dot", x.alpha_dot}, {"initial.beta_dot", x.beta_dot},
                               {"initial.u3_dot", x.u3_dot}, {"initial.nu_dot", x.nu_dot}})
    ck.range(key, v);
  if (std::abs(x.nu) >= 0.5 * M_PI)
    ck.refuse("initial.nu", x.nu, "the rope must hang below the tip (|nu| < pi/2)");
  if (x.u3 <= -0.5 * c.l2)
    ck.refuse("initial.u3", x.u3, "puts the telescope's centre behind the knuckle (needs u3 > -l2/2)");
}

// solver settings and the size of the output
void check_solver(const Checker& ck, const SolverSettings& v) {
  for (const auto& [key, x] : {std::pair{"solver.t_end", v.t_end}, {"solver.rtol", v.rtol}, {"solver.atol", v.atol},
                               {"solver.output_dt", v.output_dt}, {"solver.max_steps", double(v.max_steps)},
                               {"solver.max_samples", double(v.max_samples)}})
    ck.range(key, x);
  if (v.output_dt > v.t_end)
    ck.refuse("solver.output_dt", v.output_dt, fmt::format("must not exceed solver.t_end = {} s", v.t_end));
  const double rows = std::floor(v.t_end / v.output_dt) + 1.0;
  if (rows > double(v.max_samples))
    ck.refuse("solver.output_dt", v.output_dt,
              fmt::format("gives {:.0f} trajectory rows over t_end = {} s, above solver.max_samples = {}", rows,
                          v.t_end, v.max_samples));
}

// the [control] table's numbers, whichever law is chosen (its relations: validate_control)
void check_control_ranges(const Checker& ck, const ControlSettings& k) {
  for (const auto& [key, v] : {std::pair{"control.period", k.period}, {"control.ramp", k.ramp},
                               {"control.tip_kp", k.tip_kp}, {"control.damping", k.damping},
                               {"control.sway_gain", k.sway_gain}, {"control.sway_rate_gain", k.sway_rate_gain},
                               {"control.settle_tolerance", k.settle_tolerance}})
    ck.range(key, v);
  ck.range3("control.target", k.target);
  ck.range3("control.kp", k.kp);
  ck.range3("control.ki", k.ki);
  ck.range3("control.weights", k.weights);
  for (std::size_t i = 0; i < k.path.size(); ++i)
    for (const auto& [field, v] : {std::pair{"t", k.path[i].t}, {"x", k.path[i].x}, {"y", k.path[i].y}})
      ck.range(fmt::format("control.path[{}].{}", i, field), v);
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
// compressible model's end stops and the charts' working range (docs/CHARTS.md)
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

  // each table's numbers in range and their relations, in the order of the format
  check_crane(ck, c);
  check_linkage(ck, c.linkage);
  check_hydraulics(ck, c.hydraulics);
  for (int i = 0; i < 3; ++i) check_cylinder(ck, i, c.cylinders[i]);
  check_initial(ck, c, s.initial);
  check_solver(ck, s.solver);
  check_control_ranges(ck, s.control);

  // what needs several tables: the start pose, the targets, the held rods, the strokes
  check_start_pose(ck, c.linkage, s.initial);
  for (int i = 0; i < 3; ++i)
    check_target_close(ck, fmt::format("cylinder{}", i + 1), c, s.initial, c.cylinders[i].close_at);
  check_held_rates(ck, s);
  check_strokes(ck, s);

  validate_control(s, source);
}

}  // namespace jibsim
