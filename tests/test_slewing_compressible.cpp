// test_slewing_compressible.cpp - the slewing crane on the compressible model: the slew
// drive a rotary actuator with two chambers of constant volume (docs/MODEL.md
// (S18)-(S23)). Each law against its own equation from a sample's values (the chamber
// pressure rates, the torque on phi and its place in the equations of motion), the
// energy account of the four drives, the planar limit on the compressible model, a 90
// degree slew that stays physical, and its bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "jibsim/measures/columns.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/ode/sample.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jibsim/util/error.hpp"
#include "jacobian_differences.hpp"
#include "ode/evaluate.hpp"

namespace jibsim {
namespace {

Scenario compressible_slewing(Scenario s = {}) {
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  s.slewing = paper_slewing();
  s.slewing.enabled = true;
  return s;
}

// every loss of the slew drive at work: friction (viscous, Coulomb, Stribeck), leakage
// and a spool lag
Scenario lossy(Scenario s) {
  Cylinder& d = s.slewing.drive;
  d.viscous_friction = 2e3;  // [N m s/rad]: 500 N m at 0.25 rad/s
  d.coulomb_friction = 300.0;
  d.static_friction = 600.0;
  d.leakage = 1e-12;  // 1e-5 m^3/s at 10 MPa across the motor
  d.spool_time_constant = 0.05;
  return s;
}

// a slew of about 90 degrees: the slew valve ramped open, held and ramped shut, the
// cylinders shut. Unloaded, the P-A and B-T edges share the supply's drop, so the slew
// turns at qmax sqrt(1/2) / D = 0.18 rad/s fully open: 0.18 (0.25 + 8.2 + 0.5) = 1.6 rad.
// 0.5 % entrained air, as the shipped compressible scenario, so that the cylinders' trapped
// oil does not fall below vacuum as the slew loads them
Scenario quarter_slew(Scenario s) {
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.initial.alpha_dot = s.initial.beta_dot = s.initial.u3_dot = 0.0;
  s.crane.hydraulics.air_fraction = 0.005;
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 1.0}, {8.7, 1.0}, {9.7, 0.0}};
  s.solver.t_end = 13.0;
  return s;
}

// a state of the slewing crane on the compressible model: the start pose with every
// coordinate moving and the slew chambers apart
std::vector<double> moving_state(const Scenario& s) {
  std::vector<double> y(kSlewingCompressibleStateSize, 0.0);
  const InitialState& x = s.initial;
  const double mech[kSlewingStateSize] = {x.alpha, x.beta, x.u3, 0.05, 0.02, -0.03, 0.04, 0.1, 0.0,
                                          0.3,     0.08,   0.12, -0.2};
  std::copy(mech, mech + kSlewingStateSize, y.begin());
  const std::array<double, kHydraulicStates> h = initial_hydraulic_states(s, chamber_geometries(s), y.data());
  std::copy(h.begin(), h.end(), y.begin() + kSlewCylinderHydraulics);
  y[kSlewChambers] = 9e6, y[kSlewChambers + 1] = 3e6, y[kSlewChambers + 2] = 0.6;
  return y;
}

TEST(SlewingCompressible, TheChamberPressureRatesAreTheChamberLaw) {
  // dp/dt = K_eff / V (Q_in -+ D phi_dot -+ Q_leak), (S21), from the sample's columns;
  // no air, so that K_eff = 1 / (1/K_oil + 1/K_hose + 1/K_steel), the pressures below
  // the reliefs
  const Scenario s = lossy(compressible_slewing());
  const std::vector<double> y = moving_state(s);
  const Sample m = evaluate_sample(s, 0.0, y.data());
  Evaluation e;
  evaluate_compressible(s, chamber_geometries(s), scheduled_openings(s, 0.0), y.data(), e);
  const Hydraulics& h = s.crane.hydraulics;
  const Cylinder& d = s.slewing.drive;
  ASSERT_EQ(h.air_fraction, 0.0);
  const double k = 1.0 / (1.0 / h.oil_bulk_modulus + 1.0 / h.hose_bulk_modulus + 1.0 / h.steel_bulk_modulus);
  const double leak = d.leakage * (m.pa_slew - m.pb_slew);
  ASSERT_GT(std::abs(leak), 1e-7);
  ASSERT_GT(std::abs(m.qa_slew), 1e-6);
  ASSERT_EQ(m.q_relief_slew, 0.0);
  const double pa_dot = k / d.dead_volume_a * (m.qa_slew - d.area * m.phi_dot - leak);
  const double pb_dot = k / d.dead_volume_b * (m.qb_slew + d.area * m.phi_dot + leak);
  constexpr double kTol = 1e-12;  // the same sums in another order
  EXPECT_NEAR(e.slew.hyd_dot[0], pa_dot, kTol * std::abs(pa_dot));
  EXPECT_NEAR(e.slew.hyd_dot[1], pb_dot, kTol * std::abs(pb_dot));
  // the spool's lag (o_cmd - o) / tau: the schedule is shut at t = 0, the state at 0.6
  EXPECT_DOUBLE_EQ(e.slew.hyd_dot[2], (0.0 - 0.6) / d.spool_time_constant);
  // the valve's P-A edge at opening 0.6 in the positive direction: A takes oil, B gives
  EXPECT_GT(m.qa_slew, 0.0);
  EXPECT_LT(m.qb_slew, 0.0);
}

TEST(SlewingCompressible, TheTorqueIsTheChambersLessTheBearingFrictionAndActsOnPhi) {
  // T = D (pA - pB) - (c_v phi_dot + (T_c + (T_s - T_c) exp(-(phi_dot / v_st)^2)) tanh(phi_dot / v_s)), (S22)
  const Scenario s = lossy(compressible_slewing());
  const std::vector<double> y = moving_state(s);
  const Sample m = evaluate_sample(s, 0.0, y.data());
  const Cylinder& d = s.slewing.drive;
  const Hydraulics& h = s.crane.hydraulics;
  const double w = m.phi_dot;
  const double friction =
      d.viscous_friction * w + (d.coulomb_friction + (d.static_friction - d.coulomb_friction) *
                                                         std::exp(-std::pow(w / h.stribeck_velocity, 2))) *
                                   std::tanh(w / h.friction_velocity);
  const double torque = d.area * (m.pa_slew - m.pb_slew) - friction;
  EXPECT_NEAR(m.torque_slew, torque, 1e-12 * std::abs(torque));
  EXPECT_EQ(m.p_slew, m.pa_slew);  // direction positive: chamber A is the working one
  // (S6) along phi: (M q_ddot + h + G)[phi] is the drive's torque
  const Vec6 q = slewing_coordinates(y.data()), qd = slewing_rates(y.data());
  Vec6 qdd;
  qdd << m.alpha_ddot, m.beta_ddot, m.u3_ddot, m.nu_ddot, m.phi_ddot, m.psi_ddot;
  SlewingTerms t;
  slewing_terms(s.crane, s.slewing, q, qd, t);
  const Vec6 Q = t.M * qdd + t.h + t.G;
  EXPECT_NEAR(Q[kPhi], m.torque_slew, 1e-9 * std::abs(m.torque_slew));
  EXPECT_NEAR(Q[kPsi], 0.0, 1e-9 * std::abs(m.torque_slew));  // no drive on psi
}

TEST(SlewingCompressible, TheFourDrivesAccountBalancesAndTheirWorkIsTheChangeOfEnergy) {
  // the quarter slew with every slew loss at work, and the lifting cylinder driven too
  Scenario s = quarter_slew(lossy(compressible_slewing()));
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}, {0.2, 0.5}, {3.0, 0.5}, {3.5, 0.0}};
  s.solver.t_end = 8.0;
  const SimulationResult r = simulate(s, {.record_samples = false});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const EnergyFlows& f = r.slew_energy;
  EXPECT_GT(f.throttling, 0.0);
  EXPECT_GT(f.friction, 0.0);
  EXPECT_GT(f.leakage, 0.0);
  EXPECT_GT(f.supply, 0.0);
  EXPECT_EQ(f.stop_spring, 0.0);  // the rotary actuator has no end-stop springs
  // hydraulic: per drive supply - tank = dissipated + compression + stop springs + work;
  // the rates balance identically, so only rounding of the integration remains (the
  // compressible model's bound, 1e-12 of the account)
  std::vector<EnergyFlows> drives(r.energy.begin(), r.energy.end());
  drives.push_back(f);
  double scale = 0.0, work = 0.0;
  for (const EnergyFlows& x : drives) {
    double v[EnergyFlows::kTerms];
    x.to_array(v);
    for (double a : v) scale += std::abs(a);
  }
  for (const EnergyFlows& x : drives) {
    const double residual = x.supply - x.tank - x.dissipated() - x.compression - x.stop_spring - x.work;
    EXPECT_LT(std::abs(residual), 1e-12 * scale) << residual;
    work += x.work;
  }
  // mechanical: the four drives' work is the change of kinetic + potential energy, to
  // the compressible model's 1e-6 of the work (the work is not error-controlled)
  ASSERT_GT(std::abs(f.work), 1.0);
  EXPECT_NEAR(work, r.mechanical_energy_change, 1e-6 * std::abs(work))
      << work << " vs " << r.mechanical_energy_change;
  std::printf("work %.6g J (slew %.6g J), mechanical residual %.3g of it\n", work, f.work,
              (work - r.mechanical_energy_change) / work);
}

using State = std::array<double, kSlewingCompressibleStateSize>;

TEST(SlewingCompressible, TheAnalyticJacobianMatchesCentralDifferencesAtRandomStates) {
  // random states about the start pose: every coordinate moving, the slew valve open
  // either way or shut (a lag on every spool, so that the openings are states), chamber
  // pressures anywhere from tank to above the reliefs, friction and leakage at work, air
  // entrained. Tolerance 1e-6 of each entry above a rounding floor, as the compressible
  // model's Jacobian test: central differences with steps of 1e-7 of each state's scale
  constexpr double kTol = 1e-6, kRounding = 1e-14;
  Scenario s = lossy(compressible_slewing());
  s.crane.hydraulics.air_fraction = 0.01;
  for (Cylinder& c : s.crane.cylinders) {
    c.spool_time_constant = 0.05;
    c.coulomb_friction = 1000.0, c.static_friction = 3000.0, c.viscous_friction = 2e4, c.leakage = 1e-11;
  }
  s.slewing.drive.relief_pressure_a = s.slewing.drive.relief_pressure_b = 10e6;
  const std::array<ChamberGeometry, 3> geo = chamber_geometries(s);
  const double pn = s.crane.hydraulics.pn;
  std::mt19937 rng(20261224);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  State D;
  D.fill(1.0);
  for (int k = 0; k < 6; ++k) D[kSlewCylinderHydraulics + k] = pn;
  D[kSlewChambers] = D[kSlewChambers + 1] = pn;
  double worst = 0.0;
  for (int n = 0; n < 60; ++n) {
    State y{};
    const InitialState& x = s.initial;
    y[0] = x.alpha + uniform(-0.2, 0.2), y[1] = x.beta + uniform(-0.2, 0.2), y[2] = x.u3 + uniform(-0.2, 0.2);
    y[3] = uniform(-0.4, 0.4);
    const double rate = n % 2 ? 3e-2 : 0.3;
    for (int k = 4; k < 8; ++k) y[k] = uniform(-rate, rate);
    y[8] = uniform(0.0, 1e4);
    y[kSlewStates] = uniform(-1.0, 1.0), y[kSlewStates + 1] = uniform(-0.4, 0.4);
    y[kSlewStates + 2] = uniform(-rate, rate), y[kSlewStates + 3] = uniform(-rate, rate);
    for (int k = 0; k < 6; ++k) y[kSlewCylinderHydraulics + k] = uniform(0.0, 1.1) * pn;
    for (int k = 0; k < 3; ++k) y[kSlewCylinderHydraulics + 6 + k] = uniform(-1.0, 1.0);
    y[kSlewChambers] = uniform(0.0, 0.6) * pn, y[kSlewChambers + 1] = uniform(0.0, 0.6) * pn;
    y[kSlewChambers + 2] = n % 3 == 0 ? 0.5 * (n % 2 ? 1.0 : -1.0) : uniform(-1.0, 1.0);
    Evaluation e;
    evaluate_compressible(s, geo, 0.0, y.data(), e);
    // (the 26 x 26 of the load-sensing supply, whose leading 25 x 25 block is this supply's)
    static double J[kSlewingLoadSensingStateSize][kSlewingLoadSensingStateSize];
    rhs_jacobian_compressible_slewing(s, geo, e, J);
    const auto f = [&](const State& x) { return test::compressible_slewing_rhs(s, geo, x); };
    worst = std::max(worst, test::expect_jacobian_matches_differences(f, y, J, D, kTol, kRounding, n));
  }
  std::printf("largest error %.3g of the allowed\n", worst);
}

// the largest difference of alpha, beta, u3, nu and the six chamber pressures between
// two runs' samples, relative to each column's largest magnitude [-]
double largest_relative_difference(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.samples.size(), b.samples.size());
  const auto get = [](const Sample& m) {
    return std::vector<double>{m.alpha, m.beta, m.u3, m.nu, m.pa[0], m.pb[0], m.pa[1], m.pb[1], m.pa[2], m.pb[2]};
  };
  std::vector<double> scale(10, 0.0), worst(10, 0.0);
  for (const Sample& m : a.samples) {
    const std::vector<double> v = get(m);
    for (int k = 0; k < 10; ++k) scale[k] = std::max(scale[k], std::abs(v[k]));
  }
  for (std::size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i) {
    const std::vector<double> p = get(a.samples[i]), q = get(b.samples[i]);
    for (int k = 0; k < 10; ++k) worst[k] = std::max(worst[k], std::abs(p[k] - q[k]) / scale[k]);
  }
  return *std::max_element(worst.begin(), worst.end());
}

TEST(SlewingCompressible, AShutSlewWithTheCargoInThePlaneGivesTheCompressiblePlanarRun) {
  // the paper's motion on the compressible model; the slew shut and psi = psi_dot = 0:
  // its chambers stay at the tank pressure, phi held and psi 0, so the run is the planar
  // one but for the integrator's rounding
  Scenario planar;
  planar.crane.hydraulics.model = HydraulicsModel::compressible;
  planar.solver.rtol = 1e-10;
  planar.solver.atol = 1e-12;
  Scenario slew = planar;
  slew.slewing = paper_slewing();
  slew.slewing.enabled = true;
  const SimulationResult a = simulate(planar), b = simulate(slew);
  ASSERT_TRUE(a.status.ok() && b.status.ok()) << b.status.message;
  // the same columns but the slewing ones
  for (std::size_t k = 0; k < trajectory_columns().size(); ++k)
    EXPECT_EQ(trajectory_columns(planar)[k].name, trajectory_columns(slew)[k].name);
  for (const Sample& m : b.samples) {
    EXPECT_EQ(m.phi, 0.0);
    EXPECT_EQ(m.psi, 0.0);
    EXPECT_EQ(m.pa_slew, slew.crane.hydraulics.tank_pressure);
  }
  // held to ten times what a one-ulp change of rtol does to the planar run itself, as the
  // paper's drive's planar limit is (test_slewing_run.cpp)
  Scenario nudged = planar;
  nudged.solver.rtol = std::nextafter(planar.solver.rtol, 1.0);
  const double own = largest_relative_difference(a, simulate(nudged));
  const double limit = largest_relative_difference(a, b);
  std::printf("planar limit: %.3g relative (a one-ulp rtol change: %.3g)\n", limit, own);
  EXPECT_LE(limit, 10.0 * std::max(own, 1e-12));
}

TEST(SlewingCompressible, AQuarterSlewStaysPhysical) {
  // no chamber below vacuum, none far above its relief, the rope taut, every column
  // finite; the slew turns about 90 degrees and comes to rest held by its trapped oil
  const Scenario s = quarter_slew(compressible_slewing());
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Cylinder& d = s.slewing.drive;
  const double vacuum = -kAtmosphericPressure;
  const double over = s.crane.hydraulics.relief_override;
  for (const Sample& m : r.samples) {
    for (const Column& c : trajectory_columns(s))
      if (!c.tip_law_only) ASSERT_TRUE(std::isfinite(c.get(m))) << c.name << " at t = " << m.t;
    EXPECT_GT(m.pa_slew, vacuum) << m.t;
    EXPECT_GT(m.pb_slew, vacuum) << m.t;
    EXPECT_LT(m.pa_slew, d.relief_pressure_a + over) << m.t;
    EXPECT_LT(m.pb_slew, d.relief_pressure_b + over) << m.t;
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(m.pa[i], vacuum) << m.t;
      EXPECT_GT(m.pb[i], vacuum) << m.t;
    }
    EXPECT_GT(m.rope_tension, 0.0) << m.t;
  }
  const Sample& last = r.samples.back();
  EXPECT_GT(last.phi, 1.35);
  EXPECT_LT(last.phi, 1.8);
  // after the close the slew is held by its trapped oil: it springs on it (no friction
  // damps it here) by less than 2 % of the slew
  double lo = last.phi, hi = last.phi;
  for (const Sample& m : r.samples)
    if (m.t > 11.0) lo = std::min(lo, m.phi), hi = std::max(hi, m.phi);
  const double rate = hi - lo;
  EXPECT_LT(rate, 0.02 * last.phi);
  // the slew drove phi: the peak of its torque and the bearing's slewing torque
  double peak = 0.0;
  for (const Sample& m : r.samples) peak = std::max(peak, std::abs(m.torque_slew));
  EXPECT_GT(peak, 1e3);
  std::printf("quarter slew: phi %.4f rad at t = %.1f s, phi within %.3g rad after 11 s, peak torque %.4g N m\n",
              last.phi, last.t, rate, peak);
}

TEST(SlewingCompressible, BadSlewDriveInputIsRefusedNamingTheKey) {
  const auto refused = [](const Scenario& s, const std::string& what) {
    try {
      validate(s, "f.toml");
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "not refused: " << what;
  };
  Scenario s = compressible_slewing();
  s.slewing.drive.dead_volume_a = 0.0;
  refused(s, "slewing.dead_volume_a = 0");
  s = compressible_slewing();
  s.slewing.drive.dead_volume_b = -1e-3;
  refused(s, "slewing.dead_volume_b = -0.001");
  s = compressible_slewing();
  s.slewing.drive.coulomb_friction = 500.0, s.slewing.drive.static_friction = 100.0;
  refused(s, "slewing.static_friction = 100");
  // on the load-sensing supply the slew's compensator, the fourth section's, is checked as
  // a cylinder's (docs/MODEL.md §36a)
  Scenario ls = compressible_slewing();
  ls.crane.hydraulics.supply = Supply::load_sensing;
  ls.crane.hydraulics.valve_law = ValveLaw::orifice;
  s = ls;
  s.slewing.drive.compensator_margin = 2e6;
  refused(s, "slewing.compensator_margin = 2000000");
  // and valid ones pass, on either supply
  EXPECT_NO_THROW(validate(compressible_slewing(), "f.toml"));
  EXPECT_NO_THROW(validate(ls, "f.toml"));
}

}  // namespace
}  // namespace jibsim
