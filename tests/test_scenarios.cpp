// test_scenarios.cpp - the shipped scenarios beyond the paper's case (scenarios/): the
// larger loader crane is the paper's scaled as docs/SCENARIO.md says, runs to its end at
// the rates its flows were calibrated to, and holds its cargo at the start pose by statics;
// the slewing crane's turns 90 degrees and stays physical.
//
// The statics are checked twice over: the holding forces of measures.hpp (the Lagrangian's
// generalized gravity forces over the linkage's lever arms) against a held run, every
// valve closed, of the full dynamics at rest, and the telescope's by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/crane.hpp"
#include "jibsim/sim/simulator.hpp"

namespace {

using namespace jibsim;

// a held run integrates a state at rest: its forces are the statics' to the solver's
// tolerances (rtol 1e-8), and it does not move
constexpr double kHeldTol = 1e-6;         // relative
constexpr double kHeldMotion = 1e-9;      // [rad, m] over the held run
constexpr double kTimeTol = 1e-9;         // [s]
// the shipped flows were calibrated to 1e-6 of the target rates, and written with 17
// digits: the run gives the rates back to the calibration's tolerance
constexpr double kCalibratedRel = 1e-5;

Scenario shipped(const std::string& name) {
  return io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/" + name, {});
}

TEST(ShippedScenarios, TheSlewingCraneTurnsAQuarterTurnAndStaysPhysical) {
  const Scenario s = shipped("paper2020_slewing.toml");
  ASSERT_TRUE(s.slewing.enabled);
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  // pressures within the relief settings, a taut rope, no chamber below vacuum
  const Measures m = measure_run(s, r);
  const RunPhysics physics = run_physics(s, m);
  EXPECT_TRUE(physics.physical) << (physics.reasons.empty() ? "" : physics.reasons.front());
  EXPECT_GT(m.value("min_rope_tension"), 0.0);
  // the quarter turn its comments reason out, to 0.005 rad; the slew at rest at the end
  EXPECT_NEAR(r.samples.back().phi, M_PI / 2, 0.005);
  EXPECT_EQ(r.samples.back().phi_dot, 0.0);
  // cylinders 1 and 2 held, the telescope run out
  EXPECT_EQ(r.samples.back().alpha, s.initial.alpha);
  EXPECT_GT(r.samples.back().u3, s.initial.u3 + 0.1);
}

TEST(ShippedScenarios, LargerLoaderCraneRunsToItsEndAtItsCalibratedRates) {
  const Scenario s = shipped("loader_crane_15tm.toml");
  const Scenario paper;
  // the paper's geometry scaled by 1.5, 1.5 t of cargo at 280 bar (docs/SCENARIO.md, "A
  // crane of your own")
  constexpr double kScale = 1.5;
  EXPECT_DOUBLE_EQ(s.crane.l1, kScale * paper.crane.l1);
  EXPECT_DOUBLE_EQ(s.crane.l2, kScale * paper.crane.l2);
  const LinkageGeometry& g = s.crane.linkage;
  const LinkageGeometry& p = paper.crane.linkage;
  for (const auto& [mine, papers] : {std::pair{g.AO, p.AO}, {g.OB, p.OB}, {g.CD, p.CD}, {g.DF, p.DF},
                                     {g.FG, p.FG}, {g.EG, p.EG}, {g.DE, p.DE}})
    EXPECT_NEAR(mine, kScale * papers, 1e-12);
  EXPECT_EQ(s.crane.m4, 1500.0);
  EXPECT_EQ(s.crane.hydraulics.pn, 28e6);

  const SimulationResult r = simulate(s);
  ASSERT_EQ(r.status.reason, StopReason::completed) << r.status.message;
  ASSERT_FALSE(r.samples.empty());
  EXPECT_NEAR(r.samples.back().t, s.solver.t_end, kTimeTol);
  // its valve flows are calibrated to these rates over the paper's window (jibsim
  // calibrate, docs/STUDIES.md §5): the rates of the run are those
  const Measures m = measure_run(s, r);
  EXPECT_NEAR(m.value("mean_alpha_dot"), 0.05, kCalibratedRel * 0.05);
  EXPECT_NEAR(m.value("mean_beta_dot"), 0.15, kCalibratedRel * 0.15);
  EXPECT_NEAR(m.value("mean_u3_dot"), 0.08, kCalibratedRel * 0.08);
  // (23) keeps |p| within the supply
  for (const Sample& x : r.samples)
    for (int i = 0; i < 3; ++i) ASSERT_LE(std::abs(x.p[i]), s.crane.hydraulics.pn * (1 + kHeldTol)) << x.t;
}

TEST(ShippedScenarios, LargerLoaderCraneHoldsItsCargoAtTheStartPose) {
  Scenario s = shipped("loader_crane_15tm.toml");
  const InitialState& x = s.initial;
  const std::array<double, 3> F = holding_forces(s, x.alpha, x.beta, x.u3);

  // the telescope by hand: it carries the weights of itself and the cargo along the
  // second section, F3 = (m3 + m4) g sin(beta) pushing its ends apart (a pull here, the
  // section pointing down)
  EXPECT_NEAR(F[2], (s.crane.m3 + s.crane.m4) * s.crane.g * std::sin(x.beta), kHeldTol * std::abs(F[2]));

  // cylinder 1 holds the start pose at 10.9 MPa (the scenario's comment on its bore)
  EXPECT_NEAR(F[0] / s.crane.cylinders[0].area, 10.9e6, 0.05e6);
  // within every cylinder's rating: the crane holds its cargo there
  for (int i = 0; i < 3; ++i) {
    const double p = std::abs(F[i]) / s.crane.cylinders[i].area;
    EXPECT_LT(p, s.crane.cylinders[i].pressure_limit) << i;
    EXPECT_LT(p, s.crane.hydraulics.pn) << i;
  }

  // every valve closed: the dynamics stay at rest with those forces
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.solver.t_end = 0.5;
  s.solver.output_dt = 0.05;
  const SimulationResult r = simulate(s);
  ASSERT_EQ(r.status.reason, StopReason::completed) << r.status.message;
  for (const Sample& m : r.samples) {
    EXPECT_NEAR(m.alpha, x.alpha, kHeldMotion) << m.t;
    EXPECT_NEAR(m.beta, x.beta, kHeldMotion) << m.t;
    EXPECT_NEAR(m.u3, x.u3, kHeldMotion) << m.t;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.f[i], F[i], kHeldTol * std::abs(F[i])) << "cylinder " << i + 1 << " at " << m.t;
  }
}

}  // namespace
