// test_slewing_run.cpp - the slewing crane integrated (the paper's drive): its planar
// limit, the cargo as a spherical pendulum on a held crane (energy, angular momentum
// about the vertical through the tip, the small-amplitude periods in and out of the
// boom plane), the slew drive as a fourth drive of the energy account, the lock of a
// shutting slew valve and the end stops; the slewing crane's trajectory columns, each
// against a relation of its own (the conical pendulum's orbit and rope tension, the world
// frame, the slew's work, the bearing's loads at rest).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/ode/sample.hpp"
#include "jibsim/sim/simulator.hpp"
#include "ode/evaluate.hpp"

namespace jibsim {
namespace {

Scenario slewing(Scenario s) {
  s.slewing = paper_slewing();
  s.slewing.enabled = true;
  return s;
}

Scenario tight(Scenario s, double rtol) {
  s.solver.rtol = rtol;
  s.solver.atol = rtol * 1e-2;
  return s;
}

// every valve shut, the slew too: the crane held, the cargo hanging from a fixed tip
Scenario held(double nu, double psi, double nu_dot, double psi_dot) {
  Scenario s = slewing(paper_scenario());
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.initial.alpha_dot = s.initial.beta_dot = s.initial.u3_dot = 0.0;
  s.initial.nu = nu, s.initial.psi = psi, s.initial.nu_dot = nu_dot, s.initial.psi_dot = psi_dot;
  return s;
}

// the states every dt up to t_end [s]
std::vector<std::vector<double>> states(const Scenario& s, double dt) {
  Simulator sim(std::make_shared<const Model>(s));
  std::vector<std::vector<double>> out{sim.state()};
  const int n = static_cast<int>(std::round(s.solver.t_end / dt));
  for (int k = 1; k <= n; ++k) {
    sim.advance_to(std::min(k * dt, s.solver.t_end));
    EXPECT_TRUE(sim.status().ok()) << sim.status().message;
    out.push_back(sim.state());
  }
  return out;
}

double energy(const Scenario& s, const std::vector<double>& y) {
  const Vec6 q(y[0], y[1], y[2], y[3], y[kSlewStates], y[kSlewStates + 1]);
  const Vec6 v(y[4], y[5], y[6], y[7], y[kSlewStates + 2], y[kSlewStates + 3]);
  return slewing_kinetic_energy(s.crane, s.slewing, q, v) + slewing_potential_energy(s.crane, s.slewing, q);
}

// m4 (d x d_dot).Z of the cargo relative to the tip, the tip and the slew held: d =
// l3 (sin nu cos psi, sin psi, -cos nu cos psi) in (e_r, e_t, Z)
double angular_momentum_z(const Crane& c, const std::vector<double>& y) {
  const double nu = y[kNu], psi = y[kSlewStates + 1], nud = y[4 + kNu], psid = y[kSlewStates + 3];
  const double dr = c.l3 * std::sin(nu) * std::cos(psi), dt = c.l3 * std::sin(psi);
  const double vr = c.l3 * (std::cos(nu) * std::cos(psi) * nud - std::sin(nu) * std::sin(psi) * psid);
  const double vt = c.l3 * std::cos(psi) * psid;
  return c.m4 * (dr * vt - dt * vr);
}

// the period of a coordinate's swing from its zero crossings (linear interpolation)
double period_of(const std::vector<std::vector<double>>& ys, int index, double dt) {
  std::vector<double> crossings;
  for (std::size_t k = 1; k < ys.size(); ++k) {
    const double a = ys[k - 1][index], b = ys[k][index];
    if ((a > 0) != (b > 0)) crossings.push_back(dt * (double(k - 1) + a / (a - b)));
  }
  EXPECT_GE(crossings.size(), 8u);
  if (crossings.size() < 2) return 0.0;
  return 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

// the largest difference of alpha, beta, u3, nu between two runs' samples [rad | m]
double largest_difference(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.samples.size(), b.samples.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(a.samples.size(), b.samples.size()); ++k) {
    const Sample &p = a.samples[k], &q = b.samples[k];
    for (double d : {p.alpha - q.alpha, p.beta - q.beta, p.u3 - q.u3, p.nu - q.nu}) worst = std::max(worst, std::abs(d));
  }
  return worst;
}

TEST(SlewingRun, AShutSlewWithTheCargoInThePlaneGivesThePlanarEquationsAndRun) {
  // the paper's motion; the slew shut and psi = psi_dot = 0: phi is held and psi stays 0
  // exactly, so the six-coordinate equations reduce to the planar ones
  const Scenario planar = tight(paper_scenario(), 1e-10);
  const Scenario slew = slewing(planar);
  const SimulationResult a = simulate(planar), b = simulate(slew);
  ASSERT_TRUE(a.status.ok() && b.status.ok()) << b.status.message;
  // the right-hand side at the planar run's states: the planar accelerations to 1e-12
  for (const Sample& m : a.samples) {
    const double y[kSlewingStateSize] = {m.alpha, m.beta, m.u3, m.nu, m.alpha_dot, m.beta_dot, m.u3_dot,
                                         m.nu_dot, m.work, 0.0, 0.0, 0.0, 0.0};
    const Sample p = evaluate_sample(planar, m.t, y), q = evaluate_sample(slew, m.t, y);
    for (auto [x, z] : {std::pair{p.alpha_ddot, q.alpha_ddot}, {p.beta_ddot, q.beta_ddot}, {p.u3_ddot, q.u3_ddot},
                        {p.nu_ddot, q.nu_ddot}, {p.f[0], q.f[0]}, {p.f[1], q.f[1]}, {p.f[2], q.f[2]}})
      EXPECT_NEAR(x, z, 1e-12 * (1.0 + std::abs(x))) << m.t;
  }
  // the trajectory: the integrator's step choices follow every rounding (a one-ulp change
  // of rtol moves the planar run itself by about the tolerance), so the slewing run is
  // held to ten times what that change does to the planar run
  Scenario nudged = planar;
  nudged.solver.rtol = std::nextafter(planar.solver.rtol, 1.0);
  const double own = largest_difference(a, simulate(nudged));
  EXPECT_LE(largest_difference(a, b), 10.0 * std::max(own, 1e-12)) << own;
  Simulator sim(std::make_shared<const Model>(slew));
  sim.advance_to(slew.solver.t_end);
  const std::vector<double> y = sim.state();
  EXPECT_EQ(y[kSlewStates], 0.0);      // phi held
  EXPECT_EQ(y[kSlewStates + 1], 0.0);  // psi stays in the plane
}

TEST(SlewingRun, TheHeldCraneSwingsTheCargoAsASphericalPendulumOnAFixedTip) {
  // nothing dissipates and the tip is fixed: E and the angular momentum about the vertical
  // through the tip stay constant (gravity and the rope's pull have no moment about it)
  Scenario s = tight(held(0.2, 0.1, 0.0, 0.4), 1e-12);
  const std::vector<std::vector<double>> ys = states(s, 0.01);
  const double e0 = energy(s, ys.front()), l0 = angular_momentum_z(s.crane, ys.front());
  ASSERT_GT(std::abs(l0), 1.0);
  double de = 0.0, dl = 0.0;
  for (const std::vector<double>& y : ys) {
    de = std::max(de, std::abs(energy(s, y) - e0));
    dl = std::max(dl, std::abs(angular_momentum_z(s.crane, y) - l0));
    EXPECT_EQ(y[kAlpha], s.initial.alpha);
    EXPECT_EQ(y[kSlewStates], s.initial.phi);
  }
  EXPECT_LE(de, 1e-9 * std::abs(e0));
  EXPECT_LE(dl, 1e-9 * std::abs(l0));
  // the swing leaves the plane and comes back (a spherical, not a planar, pendulum)
  double psi_max = 0.0;
  for (const std::vector<double>& y : ys) psi_max = std::max(psi_max, std::abs(y[kSlewStates + 1]));
  EXPECT_GT(psi_max, 0.1);
}

TEST(SlewingRun, SmallSwingsInAndOutOfTheBoomPlaneHaveThePendulumPeriod) {
  // amplitude 1e-3 rad: the finite-amplitude correction (1 + a^2/16) is 6e-8
  constexpr double kAmplitude = 1e-3, kDt = 0.002;
  const Scenario in = tight(held(kAmplitude, 0.0, 0.0, 0.0), 1e-10);
  const Scenario out = tight(held(0.0, kAmplitude, 0.0, 0.0), 1e-10);
  const double exact = 2 * M_PI * std::sqrt(in.crane.l3 / in.crane.g);
  EXPECT_NEAR(period_of(states(in, kDt), kNu, kDt) / exact, 1.0, 1e-4);
  EXPECT_NEAR(period_of(states(out, kDt), kSlewStates + 1, kDt) / exact, 1.0, 1e-4);
}

TEST(SlewingRun, TheFourDrivesWorkEqualsTheChangeOfEnergy) {
  // the paper's motion with the slew opened and shut again by ramps
  Scenario s = slewing(paper_scenario());
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 0.6}, {3.0, 0.6}, {3.5, 0.0}};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  // the slew drive did work and turned the crane
  EXPECT_GT(std::abs(r.slew_energy.work), 1.0);
  double cylinders = 0.0;
  for (const EnergyFlows& f : r.energy) cylinders += f.work;
  const double work = cylinders + r.slew_energy.work;
  // W integrates all four drives' power: the same as the quadratures' work
  EXPECT_NEAR(r.samples.back().work, work, 1e-6 * std::abs(work));
  // the energy account's own tolerance (test_simulator's): 1e-6 of the work
  EXPECT_NEAR(r.mechanical_energy_change, work - r.stats.lock_loss_J, 1e-6 * std::abs(work));
  ASSERT_TRUE(r.measures);
  EXPECT_NEAR(r.measures->value("cylinder_work"), work, 1e-12 * std::abs(work));
  // the supply's energy covers the work and the throttling: the paper's drive, no storage
  const EnergyFlows& f = r.slew_energy;
  EXPECT_NEAR(f.input(), f.work + f.dissipated(), 1e-9 * std::abs(f.input()));
}

TEST(SlewingRun, AShuttingSlewValveLocksTheSlewAndAnEndStopShutsIt) {
  // the slew opened and shut by short ramps: phi_dot is 0 at once after the shut
  Scenario s = slewing(paper_scenario());
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.2, 0.0}, {0.21, 0.8}, {2.0, 0.8}, {2.01, 0.0}};
  Simulator sim(std::make_shared<const Model>(s));
  sim.advance_to(1.9);
  ASSERT_GT(std::abs(sim.state()[kSlewStates + 2]), 1e-3);
  sim.advance_to(2.5);
  const double phi_shut = sim.state()[kSlewStates];
  EXPECT_EQ(sim.state()[kSlewStates + 2], 0.0);
  sim.advance_to(s.solver.t_end);
  ASSERT_TRUE(sim.status().ok()) << sim.status().message;
  EXPECT_EQ(sim.state()[kSlewStates], phi_shut);
  EXPECT_GT(sim.result().stats.lock_loss_J, 0.0);

  // an end stop before the shut: the slew stops there, held
  Scenario stop = s;
  stop.slewing.phi_max = 0.5 * phi_shut;
  Simulator at_stop(std::make_shared<const Model>(stop));
  at_stop.advance_to(stop.solver.t_end);
  ASSERT_TRUE(at_stop.status().ok()) << at_stop.status().message;
  EXPECT_NEAR(at_stop.state()[kSlewStates], stop.slewing.phi_max, 1e-9);
  EXPECT_EQ(at_stop.state()[kSlewStates + 2], 0.0);
}

TEST(SlewingRun, TheAnalyticJacobianMatchesFiniteDifferences) {
  // a state off the plane and slewing, for valve patterns with cylinders and the slew
  // open either way or shut
  const Scenario s = slewing(paper_scenario());
  const std::array<ValveStates, 4> patterns{{{1, 1, 1, 1}, {0, 1, -1, -1}, {1, 0, 0, 0}, {-1, 1, 1, 0}}};
  for (const ValveStates& open : patterns) {
    std::array<double, kSlewingStateSize> y{s.initial.alpha + 0.1, s.initial.beta - 0.2, s.initial.u3 + 0.1, 0.05,
                                            0.1, -0.2, 0.05, 0.3, 0.0, 0.4, 0.2, 0.3, -0.4};
    // a held coordinate does not move: its rate zero, as the solver has it
    if (!open[0]) y[4] = 0.0;
    if (!open[1]) y[5] = y[4];
    if (!open[2]) y[6] = 0.0;
    if (!open[kSlewValve]) y[kSlewStates + 2] = 0.0;
    const Openings magnitude{0.5, 0.3, 0.7, 0.6};
    Openings o{};
    for (int k = 0; k < 4; ++k) o[k] = open[k] * magnitude[k];
    const auto f = [&](const std::array<double, kSlewingStateSize>& yy) {
      Evaluation e;
      evaluate(s, open, o, yy.data(), e);
      std::array<double, kSlewingStateSize> out{};
      for (int k = 0; k < 4; ++k) out[k] = e.q_dot[k], out[4 + k] = e.q_ddot[k];
      out[8] = e.power;
      out[kSlewStates] = e.slew.phi_dot, out[kSlewStates + 1] = e.slew.psi_dot;
      out[kSlewStates + 2] = e.slew.phi_ddot, out[kSlewStates + 3] = e.slew.psi_ddot;
      return out;
    };
    Evaluation e;
    evaluate(s, open, o, y.data(), e);
    double J[kSlewingStateSize][kSlewingStateSize];
    rhs_jacobian_slewing(s, open, e, J);
    for (int j = 0; j < kSlewingStateSize; ++j) {
      // central differences: truncation ~h^2 f''' and rounding ~1e-16 |f| / h, both
      // below 1e-6 of the entry's size at this step
      const double h = 1e-6 * std::max(1.0, std::abs(y[j]));
      auto yp = y, ym = y;
      yp[j] += h, ym[j] -= h;
      const auto fp = f(yp), fm = f(ym);
      for (int i = 0; i < kSlewingStateSize; ++i) {
        const double fd = (fp[i] - fm[i]) / (2 * h);
        EXPECT_NEAR(J[i][j], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "row " << i << " col " << j;
      }
    }
  }
}


// ---------------------------------------------------------------------------------------
// the slewing crane's outputs

// the paper's motion with the slew opened and shut again by ramps
Scenario slewing_motion() {
  Scenario s = slewing(paper_scenario());
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 0.6}, {3.0, 0.6}, {3.5, 0.0}};
  return s;
}

// the run stayed where the model is physical: pressures within the relief settings, a
// taut rope, no chamber below vacuum (findings.hpp)
void expect_physical(const Scenario& s, const SimulationResult& r) {
  const RunPhysics physics = run_physics(s, measure_run(s, r));
  EXPECT_TRUE(physics.physical) << (physics.reasons.empty() ? "" : physics.reasons.front());
}

TEST(SlewingRun, OnlyASlewingScenarioHasTheSlewingColumns) {
  const Scenario planar = paper_scenario();
  EXPECT_EQ(&trajectory_columns(planar), &trajectory_columns());
  const std::vector<Column>& with = trajectory_columns(slewing(planar));
  const std::vector<Column>& without = trajectory_columns();
  ASSERT_GT(with.size(), without.size());
  for (std::size_t k = 0; k < with.size(); ++k) {
    EXPECT_EQ(with[k].group == ColumnGroup::slewing, k >= without.size()) << with[k].name;
    if (k < without.size()) EXPECT_EQ(with[k].name, without[k].name);
  }
}

TEST(SlewingRun, ASteadyConicalSwingStartedOnItsOrbitStaysOnIt) {
  // the held crane, the cargo started on the conical pendulum's orbit about the vertical
  // through the tip: rope angle theta from the vertical, turning at w = sqrt(g / (l3 cos
  // theta)); at nu = theta, psi = 0 the cargo moves along e_t at l3 sin(theta) w
  constexpr double kTheta = 0.3;
  const Crane c = paper_scenario().crane;
  const double w = std::sqrt(c.g / (c.l3 * std::cos(kTheta)));
  Scenario s = tight(held(kTheta, 0.0, 0.0, w * std::sin(kTheta)), 1e-11);
  s.solver.t_end = 10.0;
  s.solver.output_dt = 0.01;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  expect_physical(s, r);
  // the orbit: a constant rope angle and height below the tip, a circle of radius l3 sin
  // theta about the tip's vertical (the run integrates nu and psi, not the circle)
  const double tension = c.m4 * c.g / std::cos(kTheta);  // the conical pendulum's
  constexpr double kOrbit = 1e-7;  // [rad | m]: rtol 1e-11 over 10 s, some 8 turns
  double psi_max = 0.0;
  for (const Sample& m : r.samples) {
    EXPECT_NEAR(m.rope_angle, kTheta, kOrbit) << m.t;
    const double dx = m.cargo_world[0] - m.tip_world[0], dy = m.cargo_world[1] - m.tip_world[1];
    EXPECT_NEAR(std::hypot(dx, dy), c.l3 * std::sin(kTheta), kOrbit) << m.t;
    EXPECT_NEAR(m.cargo_world[2] - m.tip_world[2], -c.l3 * std::cos(kTheta), kOrbit) << m.t;
    // the rope's tension in three dimensions: T = m4 g / cos(theta) all round
    EXPECT_NEAR(m.rope_tension, tension, 1e-6 * tension) << m.t;
    psi_max = std::max(psi_max, std::abs(m.psi));
  }
  // the cargo went round: a quarter turn from the start it is out of the plane by theta
  EXPECT_NEAR(psi_max, kTheta, 1e-3);
}

TEST(SlewingRun, TheSlewingColumnsAgreeWithRelationsOfTheirOwn) {
  const Scenario s = slewing_motion();
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  expect_physical(s, r);
  const std::vector<Sample>& v = r.samples;
  const double D = s.slewing.drive.area, J0 = s.slewing.j0;

  // every column of the run is a number (the tip law's aside)
  for (const Column& c : trajectory_columns(s))
    for (const Sample& m : v)
      if (!c.tip_law_only) ASSERT_TRUE(std::isfinite(c.get(m))) << c.name << " at " << m.t;

  double torque_max = 0.0;
  for (const Sample& m : v) torque_max = std::max(torque_max, std::abs(m.torque_slew));
  ASSERT_GT(torque_max, 1.0);
  for (const Sample& m : v) {
    // world coordinates: the planar tip, moved out by the offset and turned by phi
    const double R = s.slewing.offset + m.tip_x;
    EXPECT_NEAR(m.tip_world[0], R * std::cos(m.phi), 1e-12) << m.t;
    EXPECT_NEAR(m.tip_world[1], R * std::sin(m.phi), 1e-12) << m.t;
    EXPECT_NEAR(m.tip_world[2], m.tip_y, 1e-12) << m.t;
    // the cargo l3 from the tip at the rope angle from the vertical
    const double dx = m.cargo_world[0] - m.tip_world[0], dy = m.cargo_world[1] - m.tip_world[1];
    EXPECT_NEAR(std::hypot(dx, dy), s.crane.l3 * std::sin(m.rope_angle), 1e-12) << m.t;
    EXPECT_NEAR(m.cargo_world[2] - m.tip_world[2], -s.crane.l3 * std::cos(m.rope_angle), 1e-12) << m.t;
    EXPECT_NEAR(m.rope_angle, std::acos(std::cos(m.nu) * std::cos(m.psi)), 1e-7) << m.t;
    // the drive: its pressure times its displacement is its torque; the bearing's slewing
    // torque is that less what the column's own inertia takes (S12)
    if (m.opening_slew != 0.0) EXPECT_NEAR(std::abs(m.p_slew) * D, std::abs(m.torque_slew), 1e-9 * torque_max);
    EXPECT_NEAR(m.bearing_slewing_torque, m.torque_slew - J0 * m.phi_ddot, 1e-9 * torque_max) << m.t;
  }
  // rates and accelerations integrate to the changes of their coordinates; torque times
  // slew rate to the slew drive's work (trapezoids over the samples, 1 ms apart)
  // (phi_ddot from the second sample, after the jump of (23) at t = 0, up to 3.4 s: the
  // shut at 3.5 s stops the slew by the lock impulse)
  double phi = 0.0, phi_dot = 0.0, phi_dot_end = 0.0, work = 0.0;
  for (std::size_t k = 1; k < v.size(); ++k) {
    const double dt = v[k].t - v[k - 1].t;
    phi += 0.5 * dt * (v[k].phi_dot + v[k - 1].phi_dot);
    if (k >= 2 && v[k].t <= 3.4) phi_dot += 0.5 * dt * (v[k].phi_ddot + v[k - 1].phi_ddot), phi_dot_end = v[k].phi_dot;
    work += 0.5 * dt * (v[k].torque_slew * v[k].phi_dot + v[k - 1].torque_slew * v[k - 1].phi_dot);
  }
  const double turned = v.back().phi - v.front().phi;
  ASSERT_GT(std::abs(turned), 0.1);
  EXPECT_NEAR(phi, turned, 1e-5 * std::abs(turned));
  EXPECT_NEAR(phi_dot, phi_dot_end - v[1].phi_dot, 1e-3 * std::abs(phi_dot_end - v[1].phi_dot));
  EXPECT_NEAR(work, r.slew_energy.work, 1e-3 * std::abs(r.slew_energy.work));
  // the slew valve's opening is the spool schedule's
  for (const Sample& m : v)
    if (m.t >= 0.5 && m.t <= 3.0) EXPECT_EQ(m.opening_slew, 0.6) << m.t;
}

TEST(SlewingRun, TheBearingCarriesTheWeightsAtRest) {
  // the held crane at rest, slewed to 0.7 rad: the bearing's loads are the weights
  Scenario s = held(0.0, 0.0, 0.0, 0.0);
  s.initial.phi = 0.7;
  s.solver.t_end = 0.01;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Crane& c = s.crane;
  const Vec6 q(s.initial.alpha, s.initial.beta, s.initial.u3, 0.0, s.initial.phi, 0.0);
  const WorldPoints p = world_points(c, s.slewing, q);
  // radii from the slewing axis of the weights' points
  const auto radius = [](const Vec3& x) { return std::hypot(x.x(), x.y()); };
  const double weight = c.g * (c.m1 + c.m2 + c.m3 + c.m4);
  const double moment = c.g * (c.m1 * radius(p.c1) + c.m2 * radius(p.c2) + c.m3 * radius(p.c3) + c.m4 * radius(p.cargo));
  for (const Sample& m : r.samples) {
    EXPECT_NEAR(m.bearing_axial_force, weight, 1e-9 * weight);
    EXPECT_NEAR(m.bearing_tilting_moment, moment, 1e-9 * moment);
    for (double zero : {m.bearing_radial_force, m.bearing_lateral_force}) EXPECT_NEAR(zero, 0.0, 1e-9 * weight);
    for (double zero : {m.bearing_lateral_moment, m.bearing_slewing_torque}) EXPECT_NEAR(zero, 0.0, 1e-9 * moment);
    EXPECT_NEAR(m.rope_tension, c.m4 * c.g, 1e-9 * c.m4 * c.g);
    EXPECT_EQ(m.phi, 0.7);
  }
}

TEST(SlewingRun, TheSlewingMeasuresAreTheExtremesOfTheirColumnsInContinuousTime) {
  // samples 0.1 ms apart: the braking spike at the end of the slew valve's closing ramp, a
  // crest narrower than 1 ms, sampled to 5e-3 of its height
  Scenario s = slewing_motion();
  s.solver.output_dt = 1e-4;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Measures m = measure_run(s, r);
  // the samples' extremes (jumping columns outside the valve instants)
  double rope = 0.0, psi = 0.0, torque = 0.0, tilting = 0.0;
  for (const Sample& x : r.samples) {
    rope = std::max(rope, x.rope_angle);
    psi = std::max(psi, std::abs(x.psi));
    if (at_valve_instant(x)) continue;
    torque = std::max(torque, std::abs(x.torque_slew));
    tilting = std::max(tilting, std::abs(x.bearing_tilting_moment));
  }
  ASSERT_GT(rope, 0.01);
  ASSERT_GT(torque, 1.0);
  // the measures lie at or beyond them (taken inside the steps), and close
  const std::pair<const char*, double> pairs[] = {{"largest_rope_angle", rope},
                                                  {"largest_lateral_sway", psi},
                                                  {"peak_slewing_torque", torque},
                                                  {"peak_tilting_moment", tilting}};
  for (const auto& [name, sampled] : pairs) {
    EXPECT_GE(m.value(name), sampled * (1.0 - 1e-12)) << name;
    EXPECT_NEAR(m.value(name), sampled, 5e-3 * sampled) << name;
  }
  for (const char* name : {"t_largest_rope_angle", "t_peak_slewing_torque", "t_peak_tilting_moment"})
    EXPECT_TRUE(m.value(name) >= 0.0 && m.value(name) <= s.solver.t_end) << name;
  // a valve still open at the end: no residual swing
  EXPECT_FALSE(m.absent_reason("residual_rope_angle_peak").empty());

  // the held crane, every valve shut from t = 0: the residual swing is the whole run's,
  // the rope angle's in and out of the plane
  const Scenario h = tight(held(0.2, 0.1, 0.0, 0.4), 1e-10);
  const Measures mh = measure_run(h, simulate(h));
  EXPECT_EQ(mh.value("cycle_time"), 0.0);
  // (the residual stretch of an open-loop run takes the steps' points, no search inside)
  EXPECT_LE(mh.value("residual_rope_angle_peak"), mh.value("largest_rope_angle"));
  EXPECT_GT(mh.value("residual_rope_angle_peak"), 0.9 * mh.value("largest_rope_angle"));
  EXPECT_GT(mh.value("largest_rope_angle"), mh.value("largest_sway"));  // out of the plane too
  // the planar run's outputs have none of them; the slewing run's all but the vehicle's,
  // which a [vehicle] table adds, and the load-sensing supply's, which a slewing crane on
  // the paper's drive has not
  Scenario on_vehicle = s;
  on_vehicle.vehicle.enabled = true;
  for (const MeasureInfo& i : measure_table()) {
    EXPECT_EQ(measure_applies(i, paper_scenario()), !i.slewing && !i.load_sensing) << i.name;
    EXPECT_EQ(measure_applies(i, s), !i.vehicle && !i.load_sensing) << i.name;
    EXPECT_EQ(measure_applies(i, on_vehicle), !i.load_sensing) << i.name;
  }
}

}  // namespace
}  // namespace jibsim

namespace jibsim {
namespace {

// holding_forces (the statics of the dynamic coefficients and the feed-forward's load
// compensation) of a slewing scenario: the slewing crane's state is 13 entries, and at rest
// with the slew locked and the cargo below the tip its statics in the boom plane are the
// planar crane's, at any pose and slew angle
TEST(SlewingRun, HoldingForcesOfTheSlewingCraneAreThePlanarStatics) {
  Scenario planar;
  Scenario s = slewing(planar);
  s.initial.phi = 0.7;
  for (const std::array<double, 3>& pose : {std::array<double, 3>{-0.3, -1.2, 1.0}, {0.4, -0.2, 1.6}, {1.1, 0.3, 0.6}}) {
    const std::array<double, 3> f = holding_forces(s, pose[0], pose[1], pose[2]);
    const std::array<double, 3> p = holding_forces(planar, pose[0], pose[1], pose[2]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], p[i], 1e-12 * std::abs(p[i])) << i;
  }
}

TEST(SlewingRun, EveryColumnOfAScenarioIsFoundByNameWithItsUnit) {
  // find_column answers for every column any trajectory.csv can have (the report reads a
  // trajectory's units through it); a name no list has is not found
  const Scenario s = slewing(paper_scenario());
  EXPECT_EQ(&trajectory_columns(s), &trajectory_columns(s));  // built once, kept
  for (const Column& c : trajectory_columns(s)) {
    const Column* found = find_column(c.name);
    ASSERT_NE(found, nullptr) << c.name;
    EXPECT_STREQ(found->unit, c.unit) << c.name;
    EXPECT_EQ(found->group, c.group) << c.name;
  }
  EXPECT_EQ(find_column("tip_world_w"), nullptr);
  EXPECT_EQ(find_column(""), nullptr);
}

TEST(SlewingRun, CycleTimeEndsWithTheSlewValvesClosingRamp) {
  // the cylinders' valves shut, the slew valve opened and closed again: the move is over
  // at the end of the slew valve's closing ramp, a corner the run stops at, and the
  // residual measures are taken after it
  Scenario s = held(0.0, 0.0, 0.0, 0.0);
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 0.6}, {3.0, 0.6}, {3.5, 0.0}};
  s.solver.t_end = 6.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  expect_physical(s, r);
  const Measures m = measure_run(s, r);
  EXPECT_NEAR(m.value("cycle_time"), 3.5, 1e-12);
  EXPECT_NEAR(cycle_time(r.samples), 3.5, 1e-12);
  EXPECT_NEAR(valve_close_time(r.samples, kSlewValve), 3.5, 1e-12);
  // the cargo swings after the stop; the residual peak is the largest rope angle after it
  double after = 0.0;
  for (const Sample& x : r.samples)
    if (x.t >= 3.5) after = std::max(after, x.rope_angle);
  EXPECT_GT(after, 1e-3);
  EXPECT_GE(m.value("residual_rope_angle_peak"), after);
  EXPECT_LE(m.value("residual_rope_angle_peak"), after * (1.0 + 1e-3));
  // a planar crane's samples have no slew valve: it never counts as open
  EXPECT_FALSE(std::isnan(valve_opening(r.samples.front(), kSlewValve)));
  Sample planar = r.samples.back();
  planar.opening_slew = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(all_valves_closed(planar));
  planar.opening[1] = 0.2;
  EXPECT_FALSE(all_valves_closed(planar));
}

}  // namespace
}  // namespace jibsim
