// test_measures.cpp - every measure of measures.hpp against a known answer: a
// held boom with a swinging cargo (a pendulum with an exact energy integral, its
// amplitude, outreach and rope tension known in closed form), trajectories built
// by hand (ramps, peaks, valve instants, windows) whose measures are arithmetic,
// and the same run through `jibsim run`, a one-case sweep, the study and an optimiser
// evaluation, which must report the same value under the same name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sstream>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/report/study_output.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"
#include "measures/accumulator.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/studies/optimize.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jibsim/studies/study.hpp"
#include "support.hpp"

namespace jibsim {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------
// the held boom: every valve closed from t = 0, the cargo released at nu0

constexpr double kNu0 = 0.3;  // [rad]

Scenario held_boom() {
  Scenario s;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.initial.nu = kNu0;
  s.solver.t_end = 3.0;
  // tight tolerances: the energy integral then holds to ~1e-10 of the swing's energy
  s.solver.rtol = 1e-10;
  s.solver.atol = 1e-12;
  return s;
}

const SimulationResult& held_run() {
  static const SimulationResult r = simulate(held_boom());
  return r;
}

// the amplitude from the energy integral is the release angle, at every sample; with
// rtol 1e-10 the swing's energy holds to ~1e-9, so 1e-6 rad leaves a wide margin
// while a wrong formula (l3 nu_dot^2 / g: 2x the kinetic term) misses by ~0.1 rad
constexpr double kAmplitudeTol = 1e-6;  // [rad]

TEST(Measures, ResidualSwayAmplitudeOfAHeldBoomIsTheReleaseAngleWheneverTaken) {
  const Scenario s = held_boom();
  const SimulationResult& r = held_run();
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::vector<Sample>& v = r.samples;

  // no valve ever opens: the cycle is over at t = 0
  EXPECT_EQ(cycle_time(v), 0.0);
  const Measures m = measure_run(s, r);
  EXPECT_EQ(m.value("cycle_time"), 0.0);
  EXPECT_NEAR(m.value("residual_sway_amplitude"), kNu0, kAmplitudeTol);

  // taken at the end of every prefix of the run, including the samples next to a zero
  // crossing of nu (where all the energy is kinetic, and a wrong kinetic term shows most)
  int crossings = 0;
  for (std::size_t k = 1; k < v.size(); ++k) {
    const std::vector<Sample> prefix(v.begin(), v.begin() + static_cast<long>(k) + 1);
    const double a = residual_sway_amplitude(s.crane, prefix, 0.0);
    ASSERT_NEAR(a, kNu0, kAmplitudeTol) << "t = " << v[k].t;
    if ((v[k - 1].nu > 0) != (v[k].nu > 0)) {
      ++crossings;
      EXPECT_LT(std::abs(v[k].nu), 0.01);  // the sample is at the crossing: nearly all kinetic
    }
  }
  EXPECT_GE(crossings, 3);  // the period is about 1.8 s

  // the residual peak is the largest |nu| after the cycle, the release angle itself
  EXPECT_DOUBLE_EQ(m.value("residual_sway_peak"), kNu0);
  EXPECT_DOUBLE_EQ(m.value("largest_sway"), kNu0);
  EXPECT_EQ(m.value("t_largest_sway"), 0.0);
}

TEST(Measures, SwayAmplitudeIsTheEnergyIntegralOfThePendulum) {
  // at the bottom all the energy is kinetic: l3 w^2 / 2 = g (1 - cos A)
  const double l3 = 0.8, g = 9.81, A = 0.4;
  const double w = std::sqrt(2.0 * g * (1.0 - std::cos(A)) / l3);
  EXPECT_NEAR(sway_amplitude(l3, g, 0.0, w), A, 1e-14);
  EXPECT_NEAR(sway_amplitude(l3, g, 0.0, -w), A, 1e-14);
  // at the turning point all of it is potential
  EXPECT_NEAR(sway_amplitude(l3, g, -A, 0.0), A, 1e-14);
}

TEST(Measures, HeldBoomOutreachAndRopeTensionAreThePendulumsOwn) {
  const Scenario s = held_boom();
  const SimulationResult& r = held_run();
  ASSERT_TRUE(r.status.ok());
  const Measures m = measure_run(s, r);
  const Crane& c = s.crane;
  const Sample& first = r.samples.front();

  // the tip is still: the cargo reaches tip_x + l3 sin(nu0) (the start) and its height
  // is lowest at nu = 0; sampling at 1 ms misses the turning point by O((w dt)^2)
  constexpr double kSampledPosition = 1e-5;  // [m]
  EXPECT_NEAR(m.value("max_outreach"), first.tip_x + c.l3 * std::sin(kNu0), kSampledPosition);
  EXPECT_NEAR(m.value("max_height"), first.tip_y - c.l3 * std::cos(kNu0), kSampledPosition);

  // rope tension of a point pendulum: m4 g (3 cos nu - 2 cos A), least at the turning
  // points (m4 g cos A) and largest at the bottom (m4 g (3 - 2 cos A))
  constexpr double kSampledTension = 1e-5;  // relative, the same sampling of the extremes
  const double W = c.m4 * c.g;
  EXPECT_NEAR(m.value("min_rope_tension") / (W * std::cos(kNu0)), 1.0, kSampledTension);
  EXPECT_NEAR(m.value("max_rope_tension") / (W * (3.0 - 2.0 * std::cos(kNu0))), 1.0, kSampledTension);
  EXPECT_FALSE(m.absent_reason("t_rope_slack").empty());  // taut throughout

  // nothing moves the boom: no hydraulic energy, no work, holding forces before = after
  EXPECT_EQ(m.value("hydraulic_energy"), 0.0);
  EXPECT_EQ(m.value("cylinder_work"), 0.0);
  for (const char* n : {"1", "2", "3"})
    EXPECT_DOUBLE_EQ(m.value(std::string("holding_force_before") + n), m.value(std::string("holding_force_after") + n));
  // kinetic + potential is conserved: the change is the integration error only
  const double swing = W * c.l3 * (1.0 - std::cos(kNu0));
  EXPECT_LT(std::abs(m.value("mechanical_energy_change")), 1e-6 * swing);
  EXPECT_NEAR(m.value("mechanical_energy_change"), r.samples.back().energy - first.energy, 1e-9 * swing);
}

TEST(Measures, StaticReactionsAreTheSampleOfABoomAtRest) {
  // at rest with the cargo hanging still the run's first sample is statics: the joint
  // reactions of the sample (from the dynamics) equal those of the holding forces
  Scenario s = held_boom();
  s.initial.nu = 0.0;
  s.solver.t_end = 0.01;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const Sample& m0 = r.samples.front();
  const std::array<double, 2> stat = static_reactions(s);
  constexpr double kStatics = 1e-9;  // relative: two routes through the same statics, rounding only
  EXPECT_NEAR(stat[0] / std::hypot(m0.reaction_O_x, m0.reaction_O_y), 1.0, kStatics);
  EXPECT_NEAR(stat[1] / std::hypot(m0.reaction_E_x, m0.reaction_E_y), 1.0, kStatics);
  const std::array<double, 3> hold = holding_forces(s, s.initial.alpha, s.initial.beta, s.initial.u3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m0.f[i] / hold[i], 1.0, kStatics) << i;
}

// ---------------------------------------------------------------------------------------
// trajectories built by hand

// a sample at t with every valve shut and everything else zero
Sample at(double t) {
  Sample m{};
  m.t = t;
  return m;
}

TEST(Measures, ValveCloseTimeIsTheEndOfTheRampBetweenSamples) {
  // valve 2 (index 1) closes over a ramp ending at 0.2345 s, sampled every 0.01 s
  const double t_close = 0.2345, ramp = 0.1;
  std::vector<Sample> v;
  for (int k = 0; k <= 40; ++k) {
    Sample m = at(0.01 * k);
    m.opening[1] = std::clamp((t_close - m.t) / ramp, 0.0, 1.0);
    m.flow[1] = m.opening[1] > 0.0 ? 1e-4 : 0.0;
    v.push_back(m);
  }
  constexpr double kRounding = 1e-14;  // [s] a linear extrapolation, exact up to rounding
  EXPECT_NEAR(valve_close_time(v, 1), t_close, kRounding);
  EXPECT_EQ(valve_close_time(v, 0), 0.0);            // never opened
  EXPECT_EQ(valve_close_time(v, 0, 7.0), 7.0);       // ... or what the caller says then
  EXPECT_NEAR(cycle_time(v), t_close, kRounding);

  // still open at the last sample: no close time, no cycle, no residual
  v.back().opening[2] = 0.5;
  v.back().flow[2] = 1e-4;
  EXPECT_TRUE(std::isnan(valve_close_time(v, 2)));
  EXPECT_TRUE(std::isnan(cycle_time(v)));
  EXPECT_TRUE(std::isnan(residual_sway_peak(v, cycle_time(v))));
  Scenario s;
  SimulationResult r;
  r.samples = v;
  const Measures m = measure_run(s, r, {.loads = false, .energy = false, .not_computed = "not computed here"});
  for (const char* n : {"cycle_time", "residual_sway_amplitude", "residual_sway_peak"}) {
    EXPECT_TRUE(std::isnan(m.value(n))) << n;
    EXPECT_EQ(m.absent_reason(n), "a valve is still open at the end of the run") << n;
  }
  EXPECT_EQ(m.absent_reason("peak_reaction_O"), "not computed here");
  EXPECT_EQ(m.absent_reason("hydraulic_energy"), "not computed here");
}

TEST(Measures, ResidualSwayPeakIsTheLargestSwayAfterTheLastClose) {
  // nu = 0.5 sin(t) up to 1 s, the valves shut at 1 s, then nu = 0.1 sin(10 t)
  std::vector<Sample> v;
  for (int k = 0; k <= 2000; ++k) {
    Sample m = at(0.001 * k);
    m.opening[0] = m.t < 1.0 ? 1.0 - m.t : 0.0;  // a ramp from 1 to 0 over [0, 1]
    m.flow[0] = m.opening[0] > 0.0 ? 1e-4 : 0.0;
    m.nu = m.t < 1.0 ? 0.5 * std::sin(m.t) : 0.1 * std::sin(10.0 * m.t);
    v.push_back(m);
  }
  const double t_closed = cycle_time(v);
  EXPECT_NEAR(t_closed, 1.0, 1e-12);
  double expected = 0.0;
  for (const Sample& m : v)
    if (m.t >= t_closed) expected = std::max(expected, std::abs(m.nu));
  EXPECT_EQ(residual_sway_peak(v, t_closed), expected);
  EXPECT_GT(expected, 0.0999);  // 0.1 sin(10 t) reaches its crest on the 1 ms grid to 1e-4
  const Peak largest = largest_sway(v);
  EXPECT_EQ(largest.value, std::abs(v[999].nu));  // 0.5 sin(0.999), the last open sample
  EXPECT_EQ(largest.t, v[999].t);
}

TEST(Measures, PeakPressureIsTheLargestMagnitudeLikeTheForce) {
  // p3 swings from +1.2 MPa to -3.9 MPa: the peak is 3.9 MPa, with the time of the minimum
  std::vector<Sample> v;
  for (int k = 0; k <= 100; ++k) {
    Sample m = at(0.01 * k);
    m.p[2] = k == 20 ? 1.2e6 : (k == 70 ? -3.9e6 : 1e5);
    m.f[2] = -0.1 * m.p[2];
    v.push_back(m);
  }
  EXPECT_EQ(peak_pressure(v, 2).value, 3.9e6);
  EXPECT_EQ(peak_pressure(v, 2).t, v[70].t);
  EXPECT_EQ(peak_force(v, 2).value, 3.9e5);
  EXPECT_EQ(peak_force(v, 2).t, v[70].t);
}

TEST(Measures, ValveInstantsAreLeftOutOfEveryExtremeOfAJumpingQuantityAndOfNoState) {
  // one sample at the instant a spool starts to open: opening 0, flow at the floor,
  // with the jump in every load; it must set no peak, but the sway there counts
  std::vector<Sample> v;
  for (int k = 0; k <= 10; ++k) {
    Sample m = at(0.1 * k);
    for (int i = 0; i < 3; ++i) m.opening[i] = 1.0, m.flow[i] = 1e-4, m.p[i] = 1e6, m.f[i] = 1e4;
    m.rope_tension = 5e3;
    m.reaction_O_x = 1e4;
    m.reaction_E_x = 2e4;
    m.nu = 0.01;
    v.push_back(m);
  }
  Sample& j = v[4];
  ASSERT_FALSE(at_valve_instant(j));
  j.opening[1] = 0.0;
  j.flow[1] = 1e-11;  // the flow floor
  ASSERT_TRUE(at_valve_instant(j));
  j.opening[1] = 0.5 * kInstantOpening;  // below the bound, still an instant
  ASSERT_TRUE(at_valve_instant(j));
  j.p = {2e7, -2e7, 2e7};
  j.f = {9e5, -9e5, 9e5};
  j.pa = {2e7, 2e7, 2e7};
  j.pb = {-2e7, -2e7, -2e7};
  j.rope_tension = -2.5e4;
  j.reaction_O_x = 9e5;
  j.reaction_E_x = 9e5;
  j.nu = 0.3;

  Scenario s;
  SimulationResult r;
  r.samples = v;
  const Measures m = measure_run(s, r);
  for (const char* n : {"1", "2", "3"}) {
    EXPECT_EQ(m.value(std::string("peak_pressure") + n), 1e6) << n;
    EXPECT_EQ(m.value(std::string("peak_force") + n), 1e4) << n;
    EXPECT_EQ(m.value(std::string("max_pA") + n), 0.0) << n;
    EXPECT_EQ(m.value(std::string("min_pB") + n), 0.0) << n;
  }
  EXPECT_EQ(m.value("peak_reaction_O"), 1e4);
  EXPECT_EQ(m.value("peak_reaction_E"), 2e4);
  EXPECT_EQ(m.value("min_rope_tension"), 5e3);
  EXPECT_FALSE(m.absent_reason("t_rope_slack").empty());  // the instant's slack does not count
  EXPECT_EQ(m.value("largest_sway"), 0.3);                 // the sway is a state: it counts
  EXPECT_EQ(m.value("t_largest_sway"), j.t);

  // the summary's column extremes follow the same rule
  const std::vector<Column>& cols = trajectory_columns();
  const std::vector<Extremum> ext = column_extremes(v);
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (std::string(cols[c].name) == "p2") EXPECT_EQ(ext[c].min, 1e6);
    if (std::string(cols[c].name) == "rope_tension") EXPECT_EQ(ext[c].min, 5e3);
    if (std::string(cols[c].name) == "nu") EXPECT_EQ(ext[c].max, 0.3);
  }
}

TEST(Measures, PaperWindowMeansAreExactForLinearMotion) {
  // u3 = 0.058 t and p1 = 1e6 (1 + t) on an uneven grid: the mean rate is 0.058, the
  // mean pressure the value at the window's middle, 1.3e6
  std::vector<Sample> v;
  for (double t = 0.0; t <= 0.5; t += 0.0137) {
    Sample m = at(t);
    m.u3 = 0.058 * t;
    m.p[0] = 1e6 * (1.0 + t);
    v.push_back(m);
  }
  Scenario s;
  SimulationResult r;
  r.samples = v;
  const Measures m = measure_run(s, r);
  constexpr double kRounding = 1e-12;  // relative: trapezoids of a linear function are exact
  EXPECT_NEAR(m.value("mean_u3_dot") / 0.058, 1.0, kRounding);
  EXPECT_NEAR(m.value("mean_p1") / 1.3e6, 1.0, kRounding);
  EXPECT_EQ(m.value("mean_alpha_dot"), 0.0);

  // a run that ends before the window's end has no window measures, and says why
  r.samples.resize(20);  // to t = 0.26 s
  const Measures cut = measure_run(s, r);
  for (const char* n : {"mean_u3_dot", "mean_alpha_dot", "mean_beta_dot", "mean_p1", "mean_p2", "mean_p3"}) {
    EXPECT_TRUE(std::isnan(cut.value(n))) << n;
    EXPECT_NE(cut.absent_reason(n).find("window"), std::string::npos) << n;
  }
}

// a trajectory given in closed form at every instant, as the solver's interpolant gives
// the run's: the sway a sinusoid about 0.01 rad (so that its crest, which falls between
// two stretch ends, is the largest |nu|, not its trough), the rope
// tension a line through zero between two of them, p1 a sinusoid over the window
struct ClosedForm final : SampleSource {
  static constexpr double kA = 0.2, kOmega = 2.0 * M_PI * 1.3, kMid = 0.01;  // [rad, rad/s, rad]
  static constexpr double kT0 = 1000.0, kSlope = 2000.0 / 1.0137;  // [N, N/s]: zero at 0.50685 s
  static constexpr double kP = 1e6;                                // [Pa]
  Sample at(double t) const override {
    Sample m{};
    m.t = t;
    m.nu = kMid + kA * std::sin(kOmega * t);
    m.nu_dot = kA * kOmega * std::cos(kOmega * t);
    m.rope_tension = kT0 - kSlope * t;
    m.p[0] = kP * std::sin(kOmega * t);
    return m;
  }
};

TEST(Measures, TheRunsExtremesFirstInstantsAndMeansAreThoseOfContinuousTime) {
  // fed in stretches of 10 ms (the steps of a run), the accumulator finds the crest of
  // the sway between stretch ends, the slack instant between them and the window's
  // exact mean; the same trajectory fed as 10 ms samples misses the crest by
  // A (omega dt)^2 / 8 at most and puts the slack at the next sample
  const ClosedForm f;
  const Scenario s;
  MeasureAccumulator cont(s), sampled(s);
  constexpr double kDt = 0.01;  // [s]
  cont.add_point(f.at(0.0));
  sampled.add_point(f.at(0.0));
  for (int k = 1; k <= 100; ++k) {
    cont.add_stretch(f.at(k * kDt), f);
    sampled.add_point(f.at(k * kDt));
  }
  const Measures mc = cont.finish({}), ms = sampled.finish({});
  const double t_crest = M_PI / (2.0 * ClosedForm::kOmega);  // 0.1923 s, between 0.19 and 0.20
  const double t_slack = ClosedForm::kT0 / ClosedForm::kSlope;  // 0.50685 s
  // located to 1e-6 of a stretch: the crest's value to (1e-6 omega dt)^2 / 2 of it
  constexpr double kValueTol = 1e-10, kTimeTol = 1e-7;  // [-, s]
  const double crest = ClosedForm::kMid + ClosedForm::kA;
  EXPECT_NEAR(mc.value("largest_sway"), crest, kValueTol * crest);
  EXPECT_NEAR(mc.value("t_largest_sway"), t_crest, kTimeTol);
  EXPECT_NEAR(mc.value("t_rope_slack"), t_slack, kTimeTol);
  // the samples' answers are the grid's: below the crest, the slack at the next sample
  EXPECT_LT(ms.value("largest_sway"), crest * (1.0 - 1e-5));
  EXPECT_NEAR(ms.value("t_rope_slack"), 0.51, 1e-12);
  // the mean over the window by Simpson's rule on every stretch: off by (dt/2)^4
  // omega^4 / 180 of it, 2e-8
  const TimeWindow w = kPaperWindow;
  const double exact = ClosedForm::kP * (std::cos(ClosedForm::kOmega * w.start) - std::cos(ClosedForm::kOmega * w.end)) /
                       (ClosedForm::kOmega * (w.end - w.start));
  EXPECT_NEAR(mc.value("mean_p1"), exact, 1e-7 * std::abs(exact));
  EXPECT_GT(std::abs(ms.value("mean_p1") - exact), 1e-5 * std::abs(exact));  // the trapezoids' error
  EXPECT_GT(cont.evaluations(), 100);
}

// the closed form with p1 also as the cap side's pressure pA1 (the paper's model writes
// the working chamber's pressure into one of them): the searches for peak_pressure1 and
// for max_pA1 maximise the same values and so ask for the same instants
struct TwinPressures final : SampleSource {
  ClosedForm f;
  Sample at(double t) const override {
    Sample m = f.at(t);
    m.p[0] = m.pa[0] = ClosedForm::kP * (2.0 + std::sin(ClosedForm::kOmega * t));
    return m;
  }
};

// a source that counts the instants asked of it more than once in a stretch
struct CountingSource final : SampleSource {
  const SampleSource& inner;
  mutable std::vector<double> asked;
  mutable long repeats = 0;
  explicit CountingSource(const SampleSource& s) : inner(s) {}
  Sample at(double t) const override {
    repeats += std::count(asked.begin(), asked.end(), t) > 0;
    asked.push_back(t);
    return inner.at(t);
  }
};

TEST(Measures, AStretchAsksItsSourceForEachInstantOnce) {
  // the interpolant gives the same point for the same instant, so a search that comes
  // back to an instant another took (here: two channels of the same values) reuses it
  const TwinPressures f;
  const Scenario s;
  MeasureAccumulator acc(s);
  CountingSource counting(f);
  acc.add_point(f.at(0.0));
  long asked = 0;
  constexpr double kDt = 0.01;  // [s]
  for (int k = 1; k <= 100; ++k) {
    counting.asked.clear();
    acc.add_stretch(f.at(k * kDt), counting);
    asked += static_cast<long>(counting.asked.size());
  }
  EXPECT_EQ(counting.repeats, 0);
  EXPECT_EQ(acc.evaluations(), asked);
  // both searches found the crest of p1, at the same instant, between stretch ends
  const Measures m = acc.finish({});
  EXPECT_EQ(m.value("peak_pressure1"), m.value("max_pA1"));
  EXPECT_EQ(m.value("t_peak_pressure1"), m.value("t_max_pA1"));
  EXPECT_NE(std::fmod(m.value("t_peak_pressure1"), kDt), 0.0);
  EXPECT_NEAR(m.value("peak_pressure1"), 3.0 * ClosedForm::kP, 1e-9 * ClosedForm::kP);
}

TEST(Measures, ARunsMeasuresDoNotDependOnItsOutputGrid) {
  // the measures are taken during the integration: the same with samples every 1 ms,
  // every 13.7 ms and with none at all (a sweep's case), bit for bit
  Scenario fine = Scenario{};
  Scenario coarse = fine;
  coarse.solver.output_dt = 0.0137;
  const SimulationResult a = simulate(fine), b = simulate(coarse), c = simulate(fine, {.record_samples = false});
  ASSERT_TRUE(a.status.ok() && b.status.ok() && c.status.ok());
  ASSERT_TRUE(c.samples.empty());
  const Measures ma = measure_run(fine, a), mb = measure_run(coarse, b), mc = measure_run(fine, c);
  for (std::size_t k = 0; k < measure_table().size(); ++k) {
    const std::string& n = measure_table()[k].name;
    EXPECT_EQ(ma.present(k), mc.present(k)) << n;
    if (!ma.present(k)) continue;
    EXPECT_EQ(ma.value(k), mb.value(k)) << n;
    EXPECT_EQ(ma.value(k), mc.value(k)) << n;
  }
  // while the samples, taken as points, miss the telescope's pressure crest just after
  // its opening ramp ends (0.1002 s, between the samples at 0.100 and 0.101 s)
  SimulationResult points = a;
  points.measures = nullptr;
  const Measures mp = measure_run(fine, points);
  EXPECT_GT(ma.value("peak_pressure3"), mp.value("peak_pressure3") * (1.0 + 1e-3));
}

TEST(Measures, DynamicCoefficientsArePeakOverHolding) {
  const Scenario s;
  SimulationOptions o;
  const SimulationResult r = simulate(s, o);
  ASSERT_TRUE(r.status.ok());
  const Measures m = measure_run(s, r);
  double largest = 0.0;
  for (const char* n : {"1", "2", "3"}) {
    const std::string k = n;
    const double before = m.value("holding_force_before" + k), after = m.value("holding_force_after" + k);
    EXPECT_EQ(m.value("dynamic_coefficient" + k), m.value("peak_force" + k) / std::abs(before));
    EXPECT_EQ(m.value("dynamic_coefficient_larger_holding" + k),
              m.value("peak_force" + k) / std::max(std::abs(before), std::abs(after)));
    largest = std::max(largest, m.value("dynamic_coefficient" + k));
  }
  EXPECT_EQ(m.value("largest_dynamic_coefficient"), largest);
  EXPECT_EQ(m.value("dynamic_coefficient_O"), m.value("peak_reaction_O") / m.value("static_reaction_O"));
  // the energy account closes: input = dissipated + stored + work for the paper's model
  EXPECT_LT(std::abs(m.value("hydraulic_balance_residual")), 1e-9 * m.value("hydraulic_energy"));
  // the start pressures are the model's jump to Pn at t = 0, by definition at the instant
  for (const char* n : {"1", "2", "3"}) EXPECT_EQ(m.value(std::string("start_pressure") + n), s.crane.hydraulics.pn);
}

TEST(Measures, TheTableNamesEveryMeasureOnceWithAUnitAndADefinition) {
  std::set<std::string> names;
  for (const MeasureInfo& i : measure_table()) {
    EXPECT_TRUE(names.insert(i.name).second) << i.name;
    EXPECT_FALSE(i.unit.empty()) << i.name;
    EXPECT_FALSE(i.definition.empty()) << i.name;
    EXPECT_EQ(i.name.find_first_of("[], "), std::string::npos) << i.name;
    // every run measure is in summary.json; the design measures are the load chart's
    EXPECT_TRUE((i.outputs & kInSummary) || i.needs == MeasureNeeds::chart) << i.name;
  }
  // a fresh set knows every name and says each is not yet set
  const Measures m;
  for (const MeasureInfo& i : measure_table()) EXPECT_FALSE(m.absent_reason(i.name).empty()) << i.name;
  EXPECT_EQ(measure_index("residual_sway"), -1);  // the old, ambiguous name is not a measure
  EXPECT_EQ(unit_header("p1", "Pa"), "p1[Pa]");
}

TEST(Measures, DocsListEveryMeasureWithItsUnit) {
  // docs/MEASURES.md's table has one row per measure: | `name` | unit | ...
  const std::string doc = test::read_text(fs::path(JIBSIM_SOURCE_DIR) / "docs" / "MEASURES.md");
  ASSERT_FALSE(doc.empty());
  for (const MeasureInfo& i : measure_table())
    EXPECT_NE(doc.find("| `" + i.name + "` | " + i.unit + " |"), std::string::npos) << i.name;
}

// ---------------------------------------------------------------------------------------
// one run, every output: the same value under the same name

class MeasuresCli : public test::DirectoryTest {
 protected:
  MeasuresCli() : DirectoryTest("jibsim_measures_") {}
};

TEST_F(MeasuresCli, RunSweepStudyAndOptimiserReportTheSameMeasuresOfOneRun) {
  // the study's all-at-once strategy to a near target: its valves close on targets
  study::Options o;
  o.target_time = 1.0;
  o.settle = 0.5;
  o.strategies = {"simultaneous"};
  const Scenario base;
  const study::StudyResult res = study::run_study(base, o);
  ASSERT_EQ(res.rows.size(), 1u);
  const study::StrategyResult& w = res.rows[0];
  ASSERT_TRUE(w.all_closed) << w.note;

  // the final run of the strategy as a scenario file, through `jibsim run`
  Scenario s = study::strategy_scenario(base, res.target, w.open_time, o.open_ramp, o.close_ramp, w.t_end);
  validate(s, "test");
  test::write_text(dir_ / "final.toml", io::to_toml(s));
  const test::Outcome run = jibsim("run '" + (dir_ / "final.toml").string() + "' -o '" + (dir_ / "run").string() + "'");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(test::read_text(dir_ / "run" / "summary.json"));
  const nlohmann::json row = report::study_json(res)["strategies"][0];

  // every measure the study carries: present in both or absent in both, and equal
  int compared = 0;
  for (const MeasureInfo& i : measure_table()) {
    if (!(i.outputs & kInStudy) || !measure_applies(i, base)) continue;
    const bool in_run = summary["measures"].contains(i.name), in_study = row["measures"].contains(i.name);
    ASSERT_EQ(in_run, in_study) << i.name;
    EXPECT_EQ(summary["measure_units"][i.name], i.unit) << i.name;
    if (!in_run) continue;
    EXPECT_EQ(summary["measures"][i.name].get<double>(), row["measures"][i.name].get<double>()) << i.name;
    EXPECT_EQ(summary["measures"][i.name].get<double>(), w.measures.value(i.name)) << i.name;
    ++compared;
  }
  EXPECT_GT(compared, 40);
  EXPECT_TRUE(std::isfinite(summary["measures"]["cycle_time"].get<double>()));

  // an optimiser evaluation of the same scenario: its objective terms by the same names
  optimize::Options oo;
  const optimize::Evaluation e =
      optimize::evaluate(s, {res.target.alpha, res.target.beta, res.target.u3}, oo);
  ASSERT_FALSE(e.failed) << e.note;
  for (const std::string& name : optimize::measure_names()) {
    // absent in both (a control measure of this open-loop run), or the same number
    if (!summary["measures"].contains(name))
      EXPECT_TRUE(std::isnan(e.measures.value(name))) << name;
    else
      EXPECT_EQ(e.measures.value(name), summary["measures"][name].get<double>()) << name;
  }
  EXPECT_EQ(e.objective, summary["measures"]["residual_sway_amplitude"].get<double>());  // the default objective

  // a one-case sweep of the same file (m4 set to its own value): every results.csv column
  // that is a measure holds the summary's number, written to read back exactly
  const double m4 = s.crane.m4;
  const test::Outcome sw = jibsim(fmt::format("sweep '{}' -o '{}' --grid crane.m4={}:{}:1",
                                              (dir_ / "final.toml").string(), (dir_ / "sweep").string(), m4, m4));
  ASSERT_EQ(sw.code, 0) << sw.err;
  std::istringstream csv(test::read_text(dir_ / "sweep" / "results.csv"));
  std::string head_line, row_line;
  ASSERT_TRUE(std::getline(csv, head_line) && std::getline(csv, row_line));
  std::vector<std::string> head, fields;
  ASSERT_TRUE(split_csv(head_line, head) && split_csv(row_line, fields));
  ASSERT_EQ(head.size(), fields.size());
  int in_sweep = 0;
  for (std::size_t k = 0; k < head.size(); ++k) {
    const std::string name = head[k].substr(0, head[k].find('['));
    if (measure_index(name) < 0) continue;
    // absent in both (an empty field, and in measures_absent with its reason), or equal
    ASSERT_EQ(summary["measures"].contains(name), !fields[k].empty()) << name;
    if (fields[k].empty()) {
      EXPECT_TRUE(summary["measures_absent"].contains(name)) << name;
      continue;
    }
    double v = kNaN;
    ASSERT_TRUE(parse_double(fields[k], v)) << name << " = '" << fields[k] << "'";
    EXPECT_EQ(v, summary["measures"][name].get<double>()) << name;
    ++in_sweep;
  }
  EXPECT_GT(in_sweep, 80);
}

TEST(Measures, TheResidualSwayIsTakenAfterTheLastClosingOnly) {
  // the telescope runs out and stops at 1.1 s, then moves back from 2.2 s to 2.6 s: every
  // valve is closed between 1.1 and 2.2 s too, but the residual measures are those after
  // cycle_time, the last closing; the move back leaves less sway than the gap had, so a
  // measure that kept the gap's swing is too large
  Scenario s;
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}};
  s.crane.cylinders[1].spool.points = {{0.0, 0.0}};
  s.crane.cylinders[2].spool.points = {{0.0, 0.0}, {0.1, 1.0}, {1.0, 1.0}, {1.1, 0.0},
                                       {2.2, 0.0}, {2.3, -0.3}, {2.5, -0.3}, {2.6, 0.0}};
  s.solver.t_end = 6.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Measures m = measure_run(s, r);
  EXPECT_NEAR(m.value("cycle_time"), 2.6, 1e-12);
  double gap = 0.0, after = 0.0;
  for (const Sample& x : r.samples) {
    if (x.t >= 1.1 && x.t <= 2.2) gap = std::max(gap, std::abs(x.nu));
    if (x.t >= 2.6) after = std::max(after, std::abs(x.nu));
  }
  ASSERT_GT(gap, 1.1 * after);  // the case the test is about
  EXPECT_GE(m.value("residual_sway_peak"), after);
  EXPECT_LE(m.value("residual_sway_peak"), after * (1.0 + 1e-3));
}

}  // namespace
}  // namespace jibsim
