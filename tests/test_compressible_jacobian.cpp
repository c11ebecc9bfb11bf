// test_compressible_jacobian.cpp - the analytic Jacobian of the compressible model
// (rhs_jacobian_compressible, docs/MODEL.md §17) against central finite differences
// of its right-hand side (evaluate_compressible) at random states, and a whole run with
// it against a run with CVODE's difference quotients.
//
// The random states cover open and closed valves in both directions, pressures inside
// the laminar band of the supply and tank edges, relief valves passing oil, end-stop
// penetrations at both ends, Stribeck friction, leakage, a spool lag, and both valve
// laws; the test counts that each of these was visited. The same on the load-sensing
// supply (docs/MODEL.md Part V), pre- and post-compensated, with the pump line's
// pressure as the nineteenth state: the compensators throttling or wide open, the pump
// at zero, part and full flow, the main relief passing oil. And with counterbalance
// valves (docs/MODEL.md §19a) on either chamber: their poppets shut, partly open, in the
// rounding of (19a.1) and fully open, metering with the spool's edge.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "ode/evaluate.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

// the load-sensing supply's size; the constant-pressure supply leaves the last state
// unused (its row and column zero)
constexpr int N = kLoadSensingStateSize;
using State = std::array<double, N>;

// f(t, y) as CVODE's callback assembles it
State rhs_of(const Scenario& s, const std::array<ChamberGeometry, 3>& geo, double t, const State& y) {
  Evaluation e;
  evaluate_compressible(s, geo, t, y.data(), e);
  State f{};
  for (int k = 0; k < 4; ++k) {
    f[k] = e.q_dot[k];
    f[4 + k] = e.q_ddot[k];
  }
  f[8] = e.power;
  for (int k = 0; k < kHydraulicStates; ++k) f[kStateSize + k] = e.hyd_dot[k];
  if (s.crane.hydraulics.load_sensing()) f[kPumpState] = e.pump_pressure_dot;
  return f;
}

// a typical size of each state: 1 rad, 1 m, 1 rad/s or m/s, 1 J, p_n, a full opening
State state_scales(const Scenario& s) {
  State d;
  d.fill(1.0);
  for (int k = 0; k < 6; ++k) d[kStateSize + k] = s.crane.hydraulics.pn;
  d[kPumpState] = s.crane.hydraulics.pn;
  return d;
}

// the features a random state may visit, counted over all states
struct Coverage {
  int closed = 0, extend = 0, retract = 0;  // per cylinder: opening 0, > 0, < 0
  int laminar_supply = 0, laminar_tank = 0;  // |p_n - p| or |p - p_T| < p_lam at an open edge
  int relief = 0;                            // a chamber above its relief setting
  int stop_low = 0, stop_high = 0;           // x < 0, x > stroke
  int stribeck = 0;                          // |U_dot| < 3 v_st with a Stribeck peak
  int lagged_zero = 0;                       // a lagged spool exactly at 0 (one-sided)
  int near_vacuum = 0;                       // a chamber near vacuum with entrained air
  // the load-sensing supply
  int compensating = 0, compensator_open = 0;  // an open P edge's compensator throttling or wide open
  int pump_part = 0, pump_full = 0, pump_none = 0;  // Q_P inside (0, Q_max), at Q_max, at 0
  int main_relief = 0;                         // the main relief passing oil
  int cutoff = 0, cutoff_blend = 0;            // the pump's cut-off setting Q_P, in the rounding of (33.6)
  // counterbalance valves (docs/MODEL.md §19a): the poppet shut, partly open, in the
  // rounding of either end, fully open; and partly open with the meter-out edge open
  int cb_shut = 0, cb_partial = 0, cb_rounding = 0, cb_full = 0, cb_metering = 0;
};

// the scenario variants: valve law, and with or without the extras (Stribeck friction,
// viscous friction, leakage, a spool lag, low relief settings, entrained air)
Scenario variant(ValveLaw law, bool extras) {
  Scenario s;
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  s.crane.hydraulics.valve_law = law;
  if (!extras) return s;
  s.crane.hydraulics.air_fraction = 0.01;
  for (Cylinder& c : s.crane.cylinders) {
    c.static_friction = 3000.0;  // F_s > F_c > 0
    c.coulomb_friction = 1000.0;
    c.viscous_friction = 2e4;
    c.leakage = 1e-11;
    c.spool_time_constant = 0.05;
    c.relief_pressure_a = c.relief_pressure_b = 10e6;
  }
  return s;
}

// one random state with its own spool schedules (constant openings) and chamber
// geometries (an end stop moved next to the rod); `cov` counts what it visits
struct RandomCase {
  Scenario s;
  std::array<ChamberGeometry, 3> geo;
  State y;
};
RandomCase random_case(const Scenario& base, std::mt19937& rng, Coverage& cov) {
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  RandomCase c{base, chamber_geometries(base), {}};
  const Hydraulics& h = base.crane.hydraulics;
  const InitialState& x0 = base.initial;
  State& y = c.y;
  // the pose near the start, rates slow (in the friction laws' bands) or fast
  y[0] = x0.alpha + uniform(-0.2, 0.2);
  y[1] = x0.beta + uniform(-0.2, 0.2);
  y[2] = x0.u3 + uniform(-0.2, 0.2);
  y[3] = uniform(-0.4, 0.4);
  const double rate = pick(2) ? 3e-2 : 0.3;
  for (int k = 4; k < 8; ++k) y[k] = uniform(-rate, rate);
  y[8] = uniform(0.0, 1e4);
  y[kPumpState] = 0.0;
  Evaluation e;
  evaluate_compressible(c.s, c.geo, 0.0, y.data(), e);  // for the cylinder lengths

  for (int k = 0; k < 3; ++k) {
    Cylinder& cyl = c.s.crane.cylinders[k];
    ChamberGeometry& g = c.geo[k];
    // spool: closed, partly or fully open, either way; a lagged one is a state
    double o = std::array<double, 4>{0.0, uniform(-1.0, 1.0), 1.0, -1.0}[pick(4)];
    // on the load-sensing supply a lagged spool at exactly 0 ties its load signal with
    // tank pressure and with every other closed one, a kink of the maximum (32.2) where
    // no one-sided slope serves every direction: such spools are just open instead
    if (h.load_sensing() && cyl.spool_time_constant > 0.0 && o == 0.0) o = uniform(0.02, 1.0) * (pick(2) ? 1.0 : -1.0);
    if (cyl.spool_time_constant > 0.0) {
      y[kStateSize + 6 + k] = o;
      cyl.spool.points = {{0.0, uniform(-1.0, 1.0)}};  // the command it lags behind
      cov.lagged_zero += o == 0.0;
    } else {
      y[kStateSize + 6 + k] = 0.0;
      cyl.spool.points = {{0.0, o}};
    }
    (o == 0.0 ? cov.closed : o > 0.0 ? cov.extend : cov.retract)++;
    // chamber pressures: anywhere, in the laminar band of the supply or tank edge, or
    // above the relief setting (within and beyond its quadratic onset), or near vacuum
    // where entrained air softens the oil (absolute 0.2-1 bar: K changes over some
    // 1e4 Pa there, far above the difference step of 2 Pa)
    const double band = h.laminar_pressure;
    const double settings[2] = {cyl.relief_pressure_a, cyl.relief_pressure_b};
    for (int side = 0; side < 2; ++side) {
      double& p = y[kStateSize + 2 * k + side];
      switch (pick(5)) {
        case 0: p = uniform(h.tank_pressure - 5e5, 1.1 * h.pn); break;
        case 1: p = h.pn + uniform(-0.9, 0.9) * band; break;
        case 2: p = h.tank_pressure + uniform(-0.9, 0.9) * band; break;
        case 3: p = -kAtmosphericPressure + uniform(2e4, 1e5), cov.near_vacuum += h.air_fraction > 0.0; break;
        default: p = settings[side] + uniform(0.05, 3.0) * band; break;
      }
      cov.laminar_supply += o != 0.0 && std::abs(h.pn - p) < band;
      cov.laminar_tank += o != 0.0 && std::abs(p - h.tank_pressure) < band;
      cov.relief += p > settings[side];
    }
    // a counterbalance valve: the pilot (the other chamber) placed so that the poppet's
    // stroke d of (19a.1) is shut, partly open, in the rounding of either end, or beyond
    if (cyl.counterbalance) {
      const bool on_a = cyl.cb_chamber == HoldingChamber::a;
      double& p_hold = y[kStateSize + 2 * k + (on_a ? 0 : 1)];
      double& p_pilot = y[kStateSize + 2 * k + (on_a ? 1 : 0)];
      const double w = band / cyl.cb_opening_pressure;
      double d;
      switch (pick(5)) {
        case 0: d = uniform(-1.0, -w); break;
        case 1: d = uniform(w, 1.0 - w); break;
        case 2: d = uniform(-0.5, 0.5) * w; break;
        case 3: d = 1.0 + uniform(-0.5, 0.5) * w; break;
        default: d = uniform(1.0 + w, 1.5); break;
      }
      // (a pilot that would lie below tank pressure stays at it, the holding pressure rising)
      const double sum = cyl.cb_setting + d * cyl.cb_opening_pressure;
      p_pilot = std::max((sum - p_hold) / cyl.cb_pilot_ratio, h.tank_pressure);
      p_hold = sum - cyl.cb_pilot_ratio * p_pilot;
      const double x = counterbalance_opening(cyl, h, on_a ? p_hold : p_pilot, on_a ? p_pilot : p_hold);
      (x == 0.0 ? cov.cb_shut : x == 1.0 ? cov.cb_full : std::abs(d) < w || std::abs(d - 1.0) < w ? cov.cb_rounding
                                                                                                  : cov.cb_partial)++;
      // the edge from H to tank opens for a spool towards B when H = A, towards A when H = B
      const double sense = cyl.direction == Direction::extend ? 1.0 : -1.0;
      cov.cb_metering += x > 0.0 && x < 1.0 && (on_a ? sense * o < 0.0 : sense * o > 0.0);
    }
    // end stops: inside the stroke, or pressed into either stop (within and beyond
    // the ramp width)
    const double w = h.end_stop_width, depth = uniform(0.05, 2.0) * w;
    switch (pick(3)) {
      case 0: g.u_retracted = e.u[k] + depth, ++cov.stop_low; break;
      case 1: g.u_retracted = e.u[k] - g.stroke - depth, ++cov.stop_high; break;
      default: break;
    }
    cov.stribeck += cyl.static_friction > 0.0 && std::abs(e.u_dot[k]) < 3.0 * h.stribeck_velocity;
  }
  if (!h.load_sensing()) return c;
  // the pump line: about p_LS + dp_LS (the pump at part flow, at none, at full), or
  // above the main relief's setting, or about a cut-off setting placed below the load
  // signal's set point (the cut-off setting Q_P, near the set point in the rounding of
  // the smaller of the two controllers (33.6))
  evaluate_compressible(c.s, c.geo, 0.0, y.data(), e);
  const double target = e.load_pressure + h.ls_margin, dpr = h.pump_regulation_pressure;
  double& pp = y[kPumpState];
  switch (pick(5)) {
    case 0: pp = target + uniform(-1.2, 0.2) * dpr; break;
    case 1: pp = uniform(h.tank_pressure, target); break;
    case 2: pp = target + uniform(-3.0, 3.0) * h.ls_margin; break;
    case 3: {
      const double w = kPumpClampWidth;
      const double below = pick(2) ? uniform(-0.5, 0.5) * w : uniform(0.5 * w, 1.5);
      double& pc = c.s.crane.hydraulics.pump_cutoff_pressure;
      pc = target - below * dpr;
      pp = pc + uniform(-1.2, 0.2) * dpr;
      cov.cutoff += below > -0.5 * w;
      cov.cutoff_blend += std::abs(below) < 0.5 * w;
      break;
    }
    default: pp = h.pump_max_pressure + uniform(0.05, 3.0) * h.laminar_pressure; break;
  }
  evaluate_compressible(c.s, c.geo, 0.0, y.data(), e);
  const double q = e.pump_flow / h.pump_max_flow;
  (q == 0.0 ? cov.pump_none : q == 1.0 ? cov.pump_full : cov.pump_part)++;
  cov.main_relief += e.pump_relief > 0.0;
  for (int k = 0; k < 3; ++k)
    if (e.q_supply[k] != 0.0) (e.compensator_drop[k] > 0.0 ? cov.compensating : cov.compensator_open)++;
  return c;
}

// the size of the terms each rate f_i is summed from, where their rounding (about 1e-16
// of it) lies: forces on the lever arms and the mechanics terms through M^-1, each
// force times its rod speed, each flow times K / V, a spool's command and opening
// over tau
State term_scales(const Scenario& s, const std::array<ChamberGeometry, 3>& geo, const Evaluation& e,
                  const State& y) {
  const Crane& c = s.crane;
  const Hydraulics& h = c.hydraulics;
  State out{};
  double generalized = e.terms.h.cwiseAbs().sum() + e.terms.G.cwiseAbs().sum(), power = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Cylinder& cyl = c.cylinders[k];
    const ChamberGeometry& g = geo[k];
    const double friction = friction_force(cyl, h, e.u_dot[k]);
    const double pressure = e.pa[k] * g.area_a - e.pb[k] * g.area_b;
    const double stop = e.force[k] - pressure + friction;
    const double force = std::abs(e.pa[k] * g.area_a) + std::abs(e.pb[k] * g.area_b) +
                         std::abs(friction) + std::abs(stop);
    generalized += std::abs(e.lever[k]) * force;
    power += force * std::abs(e.u_dot[k]);
    // flows into each chamber: valve, both reliefs, leakage, displacement
    const double x = e.u[k] - g.u_retracted;
    const double va = cyl.dead_volume_a + g.area_a * x, vb = cyl.dead_volume_b + g.area_b * (g.stroke - x);
    const double common = e.q_relief[k] + std::abs(cyl.leakage * (e.pa[k] - e.pb[k]));
    const double Ka = mixture_bulk_modulus(h, e.pa[k]), Kb = mixture_bulk_modulus(h, e.pb[k]);
    out[kStateSize + 2 * k] = Ka / va * (std::abs(e.qa[k]) + common + g.area_a * std::abs(e.u_dot[k]));
    out[kStateSize + 2 * k + 1] = Kb / vb * (std::abs(e.qb[k]) + common + g.area_b * std::abs(e.u_dot[k]));
    const double tau = cyl.spool_time_constant;
    if (tau > 0.0) out[kStateSize + 6 + k] = (1.0 + std::abs(y[kStateSize + 6 + k])) / tau;
  }
  // the pump line: the pump, the sections' draws, the main relief, times K / V_P
  if (h.load_sensing()) {
    double drawn = 0.0;
    for (int k = 0; k < 3; ++k) drawn += std::abs(e.q_supply[k]);
    out[kPumpState] = mixture_bulk_modulus(h, e.pump_pressure) / h.pump_volume *
                      (e.pump_flow + drawn + e.pump_relief + h.pump_max_flow * 1e-3);
  }
  const Mat4 T = relative_to_absolute();
  const double inverse = (T.transpose() * e.terms.M * T).inverse().cwiseAbs().rowwise().sum().maxCoeff();
  for (int k = 0; k < 4; ++k) {
    out[k] = std::abs(e.q_dot[k]);
    out[4 + k] = inverse * generalized;
  }
  out[8] = power;
  return out;
}

// checks the analytic Jacobian against central differences at one case; keeps the
// largest error relative to the tolerance's first term
void check_case(const RandomCase& c, double rel_tol, double round_tol, double& worst,
                std::string& worst_at, const std::string& label) {
  const double t = 0.0;
  Evaluation e;
  evaluate_compressible(c.s, c.geo, t, c.y.data(), e);
  double J[N][N];
  rhs_jacobian_compressible(c.s, c.geo, e, J);
  const State S = term_scales(c.s, c.geo, e, c.y);

  // central differences with steps of 1e-7 of each state's scale: truncation
  // (h / feature)^2 stays below 1e-8 for the narrowest feature (the tanh band
  // v_s = 1e-3 m/s, the stop width 1e-3 m, the laminar band 1e5 Pa); a lagged
  // spool at exactly 0 is differenced one-sidedly, towards `direction`, as the
  // analytic derivative is taken there (the flows are linear in the opening on
  // either side, so that difference is exact)
  const State D = state_scales(c.s);
  for (int j = 0; j < N; ++j) {
    const double h = 1e-7 * D[j];
    const bool one_sided = j >= kStateSize + 6 && j < kStateSize + kHydraulicStates && c.y[j] == 0.0 &&
                           c.s.crane.cylinders[j - kStateSize - 6].spool_time_constant > 0.0;
    State yp = c.y, ym = c.y;
    yp[j] += h;
    if (!one_sided) ym[j] -= h;
    const State fp = rhs_of(c.s, c.geo, t, yp), fm = rhs_of(c.s, c.geo, t, ym);
    for (int i = 0; i < N; ++i) {
      const double fd = (fp[i] - fm[i]) / (one_sided ? h : 2 * h);
      const double err = std::abs(J[i][j] - fd);
      const double allowed = rel_tol * std::abs(fd) + round_tol * S[i] / h;
      EXPECT_LE(err, allowed) << label << " row " << i << " col " << j << ": analytic "
                              << J[i][j] << ", differences " << fd;
      const double rel = err / (std::abs(fd) + round_tol * S[i] / h / rel_tol + 1e-300);
      if (rel > worst) worst = rel, worst_at = label + " row " + std::to_string(i) + " col " + std::to_string(j);
    }
  }
}

TEST(CompressibleJacobian, MatchesCentralDifferencesAtRandomStates) {
  // tolerance 1e-6 of each entry (above its floor): truncation is below 1e-8 and
  // rounding below 1e-16 * 1e7 = 1e-9 of the row's scale, so a wrong term (a missed
  // chain factor, a sign) shows at order 1 while the differences' own error stays
  // two decades below
  constexpr double kTol = 1e-6;
  constexpr double kRounding = 1e-14;
  constexpr int kStatesPerVariant = 150;
  std::mt19937 rng(20240611);
  Coverage cov;
  double worst = 0.0;
  std::string worst_at;
  for (const ValveLaw law : {ValveLaw::orifice, ValveLaw::paper})
    for (bool extras : {false, true}) {
      const Scenario base = variant(law, extras);
      for (int n = 0; n < kStatesPerVariant; ++n) {
        const RandomCase c = random_case(base, rng, cov);
        check_case(c, kTol, kRounding, worst, worst_at, std::string(to_string(law)) + (extras ? "+extras" : "") + " state " + std::to_string(n));
      }
    }
  // the load-sensing supply, both compensations, with and without the extras
  for (const Compensation comp : {Compensation::pre, Compensation::post})
    for (bool extras : {false, true}) {
      Scenario base = variant(ValveLaw::orifice, extras);
      base.crane.hydraulics.supply = Supply::load_sensing;
      base.crane.hydraulics.compensation = comp;
      for (int n = 0; n < kStatesPerVariant; ++n) {
        const RandomCase c = random_case(base, rng, cov);
        check_case(c, kTol, kRounding, worst, worst_at,
                   std::string("load_sensing ") + to_string(comp) + (extras ? "+extras" : "") + " state " + std::to_string(n));
      }
    }
  // counterbalance valves on every cylinder, on either chamber, with and without the
  // extras (with them, edges to tank of their own drop, (24b)), on both supplies
  for (const HoldingChamber hc : {HoldingChamber::a, HoldingChamber::b})
    for (bool extras : {false, true}) {
      Scenario base = variant(ValveLaw::orifice, extras);
      if (extras) base.crane.hydraulics.supply = Supply::load_sensing;
      for (Cylinder& cyl : base.crane.cylinders) {
        cyl.counterbalance = true, cyl.cb_chamber = hc;
        if (extras) cyl.tank_edge_drop = 2e6;
      }
      for (int n = 0; n < kStatesPerVariant; ++n) {
        const RandomCase c = random_case(base, rng, cov);
        check_case(c, kTol, kRounding, worst, worst_at,
                   std::string("counterbalance on ") + to_string(hc) + (extras ? "+extras, load sensing" : "") +
                       " state " + std::to_string(n));
      }
    }
  // every feature was visited, several times
  constexpr int kVisits = 10;
  EXPECT_GE(cov.cb_shut, kVisits);
  EXPECT_GE(cov.cb_partial, kVisits);
  EXPECT_GE(cov.cb_rounding, kVisits);
  EXPECT_GE(cov.cb_full, kVisits);
  EXPECT_GE(cov.cb_metering, kVisits);
  EXPECT_GE(cov.closed, kVisits);
  EXPECT_GE(cov.extend, kVisits);
  EXPECT_GE(cov.retract, kVisits);
  EXPECT_GE(cov.laminar_supply, kVisits);
  EXPECT_GE(cov.laminar_tank, kVisits);
  EXPECT_GE(cov.relief, kVisits);
  EXPECT_GE(cov.stop_low, kVisits);
  EXPECT_GE(cov.stop_high, kVisits);
  EXPECT_GE(cov.stribeck, kVisits);
  EXPECT_GE(cov.lagged_zero, kVisits);
  EXPECT_GE(cov.near_vacuum, kVisits);
  EXPECT_GE(cov.compensating, kVisits);
  EXPECT_GE(cov.compensator_open, kVisits);
  EXPECT_GE(cov.pump_part, kVisits);
  EXPECT_GE(cov.pump_full, kVisits);
  EXPECT_GE(cov.pump_none, kVisits);
  EXPECT_GE(cov.main_relief, kVisits);
  EXPECT_GE(cov.cutoff, kVisits);
  EXPECT_GE(cov.cutoff_blend, kVisits);
  RecordProperty("largest_relative_error", std::to_string(worst));
  RecordProperty("largest_error_at", worst_at);
  std::printf("largest error %.3g of the tolerance's relative term, at %s\n", worst, worst_at.c_str());
}

TEST(CompressibleJacobian, ARunWithItMatchesARunWithDifferenceQuotients) {
  // the paper's case with the compressible model: both Jacobians only steer Newton's
  // iteration, so the two runs differ by their integration errors, each a local error
  // of rtol grown over 10 s (measured: the runs differ by 1e-8, one rtol); 100 rtol,
  // in coordinates of order 1 rad or m and pressures of order p_n, leaves room for
  // that growth without letting a run that went astray pass
  Scenario s;
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  SimulationOptions analytic, dq;
  dq.analytic_jacobian = false;
  const SimulationResult a = simulate(s, analytic), b = simulate(s, dq);
  ASSERT_TRUE(a.status.ok()) << a.status.message;
  ASSERT_TRUE(b.status.ok()) << b.status.message;
  const double tol = 100 * s.solver.rtol;
  const Sample &x = a.samples.back(), &y = b.samples.back();
  EXPECT_EQ(x.t, y.t);
  const double coordinates[][2] = {{x.alpha, y.alpha}, {x.beta, y.beta}, {x.u3, y.u3}, {x.nu, y.nu}};
  double worst = 0.0;
  for (const auto& c : coordinates) {
    EXPECT_NEAR(c[0], c[1], tol);
    worst = std::max(worst, std::abs(c[0] - c[1]));
  }
  const double pn = s.crane.hydraulics.pn;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(x.pa[i], y.pa[i], tol * pn);
    EXPECT_NEAR(x.pb[i], y.pb[i], tol * pn);
    worst = std::max({worst, std::abs(x.pa[i] - y.pa[i]) / pn, std::abs(x.pb[i] - y.pb[i]) / pn});
  }
  // and the analytic one does the work with fewer right-hand sides
  EXPECT_LT(a.stats.rhs_evals, b.stats.rhs_evals);
  RecordProperty("largest_deviation", std::to_string(worst));
  std::printf("largest deviation %.3g (rad, m or of p_n), tolerance %.3g\n", worst, tol);
}

}  // namespace
}  // namespace jibsim
