// test_load_sensing_slewing.cpp - the slewing crane on the load-sensing supply: the slew
// drive the fourth section of the valve bank (docs/MODEL.md §36a). Runs against closed
// forms: a moving slew metered out with the pump at its cut-off, a saturated pump shared
// among the four post-compensated sections as (32.6) gives,
// the planar limit is the planar load-sensing run, the energy account closes with the
// slew's block; the analytic Jacobian against central differences at random states; the
// slew section's columns.
//
// Every run also passes the physical-truth checks (load_sensing_runs.hpp): the cylinders',
// the slew drive's and the pump line's pressures within their reliefs and above vacuum, the
// rope taut.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/ode/sample.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jacobian_differences.hpp"
#include "load_sensing_runs.hpp"
#include "ode/evaluate.hpp"

namespace jibsim {
namespace {

using test::expect_physical;
using test::open_to;
using test::pump_flow_left;
using test::run_checked;
using test::window;

// the planar load-sensing crane of ls_crane with the paper's slewing gear, at rest, the
// slew valve shut
Scenario ls_slewing(Compensation comp, double m4 = 500.0) {
  Scenario s = test::ls_crane(comp, m4);
  s.initial.alpha_dot = s.initial.beta_dot = s.initial.u3_dot = 0.0;
  s.slewing = paper_slewing();
  s.slewing.enabled = true;
  return s;
}

// ---------------------------------------------------------------------------------------
// runs against closed forms

// the three cylinders' sections and the slew's open together asking 1.5 times the pump's
// flow; the run and the four demands (the slew's last)
struct Saturated {
  Scenario s;
  SimulationResult r;
  std::array<double, 4> demand;
};
Saturated saturate(Compensation comp) {
  Saturated out{ls_slewing(comp, 500.0), {}, {}};
  Scenario& s = out.s;
  constexpr double kOpening[4] = {0.4, -0.4, 0.6, 0.8};
  double total = 0.0;
  for (int i = 0; i < 4; ++i) {
    Cylinder& c = i < 3 ? s.crane.cylinders[i] : s.slewing.drive;
    open_to(c, kOpening[i]);
    out.demand[i] = c.qmax * std::abs(kOpening[i]);
    total += out.demand[i];
  }
  s.crane.hydraulics.pump_max_flow = total / 1.5;
  s.solver.t_end = 4.0;
  out.r = run_checked(s);
  return out;
}

std::array<double, 4> granted(const Sample& m) {
  return {m.flow_granted[0], m.flow_granted[1], m.flow_granted[2], m.flow_granted_slew};
}

TEST(LoadSensingSlewing, PostCompensatedSectionsAndTheSlewShareASaturatedPumpInProportion) {
  // (32.6): every spool, the slew's with them, sees p_P - p_LS, so each of the four gets
  // its demand times the same factor at every instant, and the pump's full flow
  // Q_max = sum / 1.5 makes it 1 / 1.5 in the mean over [2, 4] s, with the oil the pump
  // line stores (35.1)
  const Saturated x = saturate(Compensation::post);
  const std::vector<Sample> w = window(x.r, 2.0, 4.0);
  ASSERT_GE(w.size(), 2u);
  for (const Sample& m : w) {
    EXPECT_EQ(m.pump_flow, x.s.crane.hydraulics.pump_max_flow) << m.t;
    const std::array<double, 4> g = granted(m);
    for (int i = 1; i < 4; ++i) EXPECT_NEAR(g[i] / x.demand[i], g[0] / x.demand[0], 1e-12) << "section " << i + 1 << " t " << m.t;
  }
  const double available = pump_flow_left(x.s, w);
  double demand = 0.0;
  for (const double q : x.demand) demand += q;
  for (int i = 0; i < 4; ++i) {
    double mean = 0.0;
    for (const Sample& m : w) mean += granted(m)[i] / w.size();
    EXPECT_NEAR(mean / (x.demand[i] * available / demand), 1.0, 1e-3) << "section " << i + 1;
    EXPECT_NEAR(mean / (x.demand[i] / 1.5), 1.0, 5e-3) << "section " << i + 1;
  }
}

TEST(LoadSensingSlewing, EnergySuppliedIsWorkPlusTheLossesWithTheSlewsBlock) {
  // §36 with the slew's block: the pump's energy equals the four drives' work, every loss
  // and the energy stored in the oil, to the account's rounding; pump_energy and
  // hydraulic_efficiency count the slew's supply and work
  for (const Compensation comp : {Compensation::pre, Compensation::post}) {
    const Saturated x = saturate(comp);
    EnergyFlows sum = total(x.r.energy);
    sum += x.r.slew_energy;
    sum += x.r.pump_energy;
    const double residual = sum.input() - sum.dissipated() - sum.compression - sum.stop_spring - sum.work;
    EXPECT_NEAR(residual, 0.0, 1e-9 * sum.supply) << to_string(comp);
    EXPECT_GT(x.r.slew_energy.work, 0.0);
    EXPECT_GT(x.r.slew_energy.supply, 0.0);
    EXPECT_NEAR(x.r.samples.back().energy_supplied, sum.input(), 1e-9 * sum.supply);
    const Measures m = measure_run(x.s, x.r);
    EXPECT_DOUBLE_EQ(m.value("pump_energy"), sum.supply) << to_string(comp);
    EXPECT_DOUBLE_EQ(m.value("hydraulic_efficiency"), sum.work / sum.supply) << to_string(comp);
    EXPECT_NEAR(m.value("hydraulic_balance_residual"), 0.0, 1e-9 * sum.supply);
  }
}

TEST(LoadSensingSlewing, AMovingSlewIsMeteredOutAndHoldsThePumpAtItsCutOff) {
  // MODEL.md §36a, "The slew's meter-out edge": the slew valve alone at m = 0.5, 10 s. Its
  // B-T edge passes m qmax sqrt((p_B - p_T) / (p_max - p_T)) (the 4/3 valve's tank edge on
  // this supply), which the equal chambers make the slew's flow: below the compensated
  // qmax m unless p_B reached p_max, so p_B and p_LS lift the pump to its cut-off, where
  // (33.6) gives p_P = p_c - dp_R c^-1(Q_P / Q_max) (c^-1 the clamp's inverse past its lower
  // rounding), and the slew turns at the meter-out flow over D, 0.94 of qmax m / D here
  Scenario s = ls_slewing(Compensation::pre);
  open_to(s.slewing.drive, 0.5);
  s.solver.t_end = 10.0;
  const SimulationResult r = run_checked(s);
  const Hydraulics& h = s.crane.hydraulics;
  const Cylinder& d = s.slewing.drive;
  const double pc = cutoff_pressure(h), dpr = h.pump_regulation_pressure;
  const std::vector<Sample> w = window(r, 6.0, 10.0);
  ASSERT_GE(w.size(), 2u);
  for (const Sample& m : w) {
    const double out = d.qmax * 0.5 * std::sqrt((m.pb_slew - h.tank_pressure) / (h.pump_max_pressure - h.tank_pressure));
    ASSERT_NEAR(-m.qb_slew / out, 1.0, 1e-9) << m.t;
    ASSERT_GT(m.pump_flow / h.pump_max_flow, 0.5 * kPumpClampWidth) << m.t;  // past the clamp's rounding
    EXPECT_NEAR(m.pump_pressure, pc - dpr * m.pump_flow / h.pump_max_flow, 1e-9 * pc) << m.t;
    EXPECT_LT(m.flow_granted_slew, 0.97 * m.flow_demand_slew) << m.t;
  }
  // the mean rate over the window is the mean meter-out flow over D, with the oil chamber
  // B gives up as its pressure falls (V_B / K (p_B(6) - p_B(10)) / 4) taken off
  const Sample &a = w.front(), &b = w.back();
  const double dt = b.t - a.t, rate = (b.phi - a.phi) / dt;
  double outflow = 0.0;
  for (std::size_t k = 1; k < w.size(); ++k) outflow += -0.5 * (w[k].qb_slew + w[k - 1].qb_slew) * (w[k].t - w[k - 1].t);
  const double k = mixture_bulk_modulus(h, 0.5 * (a.pb_slew + b.pb_slew));
  const double released = d.dead_volume_b / k * (a.pb_slew - b.pb_slew);
  EXPECT_NEAR(rate * d.area * dt / (outflow - released), 1.0, 1e-3);
  const double compensated = d.qmax * 0.5 / d.area;
  EXPECT_NEAR(rate / compensated, 0.94, 0.01);
  std::printf("moving slew: %.6g rad/s, %.4f of qmax m / D; p_P %.6g Pa at the cut-off %.6g Pa\n", rate,
              rate / compensated, b.pump_pressure, pc);
}

// the largest difference of alpha, beta, u3, nu, the six chamber pressures and the pump
// pressure between two runs' samples, relative to each column's largest magnitude [-]
double largest_relative_difference(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.samples.size(), b.samples.size());
  const auto get = [](const Sample& m) {
    return std::vector<double>{m.alpha, m.beta,  m.u3,    m.nu,    m.pa[0], m.pb[0],
                               m.pa[1], m.pb[1], m.pa[2], m.pb[2], m.pump_pressure};
  };
  constexpr int kN = 11;
  std::vector<double> scale(kN, 0.0), worst(kN, 0.0);
  for (const Sample& m : a.samples) {
    const std::vector<double> v = get(m);
    for (int k = 0; k < kN; ++k) scale[k] = std::max(scale[k], std::abs(v[k]));
  }
  for (std::size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i) {
    const std::vector<double> p = get(a.samples[i]), q = get(b.samples[i]);
    for (int k = 0; k < kN; ++k) worst[k] = std::max(worst[k], std::abs(p[k] - q[k]) / scale[k]);
  }
  return *std::max_element(worst.begin(), worst.end());
}

TEST(LoadSensingSlewing, AShutSlewWithTheCargoInThePlaneGivesThePlanarLoadSensingRun) {
  // the paper's motion on the load-sensing supply; the slew shut and psi = psi_dot = 0:
  // its chambers stay at the tank pressure, its section draws nothing and signals tank,
  // so the run is the planar one but for the integrator's rounding (the slewing crane's
  // error norm over the planar model's 19 entries, as the compressible planar limit's
  // over 18)
  Scenario planar;
  planar.crane.hydraulics.model = HydraulicsModel::compressible;
  planar.crane.hydraulics.air_fraction = 0.005;
  planar.crane.hydraulics.supply = Supply::load_sensing;
  planar.solver.rtol = 1e-10;
  planar.solver.atol = 1e-12;
  Scenario slew = planar;
  slew.slewing = paper_slewing();
  slew.slewing.enabled = true;
  const SimulationResult a = simulate(planar), b = simulate(slew);
  ASSERT_TRUE(a.status.ok() && b.status.ok()) << a.status.message << b.status.message;
  expect_physical(slew, b);
  for (const Sample& m : b.samples) {
    EXPECT_EQ(m.phi, 0.0);
    EXPECT_EQ(m.psi, 0.0);
    EXPECT_EQ(m.pa_slew, slew.crane.hydraulics.tank_pressure);
    EXPECT_EQ(m.flow_granted_slew, 0.0);
  }
  // held to ten times what a one-ulp change of rtol does to the planar run itself
  Scenario nudged = planar;
  nudged.solver.rtol = std::nextafter(planar.solver.rtol, 1.0);
  const double own = largest_relative_difference(a, simulate(nudged));
  const double limit = largest_relative_difference(a, b);
  std::printf("planar limit on the LS supply: %.3g relative (a one-ulp rtol change: %.3g)\n", limit, own);
  EXPECT_LE(limit, 10.0 * std::max(own, 1e-12));
}

// ---------------------------------------------------------------------------------------
// the analytic Jacobian

constexpr int N = kSlewingLoadSensingStateSize;
using State = std::array<double, N>;


TEST(LoadSensingSlewing, TheAnalyticJacobianMatchesCentralDifferencesAtRandomStates) {
  // random states about the start pose on both compensations: every coordinate moving,
  // every valve open either way or shut (a lag on every spool, so that the openings are
  // states), chamber pressures anywhere from tank to above the reliefs (the slew's up to
  // the cylinders' so that it sets p_LS in a share of the states), the pump line about
  // p_LS + dp_LS, below it or above the main relief. Tolerance 1e-6 of each entry above a
  // rounding floor, as the compressible slewing crane's Jacobian test
  constexpr double kTol = 1e-6, kRounding = 1e-14;
  Scenario s = ls_slewing(Compensation::pre);
  s.crane.hydraulics.air_fraction = 0.01;
  for (Cylinder& c : s.crane.cylinders) {
    c.spool_time_constant = 0.05;
    c.coulomb_friction = 1000.0, c.static_friction = 3000.0, c.viscous_friction = 2e4, c.leakage = 1e-11;
  }
  Cylinder& d = s.slewing.drive;
  d.spool_time_constant = 0.05;
  d.viscous_friction = 2e3, d.coulomb_friction = 300.0, d.static_friction = 600.0, d.leakage = 1e-12;
  const std::array<ChamberGeometry, 3> geo = chamber_geometries(s);
  const double pn = s.crane.hydraulics.pn;
  std::mt19937 rng(20261224);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  State D;
  D.fill(1.0);
  for (int k = 0; k < 6; ++k) D[kSlewCylinderHydraulics + k] = pn;
  D[kSlewChambers] = D[kSlewChambers + 1] = D[kSlewPumpState] = pn;
  double worst = 0.0;
  int slew_sets_load = 0, cylinder_sets_load = 0;
  for (int n = 0; n < 60; ++n) {
    s.crane.hydraulics.compensation = n % 2 ? Compensation::post : Compensation::pre;
    State y{};
    const InitialState& x = s.initial;
    y[0] = x.alpha + uniform(-0.2, 0.2), y[1] = x.beta + uniform(-0.2, 0.2), y[2] = x.u3 + uniform(-0.2, 0.2);
    y[3] = uniform(-0.4, 0.4);
    const double rate = n % 4 < 2 ? 3e-2 : 0.3;
    for (int k = 4; k < 8; ++k) y[k] = uniform(-rate, rate);
    y[8] = uniform(0.0, 1e4);
    y[kSlewStates] = uniform(-1.0, 1.0), y[kSlewStates + 1] = uniform(-0.4, 0.4);
    y[kSlewStates + 2] = uniform(-rate, rate), y[kSlewStates + 3] = uniform(-rate, rate);
    for (int k = 0; k < 6; ++k) y[kSlewCylinderHydraulics + k] = uniform(0.0, 1.1) * pn;
    for (int k = 0; k < 3; ++k) y[kSlewCylinderHydraulics + 6 + k] = uniform(-1.0, 1.0);
    y[kSlewChambers] = uniform(0.0, 1.1) * pn, y[kSlewChambers + 1] = uniform(0.0, 1.1) * pn;
    y[kSlewChambers + 2] = n % 3 == 0 ? 0.5 * (n % 2 ? 1.0 : -1.0) : uniform(-1.0, 1.0);
    // the pump line about the load signal's set point, below it, or above the main relief
    Evaluation e;
    evaluate_compressible(s, geo, 0.0, y.data(), e);
    const Hydraulics& h = s.crane.hydraulics;
    const double target = e.load_pressure + h.ls_margin;
    switch (n % 3) {
      case 0: y[kSlewPumpState] = target + uniform(-1.2, 0.2) * h.pump_regulation_pressure; break;
      case 1: y[kSlewPumpState] = uniform(h.tank_pressure, target); break;
      default: y[kSlewPumpState] = h.pump_max_pressure + uniform(0.05, 3.0) * h.laminar_pressure; break;
    }
    evaluate_compressible(s, geo, 0.0, y.data(), e);
    (e.load_section == 3 ? slew_sets_load : cylinder_sets_load) += e.load_section >= 0;
    static double J[N][N];
    rhs_jacobian_compressible_slewing(s, geo, e, J);
    const auto f = [&](const State& z) { return test::compressible_slewing_rhs(s, geo, z); };
    worst = std::max(worst, test::expect_jacobian_matches_differences(f, y, J, D, kTol, kRounding, n));
  }
  // both kinds of section set p_LS in a share of the states
  EXPECT_GE(slew_sets_load, 5);
  EXPECT_GE(cylinder_sets_load, 5);
  std::printf("largest error %.3g of the allowed; the slew set p_LS in %d states, a cylinder in %d\n", worst,
              slew_sets_load, cylinder_sets_load);
}

TEST(LoadSensingSlewing, TheSlewSectionsColumnsFollowTheLoadSensingOnesOnTheSlewingCraneOnly) {
  // the slew's demanded and granted flow and compensator drop after the cylinders' on the
  // slewing crane on the load-sensing supply; the planar load-sensing crane has none
  Scenario s = ls_slewing(Compensation::pre);
  std::vector<std::string> names;
  for (const Column& c : trajectory_columns(s)) names.push_back(c.name);
  const auto at = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  ASSERT_LT(at("flow_demand_slew"), static_cast<long>(names.size()));
  EXPECT_EQ(at("flow_demand_slew"), at("compensator_drop3") + 1);
  EXPECT_EQ(at("flow_granted_slew"), at("flow_demand_slew") + 1);
  EXPECT_EQ(at("compensator_drop_slew"), at("flow_granted_slew") + 1);
  Scenario planar = s;
  planar.slewing.enabled = false;
  for (const Column& c : trajectory_columns(planar)) EXPECT_EQ(c.name.find("_slew"), std::string::npos) << c.name;
}

}  // namespace
}  // namespace jibsim
