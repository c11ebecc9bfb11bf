// test_simulate.cpp - whole runs against physics: a held boom with a swinging
// cargo (energy, pendulum period), statics of the holding forces, the analytic
// Jacobian against finite differences, convergence with the tolerance, energy
// balance with the cylinders' work, the paper's table, the regularisations'
// effect, and the early stops at the geometric limits.
#include <gtest/gtest.h>

#include <cmath>

#include "ode/evaluate.hpp"
#include "jibsim/studies/calibrate.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

Scenario closed_valves() {
  Scenario s;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  return s;
}

Scenario tight(Scenario s, double rtol = 1e-10) {
  s.solver.rtol = rtol;
  s.solver.atol = rtol * 1e-2;
  return s;
}

std::array<double, kStateSize> state_of(const Sample& m) {
  return {m.alpha, m.beta, m.u3, m.nu, m.alpha_dot, m.beta_dot, m.u3_dot, m.nu_dot, m.work};
}

double max_abs(const std::vector<Sample>& v, double (*get)(const Sample&)) {
  double m = 0;
  for (const Sample& s : v) m = std::max(m, std::abs(get(s)));
  return m;
}

TEST(Simulate, HeldBoomSwingingCargoConservesEnergyAndSwingsWithThePendulumPeriod) {
  Scenario s = tight(closed_valves());
  s.initial.nu = 0.3;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;

  // the boom stays still: the held coordinates have zero acceleration exactly
  for (const Sample& m : r.samples) {
    EXPECT_EQ(m.alpha, s.initial.alpha);
    EXPECT_EQ(m.beta, s.initial.beta);
    EXPECT_EQ(m.u3, s.initial.u3);
  }
  // total mechanical energy constant to 1e-8 relative; nothing dissipates
  // and the constraint forces do no work, so only the integration error remains
  const double e0 = r.samples.front().energy;
  double de = 0;
  for (const Sample& m : r.samples) de = std::max(de, std::abs(m.energy - e0));
  EXPECT_LE(de, 1e-8 * std::abs(e0));
  // and to 1e-6 of the swing's own energy m4 g l3 (1 - cos nu0), a stricter scale
  const Crane& c = s.crane;
  EXPECT_LE(de, 1e-6 * c.m4 * c.g * c.l3 * (1 - std::cos(0.3)));

  // period from the zero crossings of nu (linear interpolation is exact to
  // O(dt^3 nu''') there since nu'' = 0 at nu = 0)
  std::vector<double> crossings;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const Sample &a = r.samples[k - 1], &b = r.samples[k];
    if ((a.nu > 0) != (b.nu > 0)) crossings.push_back(a.t - a.nu * (b.t - a.t) / (b.nu - a.nu));
  }
  ASSERT_GE(crossings.size(), 8u);
  const double period = 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  // exact period of a pendulum of amplitude nu0: 4 sqrt(l/g) K(sin(nu0 / 2))
  const double exact = 4 * std::sqrt(c.l3 / c.g) * std::comp_ellint_1(std::sin(0.15));
  EXPECT_NEAR(period / exact, 1.0, 1e-4);
  EXPECT_GT(std::abs(exact / (2 * M_PI * std::sqrt(c.l3 / c.g)) - 1), 1e-3);  // amplitude matters
}

TEST(Simulate, HoldingForcesEqualHandStatics) {
  // all valves closed, at rest at the paper's pose: a statics problem
  const Scenario s = closed_valves();
  const SimulationResult r = simulate(tight(s));
  ASSERT_TRUE(r.status.ok());
  const Crane& c = s.crane;
  const double a = s.initial.alpha, b = s.initial.beta, u = s.initial.u3;
  // horizontal arms from the pivot O of the four weights (cargo hangs below the tip)
  const double xE = c.l1 * std::cos(a);
  const double x[4] = {0.5 * c.l1 * std::cos(a), xE + 0.5 * c.l2 * std::cos(b),
                       xE + (0.5 * c.l2 + u) * std::cos(b), xE + (c.l2 + u) * std::cos(b)};
  const double m[4] = {c.m1, c.m2, c.m3, c.m4};
  double moment_O = 0, moment_E = 0;
  for (int i = 0; i < 4; ++i) moment_O += m[i] * c.g * x[i];
  for (int i = 1; i < 4; ++i) moment_E += m[i] * c.g * (x[i] - xE);
  // cylinder 1 carries the moment about O, cylinder 2 the moment about the knuckle,
  // cylinder 3 the weights' component along the telescope (negative: it pulls)
  const double f1 = moment_O / cylinder1_kinematics(c.linkage, a).dU1_dalpha;
  const double f2 = moment_E / cylinder2_kinematics(c.linkage, b - a).dU2_dgamma;
  const double f3 = (c.m3 + c.m4) * c.g * std::sin(b);
  EXPECT_NEAR(moment_O, 39.9e3, 0.05e3);  // docs/MODEL.md §11: about 39.9 kN m
  for (const Sample& smp : {r.samples.front(), r.samples.back()}) {
    EXPECT_NEAR(smp.f[0], f1, 1e-9 * std::abs(f1));
    EXPECT_NEAR(smp.f[1], f2, 1e-9 * std::abs(f2));
    EXPECT_NEAR(smp.f[2], f3, 1e-9 * std::abs(f3));
    EXPECT_EQ(smp.nu, 0.0);
  }
  // docs/MODEL.md §11: about 8 MPa in cylinder 1 to hold the boom
  EXPECT_NEAR(r.samples.front().p[0], 8.0e6, 0.2e6);
}

TEST(Simulate, AnalyticJacobianMatchesFiniteDifferences) {
  const Scenario paper;
  const SimulationResult r = simulate(paper);
  ASSERT_TRUE(r.status.ok());
  const std::array<ValveStates, 5> patterns{
      {{1, 1, 1}, {0, 1, 1}, {1, 0, 0}, {0, 0, 1}, {-1, 1, -1}}};
  for (double t : {0.0005, 0.05, 0.3, 4.0, 9.5}) {
    auto y = state_of(r.samples[static_cast<std::size_t>(std::lround(t / paper.solver.output_dt))]);
    for (const auto& open : patterns) {
      // a held coordinate does not move: put its rate to zero, as the solver has it
      if (!open[0]) y[4] = 0.0;
      if (!open[1]) y[5] = y[4];
      if (!open[2]) y[6] = 0.0;
      Evaluation e;
      evaluate(paper, open, t, y.data(), e);
      double J[kStateSize][kStateSize];
      rhs_jacobian(paper, open, e, J);
      for (int j = 0; j < 8; ++j) {
        // central differences; steps scaled to each state (angles, metres, rates)
        const double h = 1e-7 * std::max(1.0, std::abs(y[j]));
        auto yp = y, ym = y;
        yp[j] += h, ym[j] -= h;
        Evaluation ep, em;
        evaluate(paper, open, t, yp.data(), ep);
        evaluate(paper, open, t, ym.data(), em);
        double fd[kStateSize], scale = 0;
        for (int i = 0; i < 4; ++i) {
          fd[i] = (ep.q_dot[i] - em.q_dot[i]) / (2 * h);
          fd[4 + i] = (ep.q_ddot[i] - em.q_ddot[i]) / (2 * h);
        }
        fd[8] = (ep.power - em.power) / (2 * h);
        for (int i = 0; i < 8; ++i) scale = std::max(scale, std::abs(fd[i]));
        // truncation ~h^2 f''' and rounding ~1e-16 f / h: 1e-6 of the column's size
        // and rounding is ~1e-16 |f| / h, large where the reversed drive brakes hard
        const double rounding = 1e-15 * std::max(1.0, e.q_ddot.cwiseAbs().maxCoeff()) / h;
        for (int i = 0; i < 8; ++i)
          EXPECT_NEAR(J[i][j], fd[i], 1e-6 * scale + rounding) << "t " << t << " row " << i << " col " << j;
        EXPECT_NEAR(J[8][j], fd[8], 1e-6 * std::max(1.0, std::abs(fd[8]))) << "t " << t << " col " << j;
      }
    }
  }
}

TEST(Simulate, PaperRunConvergesAsTheToleranceTightens) {
  // global error grows at most ~1e3 rtol over 10 s here; each decade of rtol must
  // shrink the deviation from the rtol = 1e-10 answer
  const Sample ref = simulate(tight(Scenario{}, 1e-10)).samples.back();
  double previous[4] = {1, 1, 1, 1};
  for (double rtol : {1e-6, 1e-8}) {
    const SimulationResult r = simulate(tight(Scenario{}, rtol));
    ASSERT_TRUE(r.status.ok());
    const Sample& m = r.samples.back();
    const double dev[4] = {std::abs(m.alpha - ref.alpha), std::abs(m.beta - ref.beta),
                           std::abs(m.u3 - ref.u3), std::abs(m.nu - ref.nu)};
    for (int k = 0; k < 4; ++k) {
      EXPECT_LE(dev[k], 1e3 * rtol) << "rtol " << rtol << " state " << k;
      EXPECT_LT(dev[k], 0.1 * previous[k]) << "rtol " << rtol << " state " << k;
      previous[k] = dev[k];
    }
  }
}

TEST(Simulate, CylindersWorkEqualsTheChangeOfMechanicalEnergy) {
  // dE/dt = sum F_i dU_i/dt: the generalized forces come from virtual work and the
  // mass matrix and bias are consistent; W is integrated as a ninth state
  const SimulationResult r = simulate(tight(Scenario{}));
  ASSERT_TRUE(r.status.ok());
  const double e0 = r.samples.front().energy;
  const double scale = max_abs(r.samples, [](const Sample& m) { return m.work; });
  ASSERT_GT(scale, 1e4);  // the boom is lifted: tens of kJ
  for (const Sample& m : r.samples) EXPECT_NEAR(m.energy - e0, m.work, 1e-7 * scale) << m.t;
}

TEST(Simulate, PaperTableStartPressuresAndCalibratedRates) {
  const Scenario s;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const auto rows = paper_table(measure_run(s, r));
  // rates are the calibration targets; the embedded qmax were found by `calibrate`
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(rows[k].role, "calibrated");
    EXPECT_NEAR(rows[k].computed, rows[k].reported, 1e-6 * rows[k].reported) << rows[k].quantity;
  }
  // an open rod at rest pushes with Pn (docs/MODEL.md §6; §10, deviation 15)
  for (int k = 3; k < 6; ++k) EXPECT_DOUBLE_EQ(rows[k].computed, s.crane.hydraulics.pn);
  // the other rows are predictions: reported, not asserted against the paper
  for (std::size_t k = 6; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].role, "predicted");
    EXPECT_TRUE(std::isfinite(rows[k].computed));
  }
}

TEST(Simulate, CalibrationReproducesTheEmbeddedFlows) {
  // from the defaults, and from flows 30 % off: the same answer (to 0.1 %)
  Scenario off;
  for (Cylinder& c : off.crane.cylinders) c.qmax *= 1.3;
  for (const Scenario& start : {Scenario{}, off}) {
    const CalibrationResult cal = calibrate(start, CalibrationRequest{});
    ASSERT_TRUE(cal.converged) << cal.message;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(cal.qmax[i], Scenario{}.crane.cylinders[i].qmax, 1e-3 * Scenario{}.crane.cylinders[i].qmax);
  }
}

TEST(Simulate, CalibrationOfOneCylinderKeepsTheOthersFlows) {
  // cylinder 1 alone, from a flow 30 % off: the embedded flow back, the other two
  // untouched (bit for bit), the rate met
  Scenario off;
  off.crane.cylinders[0].qmax *= 1.3;
  off.crane.cylinders[2].qmax *= 0.8;  // not calibrated: must stay as given
  CalibrationRequest req;
  req.targets = {{"alpha_dot", 0.077}};
  int calls = 0;
  req.progress = [&calls](int simulations, int, double) { EXPECT_EQ(simulations, ++calls); };
  const CalibrationResult cal = calibrate(off, req);
  ASSERT_TRUE(cal.converged) << cal.message;
  EXPECT_EQ(calls, cal.simulations);
  ASSERT_EQ(cal.achieved.size(), 1u);
  EXPECT_NEAR(cal.achieved[0], 0.077, 1e-6 * 0.077);
  EXPECT_EQ(cal.qmax[1], off.crane.cylinders[1].qmax);
  EXPECT_EQ(cal.qmax[2], off.crane.cylinders[2].qmax);
  // the rate of alpha depends a little on the telescope's flow: not the embedded
  // value exactly, but within the 0.1 % of the three-cylinder calibration
  EXPECT_NEAR(cal.qmax[0], Scenario{}.crane.cylinders[0].qmax, 1e-2 * Scenario{}.crane.cylinders[0].qmax);
  EXPECT_NE(cal.qmax[0], off.crane.cylinders[0].qmax);
}

TEST(Simulate, CalibrationOfAShutValveFailsFastAsSingular) {
  // a valve that never opens: its rate does not depend on its flow
  Scenario s;
  s.crane.cylinders[2].spool = SpoolSchedule{{{0.0, 0.0}}};
  CalibrationRequest req;
  req.targets = {{"u3_dot", 0.058}};
  const CalibrationResult cal = calibrate(s, req);
  EXPECT_FALSE(cal.converged);
  EXPECT_NE(cal.message.find("singular"), std::string::npos) << cal.message;
  EXPECT_LE(cal.simulations, 3);
}

TEST(Simulate, CalibrationRefusesTargetsThatAreNotOnePerCylinder) {
  CalibrationRequest req;
  for (const std::vector<RateTarget>& bad : std::vector<std::vector<RateTarget>>{
           {},
           {{"alpha_dot", 0.077}, {"u1_dot", 0.1}},
           {{"alpha_dot", 0.077}, {"beta_dot", 0.2}, {"u3_dot", 0.058}, {"u2_dot", 0.1}},
           {{"nu_dot", 0.1}}}) {
    req.targets = bad;
    EXPECT_THROW(calibrate(Scenario{}, req), InputError) << bad.size();
  }
}

// largest deviation of the four coordinates over a run, scaled by rtol * max |x|
double worst_scaled_change(const SimulationResult& a, const SimulationResult& b, double rtol) {
  double worst = 0;
  double (*get[4])(const Sample&) = {[](const Sample& m) { return m.alpha; },
                                     [](const Sample& m) { return m.beta; },
                                     [](const Sample& m) { return m.u3; },
                                     [](const Sample& m) { return m.nu; }};
  for (auto g : get) {
    const double tol = rtol * max_abs(a.samples, g);
    for (std::size_t k = 0; k < a.samples.size(); k += 100)
      worst = std::max(worst, std::abs(g(a.samples[k]) - g(b.samples[k])) / tol);
  }
  return worst;
}

TEST(Simulate, SmoothingBandAndFlowFloorChangeLessThanTheSolverTolerance) {
  // docs/MODEL.md §10, deviations 11-12: halving the band (or cutting the flow
  // floor 100-fold) moves every coordinate by less than the default rtol times its size; computed at
  // rtol 1e-10 so that integration error does not mask the effect
  const SimulationResult base = simulate(tight(Scenario{}));
  Scenario half = tight(Scenario{});
  half.crane.hydraulics.smoothing_pressure /= 2;
  Scenario low = tight(Scenario{});
  low.crane.hydraulics.flow_floor_fraction /= 100;
  const double rtol = Scenario{}.solver.rtol;
  EXPECT_LT(worst_scaled_change(base, simulate(half), rtol), 1.0);
  EXPECT_LT(worst_scaled_change(base, simulate(low), rtol), 1.0);
}

TEST(Simulate, StopsAtTheToggleOfCylinderTwo) {
  // the first section raised so that gravity turns the second one up towards the
  // toggle (from the paper's pose the section stalls below it, out of lever arm)
  Scenario s;
  s.initial.alpha = 1.0;
  s.initial.beta = 1.9;  // beta - alpha = 0.9, the toggle lies at 1.022
  const SimulationResult r = simulate(s);
  EXPECT_EQ(r.status.reason, StopReason::toggle) << r.status.message;
  EXPECT_LT(r.status.t, s.solver.t_end);
  const Sample& last = r.samples.back();
  EXPECT_EQ(last.t, r.status.t);
  EXPECT_NEAR(last.beta - last.alpha, find_toggle_gamma(s.crane.linkage, 0.0, 2.0), 1e-6);
}

TEST(Simulate, StopsWhereTheLinkageCannotClose) {
  Scenario s;
  s.crane.linkage.DF = s.crane.linkage.FG = 0.33;          // closes only while DG < 0.66 m
  s.crane.cylinders[1].direction = Direction::extend;  // gamma falls, DG grows
  const SimulationResult r = simulate(s);
  EXPECT_EQ(r.status.reason, StopReason::linkage_open) << r.status.message;
  const Sample& last = r.samples.back();
  EXPECT_NEAR(cylinder2_kinematics(s.crane.linkage, last.beta - last.alpha).closing_margin,
              kLinkageMarginStop, 1e-9);
}

TEST(Simulate, StopsWhenCylinderOneLosesItsLeverArm) {
  Scenario s;
  s.crane.cylinders[0].direction = Direction::retract;
  const SimulationResult r = simulate(s);
  EXPECT_EQ(r.status.reason, StopReason::lever_arm_lost) << r.status.message;
  const LinkageGeometry& g = s.crane.linkage;
  EXPECT_NEAR(r.samples.back().alpha, g.theta3 - g.theta2, 1e-6);  // angle A-O-B = 0
}

TEST(Simulate, AClosingValveHoldsItsLink) {
  Scenario s;
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}, {0.1, 1.0}, {1.0, 1.0}, {1.1, 0.0}};
  s.solver.t_end = 3.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const double a_closed = interpolate(r.samples, [](const Sample& m) { return m.alpha; }, 1.1);
  for (const Sample& m : r.samples) {
    if (m.t <= 1.1) continue;
    EXPECT_NEAR(m.alpha, a_closed, 1e-12) << m.t;
    EXPECT_LE(std::abs(m.alpha_dot), 1e-15);  // zero up to the Newton solver's rounding
    EXPECT_EQ(m.flow[0], 0.0);
    EXPECT_TRUE(std::isfinite(m.f[0]) && m.f[0] > 0);  // holds the boom up
  }
}

TEST(Simulate, OutputsAreFiniteAndOnTheGrid) {
  const Scenario s;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  ASSERT_EQ(r.samples.size(), 10001u);
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    EXPECT_NEAR(r.samples[k].t, double(k) * s.solver.output_dt, 1e-12);
    for (const Column& c : trajectory_columns())
      ASSERT_TRUE(c.tip_law_only ? std::isnan(c.get(r.samples[k])) : std::isfinite(c.get(r.samples[k]))) << c.name;
  }
}

TEST(Simulate, SamplesWithoutEnergiesKeepTheEnergyAccount) {
  // sample_energy = false: the same states and totals to the bit, NaN cumulative energies
  Scenario s;
  s.solver.t_end = 2.0;
  SimulationOptions light;
  light.sample_energy = false;
  const SimulationResult full = simulate(s), r = simulate(s, light);
  ASSERT_TRUE(full.status.ok() && r.status.ok());
  ASSERT_EQ(r.samples.size(), full.samples.size());
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    EXPECT_EQ(r.samples[k].nu, full.samples[k].nu);
    EXPECT_EQ(r.samples[k].p, full.samples[k].p);
    EXPECT_TRUE(std::isnan(r.samples[k].energy_supplied) && std::isnan(r.samples[k].energy_dissipated));
    EXPECT_TRUE(std::isfinite(full.samples[k].energy_supplied));
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.energy[i].input(), full.energy[i].input());
    EXPECT_EQ(r.energy[i].dissipated(), full.energy[i].dissipated());
  }
  EXPECT_EQ(r.mechanical_energy_change, full.mechanical_energy_change);
}

TEST(Simulate, StopFlagEndsTheRun) {
  const volatile bool stop = true;
  SimulationOptions o;
  o.stop_flag = &stop;
  const SimulationResult r = simulate(Scenario{}, o);
  EXPECT_EQ(r.status.reason, StopReason::interrupted);
}

}  // namespace
}  // namespace jibsim
