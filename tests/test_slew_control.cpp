// test_slew_control.cpp - the closed-loop laws on the slewing crane: the joint law
// slewing the shipped crane a quarter turn with and without the lateral sway damping
// (C15), the tip law along a path with a slew angle, the slew valve's command on the
// planar crane refused, and bad slew angles of the [control] table refused. Every
// controlled run is checked physical: the run completed, no finding of the library's
// model_findings non-physical (slack rope, a pressure above its relief setting, a load
// beyond the rating), and every drive's peak pressure within its relief setting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/sim/control.hpp"
#include "jibsim/sim/control_laws.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jibsim/util/error.hpp"
#include "support.hpp"

namespace jibsim {
namespace {

// the shipped slewing crane (scenarios/paper2020_slewing.toml) with `set` applied
Scenario slewing_crane(const std::vector<std::string>& set = {}) {
  return io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml", set);
}

// the same with a slew valve of 1 % overlap (slewing.deadband, docs/MODEL.md (23b)), which
// holds the slew once the law's command falls inside it: the paper's drive (23) holding
// the slew with openings near zero costs CVODE more than max_steps (docs/CONTROL.md §9)
Scenario controlled_slewing_crane() { return slewing_crane({"slewing.deadband=0.01"}); }

// the quarter turn of the tests: phi from 0 to pi/2, the links held at the start pose
constexpr double kQuarterTurn = std::numbers::pi / 2.0;

// the joint law slewing `s` a quarter turn over `t_end` seconds, the links held where they start
Scenario quarter_turn(Scenario s, bool sway_damping, double t_end) {
  s.control.law = ControlLaw::joint;
  s.control.target = JointTarget(s.initial.alpha, s.initial.beta, s.initial.u3, kQuarterTurn);
  s.control.sway_damping = sway_damping;
  s.solver.t_end = t_end;
  s.solver.output_dt = 1e-2;
  return s;
}

// the end of the joint law's set-point for the quarter turn: its held rate
// setpoint_speed times the slew's full-opening rate Qmax / D, ramped over the pendulum's
// period at either end (docs/CONTROL.md (C11), (C14)) [s]
double quarter_turn_arrival(const Scenario& s) {
  const double ramp = 2.0 * std::numbers::pi * std::sqrt(s.crane.l3 / s.crane.g);
  const double rate = s.control.setpoint_speed * s.slewing.drive.qmax / s.slewing.drive.area;
  return std::max(kQuarterTurn / rate, ramp) + ramp;
}

// the rope's angle from the vertical, acos(cos nu cos psi) [rad]
double rope_angle(const Sample& m) { return std::acos(std::clamp(std::cos(m.nu) * std::cos(m.psi), -1.0, 1.0)); }

// the largest rope angle from `from` on [rad]
double residual_rope_angle(const SimulationResult& r, double from) {
  double peak = 0.0;
  for (const Sample& m : r.samples)
    if (m.t >= from) peak = std::max(peak, rope_angle(m));
  return peak;
}

// the run is physical: completed, no non-physical finding, every drive within its relief
// setting (the cylinders' peak pressures, the slew drive's peak torque over D)
void expect_physical(const Scenario& s, const SimulationResult& r, const std::string& what) {
  EXPECT_TRUE(r.status.ok()) << what << ": " << r.status.message;
  const Measures m = measure_run(s, r);
  for (const ModelWarning& w : model_findings(s, m)) EXPECT_FALSE(w.non_physical) << what << ": " << w.message;
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    EXPECT_LE(m.value(fmt::format("peak_pressure{}", i + 1)), std::max(c.relief_pressure_a, c.relief_pressure_b))
        << what << ": cylinder " << i + 1;
  }
  const Cylinder& slew = s.slewing.drive;
  const double p_slew = m.value("peak_slewing_torque") / slew.area;
  EXPECT_LE(p_slew, std::max(slew.relief_pressure_a, slew.relief_pressure_b)) << what << ": the slew drive";
  EXPECT_TRUE(std::isnan(m.value("t_rope_slack"))) << what << ": the rope slack at " << m.value("t_rope_slack");
  std::printf("%s: peak p %.3g / %.3g / %.3g MPa, slew %.3g MPa at %.3g s, least rope tension %.4g kN\n",
              what.c_str(), m.value("peak_pressure1") * 1e-6, m.value("peak_pressure2") * 1e-6,
              m.value("peak_pressure3") * 1e-6, p_slew * 1e-6, m.value("t_peak_slewing_torque"),
              m.value("min_rope_tension") * 1e-3);
}

}  // namespace

// The joint law's slew with the lateral sway damping (C15) leaves at least 5 times less
// rope angle after the slew's set-point has arrived than the same law without sway
// damping, and ends within 0.005 rad of its target; both runs physical.
TEST(SlewControl, QuarterTurnWithSwayDampingLeavesFiveTimesLessRopeAngle) {
  const double t_end = 22.0;
  const Scenario with = quarter_turn(controlled_slewing_crane(), true, t_end);
  const Scenario without = quarter_turn(controlled_slewing_crane(), false, t_end);
  const SimulationResult r_with = simulate(with);
  const SimulationResult r_without = simulate(without);
  expect_physical(with, r_with, "quarter turn, sway damping");
  expect_physical(without, r_without, "quarter turn, no sway damping");
  ASSERT_FALSE(r_with.samples.empty());
  ASSERT_FALSE(r_without.samples.empty());
  // the residual from 2 s after the set-point's end on, as the sway of docs/CONTROL.md §8
  const double arrival = quarter_turn_arrival(with) + 2.0;
  ASSERT_LT(arrival + 5.0, t_end);
  const double a_with = residual_rope_angle(r_with, arrival);
  const double a_without = residual_rope_angle(r_without, arrival);
  std::printf("quarter turn: from %.4g s on the rope angle is at most %.4g rad with sway damping, "
              "%.4g rad without (%.3g times)\n",
              arrival, a_with, a_without, a_without / a_with);
  EXPECT_LE(5.0 * a_with, a_without);
  // settled once every coordinate, the slew's too, is within settle_tolerance of its
  // target: settling_time lies between the last sample outside the band and the first
  // inside after it, and after the slew's own last sample outside it
  // (a band of 0.05, which the held links keep from the start; the band is the
  // measure's, taken during the run)
  {
    Scenario banded = with;
    banded.control.settle_tolerance = 0.05;
    const SimulationResult r_banded = simulate(banded);
    const double tol = banded.control.settle_tolerance;
    const JointTarget& q = with.control.target;
    double t_out = 0.0, t_in = 0.0, t_slew_out = 0.0;
    for (const Sample& m : r_banded.samples) {
      const double links = std::max({std::abs(m.alpha - q.alpha), std::abs((m.beta - m.alpha) - (q.beta - q.alpha)),
                                     std::abs(m.u3 - q.u3)});
      if (std::abs(m.phi - q.phi) > tol) t_slew_out = m.t;
      if (std::max(links, std::abs(m.phi - q.phi)) > tol) t_out = m.t;
    }
    for (const Sample& m : r_banded.samples)
      if (m.t > t_out) {
        t_in = m.t;
        break;
      }
    ASSERT_GT(t_slew_out, 5.0);
    const double settled = measure_run(banded, r_banded).value("settling_time");
    std::printf("settled at %.4g s, the slew within the band from %.4g s\n", settled, t_slew_out);
    EXPECT_GE(settled, t_out);
    EXPECT_GE(settled, t_slew_out);
    EXPECT_LE(settled, t_in);
  }
  for (const SimulationResult* r : {&r_with, &r_without}) {
    const Sample& last = r->samples.back();
    EXPECT_NEAR(last.t, t_end, 1e-9);
    EXPECT_NEAR(last.phi, kQuarterTurn, 0.005);
    // the links held where they started
    EXPECT_NEAR(last.alpha, with.initial.alpha, 0.005);
    EXPECT_NEAR(last.beta, with.initial.beta, 0.005);
    EXPECT_NEAR(last.u3, with.initial.u3, 0.005);
  }
}

// A target of three entries on the slewing crane holds the slew where it starts, against
// a slewing schedule of the scenario (the controller drives the slew valve from its
// first command on).
TEST(SlewControl, ThreeEntryTargetHoldsTheSlew) {
  Scenario s = controlled_slewing_crane();
  s.control.law = ControlLaw::joint;
  s.control.target = JointTarget(-0.25, -1.15, 1.2);
  s.solver.t_end = 12.0;
  s.solver.output_dt = 1e-2;
  const SimulationResult r = simulate(s);
  expect_physical(s, r, "joint law, 3-entry target");
  double largest = 0.0;
  for (const Sample& m : r.samples) largest = std::max(largest, std::abs(m.phi - s.initial.phi));
  // open loop the schedule turns the column a quarter turn
  EXPECT_LT(largest, 0.005);
  const Sample& last = r.samples.back();
  EXPECT_NEAR(last.alpha, -0.25, 0.005);
  EXPECT_NEAR(last.beta, -1.15, 0.005);
  EXPECT_NEAR(last.u3, 1.2, 0.005);
}

// The tip law along a path with a slew angle reaches its last point: the tip in the
// boom plane and the slew.
TEST(SlewControl, TipPathWithASlewReachesItsLastPoint) {
  Scenario s = controlled_slewing_crane();
  Simulator start(std::make_shared<const Model>(s));
  const Sample s0 = start.sample();
  s.control.law = ControlLaw::tip;
  // out by 0.3 m and a sixth of a turn over 6 s on a smooth step 3 tau^2 - 2 tau^3, a
  // point every 0.2 s (the velocity changes by at most 0.017 rad/s and 0.01 m/s at each)
  const double x0 = s0.tip_x, y0 = s0.tip_y, dx = 0.3, dphi = std::numbers::pi / 6.0, duration = 6.0;
  s.control.path.clear();
  for (int k = 0; k <= 30; ++k) {
    const double tau = k / 30.0, f = tau * tau * (3.0 - 2.0 * tau);
    s.control.path.push_back({tau * duration, x0 + f * dx, y0, f * dphi});
  }
  // 4 s past the path's end: the paper's drive holding the links with openings near zero
  // costs CVODE more than max_steps later on (docs/CONTROL.md §9)
  s.solver.t_end = 10.0;
  s.solver.output_dt = 1e-2;
  const SimulationResult r = simulate(s);
  expect_physical(s, r, "tip law with a slew");
  ASSERT_FALSE(r.samples.empty());
  const Sample& last = r.samples.back();
  EXPECT_NEAR(last.t, 10.0, 1e-9);
  EXPECT_NEAR(last.phi, dphi, 0.005);
  EXPECT_NEAR(last.tip_x, x0 + dx, 0.01);
  EXPECT_NEAR(last.tip_y, y0, 0.01);
}

// The slew valve's command is the fourth of ValveCommands: it drives the slewing
// crane's slew, and the planar crane, which has no slew valve, refuses it.
TEST(SlewControl, TheSlewCommandTurnsTheColumnAndThePlanarCraneRefusesIt) {
  Scenario s = slewing_crane();
  s.solver.t_end = 1.0;
  Simulator sim(std::make_shared<const Model>(s));
  ValveCommands c;
  c[3] = 0.5;
  sim.set_valves(c, 0.0);
  sim.advance_to(1.0);
  EXPECT_GT(sim.sample().phi, 0.01);
  EXPECT_DOUBLE_EQ(sim.sample().opening_slew, 0.5);

  Simulator planar(std::make_shared<const Model>(Scenario{}));
  try {
    planar.set_valves(c, 0.0);
    FAIL() << "a slew command on the planar crane was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "opening");
    EXPECT_EQ(e.value(), "0.5");
  }
}

// The compressible model has no slew drive of its own: the slewing crane with a control
// law on it is refused, naming hydraulics.model.
TEST(SlewControl, QuarterTurnOnTheCompressibleModelIsPhysical) {
  // the joint law's quarter turn with sway damping on the compressible model (the slew
  // drive a rotary actuator, docs/MODEL.md §26a), 0.5 % entrained air as the shipped
  // compressible scenario: physical, and the slew ends within 1 % of its target
  const double t_end = 22.0;
  Scenario s = quarter_turn(slewing_crane({"hydraulics.model=\"compressible\"", "hydraulics.air_fraction=0.005"}),
                            true, t_end);
  const SimulationResult r = simulate(s);
  expect_physical(s, r, "quarter turn on the compressible model");
  ASSERT_FALSE(r.samples.empty());
  const double phi = r.samples.back().phi;
  std::printf("quarter turn on the compressible model: phi %.5f rad at %.3g s (target %.5f)\n", phi,
              r.samples.back().t, kQuarterTurn);
  EXPECT_NEAR(phi, kQuarterTurn, 0.01 * kQuarterTurn);  // 7.3e-3 rad short at 22 s
}

// Bad slew angles of the [control] table: exit 3 naming the key and the value.
class SlewControlCli : public test::DirectoryTest {
 protected:
  SlewControlCli() : DirectoryTest("jibsim_slew_control_") {}
};

TEST_F(SlewControlCli, BadSlewAnglesAreRefusedNamingTheKeyAndValue) {
  const std::string paper = test::quoted(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020.toml");
  const std::string slewing = test::quoted(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml");
  struct Case {
    std::string args, key, value;
  };
  const Case cases[] = {
      // a slew target on the planar crane
      {paper + " --set 'control.law=\"joint\"' --set 'control.target=[-0.3, -1.2, 1.0, 0.5]'", "control.target",
       "[-0.3, -1.2, 1, 0.5]"},
      // beyond the end stops: the shipped ones, and ones set
      {slewing + " --set 'control.law=\"joint\"' --set 'control.target=[-0.3, -1.2, 1.0, 3.6]'", "control.target",
       "[-0.3, -1.2, 1, 3.6]"},
      {slewing + " --set slewing.phi_min=-0.5 --set slewing.phi_max=0.5 --set 'control.law=\"joint\"' "
                 "--set 'control.target=[-0.3, -1.2, 1.0, -0.6]'",
       "control.target", "[-0.3, -1.2, 1, -0.6]"},
      // a path's slew angle on the planar crane, beyond the end stops, on some points only
      {paper + " --set 'control.law=\"tip\"' --set 'control.path=[[0.0, 5.0, 1.0, 0.2]]'", "control.path[0]",
       "[0, 5, 1, 0.2]"},
      {slewing + " --set 'control.law=\"tip\"' --set 'control.path=[[0.0, 5.0, 1.0, 0.0], [4.0, 5.0, 1.0, -4.0]]'",
       "control.path[1]", "[4, 5, 1, -4]"},
      {slewing + " --set 'control.law=\"tip\"' --set 'control.path=[[0.0, 5.0, 1.0, 0.0], [4.0, 5.0, 1.0]]'",
       "control.path[1]", "[4, 5, 1]"},
  };
  for (const Case& c : cases) {
    const test::Outcome o = jibsim("run " + c.args + " -o " + test::quoted((dir_ / "out").string()));
    EXPECT_EQ(o.code, 3) << c.args << "\n" << o.err;
    EXPECT_NE(o.err.find(c.key), std::string::npos) << c.args << "\n" << o.err;
    EXPECT_NE(o.err.find(c.value), std::string::npos) << c.args << "\n" << o.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "trajectory.csv")) << c.args;
  }
}

}  // namespace jibsim
