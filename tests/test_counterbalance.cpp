// test_counterbalance.cpp - the counterbalance valves on the compressible cylinders
// (docs/MODEL.md §19a): the poppet's opening (19a.1) and the series orifice (19a.2) by their
// own equations, a load held by a shut poppet with the spool open to lower (the rod
// drifts by the piston's leakage only, and without the valve the same run lowers the
// boom), a lowering at a fixed spool opening whose steady holding pressure satisfies the
// valve's equation with the opening the rod's flow asks, the opening column against the
// law on the sampled pressures, and the energy account closing with the poppets' loss.
// Every run is checked physical (no chamber below vacuum, no relief passing oil, rope
// taut). The Jacobian with the valves is in test_compressible_jacobian.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ode/evaluate.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

Scenario paper_compressible() {
  return io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_compressible.toml");
}

// the chamber pressures at t = 0 (they balance the holding forces, every valve shut)
Sample start_sample(const Scenario& s) {
  Scenario still = s;
  for (Cylinder& c : still.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  still.solver.t_end = 1e-3;
  const SimulationResult r = simulate(still);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  return r.samples.front();
}

// counterbalance valves on the luffing cylinders 1 and 2, each on the chamber that
// carries its load at the start
Scenario counterbalanced(Scenario s) {
  const Sample x0 = start_sample(s);
  for (int i = 0; i < 2; ++i) {
    Cylinder& c = s.crane.cylinders[i];
    c.counterbalance = true;
    c.cb_chamber = x0.pa[i] > x0.pb[i] ? HoldingChamber::a : HoldingChamber::b;
  }
  return s;
}

// the run is physical: it ends well, no model finding says otherwise (a chamber below
// vacuum, a slack rope, a pressure above its relief setting), no relief valve opens
void expect_physical(const Scenario& s, const SimulationResult& r, const std::string& what) {
  ASSERT_TRUE(r.status.ok()) << what << ": " << r.status.message;
  const Measures m = measure_run(s, r);
  for (const ModelWarning& w : model_findings(s, m)) EXPECT_FALSE(w.non_physical) << what << ": " << w.message;
  double least = std::numeric_limits<double>::infinity();
  for (const Sample& x : r.samples)
    for (int i = 0; i < 3; ++i) {
      least = std::min({least, x.pa[i], x.pb[i]});
      EXPECT_EQ(x.q_relief[i], 0.0) << what << ": cylinder " << i + 1 << "'s relief at t = " << x.t;
    }
  // above vacuum with a margin: 0.5 bar absolute
  EXPECT_GT(least, -kAtmosphericPressure + 5e4) << what;
}

// cylinder 1 lowering (its spool open against `direction`, extend) from t = 0.1 s on
void lower_cylinder_1(Scenario& s, double opening) {
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}, {0.1, -opening}};
}

// ---------------------------------------------------------------------------------------
// the component laws

TEST(CounterbalanceLaws, TheOpeningIsTheClampedStrokeRoundedAtItsEnds) {
  // (19a.1): x = d on [w/2, 1 - w/2], 0 below -w/2, 1 beyond 1 + w/2, and C1 between
  Cylinder c;
  c.cb_setting = 20e6, c.cb_pilot_ratio = 5.0, c.cb_opening_pressure = 4e6;
  Hydraulics h;
  const double w = h.laminar_pressure / c.cb_opening_pressure;
  auto stroke = [&](double ph, double pp) { return (ph + c.cb_pilot_ratio * pp - c.cb_setting) / c.cb_opening_pressure; };
  for (const double ph : {0.0, 5e6, 12e6, 19e6})
    for (double pp = 0.0; pp < 6e6; pp += 1.37e4) {
      double dh, dp;
      const double x = counterbalance_opening(c, h, ph, pp, &dh, &dp);
      const double d = stroke(ph, pp);
      if (d <= -0.5 * w) EXPECT_EQ(x, 0.0) << d;
      else if (d >= 1.0 + 0.5 * w) EXPECT_EQ(x, 1.0) << d;
      else if (d >= 0.5 * w && d <= 1.0 - 0.5 * w) EXPECT_NEAR(x, d, 1e-15) << d;
      else EXPECT_TRUE(x >= 0.0 && x <= 1.0) << d;
      // the partials against central differences (steps of 1 Pa, well inside the band w)
      constexpr double kStep = 1.0;
      const double fd_h = (counterbalance_opening(c, h, ph + kStep, pp) - counterbalance_opening(c, h, ph - kStep, pp)) / (2 * kStep);
      const double fd_p = (counterbalance_opening(c, h, ph, pp + kStep) - counterbalance_opening(c, h, ph, pp - kStep)) / (2 * kStep);
      EXPECT_NEAR(dh, fd_h, 1e-6 / c.cb_opening_pressure) << d;
      EXPECT_NEAR(dp, fd_p, 1e-6 * c.cb_pilot_ratio / c.cb_opening_pressure) << d;
      EXPECT_NEAR(dp, c.cb_pilot_ratio * dh, 1e-15);
    }
}

TEST(CounterbalanceLaws, TheSeriesOpeningAddsTheTwoDrops) {
  // (19a.2): one flow q through g1 and g2, q = g_i sqrt(dp_i) each, drops adding up to the
  // drop q = g sqrt(dp) of the pair
  for (const double g1 : {1e-3, 0.1, 0.5, 1.0})
    for (const double g2 : {2e-3, 0.3, 1.0, 4.0}) {
      double d1, d2;
      const double g = series_opening(g1, g2, &d1, &d2);
      const double q = 0.7;
      const double dp1 = (q / g1) * (q / g1), dp2 = (q / g2) * (q / g2);
      EXPECT_NEAR(q / std::sqrt(dp1 + dp2), g, 1e-14 * g);
      EXPECT_LT(g, std::min(g1, g2));
      constexpr double kStep = 1e-7;
      EXPECT_NEAR(d1, (series_opening(g1 + kStep, g2) - series_opening(g1 - kStep, g2)) / (2 * kStep), 1e-7);
      EXPECT_NEAR(d2, (series_opening(g1, g2 + kStep) - series_opening(g1, g2 - kStep)) / (2 * kStep), 1e-7);
    }
  // either one shut shuts the pair; the slope along the shut one is 1
  double d1, d2;
  EXPECT_EQ(series_opening(0.0, 0.4, &d1, &d2), 0.0);
  EXPECT_EQ(d1, 1.0);
  EXPECT_EQ(d2, 0.0);
  EXPECT_EQ(series_opening(0.4, 0.0, &d1, &d2), 0.0);
  EXPECT_EQ(d1, 0.0);
  EXPECT_EQ(d2, 1.0);
}

TEST(CounterbalanceLaws, ThePoppetsLossIsItsDropTimesItsFlow) {
  // a lowering cylinder 1 at a state outside the laminar band: the meter-out flow q
  // passes the poppet, q = cb_qmax x sqrt(dp_p / cb_nominal_drop), so the poppet's drop
  // is dp_p = cb_nominal_drop (q / (cb_qmax x))^2 and its loss dp_p q; the spool's edge
  // takes the rest of p_A - p_T
  Scenario s = paper_compressible();
  Cylinder& c = s.crane.cylinders[0];
  c.counterbalance = true;
  const Hydraulics& h = s.crane.hydraulics;
  const ChamberGeometry geo = chamber_geometry(c, 1.0);
  for (const double opening : {-0.2, -0.6, -1.0})
    for (const double pb : {3.5e6, 3.9e6, 4.3e6}) {
      const double pa = 12e6;
      const ChamberState st = chamber_state(c, h, geo, opening, 1.0, -0.01, pa, pb);
      const double x = counterbalance_opening(c, h, pa, pb);
      ASSERT_GT(x, 0.0);
      ASSERT_LT(x, 1.0);
      EXPECT_EQ(st.cb_opening, x);
      const double q = -st.qa;  // out of A, to tank
      ASSERT_GT(q, 0.0);
      const double dp_poppet = c.cb_nominal_drop * (q / (c.cb_qmax * x)) * (q / (c.cb_qmax * x));
      EXPECT_NEAR(st.power.counterbalance, dp_poppet * q, 1e-12 * (pa - h.tank_pressure) * q) << opening << " " << pb;
      EXPECT_NEAR(st.power.throttling + st.power.counterbalance, (pa - h.tank_pressure) * q + (h.pn - pb) * st.qb,
                  1e-9 * (pa - h.tank_pressure) * q);
    }
}

// ---------------------------------------------------------------------------------------
// runs of the paper's crane

TEST(Counterbalance, HoldsTheLoadWithTheSpoolOpenToLowerAndThePumpCutOff) {
  // cylinder 1's spool open to lower (0.3), the supply cut to 2.5 MPa, at which the
  // pilot cannot open the poppet: with the rod side at it, the cap side rises by
  // A_B / A_A of it, so p_A + psi p_B stays below p_crack while p_A0 + (psi + A_B / A_A)
  // p_n does
  Scenario s = counterbalanced(paper_compressible());
  lower_cylinder_1(s, 0.3);
  Cylinder& c = s.crane.cylinders[0];
  ASSERT_EQ(c.cb_chamber, HoldingChamber::a);  // the luffing cylinder carries on its cap side
  const std::array<ChamberGeometry, 3> geo = chamber_geometries(s);
  const double area_a = geo[0].area_a, ratio = geo[0].area_b / geo[0].area_a;
  const Sample x0 = start_sample(s);
  Hydraulics& h = s.crane.hydraulics;
  h.pn = 2.5e6;
  ASSERT_LT(x0.pa[0] + (c.cb_pilot_ratio + ratio) * h.pn, c.cb_setting - h.laminar_pressure);
  for (Cylinder& cyl : s.crane.cylinders) cyl.relief_pressure_a = cyl.relief_pressure_b = 25e6;
  c.leakage = 1e-13;  // 1e-6 m^3/s (0.06 L/min) across the piston at 10 MPa
  s.solver.t_end = 10.0;
  validate(s, "hold");
  const SimulationResult r = simulate(s);
  expect_physical(s, r, "held with the valve");

  // the poppet never opens; the rod moves only by the leakage q = c (p_A - p_B) and by
  // the oil's compression under the rise of p_A: |dU| <= (c max(p_A - p_B) T + V_A
  // max|p_A - p_A0| / K_min) / A_A, V_A the chamber's largest volume
  double most_drop = 0.0, most_rise = 0.0, least_k = std::numeric_limits<double>::infinity(), most_v = 0.0;
  for (const Sample& x : r.samples) {
    EXPECT_EQ(x.cb_opening[0], 0.0) << x.t;
    most_drop = std::max(most_drop, x.pa[0] - x.pb[0]);
    most_rise = std::max(most_rise, std::abs(x.pa[0] - x0.pa[0]));
    least_k = std::min(least_k, mixture_bulk_modulus(h, x.pa[0]));
    most_v = std::max(most_v, c.dead_volume_a + area_a * (x.u[0] - geo[0].u_retracted));
  }
  const double T = s.solver.t_end;
  const double leak_bound = c.leakage * most_drop * T / area_a;
  const double bound = leak_bound + most_v * most_rise / (least_k * area_a);
  const double drift = r.samples.back().u[0] - r.samples.front().u[0];
  std::printf("held: drift %.4g mm over %.0f s, bound %.4g mm (leakage %.4g mm); supply %.3g MPa\n", drift * 1e3, T,
              bound * 1e3, leak_bound * 1e3, h.pn * 1e-6);
  EXPECT_LT(drift, 0.0);  // it sinks, by the leakage
  EXPECT_LE(std::abs(drift), bound);

  // the same run without the valve lowers the boom: the cap side drains through the
  // spool's open edge
  Scenario plain = s;
  plain.crane.cylinders[0].counterbalance = plain.crane.cylinders[1].counterbalance = false;
  plain.solver.t_end = 2.0;  // by 2.7 s the boom has fallen to where cylinder 1 loses its lever arm
  const SimulationResult lowered = simulate(plain);
  expect_physical(plain, lowered, "lowered without the valve");
  const double fell = lowered.samples.back().u[0] - lowered.samples.front().u[0];
  std::printf("without the valve: %.4g mm in %.0f s\n", fell * 1e3, plain.solver.t_end);
  EXPECT_LT(fell, -10.0 * bound);
}

// a lowering of cylinder 1 at a fixed spool opening on a 6 MPa supply. The cap side
// leaves through an edge as large as the rod side's meter-in edge, at twice its flow (a
// 2:1 cylinder): the poppet meters only while the supply pushes less through the meter-in
// edge than the load drives out, g < e in (19a.2), which asks p_A > 4 (p_n - p_B); at the
// paper's 20 MPa the poppet opens fully and the spool's edge alone meters the lowering.
// With `tank_edge_drop` (24b) the edge to tank passes qmax at that drop and the poppet
// meters on the paper's supply: (p_A - p_T) / dp_T > 4 (p_n - p_B) / (p_n - p_T).
Scenario lowering(double opening, double t_end, double pn = 6e6, double tank_edge_drop = 0.0) {
  Scenario s = counterbalanced(paper_compressible());
  lower_cylinder_1(s, opening);
  s.crane.hydraulics.pn = pn;
  s.crane.cylinders[0].tank_edge_drop = tank_edge_drop;
  validate(s, "lowering");
  s.solver.t_end = t_end;
  return s;
}

constexpr double kLowering = 0.5;  // spool opening [-]
constexpr double kLoweringTime = 3.0;  // [s]

TEST(Counterbalance, LoweringHoldsTheValvesEquation) {
  // while the rod lowers, the cap side's oil leaves through the spool's edge and the
  // poppet in series (the trajectory's QA1 < 0; the cargo's sway keeps the load and so
  // p_A swinging, no state is steady), q = qmax g phi((p_A - p_T) / dp_n) with g of
  // (19a.2) from the edge's opening e and the poppet's g_p: so g_p = g e / sqrt(e^2 -
  // g^2) and x = g_p / (cb_qmax / qmax sqrt(dp_n / cb_nominal_drop)); then (19a.1) p_A +
  // psi p_B = p_crack + dp_open x, to 1e-3 of dp_open, at every sample past 1 s with the
  // poppet partly open. The flow is the rod's displacement less the oil's compression,
  // A_A |U1_dot| - V_A / K(p_A) dp_A/dt, to 2 % (dp_A/dt by central differences 1 ms
  // apart, coarse beside the oil column's own oscillation)
  // on a 6 MPa supply with the edges of one size, and on the paper's 20 MPa with an
  // edge to tank of 2 MPa at qmax (24b), at a smaller opening (at 0.3 the faster lowering
  // swings the cargo until the shut telescope's cap side falls to 0.35 bar absolute)
  struct Case {
    double pn, tank_edge_drop, opening;
  };
  for (const Case& k : {Case{6e6, 0.0, kLowering}, Case{20e6, 2e6, 0.2}}) {
  SCOPED_TRACE(k.pn);
  const double dpt_given = k.tank_edge_drop, kLowering = k.opening;
  const Scenario s = lowering(kLowering, kLoweringTime, k.pn, dpt_given);
  const SimulationResult r = simulate(s);
  expect_physical(s, r, "lowering");
  const Cylinder& c = s.crane.cylinders[0];
  const Hydraulics& h = s.crane.hydraulics;
  const ChamberGeometry geo = chamber_geometries(s)[0];
  // the edge to tank's nominal drop, (24b)
  const double dpn = dpt_given > 0.0 ? dpt_given : h.pn - h.tank_pressure;
  const double e = metered_opening(kLowering, c);
  const double scale = c.cb_qmax / c.qmax * std::sqrt(dpn / c.cb_nominal_drop);
  const double w = h.laminar_pressure / c.cb_opening_pressure;
  int partly = 0;
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
    const Sample& x = r.samples[k];
    if (x.t < 1.0 || !(x.cb_opening[0] > w && x.cb_opening[0] < 1.0 - w)) continue;
    ++partly;
    const Sample &before = r.samples[k - 1], &after = r.samples[k + 1];
    const double pa_dot = (after.pa[0] - before.pa[0]) / (after.t - before.t);
    const double va = c.dead_volume_a + geo.area_a * (x.u[0] - geo.u_retracted);
    const double q = -x.qa[0];
    ASSERT_GT(q, 0.0) << x.t;
    const double displaced = -geo.area_a * x.u_dot[0] - va / mixture_bulk_modulus(h, x.pa[0]) * pa_dot;
    EXPECT_NEAR(displaced, q, 0.02 * q) << x.t;
    const double g = q / (c.qmax * orifice_characteristic(x.pa[0] - h.tank_pressure, dpn, h.laminar_pressure));
    const double x_flow = g * e / std::sqrt(e * e - g * g) / scale;
    const double lhs = x.pa[0] + c.cb_pilot_ratio * x.pb[0];
    const double rhs = c.cb_setting + c.cb_opening_pressure * x_flow;
    worst = std::max(worst, std::abs(lhs - rhs) / c.cb_opening_pressure);
    EXPECT_NEAR(lhs, rhs, 1e-3 * c.cb_opening_pressure) << x.t << ": x " << x_flow << ", column " << x.cb_opening[0];
  }
  std::printf("samples with the poppet partly open %d, worst %.3g of dp_open\n", partly, worst);
  EXPECT_GT(partly, 1000);
  // it does lower
  EXPECT_LT(r.samples.back().u[0], r.samples.front().u[0] - 0.01);
  }
}

TEST(Counterbalance, TheOpeningColumnIsTheLawOnTheSampledPressures) {
  // cb_opening1 and cb_opening2 are written, after every other group, and equal (19a.1)
  // at the sampled chamber pressures; cylinder 3 has no valve and no column
  const Scenario s = lowering(kLowering, 1.5);
  const SimulationResult r = simulate(s);
  expect_physical(s, r, "lowering, 1.5 s");
  const std::vector<Column>& cols = trajectory_columns(s);
  ASSERT_GE(cols.size(), 2u);
  EXPECT_EQ(cols[cols.size() - 2].name, "cb_opening1");
  EXPECT_EQ(cols.back().name, "cb_opening2");
  EXPECT_EQ(std::string(cols.back().unit), "1");
  for (const Column& col : trajectory_columns(paper_compressible())) EXPECT_EQ(col.name.rfind("cb_", 0), std::string::npos);
  const Column& c1 = cols[cols.size() - 2];
  const Column& c2 = cols.back();
  double most = 0.0;
  for (const Sample& x : r.samples) {
    const Cylinder* cyl = s.crane.cylinders.data();
    const double pa1 = x.pa[0], pb1 = x.pb[0], pa2 = x.pa[1], pb2 = x.pb[1];
    const double x1 = cyl[0].cb_chamber == HoldingChamber::a ? counterbalance_opening(cyl[0], s.crane.hydraulics, pa1, pb1)
                                                           : counterbalance_opening(cyl[0], s.crane.hydraulics, pb1, pa1);
    const double x2 = cyl[1].cb_chamber == HoldingChamber::a ? counterbalance_opening(cyl[1], s.crane.hydraulics, pa2, pb2)
                                                           : counterbalance_opening(cyl[1], s.crane.hydraulics, pb2, pa2);
    EXPECT_NEAR(c1.get(x), x1, 1e-12) << x.t;
    EXPECT_NEAR(c2.get(x), x2, 1e-12) << x.t;
    EXPECT_TRUE(std::isnan(x.cb_opening[2]));
    most = std::max(most, x1);
  }
  EXPECT_GT(most, 0.0);  // the poppet did open
}

TEST(Counterbalance, TheEnergyAccountClosesWithThePoppetsLoss) {
  // the lowering with friction, leakage and a spool lag on every cylinder: supply - tank
  // = dissipated (with the poppets' loss) + stored in the oil + end-stop springs + work,
  // per cylinder to 1e-12 of the account, as TheAccountBalancesWithEveryLossActive
  Scenario s = lowering(kLowering, kLoweringTime);
  for (Cylinder& c : s.crane.cylinders) {
    c.viscous_friction = 1e4;
    c.coulomb_friction = 2e3;
    c.static_friction = 4e3;
    c.leakage = 1e-12;
    c.spool_time_constant = 0.03;
  }
  const SimulationResult r = simulate(s, {.record_samples = true});
  expect_physical(s, r, "lowering with every loss");
  double scale = 0.0;
  for (const EnergyFlows& f : r.energy) {
    double v[EnergyFlows::kTerms];
    f.to_array(v);
    for (double x : v) scale += std::abs(x);
  }
  EXPECT_GT(r.energy[0].counterbalance, 0.0);
  EXPECT_EQ(r.energy[2].counterbalance, 0.0);  // no valve on the telescope
  for (const EnergyFlows& f : r.energy) {
    const double residual = f.supply - f.tank - f.dissipated() - f.compression - f.stop_spring - f.work;
    EXPECT_LT(std::abs(residual), 1e-12 * scale) << residual;
  }
  std::printf("counterbalance loss %.4g J, throttling %.4g J of cylinder 1\n", r.energy[0].counterbalance,
              r.energy[0].throttling);
}

}  // namespace
}  // namespace jibsim
