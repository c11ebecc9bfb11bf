// test_flow_curve.cpp - a spool's flow curve (docs/MODEL.md (23d), (23e)): the monotone
// cubic through (deadband, 0), the points and (1, 1), by its own equations (its knots,
// the slopes (23e) at them, its derivative by finite differences, monotonicity, C1 at
// the inner knots), the linear metering (23b) as its limit, and the flow of a run: the
// paper's drive and the slew drive pass qmax times the curve, a load-sensing section moves
// its rod at qmax c(opening) / A; the control laws' openings through the curve's inverse
// (23f).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/sim/control_laws.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

constexpr double kDeadband = 0.05;

// a progressive spool: slow near the overlap, fast towards full opening
FlowCurve progressive() { return FlowCurve{{{0.3, 0.1}, {0.6, 0.35}, {0.85, 0.8}}}; }

// the knots of (23d): (deadband, 0), the points, (1, 1)
std::vector<FlowPoint> knots_of(const FlowCurve& c, double deadband) {
  std::vector<FlowPoint> k{{deadband, 0.0}};
  k.insert(k.end(), c.points.begin(), c.points.end());
  if (k.back().opening < 1.0) k.push_back({1.0, 1.0});
  return k;
}

// (23e) written out: the secants' weighted harmonic mean inside, the secant at the ends
std::vector<double> slopes_23e(const std::vector<FlowPoint>& k) {
  const std::size_t n = k.size();
  std::vector<double> h(n - 1), d(n - 1), m(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = k[i + 1].opening - k[i].opening;
    d[i] = (k[i + 1].fraction - k[i].fraction) / h[i];
  }
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double w0 = 2.0 * h[i] + h[i - 1], w1 = h[i] + 2.0 * h[i - 1];
    m[i] = (w0 + w1) / (w0 / d[i - 1] + w1 / d[i]);
  }
  return m;
}

TEST(FlowCurve, PassesItsKnotsWithTheSlopesOf23eIncreasingAndSmooth) {
  const FlowCurve c = progressive();
  const std::vector<FlowPoint> k = knots_of(c, kDeadband);
  const std::vector<double> m = slopes_23e(k);
  constexpr double kH = 1e-6;  // finite-difference step [-]
  for (std::size_t i = 0; i < k.size(); ++i) {
    double slope = 0.0;
    EXPECT_NEAR(flow_fraction(c, kDeadband, k[i].opening, &slope), k[i].fraction, 1e-15) << i;
    EXPECT_NEAR(slope, m[i], 1e-12 * m[i]) << i;
    // C1: the slopes just left and right of an inner knot meet (23e)'s
    if (i > 0 && i + 1 < k.size()) {
      double left = 0.0, right = 0.0;
      flow_fraction(c, kDeadband, k[i].opening - 1e-9, &left);
      flow_fraction(c, kDeadband, k[i].opening + 1e-9, &right);
      EXPECT_NEAR(left, m[i], 1e-6 * m[i]) << i;
      EXPECT_NEAR(right, m[i], 1e-6 * m[i]) << i;
    }
  }
  // increasing on a fine grid, and the slope is the derivative (central differences,
  // error ~ h^2 c''' ~ 1e-10 against round-off 1e-16 / 1e-6)
  double before = 0.0;
  for (int j = 1; j <= 10000; ++j) {
    const double a = kDeadband + (1.0 - kDeadband) * j / 10000.0;
    double slope = 0.0;
    const double f = flow_fraction(c, kDeadband, a, &slope);
    EXPECT_GT(f, before) << a;
    before = f;
    if (a - kH > kDeadband && a + kH < 1.0) {
      const double fd = (flow_fraction(c, kDeadband, a + kH) - flow_fraction(c, kDeadband, a - kH)) / (2.0 * kH);
      EXPECT_NEAR(slope, fd, 1e-7) << a;
    }
  }
  EXPECT_NEAR(before, 1.0, 1e-15);
}

TEST(FlowCurve, OnTheLineOfTheLinearMeteringIsTheLinearMetering) {
  // points on (|o| - deadband) / (1 - deadband): every secant is 1 / (1 - deadband), so
  // every slope (23e) is too and the cubic is that line; odd in the opening, 0 in the
  // overlap
  Cylinder cyl;
  cyl.deadband = kDeadband;
  auto line = [](double a) { return (a - kDeadband) / (1.0 - kDeadband); };
  cyl.flow_curve.points = {{0.2, line(0.2)}, {0.5, line(0.5)}, {0.9, line(0.9)}};
  for (int j = -1000; j <= 1000; ++j) {
    const double o = j / 1000.0;
    double s_curve = 0.0, s_line = 0.0;
    const double curve = metered_opening(o, cyl, &s_curve), linear = metered_opening(o, kDeadband, &s_line);
    EXPECT_NEAR(curve, linear, 1e-15) << o;
    EXPECT_NEAR(s_curve, s_line, 1e-12) << o;
  }
  // without overlap the same, and at opening 0 the slope is the one towards an opening
  // (23b) gives there, 1, not the 0 of a closed valve
  Cylinder no_overlap;
  no_overlap.flow_curve.points = {{0.2, 0.2}, {0.5, 0.5}, {0.9, 0.9}};
  for (double o : {-0.5, -1e-9, 0.0, 1e-9, 0.3, 1.0}) {
    double s_curve = 0.0, s_line = 0.0;
    EXPECT_NEAR(metered_opening(o, no_overlap, &s_curve), metered_opening(o, 0.0, &s_line), 1e-15) << o;
    EXPECT_NEAR(s_curve, s_line, 1e-12) << o;
  }
  // an empty curve is the linear metering, bit for bit
  Cylinder plain;
  plain.deadband = kDeadband;
  for (double o : {-0.7, -0.05, 0.0, 0.051, 0.5, 1.0}) EXPECT_EQ(metered_opening(o, plain), metered_opening(o, kDeadband));
}

// the last sample of a run at or before t
const Sample& at(const SimulationResult& r, double t) {
  std::size_t k = 0;
  while (k + 1 < r.samples.size() && r.samples[k + 1].t <= t + 1e-12) ++k;
  return r.samples[k];
}

TEST(FlowCurve, TheDrivesPassQmaxTimesTheCurve) {
  // the paper's drive: Q = qmax c(|o|) (23b), (23d), for the telescope's valve held at 0.5
  // and, on the slewing crane, the slew valve's at 0.4
  Scenario s = paper_scenario();
  s.solver.t_end = 2.0;
  Cylinder& tele = s.crane.cylinders[2];
  tele.deadband = kDeadband;
  tele.flow_curve = progressive();
  tele.spool.points = {{0.0, 0.0}, {0.2, 0.5}};
  s.slewing.enabled = true;
  s.slewing.drive.flow_curve = progressive();
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.2, 0.4}};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Sample& m = at(r, 1.5);
  EXPECT_NEAR(m.flow[2], tele.qmax * flow_fraction(tele.flow_curve, kDeadband, 0.5), 1e-15);
  EXPECT_NEAR(m.flow_slew, s.slewing.drive.qmax * flow_fraction(s.slewing.drive.flow_curve, 0.0, 0.4), 1e-15);
  // against the linear valve: the progressive curve passes less at these openings
  EXPECT_LT(m.flow[2], 0.75 * tele.qmax * metered_opening(0.5, kDeadband));
}

TEST(FlowCurve, ALoadSensingSectionMovesItsRodAtQmaxTimesTheCurveOverTheArea) {
  // the telescope alone on a pre-compensated section, the second section raised: its
  // granted flow is qmax c(opening) whatever its load (32.4) with (23d), and its rod moves
  // at that flow over the cap-side area once the chambers settle (docs/MODEL.md §32)
  Scenario s = paper_scenario();
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  s.crane.hydraulics.supply = Supply::load_sensing;
  s.crane.hydraulics.air_fraction = 0.005;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.initial.alpha = 0.3;
  s.initial.beta = 0.5;
  Cylinder& tele = s.crane.cylinders[2];
  tele.flow_curve = progressive();
  tele.spool.points = {{0.0, 0.0}, {1.0, 0.7}};
  s.solver.t_end = 20.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const double q = tele.qmax * flow_fraction(tele.flow_curve, 0.0, 0.7);
  const Sample &a = at(r, 14.0), &b = at(r, 20.0);
  for (const Sample* m : {&a, &b}) {
    EXPECT_NEAR(m->flow_demand[2], q, 1e-15);
    EXPECT_NEAR(m->flow_granted[2] / q, 1.0, 1e-6) << m->t;
  }
  const double speed = (b.u[2] - a.u[2]) / (b.t - a.t);
  EXPECT_NEAR(speed / (q / tele.area), 1.0, 1e-3);
  for (const Sample& m : r.samples) {
    ASSERT_GT(m.rope_tension, 0.0) << m.t;
    for (int i = 0; i < 3; ++i) ASSERT_GT(m.pa[i], 0.0) << m.t;
  }
}

TEST(FlowCurve, TheLinearMeteringOpeningPassesTheLinearMeteringsFlowThroughTheCurve) {
  // (23f): c(|o_c|) equals the linear metering (23b) of o, on both senses; inside the
  // overlap and without a curve o itself, to the bit
  Cylinder cyl;
  cyl.deadband = kDeadband;
  cyl.flow_curve = progressive();
  for (int k = -1000; k <= 1000; ++k) {
    const double o = k / 1000.0;
    const double oc = linear_metering_opening(o, cyl);
    ASSERT_NEAR(metered_opening(oc, cyl), metered_opening(o, kDeadband), 1e-15) << o;
    if (inside_overlap(o, kDeadband)) ASSERT_EQ(oc, o) << o;
    ASSERT_GE(oc * o, 0.0) << o;  // the same sense
  }
  // the progressive curve passes less than the line at the same opening, so the law's
  // opening is larger
  EXPECT_GT(linear_metering_opening(0.5, cyl), 0.55);
  Cylinder plain;
  plain.deadband = kDeadband;
  for (double o : {-0.7, -0.05, 0.0, 0.03, 0.5, 1.0}) EXPECT_EQ(linear_metering_opening(o, plain), o);
}

// the commands of a fresh controller of `s` on the sample m
ValveCommands commands_of(const Scenario& s, const Sample& m) { return make_controller(s)->command(m.t, m); }

TEST(FlowCurve, TheControlLawsMeterTheirLinearFlowsThroughTheValvesCurves) {
  // Each law on the same samples, once with linear valves and once with progressive
  // curves on every valve the law drives: every valve meters the same flow fraction (23f),
  // so the flow the law asks for is the flow the valve passes. The shipped tip scenario
  // and the slewing crane's joint law (the slew valve too).
  const std::string dir = std::string(JIBSIM_SOURCE_DIR) + "/scenarios/";
  for (const char* file : {"paper2020_tip_control.toml", "paper2020_slew_control.toml"}) {
    const Scenario linear = io::load_scenario_file(dir + file);
    Scenario curved = linear;
    for (Cylinder& c : curved.crane.cylinders) c.flow_curve = progressive();
    if (curved.slewing.enabled) curved.slewing.drive.flow_curve = progressive();
    Scenario run = linear;
    run.solver.t_end = 3.0;
    const SimulationResult r = simulate(run);
    ASSERT_TRUE(r.status.ok()) << file << ": " << r.status.message;
    int differing = 0;  // commands the curve changes
    for (std::size_t k = 20; k < r.samples.size(); k += 40) {
      const Sample& m = r.samples[k];
      const ValveCommands a = commands_of(linear, m), b = commands_of(curved, m);
      for (int v = 0; v < 4; ++v) {
        ASSERT_EQ(a[v].has_value(), b[v].has_value()) << file << " valve " << v;
        if (!a[v]) continue;
        const Cylinder& cl = v == kSlewValve ? linear.slewing.drive : linear.crane.cylinders[v];
        const Cylinder& cc = v == kSlewValve ? curved.slewing.drive : curved.crane.cylinders[v];
        EXPECT_NEAR(metered_opening(*b[v], cc), metered_opening(*a[v], cl), 1e-14) << file << " valve " << v << " t " << m.t;
        if (metered_opening(*a[v], cl) != 0.0 && *b[v] != *a[v]) ++differing;
      }
    }
    EXPECT_GT(differing, 10) << file;
  }
}

}  // namespace
}  // namespace jibsim
