// scenario.cpp - the paper's default scenario and the checks a scenario must pass
// before it is integrated.
#include "jibsim/scenario.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "jibsim/control_settings.hpp"
#include "jibsim/error.hpp"
#include "jibsim/linkage.hpp"
#include "jibsim/simulate.hpp"
#include "segments.hpp"

namespace jibsim {

Scenario paper_scenario() { return Scenario{}; }

namespace {

// smallest lever arm dU/d(angle) accepted at the start pose [m/rad]
constexpr double kMinLeverArm = 1e-6;

// most trajectory rows any scenario may ask for [-]: a run holds its samples in memory
// (sizeof(Sample) = 472 bytes a row); trajectory.csv is streamed, not held
constexpr long kMaxSamplesLimit = 20'000'000;

std::string num(double v) { return fmt::format("{}", v); }

struct Checker {
  const std::string& source;

  void finite(const std::string& key, double v) const {
    if (!std::isfinite(v)) throw InputError(source, key, num(v), "must be a finite number");
  }
  void positive(const std::string& key, double v) const {
    finite(key, v);
    if (!(v > 0.0)) throw InputError(source, key, num(v), "must be > 0");
  }
  void non_negative(const std::string& key, double v) const {
    finite(key, v);
    if (v < 0.0) throw InputError(source, key, num(v), "must be >= 0");
  }
};

void check_spool(const Checker& ck, const std::string& key, const SpoolSchedule& sp) {
  if (sp.points.empty()) throw InputError(ck.source, key, "[]", "needs at least one [t, opening] point");
  for (std::size_t k = 0; k < sp.points.size(); ++k) {
    const SpoolPoint& p = sp.points[k];
    const std::string pk = fmt::format("{}[{}]", key, k);
    const std::string pv = fmt::format("[{}, {}]", p.t, p.opening);
    if (!std::isfinite(p.t) || !std::isfinite(p.opening))
      throw InputError(ck.source, pk, pv, "must be finite numbers");
    if (p.t < 0.0) throw InputError(ck.source, pk, pv, "time must be >= 0");
    if (p.opening < -1.0 || p.opening > 1.0)
      throw InputError(ck.source, pk, pv, "opening must be in [-1, 1] (negative: the other way)");
    if (k > 0 && !(p.t > sp.points[k - 1].t))
      throw InputError(ck.source, pk, pv, "times must be strictly increasing");
  }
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

void check_target(const Checker& ck, const std::string& table, const Crane& c, const InitialState& x,
                  const TargetClose& tc) {
  if (!tc.enabled()) return;
  const char* name = to_string(tc.coordinate);
  ck.finite(table + ".close_at", tc.value);
  ck.positive(table + ".close_ramp", tc.ramp);
  const Range r = reachable(c, tc.coordinate);
  if (!(tc.value > r.lo && tc.value < r.hi))
    throw InputError(ck.source, table + ".close_at", num(tc.value),
                     fmt::format("{} cannot reach this value with this crane (it stays within ({}, {}))",
                                 name, r.lo, r.hi));
  // the target must lie ahead: not where the run starts
  const TargetCoordinate k = tc.coordinate;
  const double start = k == TargetCoordinate::alpha ? x.alpha
                       : k == TargetCoordinate::beta ? x.beta
                       : k == TargetCoordinate::u3   ? x.u3
                       : k == TargetCoordinate::u1   ? cylinder1_kinematics(c.linkage, x.alpha).U1
                                                     : cylinder2_kinematics(c.linkage, x.beta - x.alpha).U2;
  if (tc.value == start)
    throw InputError(ck.source, table + ".close_at", num(tc.value),
                     fmt::format("equals the initial {}: the valve would close at once", name));
}

}  // namespace

void validate(const Scenario& s, const std::string& source) {
  const Checker ck{source};
  const Crane& c = s.crane;

  // masses, lengths, inertias
  ck.positive("crane.l1", c.l1);
  ck.positive("crane.l2", c.l2);
  ck.positive("crane.l3", c.l3);
  ck.positive("crane.m1", c.m1);
  ck.positive("crane.m2", c.m2);
  ck.positive("crane.m3", c.m3);
  ck.positive("crane.m4", c.m4);
  ck.positive("crane.J1", c.J1);
  ck.positive("crane.J2", c.J2);
  ck.positive("crane.J3", c.J3);
  ck.non_negative("crane.g", c.g);

  // linkage
  const LinkageGeometry& g = c.linkage;
  ck.positive("linkage.AO", g.AO);
  ck.positive("linkage.OB", g.OB);
  ck.positive("linkage.CD", g.CD);
  ck.positive("linkage.DF", g.DF);
  ck.positive("linkage.FG", g.FG);
  ck.positive("linkage.EG", g.EG);
  ck.positive("linkage.DE", g.DE);
  ck.finite("linkage.theta1", g.theta1);
  ck.finite("linkage.theta2", g.theta2);
  ck.finite("linkage.theta3", g.theta3);
  ck.finite("linkage.theta4", g.theta4);
  ck.finite("linkage.theta5", g.theta5);

  // hydraulics
  const Hydraulics& h = c.hydraulics;
  ck.positive("hydraulics.pn", h.pn);
  ck.positive("hydraulics.rho", h.rho);
  ck.positive("hydraulics.smoothing_pressure", h.smoothing_pressure);
  if (h.smoothing_pressure >= 0.1 * h.pn)
    throw InputError(source, "hydraulics.smoothing_pressure", num(h.smoothing_pressure),
                     fmt::format("must be below a tenth of hydraulics.pn = {} Pa", h.pn));
  ck.positive("hydraulics.flow_floor_fraction", h.flow_floor_fraction);
  if (h.flow_floor_fraction > 1e-3)
    throw InputError(source, "hydraulics.flow_floor_fraction", num(h.flow_floor_fraction),
                     "must be <= 1e-3");
  // the compressible model's keys are checked whichever model is chosen, so that a
  // file stays valid when only the model changes
  ck.positive("hydraulics.oil_bulk_modulus", h.oil_bulk_modulus);
  ck.positive("hydraulics.hose_bulk_modulus", h.hose_bulk_modulus);
  ck.positive("hydraulics.steel_bulk_modulus", h.steel_bulk_modulus);
  ck.non_negative("hydraulics.tank_pressure", h.tank_pressure);
  if (h.tank_pressure >= h.pn)
    throw InputError(source, "hydraulics.tank_pressure", num(h.tank_pressure),
                     fmt::format("must be below hydraulics.pn = {} Pa", h.pn));
  ck.non_negative("hydraulics.air_fraction", h.air_fraction);
  if (h.air_fraction >= 0.2)
    throw InputError(source, "hydraulics.air_fraction", num(h.air_fraction),
                     "must be below 0.2 (a volume fraction of undissolved air; above it the oil is foam)");
  ck.positive("hydraulics.laminar_pressure", h.laminar_pressure);
  if (h.laminar_pressure >= 0.1 * (h.pn - h.tank_pressure))
    throw InputError(source, "hydraulics.laminar_pressure", num(h.laminar_pressure),
                     "must be below a tenth of hydraulics.pn - hydraulics.tank_pressure");
  ck.positive("hydraulics.relief_override", h.relief_override);
  ck.non_negative("hydraulics.end_stop_stiffness", h.end_stop_stiffness);
  ck.non_negative("hydraulics.end_stop_damping", h.end_stop_damping);
  ck.positive("hydraulics.end_stop_width", h.end_stop_width);
  ck.positive("hydraulics.friction_velocity", h.friction_velocity);
  ck.positive("hydraulics.stribeck_velocity", h.stribeck_velocity);
  for (int i = 0; i < 3; ++i) {
    const std::string t = fmt::format("cylinder{}", i + 1);
    const Cylinder& cy = c.cylinders[i];
    ck.positive(t + ".rod_area_ratio", cy.rod_area_ratio);
    if (cy.rod_area_ratio >= 1.0)
      throw InputError(source, t + ".rod_area_ratio", num(cy.rod_area_ratio),
                       "must be < 1 (the rod side is the smaller annulus)");
    ck.non_negative(t + ".retracted_length", cy.retracted_length);
    ck.non_negative(t + ".stroke", cy.stroke);
    ck.positive(t + ".dead_volume_a", cy.dead_volume_a);
    ck.positive(t + ".dead_volume_b", cy.dead_volume_b);
    ck.positive(t + ".relief_pressure_a", cy.relief_pressure_a);
    ck.positive(t + ".relief_pressure_b", cy.relief_pressure_b);
    ck.positive(t + ".pressure_limit", cy.pressure_limit);
    ck.non_negative(t + ".leakage", cy.leakage);
    ck.non_negative(t + ".spool_time_constant", cy.spool_time_constant);
    ck.non_negative(t + ".viscous_friction", cy.viscous_friction);
    ck.non_negative(t + ".coulomb_friction", cy.coulomb_friction);
    ck.non_negative(t + ".static_friction", cy.static_friction);
    if (cy.static_friction > 0.0 && cy.static_friction < cy.coulomb_friction)
      throw InputError(source, t + ".static_friction", num(cy.static_friction),
                       fmt::format("must be 0 (no Stribeck peak) or at least {}.coulomb_friction = {} N",
                                   t, cy.coulomb_friction));
  }
  for (int i = 0; i < 3; ++i) {
    const std::string t = fmt::format("cylinder{}", i + 1);
    ck.positive(t + ".area", c.cylinders[i].area);
    ck.positive(t + ".qmax", c.cylinders[i].qmax);
    ck.non_negative(t + ".reverse_area", c.cylinders[i].reverse_area);
    check_spool(ck, t + ".spool", c.cylinders[i].spool);
    check_target(ck, t, c, s.initial, c.cylinders[i].close_at);
  }

  // initial state
  const InitialState& x = s.initial;
  ck.finite("initial.alpha", x.alpha);
  ck.finite("initial.beta", x.beta);
  ck.finite("initial.u3", x.u3);
  ck.finite("initial.nu", x.nu);
  ck.finite("initial.alpha_dot", x.alpha_dot);
  ck.finite("initial.beta_dot", x.beta_dot);
  ck.finite("initial.u3_dot", x.u3_dot);
  ck.finite("initial.nu_dot", x.nu_dot);
  if (x.u3 <= -0.5 * c.l2)
    throw InputError(source, "initial.u3", num(x.u3),
                     "puts the telescope's centre behind the knuckle (needs u3 > -l2/2)");
  if (std::abs(x.nu) >= 0.5 * M_PI)
    throw InputError(source, "initial.nu", num(x.nu), "the rope must hang below the tip (|nu| < pi/2)");

  // solver settings and the size of the output
  const SolverSettings& v = s.solver;
  ck.positive("solver.t_end", v.t_end);
  ck.positive("solver.rtol", v.rtol);
  if (v.rtol > 1e-2) throw InputError(source, "solver.rtol", num(v.rtol), "must be <= 1e-2");
  if (v.rtol < 1e-14) throw InputError(source, "solver.rtol", num(v.rtol), "must be >= 1e-14");
  ck.positive("solver.atol", v.atol);
  ck.positive("solver.output_dt", v.output_dt);
  if (v.output_dt > v.t_end)
    throw InputError(source, "solver.output_dt", num(v.output_dt),
                     fmt::format("must not exceed solver.t_end = {} s", v.t_end));
  if (v.max_steps <= 0) throw InputError(source, "solver.max_steps", num(double(v.max_steps)), "must be > 0");
  if (v.max_samples <= 0)
    throw InputError(source, "solver.max_samples", num(double(v.max_samples)), "must be > 0");
  if (v.max_samples > kMaxSamplesLimit)
    throw InputError(source, "solver.max_samples", num(double(v.max_samples)),
                     fmt::format("must be <= {} (a run keeps its whole trajectory in memory)",
                                 kMaxSamplesLimit));
  const double rows = std::floor(v.t_end / v.output_dt) + 1.0;
  if (rows > double(v.max_samples))
    throw InputError(source, "solver.output_dt", num(v.output_dt),
                     fmt::format("gives {:.0f} trajectory rows over t_end = {} s, above "
                                 "solver.max_samples = {}",
                                 rows, v.t_end, v.max_samples));

  // geometry at the start pose: both drives must have a lever arm, the linkage must close
  const Cylinder1Kinematics k1 = cylinder1_kinematics(g, x.alpha);
  if (!std::isfinite(k1.dU1_dalpha) || std::abs(k1.dU1_dalpha) < kMinLeverArm)
    throw InputError(source, "initial.alpha", num(x.alpha),
                     "cylinder 1 has no lever arm at this pose (dU1/dalpha = 0)");
  const double gamma = x.beta - x.alpha;
  const Cylinder2Kinematics k2 = cylinder2_kinematics(g, gamma);
  if (!(k2.closing_margin > kLinkageMarginStop))
    throw InputError(source, "initial.beta", num(x.beta),
                     fmt::format("the four-bar linkage E-D-F-G cannot close at beta - alpha = {} rad",
                                 gamma));
  if (std::abs(k2.dU2_dgamma) < kMinLeverArm)
    throw InputError(source, "initial.beta", num(x.beta),
                     fmt::format("cylinder 2 is at its toggle position at beta - alpha = {} rad", gamma));
  // past the toggle U2 grows with beta - alpha: the linkage works the other way round and
  // the commanded motion drives the jib back into the toggle
  if (k2.dU2_dgamma > 0.0)
    throw InputError(source, "initial.beta", num(x.beta),
                     fmt::format("the pose is past cylinder 2's toggle position: at beta - alpha = {} rad, "
                                 "dU2/d(beta - alpha) = {:.4g} m/rad > 0, so the linkage works the other "
                                 "way round (it works where U2 shortens as beta - alpha grows)",
                                 gamma, k2.dU2_dgamma));

  // a valve closed at the start holds its rod: the held coordinate cannot move (in the
  // compressible model the trapped oil is a spring, so the rod may start moving)
  const Segment first = segment_at(s, 0.0);
  const double held_rate[3] = {x.alpha_dot, x.beta_dot - x.alpha_dot, x.u3_dot};
  const char* rate_key[3] = {"initial.alpha_dot", "initial.beta_dot", "initial.u3_dot"};
  for (int i = 0; i < 3; ++i) {
    if (!first.open[i] && held_rate[i] != 0.0 && !h.compressible())
      throw InputError(source, rate_key[i], num(i == 1 ? x.beta_dot : held_rate[i]),
                       fmt::format("cylinder {}'s valve is closed at t = 0, so its rod is held and "
                                   "this rate must be {}",
                                   i + 1, i == 1 ? "equal to initial.alpha_dot" : "0"));
  }

  {
    // the start must lie inside every stroke (one set of keys for every model: the
    // compressible model's end stops and the charts' working range)
    const double u0[3] = {cylinder1_kinematics(g, x.alpha).U1,
                          cylinder2_kinematics(g, x.beta - x.alpha).U2, x.u3};
    for (int i = 0; i < 3; ++i) {
      const Cylinder& cy = c.cylinders[i];
      if (cy.stroke == 0.0 && !(u0[i] > 0.0))
        throw InputError(source, fmt::format("cylinder{}.stroke", i + 1), num(cy.stroke),
                         fmt::format("cannot be derived from the start length U{} = {} m: give "
                                     "stroke and retracted_length",
                                     i + 1, u0[i]));
      // below the retracted end retracted_length is wrong, beyond the extended end the stroke
      const bool below = !(u0[i] > cy.retracted_length);
      if (cy.stroke > 0.0 && (below || !(u0[i] < cy.retracted_length + cy.stroke)))
        throw InputError(source, fmt::format("cylinder{}.{}", i + 1, below ? "retracted_length" : "stroke"),
                         num(below ? cy.retracted_length : cy.stroke),
                         fmt::format("the start length U{} = {} m lies outside [retracted_length, "
                                     "retracted_length + stroke] = [{}, {}] m",
                                     i + 1, u0[i], cy.retracted_length, cy.retracted_length + cy.stroke));
    }
  }

  validate_control(s, source);
}

}  // namespace jibsim
