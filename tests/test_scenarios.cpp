// test_scenarios.cpp - the shipped scenarios beyond the paper's case (scenarios/): each
// runs to its end, and its crane holds its cargo at the start pose by statics.
//
// The statics are checked twice over: the holding forces of measures.hpp (the Lagrangian's
// generalized gravity forces over the linkage's lever arms) against a held run, every
// valve closed, of the full dynamics at rest, and the telescope's by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/sim/simulator.hpp"

namespace {

using namespace jibsim;

// a held run integrates a state at rest: its forces are the statics' to the solver's
// tolerances (rtol 1e-8), and it does not move
constexpr double kHeldTol = 1e-6;         // relative
constexpr double kHeldMotion = 1e-9;      // [rad, m] over the held run
constexpr double kTimeTol = 1e-9;         // [s]

Scenario shipped(const std::string& name) {
  return io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/" + name, {});
}

TEST(ShippedScenarios, LargerLoaderCraneRunsToItsEndWithinItsSupply) {
  const Scenario s = shipped("loader_crane_15tm.toml");
  // not the paper's crane: longer, heavier, at a higher supply
  EXPECT_GT(s.crane.l1, Scenario{}.crane.l1);
  EXPECT_GT(s.crane.m4, Scenario{}.crane.m4);
  EXPECT_GT(s.crane.hydraulics.pn, Scenario{}.crane.hydraulics.pn);

  const SimulationResult r = simulate(s);
  ASSERT_EQ(r.status.reason, StopReason::completed) << r.status.message;
  ASSERT_FALSE(r.samples.empty());
  EXPECT_NEAR(r.samples.back().t, s.solver.t_end, kTimeTol);
  // every link moves the way its valve drives it, and (23) keeps |p| within the supply
  EXPECT_GT(r.samples.back().alpha, s.initial.alpha);
  EXPECT_GT(r.samples.back().beta, s.initial.beta);
  EXPECT_GT(r.samples.back().u3, s.initial.u3);
  for (const Sample& m : r.samples)
    for (int i = 0; i < 3; ++i) ASSERT_LE(std::abs(m.p[i]), s.crane.hydraulics.pn * (1 + kHeldTol)) << m.t;
}

TEST(ShippedScenarios, LargerLoaderCraneHoldsItsCargoAtTheStartPose) {
  Scenario s = shipped("loader_crane_15tm.toml");
  const InitialState& x = s.initial;
  const std::array<double, 3> F = holding_forces(s, x.alpha, x.beta, x.u3);

  // the telescope by hand: it carries the weights of itself and the cargo along the
  // second section, F3 = (m3 + m4) g sin(beta) pushing its ends apart (a pull here, the
  // section pointing down)
  EXPECT_NEAR(F[2], (s.crane.m3 + s.crane.m4) * s.crane.g * std::sin(x.beta), kHeldTol * std::abs(F[2]));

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
