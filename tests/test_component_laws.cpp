// test_component_laws.cpp - each component law of the compressible hydraulics
// (docs/MODEL.md §14) by its own equation, written here independently of
// src/model/hydraulics.cpp: the relief valves, the metering edges of the 4/3 valve (the
// orifice law and valve_law = "paper"), the leakage across the piston and the friction.
//
// Each law is checked twice: `chamber_state` (and `friction_force`) at chosen states, the
// flows and the pressure rates K / V (net flow) against the equations; and one
// simulation to steady state in which the law alone decides the result: a telescope held
// at its end stop with its valve open, where the relief passes what the valve lets in,
// and the same with leakage, where the piston passes what the rod side drains.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "jibsim/model/hydraulics.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

// the laws below evaluate the same formulas in another order: rounding only
constexpr double kLawRel = 1e-12;

// a cylinder of the paper's telescope size, extending, its chamber geometry at 1 m
struct Bench {
  Cylinder cyl;
  Hydraulics hyd;
  ChamberGeometry geo;
  double u = 1.0;  // inside the stroke [m]
};
Bench bench(Direction d = Direction::extend) {
  Bench b;
  b.cyl.area = 1.85e-3;
  b.cyl.qmax = 1.0e-4;
  b.cyl.direction = d;
  b.cyl.relief_pressure_a = 25e6;
  b.cyl.relief_pressure_b = 24e6;
  b.geo = chamber_geometry(b.cyl, b.u);
  return b;
}

// K_eff of docs/MODEL.md §14, no air: 1/K = 1/K_oil + 1/K_hose + 1/K_steel
double k_eff(const Hydraulics& h) {
  return 1.0 / (1.0 / h.oil_bulk_modulus + 1.0 / h.hose_bulk_modulus + 1.0 / h.steel_bulk_modulus);
}
// the chamber volumes of §14
double volume_a(const Bench& b) { return b.cyl.dead_volume_a + b.geo.area_a * (b.u - b.geo.u_retracted); }
double volume_b(const Bench& b) {
  return b.cyl.dead_volume_b + b.geo.area_b * (b.geo.stroke - (b.u - b.geo.u_retracted));
}

// the orifice characteristic phi(dp / dp_n): sgn sqrt beyond the laminar band
// |dp| < p_lam, inside it the odd cubic meeting sqrt in value and slope at r = eps =
// p_lam / dp_n: phi(r) = (5 r / eps^(1/2) - r^3 / eps^(5/2)) / 4
double orifice(double dp, double dpn, double band) {
  const double r = dp / dpn, eps = band / dpn;
  if (std::abs(dp) >= band) return (r > 0 ? 1.0 : -1.0) * std::sqrt(std::abs(r));
  return (5.0 * r / std::sqrt(eps) - r * r * r / std::pow(eps, 2.5)) / 4.0;
}

// the relief flow Q_r = Qmax / p_ov R(p - p_set; p_lam): shut below the setting,
// d^2 / (2 w) across the onset, d - w / 2 beyond
double relief(const Bench& b, double p, double setting) {
  const double d = p - setting, w = b.hyd.laminar_pressure;
  const double ramp = d <= 0 ? 0.0 : d < w ? d * d / (2 * w) : d - w / 2;
  return b.cyl.qmax / b.hyd.relief_override * ramp;
}

TEST(ComponentLaws, ReliefValvesPassTheirRampOfTheExcessPressure) {
  const Bench b = bench();
  const double K = k_eff(b.hyd), va = volume_a(b), vb = volume_b(b);
  // valve closed, rod at rest: only the reliefs change the pressures
  for (double excess : {-1e6, -1.0, 0.0, 2e4, 5e4, 1e5, 3e5, 1e6, 1.05e6, 4e6}) {
    SCOPED_TRACE(excess);
    for (int side = 0; side < 2; ++side) {
      const double pa = side == 0 ? b.cyl.relief_pressure_a + excess : 5e6;
      const double pb = side == 1 ? b.cyl.relief_pressure_b + excess : 2e6;
      const ChamberState c = chamber_state(b.cyl, b.hyd, b.geo, 0.0, b.u, 0.0, pa, pb);
      const double qra = relief(b, pa, b.cyl.relief_pressure_a), qrb = relief(b, pb, b.cyl.relief_pressure_b);
      EXPECT_NEAR(c.q_relief, qra + qrb, kLawRel * b.cyl.qmax);
      EXPECT_NEAR(c.pa_dot, -K / va * qra, kLawRel * K / va * b.cyl.qmax);
      EXPECT_NEAR(c.pb_dot, -K / vb * qrb, kLawRel * K / vb * b.cyl.qmax);
      EXPECT_EQ(c.qa, 0.0);
      EXPECT_EQ(c.qb, 0.0);
    }
  }
  // at p_ov (plus half the onset) above the setting a relief passes exactly Qmax
  const double p = b.cyl.relief_pressure_a + b.hyd.relief_override + 0.5 * b.hyd.laminar_pressure;
  EXPECT_NEAR(chamber_state(b.cyl, b.hyd, b.geo, 0.0, b.u, 0.0, p, 2e6).q_relief, b.cyl.qmax, kLawRel * b.cyl.qmax);
}

TEST(ComponentLaws, MeteringEdgesFollowTheOrificeLaw) {
  // e > 0 connects P-A and B-T, e < 0 P-B and A-T, each edge Qmax |e| phi(dp / (pn - pT));
  // with tank_edge_drop dp_T the edges to tank Qmax |e| phi(dp / dp_T) (24b)
  for (double tank_edge_drop : {0.0, 2e6})
  for (Direction d : {Direction::extend, Direction::retract}) {
    Bench b = bench(d);
    b.cyl.tank_edge_drop = tank_edge_drop;
    const Hydraulics& h = b.hyd;
    const double dpn = h.pn - h.tank_pressure, band = h.laminar_pressure;
    const double dpt = tank_edge_drop > 0.0 ? tank_edge_drop : dpn;
    const double sense = d == Direction::extend ? 1.0 : -1.0;
    const double K = k_eff(h), va = volume_a(b), vb = volume_b(b);
    struct Case {
      double opening, pa, pb, u_dot;
    };
    // drops beyond the band, inside it (pA and pB 3e4 and 6e4 from supply or tank), and
    // a chamber above the supply (flow back into the supply line)
    for (const Case& k : std::vector<Case>{{1.0, 5e6, 3e6, 0.02},
                                          {0.3, 12e6, 0.8e6, -0.01},
                                          {-0.7, 4e6, 9e6, 0.0},
                                          {0.5, h.pn - 3e4, h.tank_pressure + 6e4, 0.0},
                                          {-0.5, h.tank_pressure + 3e4, h.pn - 6e4, 0.0},
                                          {0.8, 22e6, 1e6, 0.0}}) {
      SCOPED_TRACE(testing::Message() << "direction " << sense << " opening " << k.opening << " pA " << k.pa
                                      << " pB " << k.pb);
      const ChamberState c = chamber_state(b.cyl, h, b.geo, k.opening, b.u, k.u_dot, k.pa, k.pb);
      const double e = sense * k.opening;
      auto q = [&](double dp) { return b.cyl.qmax * orifice(dp, dpn, band); };
      auto q_t = [&](double dp) { return b.cyl.qmax * orifice(dp, dpt, band); };
      const double qa = e > 0 ? e * q(h.pn - k.pa) : e * q_t(k.pa - h.tank_pressure);
      const double qb = e > 0 ? -e * q_t(k.pb - h.tank_pressure) : -e * q(h.pn - k.pb);
      EXPECT_NEAR(c.qa, qa, kLawRel * b.cyl.qmax);
      EXPECT_NEAR(c.qb, qb, kLawRel * b.cyl.qmax);
      // the pressure rates of the net flows into each chamber
      EXPECT_NEAR(c.pa_dot, K / va * (qa - b.geo.area_a * k.u_dot), kLawRel * K / va * b.cyl.qmax);
      EXPECT_NEAR(c.pb_dot, K / vb * (qb + b.geo.area_b * k.u_dot), kLawRel * K / vb * b.cyl.qmax);
    }
    // a fully open edge to tank passes Qmax at dp_T (past the laminar band)
    const double sense_a = -sense;  // the opening that connects A-T
    EXPECT_NEAR(chamber_state(b.cyl, h, b.geo, sense_a, b.u, 0.0, h.tank_pressure + dpt, 1e6).qa, -b.cyl.qmax,
                kLawRel * b.cyl.qmax);
  }
}

TEST(ComponentLaws, ThePaperValveLawGivesTheWorkingChamberQmaxTimesOneMinusPSquared) {
  // valve_law = "paper": the pressurised chamber takes Qmax |e| (1 - p |p| / pn^2), the
  // other drains to tank through its orifice edge
  Bench b = bench();
  b.hyd.valve_law = ValveLaw::paper;
  const Hydraulics& h = b.hyd;
  const double dpn = h.pn - h.tank_pressure;
  for (double p : {0.0, 3e6, 12e6, 19e6, 21e6}) {
    const double pb = 2e6;
    const ChamberState c = chamber_state(b.cyl, h, b.geo, 0.6, b.u, 0.0, p, pb);
    EXPECT_NEAR(c.qa, 0.6 * b.cyl.qmax * (1.0 - p * std::abs(p) / (h.pn * h.pn)), kLawRel * b.cyl.qmax) << p;
    EXPECT_NEAR(c.qb, -0.6 * b.cyl.qmax * orifice(pb - h.tank_pressure, dpn, h.laminar_pressure),
                kLawRel * b.cyl.qmax)
        << p;
  }
}

TEST(ComponentLaws, LeakagePassesItsCoefficientTimesThePressureDifference) {
  Bench b = bench();
  b.cyl.leakage = 2e-12;  // [m^3/(s Pa)]
  const double K = k_eff(b.hyd), va = volume_a(b), vb = volume_b(b);
  for (const auto& [pa, pb] : std::vector<std::pair<double, double>>{{8e6, 1e6}, {1e6, 8e6}, {5e6, 5e6}}) {
    const ChamberState c = chamber_state(b.cyl, b.hyd, b.geo, 0.0, b.u, 0.0, pa, pb);
    const double q = 2e-12 * (pa - pb);
    EXPECT_NEAR(c.q_leak, q, 1e-20);
    // A loses what B gains
    EXPECT_NEAR(c.pa_dot, -K / va * q, kLawRel * K / va * 1e-5);
    EXPECT_NEAR(c.pb_dot, K / vb * q, kLawRel * K / vb * 1e-5);
  }
}

TEST(ComponentLaws, FrictionIsViscousPlusCoulombWithTheStribeckPeak) {
  Bench b = bench();
  b.hyd.friction_velocity = 2e-3;
  b.hyd.stribeck_velocity = 3e-2;
  b.cyl.viscous_friction = 4e3;
  b.cyl.coulomb_friction = 1.5e3;
  b.cyl.static_friction = 2.5e3;
  const Hydraulics& h = b.hyd;
  for (double v : {-0.2, -0.03, -1e-3, 0.0, 5e-4, 2e-3, 0.01, 0.03, 0.1, 0.5}) {
    SCOPED_TRACE(v);
    const double r = v / h.stribeck_velocity;
    const double f = 4e3 * v + (1.5e3 + (2.5e3 - 1.5e3) * std::exp(-r * r)) * std::tanh(v / h.friction_velocity);
    EXPECT_NEAR(friction_force(b.cyl, h, v), f, kLawRel * 5e3);
    // the chamber force: pressures times areas, less the friction (inside the stroke)
    const double pa = 6e6, pb = 2e6;
    const ChamberState c = chamber_state(b.cyl, h, b.geo, 0.0, b.u, v, pa, pb);
    EXPECT_NEAR(c.force, pa * b.geo.area_a - pb * b.geo.area_b - f, kLawRel * pa * b.geo.area_a);
  }
}

// ---------------------------------------------------------------------------------------
// steady states that one law decides

// the telescope extended into its end stop (u3 = 1.05 m) with its valve fully open, the
// other valves closed, the compressible model, to t_end
Scenario telescope_at_its_stop(double t_end) {
  Scenario s;
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  Cylinder& c = s.crane.cylinders[2];
  c.spool.points = {{0.0, 0.0}, {0.1, 1.0}};
  c.retracted_length = 0.5;
  c.stroke = 0.55;
  s.solver.t_end = t_end;
  s.solver.output_dt = 0.01;
  return s;
}

// the root of f on [lo, hi] by bisection (f(lo) and f(hi) of opposite signs)
double root_of(const std::function<double(double)>& f, double lo, double hi) {
  const bool rising = f(hi) > f(lo);
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) > 0) == rising ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// means of pA3, pB3 and the relief and valve flows of cylinder 3 over the last second
// (the cargo still rocks the rod on its stop; over whole swings its speed averages out)
struct Means {
  double pa = 0, pb = 0, relief = 0, qa = 0;
};
Means last_second(const SimulationResult& r, double t_end) {
  Means m;
  int n = 0;
  for (const Sample& x : r.samples) {
    if (x.t < t_end - 1.0) continue;
    m.pa += x.pa[2], m.pb += x.pb[2], m.relief += x.q_relief[2], m.qa += x.qa[2];
    ++n;
  }
  m.pa /= n, m.pb /= n, m.relief /= n, m.qa /= n;
  return m;
}

TEST(ComponentLawsSteadyState, AtTheStopTheReliefPassesWhatTheValveLetsIn) {
  // the cap-side relief set below the supply: at the stop the P-A edge feeds the relief,
  //     Qmax sqrt((pn - p) / (pn - pT)) = Qmax / p_ov (p - p_set - p_lam / 2),
  // which fixes the cap-side pressure p by the two laws alone
  constexpr double kTEnd = 6.0;
  Scenario s = telescope_at_its_stop(kTEnd);
  Cylinder& c = s.crane.cylinders[2];
  c.relief_pressure_a = 15e6;
  const Hydraulics& h = s.crane.hydraulics;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Means m = last_second(r, kTEnd);

  const double dpn = h.pn - h.tank_pressure;
  const double p = root_of(
      [&](double x) {
        return std::sqrt((h.pn - x) / dpn) - (x - c.relief_pressure_a - 0.5 * h.laminar_pressure) / h.relief_override;
      },
      c.relief_pressure_a + h.laminar_pressure, h.pn);
  const double q = c.qmax * std::sqrt((h.pn - p) / dpn);
  std::printf("  steady cap side %.6g Pa (predicted %.6g Pa), relief %.6g m^3/s (predicted %.6g)\n", m.pa, p,
              m.relief, q);
  // about 0.5 MPa above the setting; the mean over the rocking to a few hundred Pa
  EXPECT_GT(p - c.relief_pressure_a, 0.3e6);
  EXPECT_NEAR(m.pa, p, 2e3);
  EXPECT_NEAR(m.relief, q, 2e-3 * q);
  EXPECT_NEAR(m.qa, q, 2e-3 * q);
  // the rod side drains to tank through the B-T edge: at tank pressure
  EXPECT_NEAR(m.pb, h.tank_pressure, 1e3);
}

TEST(ComponentLawsSteadyState, AtTheStopTheLeakagePassesWhatTheRodSideDrains) {
  // reliefs shut (the settings above the supply): the P-A edge feeds the leakage across
  // the piston, and the rod side drains it through the B-T edge,
  //     Qmax sqrt((pn - pA) / dpn) = c (pA - pB) = Qmax sqrt((pB - pT) / dpn)
  constexpr double kTEnd = 6.0;
  Scenario s = telescope_at_its_stop(kTEnd);
  Cylinder& c = s.crane.cylinders[2];
  c.leakage = 1e-11;  // 1e-4 m^3/s over 10 MPa: of the order of the valve's flow
  const Hydraulics& h = s.crane.hydraulics;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Means m = last_second(r, kTEnd);

  // by symmetry of the two edges pn - pA = pB - pT = x, so c (pn - pT - 2 x) = Qmax sqrt(x / dpn)
  const double dpn = h.pn - h.tank_pressure;
  const double x = root_of([&](double v) { return c.leakage * (dpn - 2 * v) - c.qmax * std::sqrt(v / dpn); },
                           h.laminar_pressure, dpn / 2);
  std::printf("  steady pA %.6g Pa, pB %.6g Pa (predicted %.6g, %.6g)\n", m.pa, m.pb, h.pn - x,
              h.tank_pressure + x);
  EXPECT_GT(x, 1e6);  // a law that decides: MPa from the supply and the tank
  EXPECT_NEAR(m.pa, h.pn - x, 2e3);
  EXPECT_NEAR(m.pb, h.tank_pressure + x, 2e3);
  EXPECT_NEAR(m.qa, c.leakage * (dpn - 2 * x), 2e-3 * c.qmax);
  EXPECT_LT(m.relief, 1e-12);
}

}  // namespace
}  // namespace jibsim
