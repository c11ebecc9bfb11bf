// test_simulator.cpp - the steppable Simulator against simulate() and against physics:
// stepping does not disturb the integration (bit for bit), commands that restate a
// schedule reproduce it, reset() repeats a run, two threads on one Model agree, a valve
// closed by a command holds its rod and the energy balance still closes, and bad
// arguments are InputErrors that name the argument; samples built on worker threads
// (SimulationOptions::sample_threads) are the integrating thread's, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include "jibsim/sim/control_laws.hpp"
#include "jibsim/model/dynamics.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"
#include "sample_bits.hpp"

namespace jibsim {
namespace {

// every column of two sample lists, exactly (NaN equals NaN); the first difference
testing::AssertionResult same_samples(const std::vector<Sample>& a, const std::vector<Sample>& b,
                                      double rel_tol = 0.0) {
  if (a.size() != b.size())
    return testing::AssertionFailure() << "rows " << a.size() << " vs " << b.size();
  const std::vector<Column>& cols = trajectory_columns();
  for (std::size_t k = 0; k < a.size(); ++k)
    for (const Column& c : cols) {
      const double x = c.get(a[k]), y = c.get(b[k]);
      if (std::isnan(x) && std::isnan(y)) continue;
      if (x == y) continue;
      if (std::abs(x - y) <= rel_tol * std::max(std::abs(x), std::abs(y))) continue;
      return testing::AssertionFailure()
             << "row " << k << " (t = " << a[k].t << ") column " << c.name << ": " << x << " vs " << y;
    }
  return testing::AssertionSuccess();
}

// the paper's crane with a schedule of several corners: cylinder 1 opens, holds, closes
// and opens the other way; cylinder 3 opens late; 4 s
Scenario cornered() {
  Scenario s;
  s.solver.t_end = 4.0;
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}, {0.1, 1.0}, {1.3, 1.0}, {1.5, 0.0}, {2.2, 0.0}, {2.4, -0.5}};
  s.crane.cylinders[1].spool.points = {{0.0, 0.0}, {0.2, 0.8}, {2.0, 0.8}, {2.1, 0.0}};
  s.crane.cylinders[2].spool.points = {{0.0, 0.0}, {0.7, 0.0}, {0.9, 1.0}};
  return s;
}

TEST(Simulator, AdvancedInPiecesWithoutCommandsGivesSimulateBitForBit) {
  // CVODE stops exactly only at corners; intermediate times come from its interpolant,
  // so pieces of any length leave the steps and every sample as they are
  const Scenario s = cornered();
  const SimulationResult ref = simulate(s);
  ASSERT_TRUE(ref.status.ok()) << ref.status.message;
  Simulator sim(std::make_shared<const Model>(s));
  // corners, grid points and odd times in between
  for (double t = 0.0073; t < s.solver.t_end; t += 0.0573) {
    const RunStatus st = sim.advance_to(t);
    ASSERT_EQ(st.reason, StopReason::running) << st.message;
    EXPECT_EQ(sim.time(), t);
  }
  const RunStatus end = sim.advance_to(s.solver.t_end);
  EXPECT_EQ(end.reason, StopReason::completed);
  EXPECT_TRUE(same_samples(sim.samples(), ref.samples));
  EXPECT_EQ(sim.stats().steps, ref.stats.steps);
  EXPECT_EQ(sim.stats().restarts, ref.stats.restarts);
}

TEST(Simulator, AdvancedToEveryCornerGivesSimulateBitForBit) {
  const Scenario s = cornered();
  const SimulationResult ref = simulate(s);
  Simulator sim(std::make_shared<const Model>(s));
  for (double t : {0.1, 0.2, 0.7, 0.9, 1.3, 1.5, 2.0, 2.1, 2.2, 2.4, 4.0}) sim.advance_to(t);
  EXPECT_TRUE(sim.finished());
  EXPECT_TRUE(same_samples(sim.samples(), ref.samples));
}

TEST(Simulator, SampleBetweenAdvancesIsTheRecordedGridSample) {
  // sample() at a grid time interpolates as the recorder does: the same numbers
  const Scenario s = cornered();
  Simulator sim(std::make_shared<const Model>(s));
  sim.advance_to(0.5);
  const Sample now = sim.sample();
  sim.advance_to(s.solver.t_end);
  const Sample& rec = sim.samples()[500];
  ASSERT_EQ(rec.t, 0.5);
  EXPECT_TRUE(same_samples({now}, {rec}));
}

TEST(Simulator, CommandsThatRestateTheScheduleReproduceIt) {
  // the schedules of `cornered` given as commands, from a model whose valves stay shut:
  // stepped to every corner, each valve with a corner there is sent toward its next
  // point over the time to it. The same run to 1e-12: the commands restart CVODE at the
  // corners where simulate() restarts it, with the same next corner
  const Scenario s = cornered();
  const SimulationResult ref = simulate(s);
  Scenario shut = s;
  for (Cylinder& c : shut.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  Simulator sim(std::make_shared<const Model>(shut));
  std::vector<double> corners;
  for (const Cylinder& c : s.crane.cylinders)
    for (const SpoolPoint& p : c.spool.points) corners.push_back(p.t);
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  for (double tc : corners) {
    sim.advance_to(tc);
    for (int i = 0; i < 3; ++i) {
      const std::vector<SpoolPoint>& pts = s.crane.cylinders[i].spool.points;
      for (std::size_t k = 0; k + 1 < pts.size(); ++k)
        if (pts[k].t == tc) sim.set_valve(i + 1, pts[k + 1].opening, pts[k + 1].t - tc);
    }
  }
  sim.advance_to(s.solver.t_end);
  ASSERT_TRUE(sim.status().ok()) << sim.status().message;
  // a sample at the instant of a command was recorded before it (at t = 0 with the
  // valves shut: the holding forces); every other sample is the scheduled run's
  constexpr double kTol = 1e-12;  // relative; ramps from "now" round differently
  ASSERT_EQ(sim.samples().size(), ref.samples.size());
  std::vector<Sample> a, b;
  for (std::size_t k = 0; k < ref.samples.size(); ++k) {
    if (std::find(corners.begin(), corners.end(), ref.samples[k].t) != corners.end()) continue;
    a.push_back(sim.samples()[k]), b.push_back(ref.samples[k]);
  }
  EXPECT_GT(a.size(), ref.samples.size() - 20);
  EXPECT_TRUE(same_samples(a, b, kTol));
  // the schedule as followed is the scenario's: the same opening at every time
  const auto followed = sim.followed_schedules();
  for (int i = 0; i < 3; ++i) {
    const SpoolSchedule as_followed{followed[i]};
    for (double t = 0.0; t <= s.solver.t_end; t += 0.01)
      EXPECT_NEAR(as_followed.opening(t), s.crane.cylinders[i].spool.opening(t), 1e-14)
          << "cylinder " << i + 1 << " at t = " << t;
  }
}

TEST(Simulator, CommandsAtTimesOfTheirOwnGiveTheScheduledRunToTheTolerance) {
  // the same schedules commanded only when each ramp starts (holds are not announced):
  // CVODE's first step after a restart then sees other next corners, so the runs agree
  // to the integration tolerance, not to rounding
  const Scenario s = cornered();
  const SimulationResult ref = simulate(s);
  Scenario shut = s;
  for (Cylinder& c : shut.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  Simulator sim(std::make_shared<const Model>(shut));
  sim.set_valve(1, 1.0, 0.1);
  sim.set_valve(2, 0.8, 0.2);
  sim.advance_to(0.7), sim.set_valve(3, 1.0, 0.2);
  sim.advance_to(1.3), sim.set_valve(1, 0.0, 0.2);
  sim.advance_to(2.0), sim.set_valve(2, 0.0, 0.1);
  sim.advance_to(2.2), sim.set_valve(1, -0.5, 0.2);
  sim.advance_to(s.solver.t_end);
  ASSERT_TRUE(sim.status().ok()) << sim.status().message;
  double worst = 0.0;
  for (std::size_t k = 1; k < ref.samples.size(); ++k)
    for (double (*get)(const Sample&) : {+[](const Sample& m) { return m.alpha; },
                                        +[](const Sample& m) { return m.beta; },
                                        +[](const Sample& m) { return m.u3; },
                                        +[](const Sample& m) { return m.nu; }})
      worst = std::max(worst, std::abs(get(sim.samples()[k]) - get(ref.samples[k])));
  // rtol 1e-8 on coordinates of order 1 over 4 s: the global error is a few 1e-8
  EXPECT_LT(worst, 1e-6);
}

TEST(Simulator, ResetRepeatsTheRunBitForBit) {
  for (const HydraulicsModel model : {HydraulicsModel::paper, HydraulicsModel::compressible}) {
    Scenario s = cornered();
    s.crane.hydraulics.model = model;
    s.solver.t_end = 2.0;
    Simulator sim(std::make_shared<const Model>(s));
    sim.advance_to(0.8), sim.set_valve(3, 0.0, 0.0);
    sim.advance_to(2.0);
    const SimulationResult first = sim.result();
    sim.reset();
    EXPECT_EQ(sim.time(), 0.0);
    EXPECT_EQ(sim.samples().size(), 1u);
    sim.advance_to(0.8), sim.set_valve(3, 0.0, 0.0);
    sim.advance_to(2.0);
    const SimulationResult again = sim.result();
    EXPECT_TRUE(same_samples(again.samples, first.samples)) << to_string(model);
    EXPECT_EQ(again.stats.steps, first.stats.steps) << to_string(model);
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(std::memcmp(&again.energy[i], &first.energy[i], sizeof(EnergyFlows)), 0) << to_string(model);
  }
}

TEST(Simulator, ResetToAnotherModelOfAnotherSizeRunsIt) {
  Scenario paper = cornered(), comp = cornered();
  paper.solver.t_end = comp.solver.t_end = 1.0;
  comp.crane.hydraulics.model = HydraulicsModel::compressible;
  Simulator sim(std::make_shared<const Model>(paper));
  sim.advance_to(1.0);
  sim.reset(std::make_shared<const Model>(comp));
  sim.advance_to(1.0);
  EXPECT_TRUE(same_samples(sim.samples(), simulate(comp).samples));
  EXPECT_EQ(sim.state().size(), std::size_t(kCompressibleStateSize));
  sim.reset(std::make_shared<const Model>(paper));
  sim.advance_to(1.0);
  EXPECT_TRUE(same_samples(sim.samples(), simulate(paper).samples));
}

TEST(Simulator, AReusedSimulatorGivesAFreshOnesRunBitForBit) {
  // simulate() reuses one Simulator per thread: runs of other models and options before
  // leave no trace
  Scenario other = cornered();
  other.crane.m4 = 800.0, other.solver.rtol = 1e-6;
  Simulator reused(std::make_shared<const Model>(other));
  reused.advance_to(2.5);
  SimulationOptions light;
  light.energy_account = false;
  reused.reset(std::make_shared<const Model>(paper_scenario()), light);
  reused.advance_to(3.0);
  const auto model = std::make_shared<const Model>(cornered());
  reused.reset(model, SimulationOptions{});
  reused.advance_to(model->scenario().solver.t_end);
  Simulator fresh(model);
  fresh.advance_to(model->scenario().solver.t_end);
  EXPECT_TRUE(same_samples(reused.samples(), fresh.samples()));
  EXPECT_EQ(reused.stats().steps, fresh.stats().steps);
}

TEST(Simulator, TwoThreadsOnOneModelGiveTheResultsOfOne) {
  const auto model = std::make_shared<const Model>(cornered());
  const SimulationResult ref = simulate(model->scenario());
  SimulationResult a, b;
  auto run = [&](SimulationResult& out) {
    Simulator sim(model);
    sim.advance_to(model->scenario().solver.t_end);
    out = sim.take_result();
  };
  std::thread ta(run, std::ref(a)), tb(run, std::ref(b));
  ta.join(), tb.join();
  EXPECT_TRUE(same_samples(a.samples, ref.samples));
  EXPECT_TRUE(same_samples(b.samples, ref.samples));
}

TEST(Simulator, AValveClosedByAStepHoldsItsRodAndTheEnergyBalanceCloses) {
  // the paper's motion; at 1.0 s the telescope's valve is shut by a step: its rod stops
  // at once (an impulse, its kinetic energy counted as lost) and stays; the cylinders'
  // work minus that loss equals the change of T + V to the integration error
  const Scenario s = paper_scenario();
  Simulator sim(std::make_shared<const Model>(s));
  sim.advance_to(1.0);
  const double u3_at_close = sim.state()[kU3];
  ASSERT_GT(std::abs(sim.state()[4 + kU3]), 1e-3);  // it was moving
  sim.set_valve(3, 0.0, 0.0);
  EXPECT_EQ(sim.state()[4 + kU3], 0.0);  // stopped
  EXPECT_EQ(sim.opening(3), 0.0);
  sim.advance_to(s.solver.t_end);
  ASSERT_TRUE(sim.status().ok()) << sim.status().message;
  for (const Sample& m : sim.samples())
    if (m.t > 1.0) EXPECT_NEAR(m.u3, u3_at_close, 1e-9) << m.t;  // held by the constraint
  const SimulationResult r = sim.result();
  EXPECT_GT(r.stats.lock_loss_J, 0.0);
  const double work = r.samples.back().work;
  // the energy account's own tolerance (test_simulate's balance test): 1e-6 of the work
  EXPECT_NEAR(r.mechanical_energy_change, work - r.stats.lock_loss_J, 1e-6 * std::abs(work));
}

TEST(Simulator, ACommandDropsTheValvesTargetClose) {
  Scenario s = paper_scenario();
  s.crane.cylinders[2].close_at = {TargetCoordinate::u3, 1.1, 0.1};
  Simulator sim(std::make_shared<const Model>(s));
  sim.advance_to(0.5);
  sim.set_valve(3, 0.5, 0.05);  // from now on half open: the target no longer closes it
  sim.advance_to(s.solver.t_end);
  EXPECT_GT(sim.samples().back().u3, 1.2);
  EXPECT_EQ(sim.samples().back().opening[2], 0.5);
}

TEST(Simulator, CompressibleModelFollowsACommandedOpening) {
  // every valve shut: the start pressures hold the pose; then cylinder 1 opened by a ramp
  Scenario s;
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  s.solver.t_end = 1.0;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  Simulator sim(std::make_shared<const Model>(s));
  sim.advance_to(0.3);
  EXPECT_NEAR(sim.state()[kAlpha], s.initial.alpha, 1e-6);  // held by the oil
  sim.set_valve(1, 1.0, 0.1);
  sim.advance_to(1.0);
  ASSERT_TRUE(sim.status().ok()) << sim.status().message;
  EXPECT_GT(sim.samples().back().alpha, s.initial.alpha + 0.01);  // it lifts
}

TEST(Simulator, CommandsOfOneInstantRestartOnceAndAgreeWithSeparateOnes) {
  // three valves commanded at 0.5 s: set_valves restarts CVODE once, three set_valve
  // calls three times; both solve the same problem, to the solver's tolerance
  const auto model = std::make_shared<const Model>(cornered());
  Simulator together(model), apart(model);
  together.advance_to(0.5), apart.advance_to(0.5);
  const long before = together.stats().restarts;
  together.set_valves({0.5, -0.3, 0.2}, 0.05);
  EXPECT_EQ(together.stats().restarts, before + 1);
  apart.set_valve(1, 0.5, 0.05), apart.set_valve(2, -0.3, 0.05), apart.set_valve(3, 0.2, 0.05);
  EXPECT_EQ(apart.stats().restarts, before + 3);
  together.advance_to(2.0), apart.advance_to(2.0);
  const std::vector<double> a = together.state(), b = apart.state();
  for (std::size_t k = 0; k < 8; ++k) EXPECT_NEAR(a[k], b[k], 1e-6 * (1.0 + std::abs(b[k]))) << "state " << k;
  // a step to the opening a valve already holds changes nothing: no restart
  const long held = together.stats().restarts;
  together.set_valves({together.opening(1), std::nullopt, std::nullopt});
  EXPECT_EQ(together.stats().restarts, held);
  // one bad command refuses them all, before anything changes
  const double o0 = together.opening(1);
  EXPECT_THROW(together.set_valves({0.1, 2.0, 0.1}), InputError);
  EXPECT_EQ(together.stats().restarts, held);
  EXPECT_EQ(together.opening(1), o0);
}

TEST(Simulator, BadArgumentsAreInputErrorsNamingThem) {
  Simulator sim(std::make_shared<const Model>(cornered()));
  auto key_of = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(key_of([&] { sim.set_valve(4, 0.0); }), "cylinder");
  EXPECT_EQ(key_of([&] { sim.set_valve(0, 0.0); }), "cylinder");
  EXPECT_EQ(key_of([&] { sim.set_valve(1, 1.5); }), "opening");
  EXPECT_EQ(key_of([&] { sim.set_valve(1, NAN); }), "opening");
  EXPECT_EQ(key_of([&] { sim.set_valve(1, 0.5, -1.0); }), "ramp");
  EXPECT_EQ(key_of([&] { sim.advance_to(NAN); }), "t");
  EXPECT_EQ(key_of([&] { sim.advance_to(5.0); }), "t");  // beyond t_end = 4
  sim.advance_to(1.0);
  EXPECT_EQ(key_of([&] { sim.advance_to(0.5); }), "t");  // backwards
  sim.advance_to(4.0);
  EXPECT_EQ(key_of([&] { sim.set_valve(1, 0.0); }), "t");  // the run has ended
  EXPECT_EQ(sim.advance_to(4.0).reason, StopReason::completed);    // and stays ended
}

using test::same_bits;

// runs that reach every path of the recorder: the paper's case, corners, the
// compressible model, a target closing a valve (a root inside the run), a stop at the
// toggle (a last sample off the grid), a t_end between grid points, a closed loop
SimulationOptions with_sample_threads(int n) {
  SimulationOptions o;
  o.sample_threads = n;
  return o;
}
std::vector<std::pair<std::string, Scenario>> recorder_cases() {
  std::vector<std::pair<std::string, Scenario>> cases;
  cases.emplace_back("paper", paper_scenario());
  cases.emplace_back("cornered", cornered());
  Scenario comp = cornered();
  comp.crane.hydraulics.model = HydraulicsModel::compressible;
  comp.solver.t_end = 2.0;
  cases.emplace_back("compressible", comp);
  Scenario target;
  target.solver.t_end = 3.0;
  target.crane.cylinders[0].close_at = {TargetCoordinate::alpha, -0.2, 0.1};
  cases.emplace_back("target", target);
  Scenario toggle;
  toggle.initial.alpha = 1.0;
  toggle.initial.beta = 1.9;  // beta - alpha = 0.9, the toggle lies at 1.022
  cases.emplace_back("toggle", toggle);
  Scenario off_grid = cornered();
  off_grid.solver.t_end = 1.2345;
  cases.emplace_back("off_grid", off_grid);
  Scenario loop = paper_scenario();
  loop.control.law = ControlLaw::tip;
  loop.control.path = {{0.0, 4.9084, -3.9782}, {0.5, 4.9084, -3.9782}, {5.5, 4.9084, -2.9782}};
  loop.solver.t_end = 6.0;
  cases.emplace_back("closed_loop", loop);
  return cases;
}

TEST(Simulator, SamplesBuiltOnWorkerThreadsAreTheSerialOnesBitForBit) {
  for (const auto& [name, s] : recorder_cases()) {
    const SimulationResult serial = simulate(s, with_sample_threads(1));
    // (the cases do reach their paths)
    if (name == "toggle") EXPECT_EQ(serial.status.reason, StopReason::toggle);
    if (name != "toggle") EXPECT_TRUE(serial.status.ok()) << name << ": " << serial.status.message;
    if (name == "target")
      EXPECT_GT(serial.followed_schedules[0].size(), s.crane.cylinders[0].spool.points.size());
    if (name == "off_grid") EXPECT_EQ(serial.samples.back().t, s.solver.t_end);
    for (const int threads : {2, 3, 5, 0}) {
      const SimulationResult r = simulate(s, with_sample_threads(threads));
      EXPECT_TRUE(same_bits(r.samples, serial.samples)) << name << ", " << threads << " threads";
      EXPECT_EQ(r.status.reason, serial.status.reason) << name;
      EXPECT_EQ(r.status.t, serial.status.t) << name;
      EXPECT_EQ(r.stats.steps, serial.stats.steps) << name;
    }
  }
}

TEST(Simulator, SamplesBuiltOnWorkerThreadsAreCompleteBetweenAdvances) {
  // a caller reads the samples between two advances and commands a valve: each
  // advance hands over every sample up to its time, the same as the serial recorder's
  for (const HydraulicsModel model : {HydraulicsModel::paper, HydraulicsModel::compressible}) {
    Scenario s = cornered();
    s.crane.hydraulics.model = model;
    const auto m = std::make_shared<const Model>(s);
    Simulator serial(m, with_sample_threads(1)), piped(m, with_sample_threads(3));
    for (const double t : {0.0004, 0.9876, 1.5, 2.75}) {
      serial.advance_to(t), piped.advance_to(t);
      ASSERT_TRUE(same_bits(piped.samples(), serial.samples())) << to_string(model) << " at " << t;
      EXPECT_EQ(piped.samples().back().t, serial.samples().back().t);
      if (t == 0.9876) serial.set_valve(3, 0.3, 0.05), piped.set_valve(3, 0.3, 0.05);
    }
    serial.advance_to(s.solver.t_end), piped.advance_to(s.solver.t_end);
    EXPECT_TRUE(same_bits(piped.samples(), serial.samples())) << to_string(model);
    // and a run without the command after a reset, reusing the pipeline
    piped.reset();
    piped.advance_to(s.solver.t_end);
    EXPECT_TRUE(same_bits(piped.take_result().samples, simulate(s).samples)) << to_string(model);
  }
}

TEST(Simulator, ModelValidatesItsScenario) {
  Scenario s;
  s.crane.m1 = -1.0;
  try {
    Model m(s, "my.toml");
    FAIL() << "accepted a negative mass";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "my.toml");
    EXPECT_EQ(e.key(), "crane.m1");
  }
}

}  // namespace
}  // namespace jibsim
