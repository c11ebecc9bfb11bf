// test_load_sensing.cpp - the load-sensing supply of the compressible model
// (hydraulics.supply = "load_sensing", docs/MODEL.md Part V): each component law by its
// own equation, then runs against closed forms: load independence of a compensated
// section, the pump pressure at the highest load plus the margin, flow sharing in
// saturation with pre- and post-compensated sections, and the energy account.
//
// Every run also passes the physical-truth checks: chamber and pump pressures within
// their reliefs and above tank-side vacuum, the rope taut.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ode/evaluate.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/sim/simulator.hpp"
#include "load_sensing_runs.hpp"

namespace jibsim {
namespace {

using test::ls_crane;
using test::open_to;
using test::pump_flow_left;
using test::run_checked;
using test::window;

// ---------------------------------------------------------------------------------------
// the component laws, each by its own equation

TEST(LoadSensingLaws, PumpControllerIsTheClampedProportionalLaw) {
  // (33.1)-(33.2): Q_P = Q_max (p_LS + dp_LS - p_P) / dp_R inside the clamp's straight
  // part, 0 at and above the standby pressure (35.2), Q_max below the full-flow corner
  Hydraulics h;
  h.pump_max_flow = 1.2e-3, h.ls_margin = 2e6, h.pump_regulation_pressure = 1e5;
  const double pls = 7.3e6, dpr = h.pump_regulation_pressure, w = kPumpClampWidth;
  for (const double x : {w / 2, 0.2, 0.5, 0.77, 1.0 - w / 2}) {
    const PumpFlow q = pump_flow(h, pls + h.ls_margin - x * dpr, pls);
    EXPECT_NEAR(q.flow, h.pump_max_flow * x, 1e-15) << "x = " << x;
    EXPECT_NEAR(q.d_ls, h.pump_max_flow / dpr, 1e-20);
    EXPECT_NEAR(q.d_pump, -h.pump_max_flow / dpr, 1e-20);
  }
  EXPECT_EQ(pump_flow(h, standby_pressure(h, pls), pls).flow, 0.0);
  EXPECT_EQ(pump_flow(h, standby_pressure(h, pls) + 1e6, pls).flow, 0.0);
  EXPECT_EQ(pump_flow(h, pls + h.ls_margin - (1.0 + w / 2) * dpr, pls).flow, h.pump_max_flow);
  EXPECT_EQ(pump_flow(h, 0.0, pls).flow, h.pump_max_flow);
}

TEST(LoadSensingLaws, PumpCutOffTakesTheSmallerDisplacement) {
  // (33.5)-(33.6): with a load signal above p_c - dp_LS the cut-off's error
  // (p_c - p_P) / dp_R sets the displacement, Q_P = Q_max (p_c - p_P) / dp_R in the
  // straight part, independent of p_LS; below it the LS controller's (33.1) is
  // untouched, to the bit; across the rounding Q_P and its partials are continuous
  Hydraulics h;
  h.pump_max_flow = 1.2e-3, h.ls_margin = 2e6, h.pump_regulation_pressure = 1e5;
  h.pump_max_pressure = 26e6, h.pump_cutoff_pressure = 22e6;
  const double pc = h.pump_cutoff_pressure, dpr = h.pump_regulation_pressure, w = kPumpClampWidth;
  EXPECT_EQ(cutoff_pressure(h), pc);
  for (const double pls : {pc - h.ls_margin + w * dpr, pc, 24.5e6})
    for (const double x : {w / 2, 0.2, 0.5, 0.77, 1.0 - w / 2}) {
      const PumpFlow q = pump_flow(h, pc - x * dpr, pls);
      EXPECT_NEAR(q.flow, h.pump_max_flow * x, 1e-15) << "p_LS = " << pls << ", x = " << x;
      EXPECT_NEAR(q.d_pump, -h.pump_max_flow / dpr, 1e-20);
      EXPECT_NEAR(q.d_ls, 0.0, 1e-15 * h.pump_max_flow / dpr);
    }
  // the cut-off's standby: no flow at p_c + (w/2) dp_R (33.7), to the rounding of
  // x - (x - x_c), and none above it
  EXPECT_LT(pump_flow(h, pc + 0.5 * w * dpr, 24e6).flow, 1e-15 * h.pump_max_flow);
  EXPECT_EQ(pump_flow(h, pc + 0.5 * w * dpr + 1e3, 24e6).flow, 0.0);
  // below the blend, the LS law of (33.1)-(33.2) exactly
  Hydraulics plain = h;
  plain.pump_cutoff_pressure = 1e9;  // never reached
  for (const double pp : {10e6, 19.5e6, 19.95e6})
    for (const double pls : {9e6, pc - h.ls_margin - 0.5 * w * dpr}) {
      const PumpFlow a = pump_flow(h, pp, pls), b = pump_flow(plain, pp, pls);
      EXPECT_EQ(a.flow, b.flow) << pp << " " << pls;
      EXPECT_EQ(a.d_pump, b.d_pump);
      EXPECT_EQ(a.d_ls, b.d_ls);
    }
  // the partials against central differences across the rounding of the smaller
  // (x - x_c within +-w/2) and of the clamp
  for (const double pls : {pc - h.ls_margin - 0.3 * w * dpr, pc - h.ls_margin + 0.2 * w * dpr})
    for (const double pp : {pc - 0.7 * dpr, pc - 0.03 * dpr, pc + 0.02 * dpr}) {
      const PumpFlow q = pump_flow(h, pp, pls);
      const double d = 1.0;
      const double fd_p = (pump_flow(h, pp + d, pls).flow - pump_flow(h, pp - d, pls).flow) / (2 * d);
      const double fd_l = (pump_flow(h, pp, pls + d).flow - pump_flow(h, pp, pls - d).flow) / (2 * d);
      EXPECT_NEAR(q.d_pump, fd_p, 1e-6 * h.pump_max_flow / dpr) << pp << " " << pls;
      EXPECT_NEAR(q.d_ls, fd_l, 1e-6 * h.pump_max_flow / dpr) << pp << " " << pls;
    }
  // the default setting: kCutoffBelowRelief below the main relief
  h.pump_cutoff_pressure = 0.0;
  EXPECT_EQ(cutoff_pressure(h), h.pump_max_pressure - kCutoffBelowRelief);
}

TEST(LoadSensingLaws, PreCompensatorHoldsItsMarginAcrossTheSpool) {
  // (32.3)-(32.4): with room, the spool's drop is dp_C and the fully open edge passes
  // qmax whatever the chamber's pressure; without room the compensator is wide open and
  // the edge passes qmax sqrt((p_P - p) / dp_C)
  Hydraulics h;
  h.compensation = Compensation::pre;
  Cylinder c;
  c.qmax = 3e-4, c.compensator_margin = 1.2e6;
  const double b = h.laminar_pressure, pp = 15e6;
  for (const double p : {1e6, 6e6, 12e6, pp - c.compensator_margin - 0.5 * b}) {
    const SupplyEdge e = supply_edge(c, h, {pp, 0.0}, p);
    EXPECT_NEAR(e.flow, c.qmax, 1e-15 * c.qmax) << "p = " << p;
    EXPECT_NEAR(e.compensator_drop, pp - p - c.compensator_margin, 1e-9) << "p = " << p;
    EXPECT_EQ(e.d_chamber, 0.0);  // load independent
  }
  for (const double p : {pp - c.compensator_margin + 0.5 * b, pp - 0.5e6}) {
    const SupplyEdge e = supply_edge(c, h, {pp, 0.0}, p);
    EXPECT_NEAR(e.flow, c.qmax * std::sqrt((pp - p) / c.compensator_margin), 1e-12 * c.qmax) << "p = " << p;
    EXPECT_EQ(e.compensator_drop, 0.0);
  }
}

TEST(LoadSensingLaws, PostCompensatorGivesEverySpoolTheSameDrop) {
  // (32.5)-(32.6): the spool's outlet held at p_LS, its drop p_P - p_LS for every
  // section, the fully open edge passing qmax sqrt((p_P - p_LS) / dp_LS); the
  // compensator takes p_LS - p
  Hydraulics h;
  h.compensation = Compensation::post;
  h.ls_margin = 2e6;
  Cylinder c;
  c.qmax = 3e-4;
  const double pls = 11e6;
  for (const double pp : {pls + 2e6, pls + 1.3e6, pls + 0.4e6})
    for (const double p : {2e6, 9e6, pls}) {
      const SupplyEdge e = supply_edge(c, h, {pp, pls}, p);
      EXPECT_NEAR(e.flow, c.qmax * std::sqrt((pp - pls) / h.ls_margin), 1e-12 * c.qmax);
      EXPECT_NEAR(e.compensator_drop, pls - p, 1e-9);
    }
}

TEST(LoadSensingLaws, MainReliefAndLoadSignal) {
  // (34.1): shut below its setting, then the ramp to pump_max_flow at relief_override above
  Hydraulics h;
  const double g = h.pump_max_flow / h.relief_override, b = h.laminar_pressure;
  EXPECT_EQ(main_relief_flow(h, h.pump_max_pressure), 0.0);
  EXPECT_NEAR(main_relief_flow(h, h.pump_max_pressure + 3e5), g * (3e5 - 0.5 * b), 1e-18);
  // (32.1): the working chamber of the open P edge, tank with the spool in its overlap,
  // blended from tank below kLoadPortOpening
  Cylinder c;
  c.direction = Direction::extend;
  c.deadband = 0.1;
  const double pa = 9e6, pb = 3e6, pt = h.tank_pressure;
  EXPECT_EQ(load_signal(c, h, 0.05, pa, pb).pressure, pt);
  EXPECT_EQ(load_signal(c, h, 0.5, pa, pb).pressure, pa);
  EXPECT_EQ(load_signal(c, h, -0.5, pa, pb).pressure, pb);
  const double m = 0.5 * kLoadPortOpening;  // metered opening
  EXPECT_NEAR(load_signal(c, h, 0.1 + m * 0.9, pa, pb).pressure, pt + 0.5 * (pa - pt), 1e-6);
}

TEST(LoadSensingKeys, AreWrittenOnlyOnTheLoadSensingSupplyAndReadBack) {
  // a load-sensing scenario's file holds its keys and reads back to the same values; the
  // constant-pressure supply's writes none of them (its files stay as they were)
  Scenario s = ls_crane(Compensation::post);
  s.crane.hydraulics.pump_max_flow = 7.5e-4;
  s.crane.hydraulics.ls_margin = 2.5e6;
  s.crane.cylinders[1].compensator_margin = 8e5;
  const Scenario back = io::parse_scenario(io::to_toml(s), "ls.toml");
  EXPECT_EQ(back.crane.hydraulics.supply, Supply::load_sensing);
  EXPECT_EQ(back.crane.hydraulics.compensation, Compensation::post);
  EXPECT_EQ(back.crane.hydraulics.pump_max_flow, 7.5e-4);
  EXPECT_EQ(back.crane.hydraulics.ls_margin, 2.5e6);
  EXPECT_EQ(back.crane.cylinders[1].compensator_margin, 8e5);
  EXPECT_TRUE(io::to_json(s)["hydraulics"].contains("pump_max_flow"));
  Scenario cp;
  cp.crane.hydraulics.model = HydraulicsModel::compressible;
  const nlohmann::json j = io::to_json(cp);
  for (const char* k : {"supply", "pump_max_flow", "pump_max_pressure", "ls_margin", "compensation", "pump_volume",
                        "pump_regulation_pressure"})
    EXPECT_FALSE(j["hydraulics"].contains(k)) << k;
  EXPECT_FALSE(j["cylinder1"].contains("compensator_margin"));
}

// ---------------------------------------------------------------------------------------
// runs against closed forms

// the telescope (cylinder 3) extending with the second section raised above the
// horizontal, the other two closed, over 28 s: the weight of the cargo and the telescope
// along the second section is a load against the cap side that stays as it is while the
// telescope moves
Scenario extend_telescope(Supply supply, double m4, double opening) {
  Scenario s = ls_crane(Compensation::pre, m4);
  s.crane.hydraulics.supply = supply;
  s.initial.alpha = 0.3;
  s.initial.beta = 0.5;
  open_to(s.crane.cylinders[2], opening);
  s.solver.t_end = 28.0;
  return s;
}

TEST(LoadSensingRuns, CompensatedSectionSpeedIsItsFlowOverTheAreaForAnyLoad) {
  // one pre-compensated section within the pump's flow: it takes qmax m whatever its
  // load, so its rod moves at qmax m / A_A for every cargo; the constant-pressure
  // supply's rod speed falls as the load grows. The chambers settle with a time
  // constant of about 1.5 s (the meter-out edge's slope against the rod side's oil
  // spring), so the mean speed is taken over [20, 28] s, (U(28) - U(20)) / 8, with the
  // oil the cap side stores meanwhile, V_A / K(p_A) (p_A(28) - p_A(20)), added back (the
  // chamber's pressure still follows the cargo's sway: uncorrected the speed is within
  // 5e-4)
  const Scenario base = ls_crane(Compensation::pre);
  const Cylinder& c = base.crane.cylinders[2];
  constexpr double kOpening = 0.5;
  const double expected = c.qmax * kOpening / c.area;
  std::vector<double> constant;
  for (const double m4 : {200.0, 500.0, 900.0}) {
    const SimulationResult r = run_checked(extend_telescope(Supply::load_sensing, m4, kOpening));
    const std::vector<Sample> w = window(r, 20.0, 28.0);
    ASSERT_GE(w.size(), 2u);
    const Sample &a = w.front(), &b = w.back();
    const double dt = b.t - a.t, speed = (b.u[2] - a.u[2]) / dt;
    const ChamberGeometry g = chamber_geometries(r.samples.empty() ? base : extend_telescope(Supply::load_sensing, m4, kOpening))[2];
    const double va = c.dead_volume_a + g.area_a * (0.5 * (a.u[2] + b.u[2]) - g.u_retracted);
    const double k = mixture_bulk_modulus(base.crane.hydraulics, 0.5 * (a.pa[2] + b.pa[2]));
    const double stored = va / k * (b.pa[2] - a.pa[2]) / dt / g.area_a;
    EXPECT_NEAR((speed + stored) / expected, 1.0, 1e-4) << "m4 = " << m4;
    EXPECT_NEAR(speed / expected, 1.0, 5e-4) << "m4 = " << m4;
    for (const Sample& m : w) ASSERT_NEAR(m.flow_granted[2] / (c.qmax * kOpening), 1.0, 1e-6) << m.t;
    const SimulationResult rc = run_checked(extend_telescope(Supply::constant_pressure, m4, kOpening));
    const std::vector<Sample> wc = window(rc, 20.0, 28.0);
    constant.push_back((wc.back().u[2] - wc.front().u[2]) / (wc.back().t - wc.front().t));
    std::printf("m4 = %g kg: speed %.8g m/s on the LS supply (qmax m / A = %.8g), %.8g on the constant pressure\n",
                m4, speed, expected, constant.back());
  }
  // under the constant pressure the heavier cargo extends slower, by far more than 1e-4
  EXPECT_GT(std::abs(constant[0]), std::abs(constant[1]) * (1 + 1e-2));
  EXPECT_GT(std::abs(constant[1]), std::abs(constant[2]) * (1 + 1e-2));
}

TEST(LoadSensingRuns, PumpPressureIsTheHighestLoadPressurePlusTheMargin) {
  // in steady motion the pump delivers what the section draws, Q_P = q, so (33.1)
  // gives p_P = p_LS + dp_LS - dp_R q / Q_max; p_LS is the working chamber's pressure,
  // (the cap side), which the statics give as (F + p_B A_B) / A_A with F the force that
  // holds the pose
  const Scenario s = extend_telescope(Supply::load_sensing, 500.0, 0.5);
  const SimulationResult r = run_checked(s);
  const Hydraulics& h = s.crane.hydraulics;
  const std::array<ChamberGeometry, 3> geo = chamber_geometries(s);
  for (const Sample& m : window(r, 20.0, 28.0)) {
    const double pls = m.pa[2];
    EXPECT_NEAR(m.pump_pressure, pls + h.ls_margin - h.pump_regulation_pressure * m.pump_flow / h.pump_max_flow,
                1e-3 * h.ls_margin)
        << m.t;
  }
  // the statics at the window's middle: the holding force of the pose with the cargo
  // hanging still, and the rod side's pressure of the sample
  const std::vector<Sample> w = window(r, 20.0, 28.0);
  double mean_pa = 0.0, mean_pb = 0.0, mean_pump = 0.0, mean_q = 0.0;
  for (const Sample& m : w) {
    mean_pa += m.pa[2] / w.size(), mean_pb += m.pb[2] / w.size();
    mean_pump += m.pump_flow / w.size(), mean_q += m.flow_granted[2] / w.size();
  }
  // the pump delivers what the section draws, up to the oil the line's pressure
  // swings store (the cargo's sway moves p_LS)
  EXPECT_NEAR(mean_pump / mean_q, 1.0, 1e-3);
  const Sample& mid = w[w.size() / 2];
  const double y[kStateSize] = {mid.alpha, mid.beta, mid.u3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  Evaluation e;
  evaluate(s, ValveStates{0, 0, 0}, mid.t, y, e);
  const double p_static = (e.force[2] + mean_pb * geo[2].area_b) / geo[2].area_a;
  EXPECT_NEAR(mean_pa / p_static, 1.0, 1e-3);
}

TEST(LoadSensingRuns, StalledSectionHoldsThePumpAtItsCutOff) {
  // the telescope at full opening driven into its end stop 2 cm out: the working
  // chamber rises towards p_P, the load signal past p_c - dp_LS, and the cut-off (33.5)
  // destrokes the pump. Stalled, the section draws nothing (no leakage, its relief at
  // 25 MPa above p_c), so Q_P -> 0 and p_P settles at the cut-off's standby
  // p_c + (w/2) dp_R (33.7); with Q_P > 0 still, at p_c - dp_R c^-1(Q_P / Q_max) (33.6);
  // once Q_P is 0 the sealed line keeps what the approach left (a few hundred Pa above).
  // That lies below p_max - b/2, where (34.1) passes nothing: the relief is shut and
  // the pump's power p_P Q_P falls to the compressed oil's
  Scenario s = extend_telescope(Supply::load_sensing, 500.0, 1.0);
  Cylinder& c = s.crane.cylinders[2];
  const ChamberGeometry g0 = chamber_geometries(s)[2];
  c.retracted_length = g0.u_retracted;
  c.stroke = g0.u_retracted + 0.02;  // the rod starts g0.u_retracted out
  s.solver.t_end = 10.0;
  const SimulationResult r = run_checked(s);
  const Hydraulics& h = s.crane.hydraulics;
  const double pc = cutoff_pressure(h), dpr = h.pump_regulation_pressure, w = kPumpClampWidth;
  ASSERT_EQ(pc, 23e6);
  // c^-1 on [0, 1]: the lower rounding (y + w/2)^2 / (2w) below w/2, then y = c
  auto clamp_inverse = [w](double q) { return q < 0.5 * w ? std::sqrt(2.0 * w * q) - 0.5 * w : q; };
  const std::vector<Sample> stalled = window(r, 6.0, 10.0);
  ASSERT_GE(stalled.size(), 2u);
  double peak = 0.0;
  for (const Sample& m : r.samples) peak = std::max(peak, m.pump_pressure);
  for (const Sample& m : stalled) {
    ASSERT_GT(m.u[2], g0.u_retracted + c.stroke) << "not at its end stop, t = " << m.t;
    ASSERT_GT(m.pa[2] + h.ls_margin, pc) << "the load signal below the cut-off's reach, t = " << m.t;
    const double law = pc - dpr * clamp_inverse(m.pump_flow / h.pump_max_flow);
    EXPECT_NEAR(m.pump_pressure / law, 1.0, 1e-3) << m.t;
    EXPECT_NEAR(m.pump_pressure / (pc + 0.5 * w * dpr), 1.0, 1e-3) << m.t;
    // the pump's power at stall: a thousandth of p_c Q_max (without the cut-off the
    // pump delivers Q_max over the relief at p_max and more)
    EXPECT_LT(m.pump_pressure * m.pump_flow, 1e-3 * pc * h.pump_max_flow) << m.t;
  }
  // (34.1) at the run's highest p_P bounds the relief's flow; p_P never reaches
  // p_max - b/2, so the bound and the relief's energy are 0
  const double bound = main_relief_flow(h, peak);
  EXPECT_LT(peak, h.pump_max_pressure - 0.5 * h.laminar_pressure);
  EXPECT_EQ(bound, 0.0);
  EXPECT_LE(r.pump_energy.relief, (peak - h.tank_pressure) * bound * s.solver.t_end);
  // the energy account balances through the cut-off as everywhere (§36)
  EnergyFlows sum = total(r.energy);
  sum += r.pump_energy;
  const double residual = sum.input() - sum.dissipated() - sum.compression - sum.stop_spring - sum.work;
  EXPECT_NEAR(residual, 0.0, 1e-9 * sum.supply);
  std::printf("stalled: p_P %.9g Pa (p_c + w/2 dp_R = %.9g), Q_P %.3g m^3/s, peak p_P %.9g Pa, relief %.3g J\n",
              stalled.back().pump_pressure, pc + 0.5 * w * dpr, stalled.back().pump_flow, peak, r.pump_energy.relief);
}

// three sections open together asking 1.5 times the pump's flow; returns the run and
// the demands
struct Saturated {
  Scenario s;
  SimulationResult r;
  std::array<double, 3> demand;
};
Saturated saturate(Compensation comp) {
  Saturated out{ls_crane(comp, 500.0), {}, {}};
  Scenario& s = out.s;
  constexpr double kOpening[3] = {0.4, -0.4, 0.6};
  double total = 0.0;
  for (int i = 0; i < 3; ++i) {
    open_to(s.crane.cylinders[i], kOpening[i]);
    out.demand[i] = s.crane.cylinders[i].qmax * std::abs(kOpening[i]);
    total += out.demand[i];
  }
  s.crane.hydraulics.pump_max_flow = total / 1.5;
  s.solver.t_end = 4.0;
  out.r = run_checked(s);
  return out;
}

TEST(LoadSensingRuns, PostCompensatedSectionsShareASaturatedPumpInProportion) {
  // (32.6): every spool sees p_P - p_LS, so each section gets its demand times the same
  // factor, and the pump's full flow Q_max = sum / 1.5 makes it 1 / 1.5
  // in the mean over [2, 4] s, with the oil the pump line stores as p_P follows the
  // loads, sum q = Q_max - V_P / K(p_P) dp_P/dt (35.1); at every instant the factor is
  // the same for the three
  const Saturated x = saturate(Compensation::post);
  const std::vector<Sample> w = window(x.r, 2.0, 4.0);
  for (const Sample& m : w) {
    EXPECT_EQ(m.pump_flow, x.s.crane.hydraulics.pump_max_flow) << m.t;
    const double f0 = m.flow_granted[0] / x.demand[0];
    for (int i = 1; i < 3; ++i) EXPECT_NEAR(m.flow_granted[i] / x.demand[i], f0, 1e-12) << "section " << i + 1 << " t " << m.t;
  }
  const double available = pump_flow_left(x.s, w);
  for (int i = 0; i < 3; ++i) {
    double mean = 0.0;
    for (const Sample& m : w) mean += m.flow_granted[i] / w.size();
    EXPECT_NEAR(mean / (x.demand[i] * available / (x.demand[0] + x.demand[1] + x.demand[2])), 1.0, 1e-3) << "section " << i + 1;
    EXPECT_NEAR(mean / (x.demand[i] / 1.5), 1.0, 5e-3) << "section " << i + 1;
  }
}

TEST(LoadSensingRuns, PreCompensatedSectionsStarveTheHeaviestLoadFirst) {
  // (32.3): the pump pressure falls until it feeds the lighter-loaded sections' margins
  // only; they keep their full demand, the most heavily loaded section gets the rest
  const Saturated x = saturate(Compensation::pre);
  const std::vector<Sample> w = window(x.r, 2.0, 4.0);
  int heaviest = -1;
  for (const Sample& m : w) {
    std::array<double, 3> load{};
    for (int i = 0; i < 3; ++i) load[i] = m.opening[i] * sign_of(x.s.crane.cylinders[i].direction) > 0 ? m.pa[i] : m.pb[i];
    const int h = int(std::max_element(load.begin(), load.end()) - load.begin());
    if (heaviest < 0) heaviest = h;
    ASSERT_EQ(h, heaviest) << m.t;
    for (int i = 0; i < 3; ++i)
      if (i != heaviest) EXPECT_NEAR(m.flow_granted[i] / x.demand[i], 1.0, 1e-6) << "section " << i + 1 << " t " << m.t;
  }
  // the heaviest the rest, in the mean over the window (the pump line's storage as in
  // the post-compensated case)
  double others = 0.0, mean = 0.0;
  for (int i = 0; i < 3; ++i)
    if (i != heaviest) others += x.demand[i];
  for (const Sample& m : w) mean += m.flow_granted[heaviest] / w.size();
  EXPECT_NEAR(mean / (pump_flow_left(x.s, w) - others), 1.0, 1e-3) << "heaviest " << heaviest + 1;
}

TEST(LoadSensingRuns, EnergySuppliedIsWorkPlusTheLossesByComponent) {
  // §36: the pump's energy (the sections' supply plus the pump line's) equals the work,
  // every loss (spools, compensators, main and cylinder reliefs, friction, leakage, end
  // stops) and the energy stored in the oil, to the account's rounding; the
  // compensators take a share in a pre-compensated move of sections with unequal loads
  for (const Compensation comp : {Compensation::pre, Compensation::post}) {
    const Saturated x = saturate(comp);
    EnergyFlows sum = total(x.r.energy);
    sum += x.r.pump_energy;
    const double residual = sum.input() - sum.dissipated() - sum.compression - sum.stop_spring - sum.work;
    EXPECT_NEAR(residual, 0.0, 1e-9 * sum.supply) << to_string(comp);
    EXPECT_GT(sum.work, 0.0);
    EXPECT_GT(sum.compensation, 0.0) << to_string(comp);
    EXPECT_GT(sum.throttling, 0.0);
    // the sample's cumulative account is the run's
    EXPECT_NEAR(x.r.samples.back().energy_supplied, sum.input(), 1e-9 * sum.supply);
  }
}

TEST(LoadSensingRuns, SummaryCountsThePumpLineAndTheCompensators) {
  // the summary's energy account and the measures hold the pump line's block (§36) and
  // the compensators' term on the load-sensing supply, and keep their constant-pressure
  // form without it
  const Saturated x = saturate(Compensation::pre);
  const nlohmann::json j = io::summary_json(x.s, x.r)["energy"];
  ASSERT_TRUE(j.contains("pump_line"));
  EnergyFlows sum = total(x.r.energy);
  sum += x.r.pump_energy;
  EXPECT_DOUBLE_EQ(j["hydraulic_input_J"].get<double>(), sum.input());
  EXPECT_DOUBLE_EQ(j["dissipated_J"].get<double>(), sum.dissipated());
  EXPECT_DOUBLE_EQ(j["pump_line"]["relief_J"].get<double>(), x.r.pump_energy.relief);
  EXPECT_GT(j["cylinders"][0]["compensation_J"].get<double>() + j["cylinders"][1]["compensation_J"].get<double>() +
                j["cylinders"][2]["compensation_J"].get<double>(),
            0.0);
  EXPECT_NEAR(j["hydraulic_balance_residual_J"].get<double>(), 0.0, 1e-9 * sum.supply);
  const Measures m = measure_run(x.s, x.r);
  EXPECT_DOUBLE_EQ(m.value("hydraulic_energy"), sum.input());

  Scenario cp = x.s;
  cp.crane.hydraulics.supply = Supply::constant_pressure;
  cp.solver.t_end = 0.5;
  const nlohmann::json jc = io::summary_json(cp, simulate(cp))["energy"];
  EXPECT_FALSE(jc.contains("pump_line"));
  EXPECT_FALSE(jc["cylinders"][0].contains("compensation_J"));
}

// ---------------------------------------------------------------------------------------
// the load-sensing supply's trajectory columns (docs/OUTPUTS.md), read back from the
// CSV text by their `name[unit]` headers, each against a relation of its own

using Csv = std::map<std::string, std::vector<double>>;

Csv csv_of(const Scenario& s, const std::vector<Sample>& samples) {
  std::istringstream in(io::trajectory_csv(samples, trajectory_columns(s), 1));
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> headers;
  for (std::istringstream h(line); std::getline(h, cell, ',');) headers.push_back(cell);
  Csv csv;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    for (const std::string& h : headers) {
      if (!std::getline(r, cell, ',')) cell.clear();
      csv[h].push_back(cell.empty() ? std::nan("") : std::stod(cell));
    }
  }
  return csv;
}

constexpr const char* kLoadSensingHeaders[] = {
    "pump_pressure[Pa]",     "pump_flow[m^3/s]",      "flow_demand1[m^3/s]",  "flow_demand2[m^3/s]",
    "flow_demand3[m^3/s]",   "flow_granted1[m^3/s]",  "flow_granted2[m^3/s]", "flow_granted3[m^3/s]",
    "compensator_drop1[Pa]", "compensator_drop2[Pa]", "compensator_drop3[Pa]"};

TEST(LoadSensingColumns, FollowThePlanarOnesOnTheLoadSensingSupplyOnly) {
  Scenario ls = ls_crane(Compensation::pre);
  Scenario cp = ls;
  cp.crane.hydraulics.supply = Supply::constant_pressure;
  const std::vector<Column>& planar = trajectory_columns();
  const std::vector<Column>& cols = trajectory_columns(ls);
  EXPECT_EQ(trajectory_columns(cp).size(), planar.size());
  ASSERT_EQ(cols.size(), planar.size() + std::size(kLoadSensingHeaders));
  for (std::size_t k = 0; k < std::size(kLoadSensingHeaders); ++k) {
    const Column& c = cols[planar.size() + k];
    EXPECT_EQ(unit_header(c.name, c.unit), kLoadSensingHeaders[k]);
    EXPECT_EQ(c.group, ColumnGroup::load_sensing);
    ASSERT_NE(find_column(c.name), nullptr) << c.name;
  }
}

TEST(LoadSensingColumns, EachColumnAgainstARelationOfItsOwn) {
  // the telescope extending at half opening, the other spools shut, 1 ms rows over
  // [20, 28] s where the chambers have settled:
  //   flow_demand3 = qmax |m| (32.7), the others 0;
  //   compensator_drop3 = p_P - p_A3 - dp_C, the pre-compensator throttling (32.3)-(32.4);
  //   pump_pressure = p_A3 + dp_LS - dp_R pump_flow / Q_max, the droop of (33.3);
  //   flow_granted3 = A_A u3_dot + V_A / K(p_A) dp_A/dt, the cap side's volume balance
  //   (window means: the rod's travel and the oil stored);
  //   pump_flow = sum of flow_granted + V_P / K(p_P) dp_P/dt (35.1) (the relief shut), as
  //   a volume over the window
  const Scenario s = extend_telescope(Supply::load_sensing, 500.0, 0.5);
  const SimulationResult r = run_checked(s);
  const Csv csv = csv_of(s, r.samples);
  for (const char* h : kLoadSensingHeaders) ASSERT_TRUE(csv.count(h)) << h;
  const Hydraulics& h = s.crane.hydraulics;
  const Cylinder& c = s.crane.cylinders[2];
  const ChamberGeometry g = chamber_geometries(s)[2];
  const std::vector<double>& t = csv.at("time[s]");
  const std::vector<double>&pp = csv.at("pump_pressure[Pa]"), &qp = csv.at("pump_flow[m^3/s]");
  const std::vector<double>&pa = csv.at("pA3[Pa]"), &u3 = csv.at("u3[m]");
  std::size_t k0 = 0, k1 = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] <= 20.0) k0 = k;
    if (t[k] <= 28.0) k1 = k;
  }
  for (std::size_t k = k0; k <= k1; ++k) {
    EXPECT_NEAR(csv.at("flow_demand3[m^3/s]")[k], c.qmax * 0.5, 1e-9 * c.qmax) << t[k];
    EXPECT_EQ(csv.at("flow_demand1[m^3/s]")[k], 0.0);
    EXPECT_EQ(csv.at("flow_granted2[m^3/s]")[k], 0.0);
    EXPECT_NEAR(csv.at("compensator_drop3[Pa]")[k], pp[k] - pa[k] - c.compensator_margin, 1e-8 * pp[k]) << t[k];
    EXPECT_NEAR(pp[k], pa[k] + h.ls_margin - h.pump_regulation_pressure * qp[k] / h.pump_max_flow, 1e-3 * h.ls_margin)
        << t[k];
  }
  const double dt = t[k1] - t[k0];
  double granted = 0.0, pumped = 0.0;
  for (std::size_t k = k0 + 1; k <= k1; ++k) {
    granted += 0.5 * (csv.at("flow_granted3[m^3/s]")[k - 1] + csv.at("flow_granted3[m^3/s]")[k]) * (t[k] - t[k - 1]);
    pumped += 0.5 * (qp[k - 1] + qp[k]) * (t[k] - t[k - 1]);
  }
  const double va = c.dead_volume_a + g.area_a * (0.5 * (u3[k0] + u3[k1]) - g.u_retracted);
  const double stored_a = va / mixture_bulk_modulus(h, 0.5 * (pa[k0] + pa[k1])) * (pa[k1] - pa[k0]);
  EXPECT_NEAR(granted / (g.area_a * (u3[k1] - u3[k0]) + stored_a), 1.0, 1e-4);
  const double stored_p = h.pump_volume / mixture_bulk_modulus(h, 0.5 * (pp[k0] + pp[k1])) * (pp[k1] - pp[k0]);
  EXPECT_NEAR((pumped - stored_p) / granted, 1.0, 1e-4) << "over " << dt << " s";
}

// ---------------------------------------------------------------------------------------
// the load-sensing supply's measures (docs/MEASURES.md), each against its trajectory
// columns computed here

// the integral of f over the samples by the trapezoidal rule
template <class F>
double trapezoid(const std::vector<Sample>& v, F&& f) {
  double sum = 0.0;
  for (std::size_t k = 1; k < v.size(); ++k) sum += 0.5 * (f(v[k - 1]) + f(v[k])) * (v[k].t - v[k - 1].t);
  return sum;
}

TEST(LoadSensingMeasures, AgreeWithTheirColumns) {
  // the saturated three-section move (1 ms samples): the largest p_P of the samples, the
  // time they spend at Q_P >= 0.95 Q_max (each crossing within one sample spacing), the
  // pump's energy as the trapezoidal integral of p_P Q_P, and the cylinders' work over it
  for (const Compensation comp : {Compensation::pre, Compensation::post}) {
    const Saturated x = saturate(comp);
    const Measures m = measure_run(x.s, x.r);
    const std::vector<Sample>& v = x.r.samples;
    const Hydraulics& h = x.s.crane.hydraulics;
    const Sample& top = *std::max_element(v.begin(), v.end(), [](const Sample& a, const Sample& b) {
      return a.pump_pressure < b.pump_pressure;
    });
    // the measure's continuous-time extreme lies at or above the samples', within the
    // curvature over a sample spacing
    EXPECT_GE(m.value("largest_pump_pressure"), top.pump_pressure);
    EXPECT_NEAR(m.value("largest_pump_pressure") / top.pump_pressure, 1.0, 1e-4) << to_string(comp);
    EXPECT_NEAR(m.value("t_largest_pump_pressure"), top.t, x.s.solver.output_dt);
    const double threshold = (1.0 - 0.5 * kPumpClampWidth) * h.pump_max_flow;
    double saturated = 0.0;
    int crossings = 0;
    for (std::size_t k = 1; k < v.size(); ++k) {
      const bool a = v[k - 1].pump_flow >= threshold, b = v[k].pump_flow >= threshold;
      if (a && b) saturated += v[k].t - v[k - 1].t;
      crossings += a != b;
    }
    ASSERT_GT(saturated, 1.0) << to_string(comp);
    EXPECT_NEAR(m.value("pump_saturated_time"), saturated, (crossings + 1) * x.s.solver.output_dt) << to_string(comp);
    const double pump = trapezoid(v, [](const Sample& s) { return s.pump_pressure * s.pump_flow; });
    EXPECT_NEAR(m.value("pump_energy") / pump, 1.0, 1e-3) << to_string(comp);
    EnergyFlows sum = total(x.r.energy);
    sum += x.r.pump_energy;
    EXPECT_NEAR(m.value("hydraulic_efficiency"), sum.work / pump, 1e-3 * sum.work / pump) << to_string(comp);
    EXPECT_GT(m.value("hydraulic_efficiency"), 0.0);
    EXPECT_LT(m.value("hydraulic_efficiency"), 1.0);
  }
  // one section inside the pump's flow: never saturated
  const Scenario s = extend_telescope(Supply::load_sensing, 500.0, 0.5);
  EXPECT_EQ(measure_run(s, run_checked(s)).value("pump_saturated_time"), 0.0);
}

TEST(LoadSensingMeasures, AreInTheOutputsOfALoadSensingRunOnly) {
  // summary.json carries them on the load-sensing supply, a constant-pressure run's leaves
  // them out (its outputs are as they were)
  const Saturated x = saturate(Compensation::pre);
  const nlohmann::json j = io::summary_json(x.s, x.r)["measures"];
  Scenario cp = x.s;
  cp.crane.hydraulics.supply = Supply::constant_pressure;
  cp.solver.t_end = 0.5;
  const nlohmann::json jc = io::summary_json(cp, simulate(cp))["measures"];
  for (const char* n : {"largest_pump_pressure", "t_largest_pump_pressure", "pump_saturated_time", "pump_energy",
                        "hydraulic_efficiency"}) {
    EXPECT_TRUE(j.contains(n)) << n;
    EXPECT_FALSE(jc.contains(n)) << n;
  }
}

}  // namespace
}  // namespace jibsim
