// test_slew_findings.cpp - the model's findings on the slew drive's chambers (findings.hpp):
// a compressible slewing run whose slew chamber falls below vacuum, or rises above its relief
// setting plus hydraulics.relief_override, is warned about with the chamber, the drive and the
// time (the measures min_pA_slew ... max_pB_slew), in run_physics' reasons and in
// summary.json's "warnings"; a quarter slew within its chambers' range has no warning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/sim/simulator.hpp"
#include "support.hpp"

namespace jibsim {
namespace {

// the slewing crane on the compressible model, cylinders shut, 0.5 % entrained air (so
// that the cylinders' trapped oil stays above vacuum as the slew loads them), the slew
// valve opened over 0.5 s and shut at `shut` over `closing` [s]
Scenario slew(double shut, double closing) {
  Scenario s;
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  s.crane.hydraulics.air_fraction = 0.005;
  s.slewing = paper_slewing();
  s.slewing.enabled = true;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.initial.alpha_dot = s.initial.beta_dot = s.initial.u3_dot = 0.0;
  s.slewing.drive.spool.points = {{0.0, 0.0}, {0.5, 1.0}, {shut, 1.0}, {shut + closing, 0.0}};
  s.solver.t_end = shut + closing + 2.0;
  return s;
}

// the findings' messages that name `what`
std::vector<std::string> naming(const std::vector<std::string>& messages, const std::string& what) {
  std::vector<std::string> out;
  std::copy_if(messages.begin(), messages.end(), std::back_inserter(out),
               [&](const std::string& m) { return m.find(what) != std::string::npos; });
  return out;
}

// the least and largest slew chamber pressures of the samples [Pa]
struct Extremes {
  double min_a = 1e300, min_b = 1e300, max_a = -1e300, max_b = -1e300;
};
Extremes extremes(const SimulationResult& r) {
  Extremes e;
  for (const Sample& m : r.samples) {
    e.min_a = std::min(e.min_a, m.pa_slew), e.min_b = std::min(e.min_b, m.pb_slew);
    e.max_a = std::max(e.max_a, m.pa_slew), e.max_b = std::max(e.max_b, m.pb_slew);
  }
  return e;
}

// the slew at full speed shut in 10 ms at t = 3 s, without entrained air: the chamber it
// was filling is stretched by the turning jib until its oil would cavitate (at about
// 3.54 s; the cylinders' trapped oil, loaded by the swinging jib, falls below it as well,
// which are the cylinders' own findings)
Scenario hard_stop() {
  Scenario s = slew(3.0, 0.01);
  s.crane.hydraulics.air_fraction = 0.0;
  s.solver.t_end = 3.7;
  return s;
}

TEST(SlewFindings, AHardStopPullsTheInletChamberBelowVacuumAndItIsWarned) {
  const Scenario s = hard_stop();
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Measures m = measure_run(s, r);
  const Extremes e = extremes(r);
  ASSERT_LT(e.min_a, kVacuumGauge);  // chamber A turns phi positive: the one the valve filled
  // the measure is the samples' least (located between them, so at most as low)
  EXPECT_LE(m.value("min_pA_slew"), e.min_a);
  EXPECT_GT(m.value("t_min_pA_slew"), 3.0);
  const std::vector<std::string> w = naming(model_warnings(s, m), "of the slew drive falls to");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("chamber A of the slew drive"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find(fmt::format("at t = {:.4g} s", m.value("t_min_pA_slew"))), std::string::npos) << w[0];
  // the run is not physical, for that reason
  const RunPhysics p = run_physics(s, m);
  EXPECT_FALSE(p.physical);
  EXPECT_EQ(naming(p.reasons, "chamber A of the slew drive").size(), 1u);
}

TEST(SlewFindings, AChamberAboveItsReliefIsWarnedNamingTheSlewingKey) {
  // the column turning at 0.8 rad/s from the start, over three times what the open valve
  // drives: chamber B, the outlet, is pressed out faster than its relief passes qmax at
  // the setting plus relief_override (at about 0.07 s)
  Scenario s = slew(3.0, 0.01);
  s.slewing.drive.spool.points = {{0.0, 1.0}, {0.3, 1.0}, {0.31, 0.0}};
  s.initial.phi_dot = 0.8;
  s.solver.t_end = 1.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Measures m = measure_run(s, r);
  const double limit = s.slewing.drive.relief_pressure_b + s.crane.hydraulics.relief_override;
  ASSERT_GT(extremes(r).max_b, limit);
  EXPECT_GE(m.value("max_pB_slew"), extremes(r).max_b);
  const std::vector<std::string> w = naming(model_warnings(s, m), "above its relief setting");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("chamber B of the slew drive reaches"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("slewing.relief_pressure_b = 25 MPa plus hydraulics.relief_override = 1 MPa"), std::string::npos)
      << w[0];
  EXPECT_NE(w[0].find(fmt::format("at t = {:.4g} s", m.value("t_max_pB_slew"))), std::string::npos) << w[0];
  EXPECT_FALSE(run_physics(s, m).physical);
}

TEST(SlewFindings, ASlewReliefAtTheSupplyIsAnAdvisoryNamingItsKey) {
  Scenario s = slew(3.0, 1.0);
  s.slewing.drive.relief_pressure_a = s.crane.hydraulics.pn;
  s.solver.t_end = 0.5;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Measures m = measure_run(s, r);
  const std::vector<std::string> w = naming(model_warnings(s, m), "slewing.relief_pressure_a = 20 MPa is at or below");
  EXPECT_EQ(w.size(), 1u);
}

TEST(SlewFindings, AQuarterSlewClosedGentlyHasNone) {
  // the valve shut over 1 s: both chambers stay between vacuum and their reliefs
  const Scenario s = slew(8.7, 1.0);
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Extremes e = extremes(r);
  EXPECT_GT(std::min(e.min_a, e.min_b), kVacuumGauge);
  EXPECT_LT(e.max_a, s.slewing.drive.relief_pressure_a);
  EXPECT_LT(e.max_b, s.slewing.drive.relief_pressure_b);
  const Measures m = measure_run(s, r);
  const std::vector<std::string> w = model_warnings(s, m);
  EXPECT_TRUE(w.empty()) << w.front();
  EXPECT_TRUE(run_physics(s, m).physical);
  EXPECT_TRUE(physical_checks(false).starts_with("no slack rope, no chamber below vacuum"));
}

TEST(SlewFindings, ThePapersSlewDriveHasNoChamberMeasures) {
  Scenario s = slew(3.0, 1.0);
  s.crane.hydraulics.model = HydraulicsModel::paper;
  s.solver.t_end = 1.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Measures m = measure_run(s, r);
  for (const char* n : {"max_pA_slew", "t_max_pA_slew", "min_pB_slew", "t_min_pB_slew"}) {
    EXPECT_TRUE(std::isnan(m.value(n))) << n;
    EXPECT_EQ(m.absent_reason(n), "the paper's slew drive has no chambers") << n;
  }
  EXPECT_TRUE(naming(model_warnings(s, m), "the slew drive").empty());
}

class SlewFindingsCommand : public test::DirectoryTest {
 protected:
  SlewFindingsCommand() : DirectoryTest("jibsim_slew_findings_") {}
};

TEST_F(SlewFindingsCommand, TheSummaryAndTheReportCarryTheSlewChamberWarning) {
  // the hard stop of the first test as a file: summary.json's "warnings" and the report's
  // physical-status banner
  test::write_text(dir_ / "hard_stop.toml",
                   "format_version = 1\n[hydraulics]\nmodel = \"compressible\"\nair_fraction = 0.0\n"
                   "[cylinder1]\nspool = [[0.0, 0.0]]\n[cylinder2]\nspool = [[0.0, 0.0]]\n[cylinder3]\n"
                   "spool = [[0.0, 0.0]]\n[slewing]\nspool = [[0.0, 0.0], [0.5, 1.0], [3.0, 1.0], [3.01, 0.0]]\n"
                   "[solver]\nt_end = 3.7\n");
  const auto r = jibsim("run " + test::quoted((dir_ / "hard_stop.toml").string()) + " -o " +
                        test::quoted((dir_ / "out").string()) + " --report");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir_ / "out" / "summary.json"));
  std::vector<std::string> warnings = j.at("warnings").get<std::vector<std::string>>();
  EXPECT_EQ(naming(warnings, "chamber A of the slew drive falls to").size(), 1u) << j.at("warnings").dump();
  EXPECT_FALSE(j.at("physical").get<bool>());
  EXPECT_EQ(naming(j.at("physical_reasons").get<std::vector<std::string>>(), "chamber A of the slew drive").size(), 1u);
  const std::string html = test::read_text(dir_ / "out" / "report.html");
  EXPECT_NE(html.find("<strong>Not physical</strong>"), std::string::npos);
  EXPECT_NE(html.find("chamber A of the slew drive falls to"), std::string::npos);
}

}  // namespace
}  // namespace jibsim
