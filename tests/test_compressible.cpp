// test_compressible.cpp - the compressible two-chamber model ([hydraulics] model =
// "compressible", docs/MODEL.md Part II) against physics: a still start, the hydraulic
// natural frequency of a locked cylinder, the stiff-oil limit against the paper's
// model, mass balance of trapped oil, the relief valve and the end stops.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ode/evaluate.hpp"
#include "jibsim/studies/calibrate.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

Scenario compressible(Scenario s = {}) {
  s.crane.hydraulics.model = HydraulicsModel::compressible;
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
  EXPECT_GT(first.pa[0], 7e6);  // about 8 MPa on the cap side of cylinder 1 (docs/MODEL.md §11)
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
  // within 1 %; the linearisation error at this amplitude is far smaller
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
    s.crane.hydraulics.valve_law = ValveLaw::paper;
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

// the sum of every term of the account (its scale, for relative tolerances) [J]
double account_scale(const SimulationResult& r) {
  double sum = 0.0;
  for (const EnergyFlows& f : r.energy) {
    double v[EnergyFlows::kTerms];
    f.to_array(v);
    for (double x : v) sum += std::abs(x);
  }
  return sum;
}

TEST(CompressibleEnergy, TheAccountBalancesWithEveryLossActive) {
  // the paper's schedule with friction (viscous, Coulomb, Stribeck), leakage and a
  // spool lag on every cylinder, and the telescope run into its end stop against a
  // relief set at half the supply pressure, so that every term is at work
  Scenario s = telescope_to_its_end_stop();
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}, {0.1, 1.0}};
  s.crane.cylinders[1].spool.points = {{0.0, 0.0}, {0.1, 1.0}};
  s.crane.cylinders[2].relief_pressure_a = 10e6;
  for (Cylinder& c : s.crane.cylinders) {
    c.viscous_friction = 1e4;
    c.coulomb_friction = 2e3;
    c.static_friction = 4e3;
    c.leakage = 1e-12;  // 1e-5 m^3/s at 10 MPa across the piston
    c.spool_time_constant = 0.03;
  }
  const SimulationResult r = simulate(s, {.record_samples = false});
  ASSERT_TRUE(r.status.ok()) << r.status.message;

  // the second law: what is dissipated is never negative, and each loss is at work
  for (int i = 0; i < 3; ++i) {
    const EnergyFlows& f = r.energy[i];
    EXPECT_GT(f.throttling, 0.0) << i;
    EXPECT_GT(f.friction, 0.0) << i;
    EXPECT_GT(f.leakage, 0.0) << i;
    EXPECT_GE(f.relief, 0.0) << i;
    EXPECT_GE(f.stop_damping, 0.0) << i;
    EXPECT_GT(f.supply, 0.0) << i;
    EXPECT_GT(f.tank, 0.0) << i;  // the return flow at tank pressure
  }
  EXPECT_GT(r.energy[2].relief, 1.0);
  EXPECT_GT(r.energy[2].stop_damping, 1e-3);
  EXPECT_GT(std::abs(r.energy[2].stop_spring), 1e-3);

  // hydraulic: supply - tank = dissipated + stored in the oil + end-stop springs +
  // work, term by term per cylinder; the rates balance identically, so only rounding
  // of the integration (1e-12 of the account) may remain
  const double scale = account_scale(r);
  double work = 0.0;
  for (const EnergyFlows& f : r.energy) {
    const double residual = f.supply - f.tank - f.dissipated() - f.compression - f.stop_spring - f.work;
    EXPECT_LT(std::abs(residual), 1e-12 * scale) << residual;
    work += f.work;
  }
  // mechanical: the cylinders' work is the change of kinetic + potential energy; the
  // work is integrated beside the state, not error-controlled, so it carries the
  // integration error, of order rtol = 1e-8 of the work: bound 1e-6
  EXPECT_NEAR(work, r.mechanical_energy_change, 1e-6 * std::abs(work))
      << work << " vs " << r.mechanical_energy_change;
  std::printf("work %.6g J, mechanical residual %.3g of it; relief %.4g J, end-stop damping %.4g J\n",
              work, (work - r.mechanical_energy_change) / work, r.energy[2].relief,
              r.energy[2].stop_damping);
}

TEST(CompressibleEnergy, WorkQuadratureMatchesTheWorkStateAndTheSampledPower) {
  // one integrand, three integrals: the error-controlled state W, the quadrature, and
  // the trapezoidal rule over samples 1 ms apart (its error ~ dt^2/12 |P''| T, below
  // 1e-4 of the work here; estimated by halving dt, printed)
  Scenario s = compressible();
  s.solver.t_end = 4.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const double work = r.energy[0].work + r.energy[1].work + r.energy[2].work;
  EXPECT_NEAR(work, r.samples.back().work, 1e-6 * std::abs(work));
  auto trapezoid = [&](std::size_t stride) {
    double sum = 0.0;
    auto power = [](const Sample& m) { return m.f[0] * m.u_dot[0] + m.f[1] * m.u_dot[1] + m.f[2] * m.u_dot[2]; };
    for (std::size_t k = stride; k < r.samples.size(); k += stride)
      sum += 0.5 * (power(r.samples[k]) + power(r.samples[k - stride])) * (r.samples[k].t - r.samples[k - stride].t);
    return sum;
  };
  const double fine = trapezoid(1), coarse = trapezoid(2);
  EXPECT_NEAR(fine, work, 1e-4 * std::abs(work)) << "halving estimate " << (coarse - fine) / 3;
  // the sampled cumulative columns follow the account
  EXPECT_NEAR(r.samples.back().energy_supplied,
              r.energy[0].supply + r.energy[1].supply + r.energy[2].supply -
                  (r.energy[0].tank + r.energy[1].tank + r.energy[2].tank),
              1e-9 * account_scale(r));
  EXPECT_EQ(r.samples.front().energy_supplied, 0.0);
}

// ln of the mixture's density over a reference, the integral of dp / K(p) with the
// bulk modulus of mixture_bulk_modulus in closed form: with P = p + p0, a = x0 p0,
// b = 1 - x0, 1/K = (1 - phi)/K_l + phi/P and phi = a / (b P + a),
//     int dP / K = (P - (a/b) ln(b P + a)) / K_l + ln P - ln(b P + a)   (+ const);
// for x0 = 0 it is P / K_l
double log_density(const Hydraulics& h, double p) {
  const double P = p + kAtmosphericPressure, x0 = h.air_fraction;
  const double a = x0 * kAtmosphericPressure, b = 1.0 - x0;
  const double Kl = h.effective_bulk_modulus();
  if (x0 == 0.0) return P / Kl;
  return (P - a / b * std::log(b * P + a)) / Kl + std::log(P) - std::log(b * P + a);
}

// the model is a mass balance with a density rho(p), d rho / rho = dp / K(p):
// d/dt (rho V) = rho Q_net exactly, so the valve flows integrated over the paper's run
// must give the oil in each chamber at the end. Trapezoidal rule over samples 0.1 ms
// apart; measured |flows - oil| <= 5e-10 of the flow through the chamber (rule and
// integration error), bound 1e-8 of it; a wrong area, sign or modulus would be far
// larger. No relief opens and no leak is set, so Q_net is the valve flow alone.
void check_mass_balance(double air_fraction) {
  Scenario s = compressible();
  s.crane.hydraulics.air_fraction = air_fraction;
  s.solver.t_end = 3.0;
  s.solver.output_dt = 1e-4;
  const SimulationResult r = simulate(s, {.sample_loads = false});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Hydraulics& h = s.crane.hydraulics;
  const std::array<ChamberGeometry, 3> geo = chamber_geometries(s);
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    for (int side = 0; side < 2; ++side) {
      auto p = [&](const Sample& m) { return side == 0 ? m.pa[i] : m.pb[i]; };
      auto q = [&](const Sample& m) { return side == 0 ? m.qa[i] : m.qb[i]; };
      auto volume = [&](const Sample& m) {
        const double x = m.u[i] - geo[i].u_retracted;
        return side == 0 ? c.dead_volume_a + geo[i].area_a * x
                         : c.dead_volume_b + geo[i].area_b * (geo[i].stroke - x);
      };
      auto oil = [&](const Sample& m) { return std::exp(log_density(h, p(m))) * volume(m); };
      auto rate = [&](const Sample& m) { return std::exp(log_density(h, p(m))) * q(m); };
      double in = 0.0, throughput = 0.0;
      for (std::size_t k = 1; k < r.samples.size(); ++k) {
        const Sample &a = r.samples[k - 1], &b = r.samples[k];
        ASSERT_EQ(a.q_relief[i], 0.0);
        in += 0.5 * (rate(a) + rate(b)) * (b.t - a.t);
        throughput += 0.5 * (std::abs(rate(a)) + std::abs(rate(b))) * (b.t - a.t);
      }
      const double change = oil(r.samples.back()) - oil(r.samples.front());
      EXPECT_GT(throughput, 1e-4) << "cylinder " << i + 1 << " side " << side;  // > 0.1 L moves
      std::printf("air %g, cylinder %d %c: |flows - oil| = %.3g of the throughput %.4g m^3\n",
                  air_fraction, i + 1, side == 0 ? 'A' : 'B', std::abs(in - change) / throughput,
                  throughput);
      EXPECT_NEAR(in, change, 1e-8 * throughput)
          << "cylinder " << i + 1 << (side == 0 ? " A" : " B") << ": flows " << in
          << " m^3, oil " << change << " m^3";
    }
  }
}

TEST(CompressibleMass, IntegratedValveFlowsMatchTheOilInEachChamberWithOpenValves) {
  check_mass_balance(0.0);
}

TEST(CompressibleMass, TheSameWithEntrainedAir) {
  // 0.5 % air: the modulus falls to a third of the oil's at tank pressure
  check_mass_balance(0.005);
}

TEST(CompressibleAir, TheMixtureModulusIsTheOilsAtHighPressureAndVanishesAtVacuum) {
  Hydraulics h;
  const double Kl = h.effective_bulk_modulus();
  EXPECT_EQ(mixture_bulk_modulus(h, 1e5), Kl);  // no air: the oil's
  h.air_fraction = 0.01;
  // at 20 MPa the air is compressed to 1/198 of its volume: within 1e-2 of K_l
  EXPECT_NEAR(mixture_bulk_modulus(h, 20e6), Kl, 1e-2 * Kl);
  EXPECT_LT(mixture_bulk_modulus(h, 20e6), Kl);
  // near vacuum the air dominates: K = P / phi -> P once P << x0 p0 = 1013 Pa (at 10 Pa
  // absolute phi = 0.990)
  const double P = 10.0;  // [Pa] absolute
  EXPECT_NEAR(mixture_bulk_modulus(h, P - kAtmosphericPressure), P, 0.015 * P);
  EXPECT_GT(mixture_bulk_modulus(h, P - kAtmosphericPressure), P);
  // the slope against central differences (steps 1e-6 of the absolute pressure)
  for (double p : {-9e4, -5e4, 0.0, 1e5, 1e6, 1e7}) {
    double slope;
    mixture_bulk_modulus(h, p, &slope);
    const double d = 1e-6 * (p + kAtmosphericPressure);
    const double fd = (mixture_bulk_modulus(h, p + d) - mixture_bulk_modulus(h, p - d)) / (2 * d);
    EXPECT_NEAR(slope, fd, 1e-6 * std::abs(fd) + 1e-9) << p;
  }
}

TEST(Warnings, ThePapersCaseHasNone) {
  // the paper's model jumps at the instant the spools start to open (t = 0): those
  // samples are left out of the chamber extremes and of the rope check, as of the peaks
  const Scenario s;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const std::vector<std::string> w = model_warnings(s, measure_run(s, r));
  EXPECT_TRUE(w.empty()) << w.front();
}

TEST(CompressibleAir, TheTelescopeCavitatesWithoutAirAndTheSummaryWarns) {
  // the paper's case: gravity pulls the telescope out ahead of its supply, and its cap
  // side falls below vacuum at about 0.19 s (the model has no cavitation); with 0.5 %
  // air the absolute pressure stays positive and there is no warning
  Scenario s = compressible();
  s.solver.t_end = 1.0;
  const SimulationResult r_dry = simulate(s);
  const Measures dry = measure_run(s, r_dry);
  EXPECT_LT(dry.value("min_pA3"), kVacuumGauge);
  const std::vector<std::string> warnings = model_warnings(s, dry);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("chamber A of cylinder 3"), std::string::npos) << warnings[0];
  s.crane.hydraulics.air_fraction = 0.005;
  const SimulationResult r = simulate(s);
  const Measures wet = measure_run(s, r);
  EXPECT_TRUE(model_warnings(s, wet).empty());
  for (const Sample& m : r.samples)
    for (int i = 0; i < 3; ++i) {
      ASSERT_GT(m.pa[i], kVacuumGauge) << m.t;
      ASSERT_GT(m.pb[i], kVacuumGauge) << m.t;
    }
  RecordProperty("min_pA3_dry_Pa", std::to_string(dry.value("min_pA3")));
  RecordProperty("min_pA3_air_Pa", std::to_string(wet.value("min_pA3")));
}

TEST(PaperEnergy, SupplyMinusThrottlingIsTheWorkAndLockImpulsesAreCounted) {
  // the paper's model with valves that close by a step while the rods move: the
  // impulses take kinetic energy out (SolverStats::lock_loss_J); work - lock loss is
  // the change of the crane's energy to the integration error (1e-6 of the work)
  Scenario s;
  s.solver.t_end = 3.0;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}, {0.1, 1.0}, {1.5, 1.0}, {1.5, 0.0}};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_GT(r.stats.lock_loss_J, 1.0);
  double work = 0.0;
  for (int i = 0; i < 3; ++i) {
    const EnergyFlows& f = r.energy[i];
    EXPECT_NEAR(f.supply - f.throttling, f.work, 1e-12 * account_scale(r));
    EXPECT_GT(f.throttling, 0.0);
    EXPECT_EQ(f.compression, 0.0);
    // the supply delivers the displaced oil at Pn: Pn A d (U_end - U_0), whatever the
    // path (integration error only: 1e-7 of it)
    const Cylinder& c = s.crane.cylinders[i];
    const double displaced = c.area * c.drive_sign(1) * (r.samples.back().u[i] - r.samples.front().u[i]);
    EXPECT_NEAR(f.supply, s.crane.hydraulics.pn * displaced, 1e-7 * std::abs(f.supply)) << i;
    work += f.work;
  }
  EXPECT_NEAR(work - r.stats.lock_loss_J, r.mechanical_energy_change, 1e-6 * std::abs(work));
}

TEST(Compressible, TheShippedCalibratedScenarioMeetsThePapersSpeeds) {
  // scenarios/paper2020_compressible.toml holds the flows `calibrate` finds for this
  // model; calibrating again from them must return them (to 1e-3, as for the paper's
  // model) with the rates met to the calibration's tolerance
  const Scenario s =
      io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_compressible.toml", {});
  ASSERT_TRUE(s.crane.hydraulics.compressible());
  const CalibrationRequest req;
  const CalibrationResult cal = calibrate(s, req);
  ASSERT_TRUE(cal.converged) << cal.message;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(cal.qmax[i], s.crane.cylinders[i].qmax, 1e-3 * s.crane.cylinders[i].qmax) << i;
    EXPECT_NEAR(cal.achieved[i], req.targets[i].value, 1e-6 * std::abs(req.targets[i].value)) << i;
  }
}

}  // namespace
}  // namespace jibsim
