// test_stability_dynamics.cpp - the stability against overturning over a run (docs/MODEL.md
// Part IV, §30-§31), each output against a relation of its own: the margin of a cargo
// swinging on a held crane oscillates at the pendulum's period (in the boom plane) or at
// half of it (across the plane); a slew stopped hard takes the margin below the static one
// at the same pose; the support reactions carry the weights and the vertical inertial
// forces, these from the world points' accelerations by finite differences; the margin of
// a sample at rest is the static moment balance of (T3) and 1 at the stability capacity,
// where the machine's centre of gravity lies on the tipping edge; that centre of gravity
// times the total weight is the masses' moments at their world points;
// the vehicle's measures are the extremes and first instants of their columns; without a
// [vehicle] table none of it is computed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/model/stability.hpp"
#include "jibsim/ode/sample.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

// a light vehicle on a square of outriggers around the slewing axis, small enough that the
// paper's crane reaches outside it at any slew angle (a finite margin about some edge)
Vehicle square_vehicle() {
  Vehicle v;
  v.mass = 2500.0;
  v.cg = Vec3(-0.3, 0.1, -0.8);
  v.supports = {{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}};
  v.ground = -1.6;
  return v;
}

// the paper's scenario on the slewing column, on `v`
Scenario on_vehicle(Scenario s, const Vehicle& v = square_vehicle()) {
  s.slewing = paper_slewing();
  s.slewing.enabled = true;
  s.vehicle = v;
  s.vehicle.enabled = true;
  check_vehicle(s.vehicle, "test");
  return s;
}

// every valve shut, the slew too: the crane held, the cargo hanging from a fixed tip
Scenario held(double nu, double psi) {
  Scenario s = on_vehicle(paper_scenario());
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.initial.alpha_dot = s.initial.beta_dot = s.initial.u3_dot = 0.0;
  s.initial.nu = nu, s.initial.psi = psi;
  s.solver.rtol = 1e-10;
  s.solver.atol = 1e-12;
  return s;
}

Vec6 coordinates(const Sample& m) {
  Vec6 q;
  q << m.alpha, m.beta, m.u3, m.nu, m.phi, m.psi;
  return q;
}

// the margin of the loads at rest at pose q (the cargo hanging still): (T10) of the
// bearing's static loads
double static_margin(const Scenario& s, const Vec6& q) {
  const BearingLoads L = bearing_loads(s.crane, s.slewing, q, Vec6::Zero(), Vec6::Zero());
  return stability_margin(support_polygon(s.vehicle), weight_wrench(s.vehicle, s.slewing, s.crane.g), bearing_wrench(s.vehicle, L, q[4])).margin;
}

// the instants of the local minima of the margin over the samples, each refined by the
// parabola through the least sample and its neighbours [s]
std::vector<double> margin_minima(const std::vector<Sample>& v) {
  std::vector<double> t;
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    const double a = v[k - 1].stability_margin, b = v[k].stability_margin, c = v[k + 1].stability_margin;
    if (b < a && b <= c) {
      const double h = v[k + 1].t - v[k].t;
      t.push_back(v[k].t + 0.5 * h * (a - c) / (a - 2.0 * b + c));
    }
  }
  return t;
}

// the mean spacing of the minima, the first left out (the swing's start) [s]
double period_of_minima(const std::vector<double>& t) {
  EXPECT_GE(t.size(), 5u);
  if (t.size() < 3) return 0.0;
  return (t.back() - t[1]) / static_cast<double>(t.size() - 2);
}

TEST(StabilityDynamics, TheMarginOfACargoSwingingOnAHeldCraneHasThePendulumsPeriod) {
  // The crane held and the slew shut, the tip stands still; the bearing's loads are the
  // sections' weights and the rope's pull at the tip, T = m4 (g cos theta + l3 theta_dot^2)
  // along the rope. At phi = 0 the boom faces edge 1 (x = 1, along y), which is the
  // margin's edge for a small swing.
  // In the boom plane (nu = A cos w t): the pull's horizontal part T sin nu, along x and
  // odd in nu, turns the machine about edge 1 with the tip's height above the ground as
  // lever; to first order in A the overturning moment is O0 + c nu, so the margin has one
  // minimum per swing: the period of the pendulum, 2 pi sqrt(l3 / g) (1 + A^2 / 16 + ...).
  // Across the plane (psi = A cos w t, nu = 0): the horizontal part is along y, parallel
  // to edge 1, and has no moment about it; the vertical part T cos psi, even in psi, varies
  // as cos 2 w t: one minimum per half swing, half the pendulum's period.
  constexpr double kAmplitude = 0.05;  // rad: the amplitude correction A^2 / 16 is 1.6e-4
  constexpr double kRel = 1e-2;
  for (const bool in_plane : {true, false}) {
    Scenario s = held(in_plane ? kAmplitude : 0.0, in_plane ? 0.0 : kAmplitude);
    const double pendulum =
        2.0 * std::numbers::pi * std::sqrt(s.crane.l3 / s.crane.g) * (1.0 + kAmplitude * kAmplitude / 16.0);
    s.solver.t_end = 6.5 * pendulum;
    const SimulationResult r = simulate(s);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    for (const Sample& m : r.samples) {
      ASSERT_TRUE(std::isfinite(m.stability_margin)) << m.t;
      EXPECT_EQ(m.stability_edge, 1.0) << m.t;
    }
    const double period = period_of_minima(margin_minima(r.samples));
    EXPECT_NEAR(period / (in_plane ? pendulum : 0.5 * pendulum), 1.0, kRel) << (in_plane ? "nu" : "psi");
    // the swing moves the margin about its static value at the pose
    Vec6 hanging = coordinates(r.samples.front());
    hanging[3] = hanging[5] = 0.0;
    const double still = static_margin(s, hanging);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Sample& m : r.samples) lo = std::min(lo, m.stability_margin), hi = std::max(hi, m.stability_margin);
    EXPECT_LT(lo, still);
    if (in_plane) EXPECT_GT(hi, still);
  }
}

TEST(StabilityDynamics, ASlewStoppedHardGivesASmallerMarginThanTheStaticOneAtThatPose) {
  // the cylinders held, the slew opened by a short ramp and shut by one: the shut valve
  // locks the slew at once, the cargo swings on across the boom plane, and the rope's pull
  // at the bottom of each swing (m4 (g + l3 psi_dot^2)) exceeds the static one
  Scenario s = held(0.0, 0.0);
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.2, 0.0}, {0.21, 0.8}, {1.5, 0.8}, {1.51, 0.0}};
  s.solver.t_end = 4.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Sample& end = r.samples.back();
  ASSERT_EQ(end.phi_dot, 0.0);
  ASSERT_GT(std::abs(end.phi), 0.1);
  // the static margin at the pose the slew stopped at, the cargo hanging still
  Vec6 q = coordinates(end);
  q[3] = q[5] = 0.0;
  const double still = static_margin(s, q);
  double after = std::numeric_limits<double>::infinity();
  for (const Sample& m : r.samples)
    if (m.t > 1.51) after = std::min(after, m.stability_margin);
  EXPECT_LT(after, still);
  // before the slew opens the crane is at rest: the static margin at the start pose
  const Sample& first = r.samples.front();
  EXPECT_NEAR(first.stability_margin, static_margin(s, coordinates(first)), 1e-12 * first.stability_margin);
  // the run's measure is the least margin in continuous time, on the column's edge there
  ASSERT_TRUE(r.measures);
  double least = std::numeric_limits<double>::infinity(), edge = -1.0;
  for (const Sample& m : r.samples)
    if (m.stability_margin < least) least = m.stability_margin, edge = m.stability_edge;
  const Measures& mm = *r.measures;
  EXPECT_LE(mm.value("smallest_stability_margin"), least);
  EXPECT_NEAR(mm.value("smallest_stability_margin"), least, 1e-4 * least);
  EXPECT_EQ(mm.value("smallest_stability_margin_edge"), edge);
  EXPECT_GE(mm.value("t_smallest_stability_margin"), 0.0);
}

// the vertical acceleration of a world point p(q) along the sample's motion: d^2/ds^2 of
// p(q + s q_dot + s^2/2 q_ddot) at s = 0, by central differences at h, h/2, h/4, twice
// Richardson-extrapolated: truncation O(h^6), which the start's accelerations of the jump
// of (23) (u3_ddot ~ 300 m/s^2) need; rounding about 1e-16 |z| / (h/4)^2, 5e-9 m/s^2 [m/s^2]
template <class Point>
double vertical_acceleration(const Vec6& q, const Vec6& qd, const Vec6& qdd, Point&& point) {
  auto z = [&](double s) { return point(Vec6(q + s * qd + 0.5 * s * s * qdd)); };
  auto second = [&](double h) { return (z(h) - 2.0 * z(0.0) + z(-h)) / (h * h); };
  constexpr double kH = 1e-3;
  const double d1 = second(kH), d2 = second(0.5 * kH), d4 = second(0.25 * kH);
  const double r1 = (4.0 * d2 - d1) / 3.0, r2 = (4.0 * d4 - d2) / 3.0;
  return (16.0 * r2 - r1) / 15.0;
}

TEST(StabilityDynamics, TheSupportReactionsCarryTheWeightsAndTheVerticalInertialForces) {
  // The relation: the chassis, the column and the jib system with the cargo, as one
  // system, stand on the supports; vertically, sum R_k = (m_v + m_c) g + sum_i m_i (g +
  // z_i''), i over the three sections (at their centres c1, c2, c3) and the cargo, z_i''
  // their vertical accelerations (the vehicle does not move; the column turns about its
  // axis, its centre of gravity on it). The sample's reactions come from the bearing's
  // axial force (S12), which holds the slewing parts' dynamics; here the accelerations come
  // from the world points alone. The paper's motion with the slew turning and stopping, on
  // the default truck (paper_vehicle), which it does not tip.
  Scenario s = on_vehicle(paper_scenario(), paper_vehicle());
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 0.6}, {3.0, 0.6}, {3.5, 0.0}};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Crane& c = s.crane;
  const Vehicle& v = s.vehicle;
  const int n = static_cast<int>(v.supports.size());
  double largest_inertial = 0.0;
  for (const Sample& m : r.samples) {
    const Vec6 q = coordinates(m);
    Vec6 qd, qdd;
    qd << m.alpha_dot, m.beta_dot, m.u3_dot, m.nu_dot, m.phi_dot, m.psi_dot;
    qdd << m.alpha_ddot, m.beta_ddot, m.u3_ddot, m.nu_ddot, m.phi_ddot, m.psi_ddot;
    double inertial = 0.0;
    const double masses[4] = {c.m1, c.m2, c.m3, c.m4};
    for (int i = 0; i < 4; ++i)
      inertial += masses[i] * vertical_acceleration(q, qd, qdd, [&](const Vec6& x) {
                    const WorldPoints p = world_points(c, s.slewing, x);
                    const Vec3* at[4] = {&p.c1, &p.c2, &p.c3, &p.cargo};
                    return at[i]->z();
                  });
    const double weight = (v.mass + s.slewing.column_mass + c.m1 + c.m2 + c.m3 + c.m4) * c.g;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += m.support_reaction[k];
    for (int k = n; k < kMaxSupports; ++k) EXPECT_TRUE(std::isnan(m.support_reaction[k])) << k;
    EXPECT_NEAR(sum, weight + inertial, 1e-9 * weight) << m.t;
    largest_inertial = std::max(largest_inertial, std::abs(inertial));
  }
  // the motion's inertial forces are many times the tolerance
  EXPECT_GT(largest_inertial, 1e3 * 1e-9 * (v.mass + c.m1 + c.m2 + c.m3 + c.m4) * c.g);
}

TEST(StabilityDynamics, TheMarginAtRestIsTheStaticMomentBalanceAndOneAtTheCapacity) {
  // the held crane at rest slewed to 0.7 rad: the margin column against the moment balance
  // about every edge of (T3), S_k = g (m_v delta_k(c_v) + m_c delta_k(0)), O_k = -g sum_i
  // m_i delta_k(p_i) over the sections' centres and the cargo below the tip; then the cargo
  // of the stability capacity (stability_factor 1) puts the margin at 1 on the tipping edge
  for (const bool at_capacity : {false, true}) {
    Scenario s = held(0.0, 0.0);
    s.initial.phi = 0.7;
    s.solver.t_end = 0.01;
    s.vehicle.stability_factor = 1.0;
    const Vec6 q(s.initial.alpha, s.initial.beta, s.initial.u3, 0.0, s.initial.phi, 0.0);
    const StabilityCapacity cap = stability_capacity(s.crane, s.slewing, s.vehicle, q);
    if (at_capacity) s.crane.m4 = cap.capacity;
    const SimulationResult r = simulate(s);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    const Crane& c = s.crane;
    const Vehicle& v = s.vehicle;
    const WorldPoints p = world_points(c, s.slewing, q);
    double margin = std::numeric_limits<double>::infinity();
    int edge = -1;
    const std::vector<SupportEdge> edges = support_polygon(v);
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const SupportEdge& e = edges[k];
      const double S = c.g * (v.mass * inside_distance(e, v.cg.head<2>()) +
                              s.slewing.column_mass * inside_distance(e, Vec2::Zero()));
      const double O = -c.g * (c.m1 * inside_distance(e, p.c1.head<2>()) +
                               c.m2 * inside_distance(e, p.c2.head<2>()) +
                               c.m3 * inside_distance(e, p.c3.head<2>()) +
                               c.m4 * inside_distance(e, p.cargo.head<2>()));
      if (O > 0.0 && S / O < margin) margin = S / O, edge = static_cast<int>(k);
    }
    ASSERT_GE(edge, 0);
    for (const Sample& m : r.samples) {
      EXPECT_NEAR(m.stability_margin, margin, 1e-12 * margin) << m.t;
      EXPECT_EQ(m.stability_edge, edge) << m.t;
      // the machine's centre of gravity: inside every edge exactly when the margin is
      // above 1; at the capacity on the tipping edge's line
      const Vec2 cg(m.machine_cg_x, m.machine_cg_y);
      bool inside = true;
      for (const SupportEdge& e : edges) inside = inside && inside_distance(e, cg) > 0.0;
      if (!at_capacity) EXPECT_EQ(inside, m.stability_margin > 1.0) << m.t;
      if (at_capacity) {
        EXPECT_NEAR(m.stability_margin, 1.0, 1e-12) << m.t;
        EXPECT_EQ(m.stability_edge, cap.tipping_edge) << m.t;
        const SupportEdge& e = edges[cap.tipping_edge];
        EXPECT_NEAR(inside_distance(e, cg), 0.0, 1e-12 * (e.to - e.from).norm()) << m.t;
      }
    }
  }
}

TEST(StabilityDynamics, TheVehiclesMeasuresAreTheExtremesAndFirstInstantsOfTheirColumns) {
  // the paper's motion with the slew turning, on the light vehicle (it tips as the motion
  // starts: every reaction 0), on the default truck and on a heavy vehicle centred on the
  // axis (no support lifts)
  Vehicle heavy = square_vehicle();
  heavy.mass = 60000.0;
  heavy.cg = Vec3(0.0, 0.0, -0.8);
  bool lifted_somewhere = false, stayed_somewhere = false;
  for (const Vehicle& v : {square_vehicle(), paper_vehicle(), heavy}) {
    Scenario s = on_vehicle(paper_scenario(), v);
    s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 0.6}, {3.0, 0.6}, {3.5, 0.0}};
    const SimulationResult r = simulate(s);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    ASSERT_TRUE(r.measures);
    const Measures& mm = *r.measures;
    const int n = static_cast<int>(v.supports.size());
    // the first sample with a support's reaction 0, and the largest reaction, by hand
    double t_lift = std::numeric_limits<double>::quiet_NaN(), t_before = 0.0;
    int lifted = -1;
    double largest = -1.0;
    int largest_k = -1;
    for (std::size_t j = 0; j < r.samples.size(); ++j) {
      const Sample& m = r.samples[j];
      if (at_valve_instant(m)) continue;  // the rule of valve instants (measures.hpp): the loads jump
      for (int k = 0; k < n; ++k) {
        if (std::isnan(t_lift) && m.support_reaction[k] == 0.0) {
          t_lift = m.t, lifted = k, t_before = j ? r.samples[j - 1].t : m.t;
        }
        if (m.support_reaction[k] > largest) largest = m.support_reaction[k], largest_k = k;
      }
    }
    if (std::isnan(t_lift)) {
      stayed_somewhere = true;
      EXPECT_TRUE(std::isnan(mm.value("first_lift_off")));
      EXPECT_EQ(mm.absent_reason("first_lift_off"), "no support lifts off");
      EXPECT_TRUE(std::isnan(mm.value("first_lift_off_support")));
    } else {
      lifted_somewhere = true;
      EXPECT_LE(mm.value("first_lift_off"), t_lift);
      EXPECT_GE(mm.value("first_lift_off"), t_before);
      EXPECT_EQ(mm.value("first_lift_off_support"), lifted);
    }
    EXPECT_GE(mm.value("largest_support_reaction"), largest);
    EXPECT_NEAR(mm.value("largest_support_reaction"), largest, 1e-4 * largest);
    EXPECT_EQ(mm.value("largest_support_reaction_support"), largest_k);
    // every vehicle measure is one of this scenario's
    for (const MeasureInfo& i : measure_table())
      if (i.vehicle) EXPECT_TRUE(measure_applies(i, s)) << i.name;
  }
  EXPECT_TRUE(lifted_somewhere);
  EXPECT_TRUE(stayed_somewhere);
}

TEST(StabilityDynamics, TheMachineCgColumnsTimesTheWeightAreTheMassesMomentsAtTheirWorldPoints) {
  // the paper's motion with the slew turning: at every sample machine_cg_x, _y times the
  // total weight (the cargo's times f) is the sum of each mass's weight times its world x,
  // y, the sections' centres and the tip from world_points of the sample's coordinates,
  // the cargo below the tip, the column on the axis (weight, no moment)
  Scenario s = on_vehicle(paper_scenario());
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 0.6}, {3.0, 0.6}, {3.5, 0.0}};
  s.vehicle.stability_factor = 1.4;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Column* cx = find_column("machine_cg_x");
  const Column* cy = find_column("machine_cg_y");
  ASSERT_TRUE(cx && cy);
  EXPECT_EQ(std::string(cx->unit), "m");
  EXPECT_EQ(std::string(cy->unit), "m");
  const Crane& c = s.crane;
  const Vehicle& v = s.vehicle;
  const double f = v.stability_factor;
  const double W = c.g * (v.mass + s.slewing.column_mass + c.m1 + c.m2 + c.m3 + f * c.m4);
  double y_lo = INFINITY, y_hi = -INFINITY;
  for (const Sample& m : r.samples) {
    const WorldPoints p = world_points(c, s.slewing, coordinates(m));
    const Vec2 moment = c.g * (v.mass * v.cg.head<2>() + c.m1 * p.c1.head<2>() + c.m2 * p.c2.head<2>() +
                               c.m3 * p.c3.head<2>() + f * c.m4 * p.tip.head<2>());
    constexpr double kRound = 1e-12;  // a sum of six products in double, relative to its largest term
    const double scale = W * (1.0 + p.tip.head<2>().norm());
    EXPECT_NEAR(cx->get(m) * W, moment.x(), kRound * scale) << m.t;
    EXPECT_NEAR(cy->get(m) * W, moment.y(), kRound * scale) << m.t;
    y_lo = std::min(y_lo, cy->get(m)), y_hi = std::max(y_hi, cy->get(m));
  }
  // the slew carries the point round: the relation is tested over a path, not a point
  EXPECT_GT(y_hi - y_lo, 0.1);
}

TEST(StabilityDynamics, AVehicleAddsTheMarginItsEdgeAndOneReactionPerSupport) {
  // after the slewing crane's columns: stability_margin, stability_edge,
  // support_reaction_k for the scenario's supports and machine_cg_x, _y, each column its
  // sample's field
  Scenario slew = paper_scenario();
  slew.slewing = paper_slewing();
  slew.slewing.enabled = true;
  Vehicle five = square_vehicle();
  five.supports = {{-1.0, -1.0}, {1.0, -1.0}, {1.5, 0.0}, {1.0, 1.0}, {-1.0, 1.0}};
  const Scenario s = on_vehicle(paper_scenario(), five);
  const std::vector<Column>& with = trajectory_columns(s);
  const std::vector<Column>& without = trajectory_columns(slew);
  ASSERT_EQ(with.size(), without.size() + 2 + 5 + 2);
  for (std::size_t k = 0; k < without.size(); ++k) EXPECT_EQ(with[k].name, without[k].name);
  std::vector<std::string> names;
  for (std::size_t k = without.size(); k < with.size(); ++k) {
    names.push_back(with[k].name + "[" + with[k].unit + "]");
    EXPECT_EQ(with[k].group, ColumnGroup::vehicle);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"stability_margin[1]", "stability_edge[1]", "support_reaction_0[N]",
                                             "support_reaction_1[N]", "support_reaction_2[N]",
                                             "support_reaction_3[N]", "support_reaction_4[N]", "machine_cg_x[m]",
                                             "machine_cg_y[m]"}));
  Sample m{};
  m.stability_margin = 1.5, m.stability_edge = 2.0;
  for (int k = 0; k < kMaxSupports; ++k) m.support_reaction[k] = 100.0 * (k + 1);
  const std::size_t b = without.size();
  EXPECT_EQ(with[b].get(m), 1.5);
  EXPECT_EQ(with[b + 1].get(m), 2.0);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(with[b + 2 + k].get(m), 100.0 * (k + 1));
  m.machine_cg_x = 0.25, m.machine_cg_y = -0.5;
  EXPECT_EQ(with[b + 7].get(m), 0.25);
  EXPECT_EQ(with[b + 8].get(m), -0.5);
  // every column a vehicle can have is found by name, none past kMaxSupports
  EXPECT_NE(find_column("support_reaction_" + std::to_string(kMaxSupports - 1)), nullptr);
  EXPECT_EQ(find_column("support_reaction_" + std::to_string(kMaxSupports)), nullptr);
}

TEST(StabilityDynamics, WithoutAVehicleNothingOfItIsComputed) {
  // the slewing crane without a [vehicle] table and the planar crane: NaN, the measures
  // absent and none of the scenario's
  Scenario slew = paper_scenario();
  slew.slewing = paper_slewing();
  slew.slewing.enabled = true;
  for (const Scenario& s : {paper_scenario(), slew}) {
    const SimulationResult r = simulate(s);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    for (const Sample& m : r.samples) {
      EXPECT_TRUE(std::isnan(m.stability_margin) && std::isnan(m.stability_edge)) << m.t;
      for (const double x : m.support_reaction) EXPECT_TRUE(std::isnan(x)) << m.t;
      EXPECT_TRUE(std::isnan(m.machine_cg_x) && std::isnan(m.machine_cg_y)) << m.t;
    }
    ASSERT_TRUE(r.measures);
    for (const MeasureInfo& i : measure_table())
      if (i.vehicle) {
        EXPECT_FALSE(measure_applies(i, s)) << i.name;
        EXPECT_TRUE(std::isnan(r.measures->value(i.name))) << i.name;
      }
  }
}

TEST(StabilityDynamics, AMachineThatTipsIsNotPhysicalAndSaysAboutWhichEdge) {
  // the paper's motion with the slew turning: on the light vehicle the margin falls
  // below 1 (the machine tips, which the model, holding it on its supports, does not
  // cover); on a heavy vehicle centred on the axis it stays above
  Vehicle heavy = square_vehicle();
  heavy.mass = 60000.0;
  heavy.cg = Vec3(0.0, 0.0, -0.8);
  for (const Vehicle& v : {square_vehicle(), heavy}) {
    Scenario s = on_vehicle(paper_scenario(), v);
    s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 0.6}, {3.0, 0.6}, {3.5, 0.0}};
    const SimulationResult r = simulate(s);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    const Measures m = measure_run(s, r);
    const double margin = m.value("smallest_stability_margin");
    const RunPhysics p = run_physics(s, m);
    int tips = 0;
    for (const std::string& w : p.reasons)
      if (w.find("the machine tips") != std::string::npos) {
        ++tips;
        const int k = static_cast<int>(m.value("smallest_stability_margin_edge"));
        EXPECT_NE(w.find(fmt::format("about edge {} (support {} to support {})", k, k, (k + 1) % 4)),
                  std::string::npos)
            << w;
        EXPECT_NE(w.find(fmt::format("falls to {:.4g}", margin)), std::string::npos) << w;
      }
    if (v.mass == heavy.mass) {
      ASSERT_GT(margin, 1.0);
      EXPECT_EQ(tips, 0);
    } else {
      ASSERT_LT(margin, 1.0);
      EXPECT_EQ(tips, 1);
      EXPECT_FALSE(p.physical);
    }
  }
  // what a physical run stayed within names the supports on a vehicle only
  EXPECT_NE(physical_checks(true).find("the vehicle on its supports"), std::string::npos);
  EXPECT_EQ(physical_checks(false).find("supports"), std::string::npos);
}

}  // namespace
}  // namespace jibsim
