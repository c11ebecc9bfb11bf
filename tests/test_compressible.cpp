// test_compressible.cpp - the compressible two-chamber model ([hydraulics] model =
// "compressible", docs/HYDRAULICS.md) against physics: a still start, the hydraulic
// natural frequency of a locked cylinder, the stiff-oil limit against the paper's
// model, mass balance of trapped oil, the relief valve and the end stops.
#include <gtest/gtest.h>

#include <cmath>

#include "evaluate.hpp"
#include "jibsim/hydraulics.hpp"
#include "jibsim/linkage.hpp"
#include "jibsim/simulate.hpp"

namespace jibsim {
namespace {

Scenario compressible(Scenario s = {}) {
  s.crane.hydraulics.model = "compressible";
  return s;
}

void close_all(Scenario& s) {
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
}

bool all_finite(const Sample& m) {
  const double v[] = {m.alpha, m.beta, m.u3, m.nu, m.pa[0], m.pb[0], m.pa[1], m.pb[1],
                      m.pa[2], m.pb[2], m.qa[2], m.qb[2], m.q_relief[2], m.f[2], m.energy};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// mean period from the zero crossings of x(t) - x0 (linear interpolation)
double period_of(const std::vector<Sample>& v, double (*get)(const Sample&), double x0) {
  std::vector<double> crossings;
  for (std::size_t k = 1; k < v.size(); ++k) {
    const double a = get(v[k - 1]) - x0, b = get(v[k]) - x0;
    if ((a > 0) != (b > 0)) crossings.push_back(v[k - 1].t - a * (v[k].t - v[k - 1].t) / (b - a));
  }
  if (crossings.size() < 4) return NAN;
  return 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

TEST(Compressible, ClosedValvesKeepTheStartPoseStill) {
  // the chamber pressures at t = 0 balance the holding forces, so nothing moves;
  // only rounding of the balance (about 1e-16 of the forces) drives the motion,
  // which stays far below 1e-9 rad or m over 2 s
  constexpr double kStill = 1e-9;  // [rad | m]
  Scenario s = compressible();
  close_all(s);
  s.solver.t_end = 2.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Sample& first = r.samples.front();
  for (const Sample& m : r.samples) {
    EXPECT_NEAR(m.alpha, s.initial.alpha, kStill);
    EXPECT_NEAR(m.beta, s.initial.beta, kStill);
    EXPECT_NEAR(m.u3, s.initial.u3, kStill);
    EXPECT_NEAR(m.nu, s.initial.nu, kStill);
  }
  // the loaded chambers carry the statics, the others sit at tank pressure
  const Hydraulics& h = s.crane.hydraulics;
  EXPECT_GT(first.pa[0], 7e6);  // about 8 MPa on the cap side of cylinder 1 (MODEL-NOTES)
  EXPECT_EQ(first.pb[0], h.tank_pressure);
  EXPECT_EQ(first.pa[1], h.tank_pressure);  // cylinder 2 pulls: its rod side carries
  EXPECT_GT(first.pb[1], h.tank_pressure);
}

TEST(Compressible, LockedTelescopeOscillatesAtTheHydraulicNaturalFrequency) {
  // both sections vertical (alpha = beta = -pi/2): the mass matrix does not couple the
  // telescope to the other coordinates (M_alpha_u ~ sin(beta - alpha) = 0, M_u_nu ~
  // cos(nu - beta) = 0) and gravity's stiffness has no cross terms, so to first order the
  // telescope is a mass m3 + m4 on the oil spring k_h = K (A_A^2 / V_A + A_B^2 / V_B)
  Scenario s = compressible();
  close_all(s);
  s.initial.alpha = -M_PI / 2;
  s.initial.beta = -M_PI / 2;
  s.initial.u3_dot = 1e-4;  // amplitude about 2 micrometres: linear
  s.solver.t_end = 1.0;
  s.solver.output_dt = 1e-4;
  s.solver.rtol = 1e-10;
  s.solver.atol = 1e-12;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;

  const Crane& c = s.crane;
  const ChamberGeometry g = chamber_geometries(s)[2];
  const Cylinder& cyl = c.cylinders[2];
  const double x = s.initial.u3 - g.u_retracted;
  const double va = cyl.dead_volume_a + g.area_a * x, vb = cyl.dead_volume_b + g.area_b * (g.stroke - x);
  const double k_h = c.hydraulics.effective_bulk_modulus() *
                     (g.area_a * g.area_a / va + g.area_b * g.area_b / vb);
  const double expected = 2 * M_PI * std::sqrt((c.m3 + c.m4) / k_h);
  const double period = period_of(r.samples, [](const Sample& m) { return m.u3; }, s.initial.u3);
  // issue 7: within 1 %; the linearisation error at this amplitude is far smaller
  EXPECT_NEAR(period / expected, 1.0, 1e-2) << "period " << period << " s, expected " << expected;
  RecordProperty("period_ratio", std::to_string(period / expected));
}

TEST(Compressible, StiffOilWithThePaperValveLawTendsToThePapersModel) {
  // with valve_law = "paper" the working chamber takes Q (1 - p|p| / Pn^2), the steady
  // form of (23); with a negligible return area (reverse_area = 1e-3 area) and tank
  // pressure 0 the force is p A as in (23). As K_eff grows the compressed volume
  // V p / K_eff vanishes and the run approaches the paper's: the deviation of the
  // final pose must fall about tenfold per decade of K_eff and be small at the stiffest
  Scenario paper;
  paper.solver.t_end = 2.0;
  for (Cylinder& c : paper.crane.cylinders) c.reverse_area = 1e-3 * c.area;  // unused by (23) here
  paper.crane.hydraulics.tank_pressure = 0.0;
  const SimulationResult ref = simulate(paper);
  ASSERT_TRUE(ref.status.ok()) << ref.status.message;

  auto deviation = [&](double k) {
    Scenario s = compressible(paper);
    s.crane.hydraulics.valve_law = "paper";
    s.crane.hydraulics.oil_bulk_modulus = 3 * k;
    s.crane.hydraulics.hose_bulk_modulus = 3 * k;
    s.crane.hydraulics.steel_bulk_modulus = 3 * k;  // K_eff = k
    const SimulationResult r = simulate(s);
    EXPECT_TRUE(r.status.ok()) << r.status.message;
    const Sample &a = r.samples.back(), &b = ref.samples.back();
    return std::max({std::abs(a.alpha - b.alpha), std::abs(a.beta - b.beta), std::abs(a.u3 - b.u3)});
  };
  const double d1 = deviation(1e11), d2 = deviation(1e12);
  RecordProperty("deviation_1e11", std::to_string(d1));
  RecordProperty("deviation_1e12", std::to_string(d2));
  EXPECT_LT(d2, 0.2 * d1) << d1 << " " << d2;
  EXPECT_LT(d2, 1e-4) << d2;  // of coordinates that move by about 0.5 rad or m
}

TEST(Compressible, TrappedOilKeepsItsMass) {
  // with every valve closed and no leakage the chambers exchange no oil, so
  // dp/dt = -K dV/dt / V integrates to p = p0 - K ln(V / V0) exactly; the cargo
  // swinging at nu0 = 0.3 rad shakes the boom and makes V change
  Scenario s = compressible();
  close_all(s);
  s.initial.nu = 0.3;
  s.solver.t_end = 2.0;
  s.solver.rtol = 1e-10;
  s.solver.atol = 1e-12;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::array<ChamberGeometry, 3> geo = chamber_geometries(s);
  const double K = s.crane.hydraulics.effective_bulk_modulus();
  const Sample& m0 = r.samples.front();
  double swing = 0, err = 0;
  for (const Sample& m : r.samples) {
    for (int i = 0; i < 3; ++i) {
      const Cylinder& c = s.crane.cylinders[i];
      auto va = [&](double u) { return c.dead_volume_a + geo[i].area_a * (u - geo[i].u_retracted); };
      auto vb = [&](double u) {
        return c.dead_volume_b + geo[i].area_b * (geo[i].stroke - (u - geo[i].u_retracted));
      };
      const double pa = m0.pa[i] - K * std::log(va(m.u[i]) / va(m0.u[i]));
      const double pb = m0.pb[i] - K * std::log(vb(m.u[i]) / vb(m0.u[i]));
      err = std::max({err, std::abs(m.pa[i] - pa), std::abs(m.pb[i] - pb)});
      swing = std::max(swing, std::abs(m.pa[i] - m0.pa[i]));
    }
  }
  EXPECT_GT(swing, 1e4);  // the pressures do move (by more than 0.1 bar)
  // integration error only: 1e-6 of the pressure swing at rtol 1e-10
  EXPECT_LT(err, 1e-6 * swing) << err << " of " << swing;
}

// the telescope alone runs out against its end stop 5 cm ahead; the other valves closed
Scenario telescope_to_its_end_stop() {
  Scenario s = compressible();
  close_all(s);
  Cylinder& c = s.crane.cylinders[2];
  c.spool.points = {{0.0, 0.0}, {0.1, 1.0}};
  c.retracted_length = 0.5;
  c.stroke = 0.55;  // end stop at u3 = 1.05 m
  s.solver.t_end = 3.0;
  return s;
}

TEST(Compressible, AnEndStopStopsTheRodWithoutSolverTrouble) {
  const Scenario s = telescope_to_its_end_stop();
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Hydraulics& h = s.crane.hydraulics;
  const double limit = 1.05;
  double u_max = 0, f_max = 0;
  for (const Sample& m : r.samples) {
    ASSERT_TRUE(all_finite(m)) << "at t = " << m.t;
    u_max = std::max(u_max, m.u3);
    f_max = std::max(f_max, std::abs(m.pa[2] * 1.85e-3));
  }
  // it reaches the stop, and penetrates no more than the ramp plus the spring's give
  EXPECT_GT(u_max, limit);
  EXPECT_LT(u_max, limit + h.end_stop_width + 2 * f_max / h.end_stop_stiffness);
  // and stays there (the swinging cargo still rocks it on the stop's spring, by far
  // less than the free speed 0.057 m/s), the cap side near supply pressure
  const Sample& last = r.samples.back();
  EXPECT_GT(last.u3, limit);
  EXPECT_LT(std::abs(last.u3_dot), 1e-3);
  EXPECT_NEAR(last.pa[2], h.pn, 0.05 * h.pn);
  RecordProperty("penetration_m", std::to_string(u_max - limit));
  RecordProperty("final_u3_dot", std::to_string(last.u3_dot));
}

TEST(Compressible, TheReliefValveCapsThePressure) {
  // the same stall with the cap-side relief set at half the supply pressure: the
  // pressure settles where the relief passes the valve's flow, within the override
  Scenario s = telescope_to_its_end_stop();
  const double setting = 10e6;
  s.crane.cylinders[2].relief_pressure_a = setting;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Hydraulics& h = s.crane.hydraulics;
  double p_max = 0, q_relief = 0;
  for (const Sample& m : r.samples) {
    p_max = std::max(p_max, m.pa[2]);
    q_relief = std::max(q_relief, m.q_relief[2]);
  }
  EXPECT_GT(p_max, setting);
  EXPECT_LT(p_max, setting + h.relief_override + h.laminar_pressure);
  EXPECT_GT(q_relief, 0.1 * s.crane.cylinders[2].qmax);  // it is the relief that caps it
}

TEST(Compressible, ThePapersModelHasChamberColumnsWithoutNaN) {
  // model "paper": the working chamber shows p and the displacement flow, the other 0
  Scenario s;
  s.solver.t_end = 0.5;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const Sample& m = r.samples.back();
  EXPECT_EQ(m.pa[0], m.p[0]);
  EXPECT_EQ(m.pb[0], 0.0);
  EXPECT_EQ(m.pb[1], m.p[1]);  // cylinder 2 retracts: its working chamber is the rod side
  EXPECT_EQ(m.pa[1], 0.0);
  EXPECT_NEAR(m.qa[2], s.crane.cylinders[2].area * m.u3_dot, 1e-15);
  EXPECT_EQ(m.q_relief[0], 0.0);
}

}  // namespace
}  // namespace jibsim
