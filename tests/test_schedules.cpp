// test_schedules.cpp - valve schedules beyond the paper's single opening: closing
// ramps, target-based closes, signed openings that reverse a drive, and the
// checks that refuse impossible schedules.
#include <gtest/gtest.h>

#include <cmath>

#include "jibsim/util/error.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

double alpha_of(const Sample& m) { return m.alpha; }

TEST(Schedules, TargetCloseStopsTheLinkWithinTheRampsTravelAndHolds) {
  Scenario s;
  s.solver.t_end = 4.0;
  Cylinder& c1 = s.crane.cylinders[0];
  c1.close_at = {TargetCoordinate::alpha, -0.2, 0.1};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  // the instant of the crossing and the rate then
  std::size_t k = 0;
  while (r.samples[k].alpha < -0.2) ++k;
  const double t_hit = r.samples[k].t, rate = r.samples[k].alpha_dot;
  ASSERT_GT(rate, 0.0);
  // a linear closing ramp of 0.1 s lets the link travel about rate * ramp / 2; never
  // more than rate * ramp
  const double final_alpha = r.samples.back().alpha;
  EXPECT_GT(final_alpha, -0.2);
  EXPECT_LT(final_alpha - (-0.2), rate * 0.1);
  EXPECT_NEAR(final_alpha - (-0.2), 0.5 * rate * 0.1, 0.25 * rate * 0.1);
  // and then holds: the valve is closed, the rod is a constraint
  for (const Sample& m : r.samples) {
    if (m.t <= t_hit + 0.1 + 1e-3) continue;
    EXPECT_NEAR(m.alpha, final_alpha, 1e-12);
    EXPECT_EQ(m.opening[0], 0.0);
  }
  // the other links go on moving
  EXPECT_GT(r.samples.back().u3 - interpolate(r.samples, [](const Sample& m) { return m.u3; }, t_hit), 0.1);
}

TEST(Schedules, TargetCloseOnACylinderLength) {
  Scenario s;
  s.solver.t_end = 3.0;
  const double u2_0 = cylinder2_kinematics(s.crane.linkage, s.initial.beta - s.initial.alpha).U2;
  s.crane.cylinders[1].close_at = {TargetCoordinate::u2, u2_0 - 0.05, 0.05};  // retracts by 5 cm
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const double u2_end = r.samples.back().u[1];
  EXPECT_LT(u2_end, u2_0 - 0.05);
  EXPECT_GT(u2_end, u2_0 - 0.05 - 0.05 * 0.05);  // rod speed < 0.05 m/s times the ramp
  EXPECT_NEAR(r.samples.back().u_dot[1], 0.0, 1e-12);
}

TEST(Schedules, SignedOpeningReversesTheTelescope) {
  Scenario s;
  s.solver.t_end = 3.0;
  Cylinder& c3 = s.crane.cylinders[2];
  c3.reverse_area = 0.0012;  // the rod-side annulus
  c3.spool.points = {{0.0, 0.0}, {0.1, 1.0}, {1.0, 1.0}, {1.2, -1.0}, {2.0, -1.0}, {2.1, 0.0}};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  auto at = [&](double t) { return r.samples[static_cast<std::size_t>(std::lround(t / s.solver.output_dt))]; };
  EXPECT_GT(at(0.8).u3_dot, 0.0);  // extends
  EXPECT_LT(at(1.6).u3_dot, 0.0);  // retracts
  // retracting against gravity is flow-limited by the annulus: about Q / A_rod
  EXPECT_NEAR(-at(1.8).u3_dot, c3.qmax / c3.reverse_area, 0.2 * c3.qmax / c3.reverse_area);
  // at rest in the reversed sense the working pressure is Pn on the annulus
  EXPECT_GT(at(1.6).p[2], 0.0);
  // held after the last ramp, and the energy balance holds throughout (to 1 J of the
  // ~1e5 J of work: the valve closes on a ramp, so the lock impulse at 2.1 s finds
  // the rod nearly still and dissipates next to nothing)
  EXPECT_NEAR(r.samples.back().u3, at(2.2).u3, 1e-12);
  const double e0 = r.samples.front().energy;
  for (const Sample& m : r.samples) EXPECT_NEAR(m.energy - e0, m.work, 1.0) << m.t;
}

void expect_refused(const Scenario& s, const std::string& key) {
  try {
    validate(s, "case.toml");
    ADD_FAILURE() << "accepted a bad " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key().rfind(key, 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("case.toml"), std::string::npos);
  }
}

TEST(Schedules, ImpossibleSchedulesAreRefused) {
  Scenario s;
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}, {0.5, 1.0}, {0.5, 0.0}};
  expect_refused(s, "cylinder1.spool[2]");
  s = Scenario{};
  s.crane.cylinders[1].spool.points = {{0.0, 0.0}, {0.1, 1.5}};
  expect_refused(s, "cylinder2.spool[1]");
  s = Scenario{};
  s.crane.cylinders[0].close_at = {TargetCoordinate::alpha, 3.0, 0.1};  // past the lever-arm loss
  expect_refused(s, "cylinder1.close_at");
  s = Scenario{};
  s.crane.cylinders[0].close_at = {TargetCoordinate::u1, 5.0, 0.1};  // longer than AO + OB
  expect_refused(s, "cylinder1.close_at");
  s = Scenario{};
  s.crane.cylinders[0].close_at = {TargetCoordinate::alpha, 0.2, 0.0};
  expect_refused(s, "cylinder1.close_ramp");
}

}  // namespace
}  // namespace jibsim

namespace jibsim {
namespace {

TEST(Schedules, AValveClosedByAStepStopsItsRodByAnImpulseWhoseLossIsCounted) {
  // closing cylinder 3 at once while the telescope runs: the held coordinate stops,
  // momentum is kept in the others, and E - E0 = W - lock losses
  Scenario s;
  s.solver.t_end = 1.5;
  s.solver.rtol = 1e-10;
  s.solver.atol = 1e-12;
  s.crane.cylinders[2].spool.points = {{0.0, 0.0}, {0.1, 1.0}, {1.0, 1.0}, {1.0 + 1e-9, 0.0}};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_GT(r.stats.lock_loss_J, 0.0);
  const double e0 = r.samples.front().energy;
  const Sample& last = r.samples.back();
  EXPECT_NEAR(last.energy - e0, last.work - r.stats.lock_loss_J, 1e-6 * std::abs(last.work));
  EXPECT_EQ(last.u3_dot, 0.0);
}

}  // namespace
}  // namespace jibsim

namespace jibsim {
namespace {

TEST(Schedules, CornersAndTargetsWithinRoundingOfAnOutputTimeRunThrough) {
  // a corner a few ulps off the grid (0.25 + 0.1 is not 350 * 0.001), and targets
  // that are reached on a grid time: both once made CVODE refuse the next output time
  Scenario s;
  s.solver.t_end = 1.0;
  s.crane.cylinders[0].spool.points = {{0.25, 0.0}, {0.25 + 0.1, 1.0}};
  const SimulationResult a = simulate(s);
  EXPECT_TRUE(a.status.ok()) << a.status.message;
  EXPECT_EQ(a.samples.size(), 1001u);

  Scenario paper;
  paper.solver.t_end = 5.0;
  const Sample at5 = simulate(paper).samples.back();
  Scenario t = Scenario{};
  t.solver.t_end = 7.0;
  t.crane.cylinders[0].close_at = {TargetCoordinate::alpha, at5.alpha, 0.1};
  t.crane.cylinders[2].close_at = {TargetCoordinate::u3, at5.u3, 0.1};
  const SimulationResult b = simulate(t);
  EXPECT_TRUE(b.status.ok()) << b.status.message;
  EXPECT_EQ(b.samples.size(), 7001u);
  for (std::size_t k = 1; k < b.samples.size(); ++k) EXPECT_GT(b.samples[k].t, b.samples[k - 1].t);
}

}  // namespace
}  // namespace jibsim
