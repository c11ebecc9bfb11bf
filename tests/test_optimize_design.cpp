// test_optimize_design.cpp - crane design optimisation: `jibsim optimize`
// varying a linkage dimension for the load chart's design measures. The lever-arm
// formula of (11) predicts how cylinder 1's capacity grows with OB, and so where the
// optimum lies; the capacity objective is `jibsim chart load`'s number; refused
// geometries are failed evaluations, never NaN; bad input is exit 3 naming the value.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/studies/charts.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/studies/optimize.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace jibsim::optimize {
namespace {

using test::Outcome;
using test::read_text;

// the lever arm of cylinder 1 by the triangle A-O-B of (11), written out here:
// h = dU1/dalpha = AO OB sin(phi) / U1, U1^2 = AO^2 + OB^2 - 2 AO OB cos(phi),
// phi = theta2 + alpha - theta3 [m/rad]
double lever_arm_by_formula(const LinkageGeometry& g, double alpha) {
  const double phi = g.theta2 + alpha - g.theta3;
  return g.AO * g.OB * std::sin(phi) / std::sqrt(g.AO * g.AO + g.OB * g.OB - 2.0 * g.AO * g.OB * std::cos(phi));
}

// the design problem: OB within [lo, hi], the full-outreach capacity maximised
Options ob_problem(double lo, double hi) {
  Options o;
  o.variables.push_back(parse_variable(fmt::format("linkage.OB={}:{}", lo, hi)));
  o.objective = parse_objective("-1e-3*full_outreach_capacity");
  o.chart_grid = {21, 21, 3};
  o.starts = 1;
  o.threads = 1;
  o.max_evals = 40;
  return o;
}

// the candidate's design measures through the optimiser's own evaluation
Evaluation design_evaluation(const Options& o, double ob) {
  const Scenario base;
  const Scenario s = design_scenario(base, o, {ob});
  return evaluate(s, {base.initial.alpha, base.initial.beta, base.initial.u3}, o);
}

TEST(OptimizeDesign, TheLeverArmFormulaGivesHowCylinder1sCapacityGrowsWithOB) {
  // Rotating alpha with gamma and u3 held turns the whole jib rigidly about O, so by
  // virtual work F1 h = g (S + m r): S the jib's static moment about O (no part of it
  // depends on OB), m the cargo at outreach r. Where cylinder 1 limits, F1 = p_lim A1,
  // and the capacity m* = (p_lim A1 h - g S) / (g r): two values of OB at one pose
  // differ by p_lim A1 (h2 - h1) / (g r), h from the formula alone.
  constexpr double kRel = 1e-9;  // the affine fit of the holding pressures loses ~1e-12
  const Scenario base;
  const InitialState& x = base.initial;
  Options o = ob_problem(0.4, 0.6);
  const Scenario s1 = design_scenario(base, o, {0.45}), s2 = design_scenario(base, o, {0.55});
  const PoseCapacity c1 = pose_capacity(s1, x.alpha, x.beta, x.u3), c2 = pose_capacity(s2, x.alpha, x.beta, x.u3);
  ASSERT_EQ(c1.limiting, 0);
  ASSERT_EQ(c2.limiting, 0);
  EXPECT_DOUBLE_EQ(c1.outreach, c2.outreach);  // OB moves no part of the jib
  const Cylinder& cyl = base.crane.cylinders[0];
  const double h1 = lever_arm_by_formula(s1.crane.linkage, x.alpha), h2 = lever_arm_by_formula(s2.crane.linkage, x.alpha);
  EXPECT_NEAR(h1, cylinder1_kinematics(s1.crane.linkage, x.alpha).dU1_dalpha, 1e-15);
  const double predicted = cyl.pressure_limit * cyl.area * (h2 - h1) / (base.crane.g * c1.outreach);
  EXPECT_NEAR(c2.capacity - c1.capacity, predicted, kRel * c2.capacity);

  // d ln h / d OB = AO (AO - OB cos phi) / (OB U1^2) > 0 for OB < AO at every phi: a
  // capacity that cylinder 1 limits grows with OB over [0.4, 0.6] m, and so does the
  // chart's at full outreach (cylinder 1 limits it there at both bounds)
  for (double ob : {0.4, 0.6}) {
    const LoadChart chart = load_chart(design_scenario(base, o, {ob}), o.chart_grid, "test");
    const PoseCapacity* far = &chart.poses[0];
    for (const PoseCapacity& p : chart.poses)
      if (p.outreach > far->outreach) far = &p;
    EXPECT_EQ(far->limiting, 0) << "OB = " << ob;
  }
  double previous = 0.0;
  for (double ob = 0.40; ob <= 0.6 + 1e-12; ob += 0.05) {
    const Evaluation e = design_evaluation(o, ob);
    ASSERT_FALSE(e.failed) << e.note;
    const double capacity = e.measures.value("full_outreach_capacity");
    EXPECT_GT(capacity, previous) << "OB = " << ob;
    previous = capacity;
  }
}

TEST(OptimizeDesign, OptimisingOBForTheFullOutreachCapacityEndsAtTheUpperBound) {
  // the known answer of the test above: the largest OB of the box. From OB = 0.45 m
  // (below the paper's 0.5 m), COBYLA must reach 0.6 m; 1 mm is far inside the 0.2 m
  // box and far outside its stop (xtol 1e-4 of the box, 0.02 mm)
  constexpr double kTol = 1e-3;  // [m]
  Options o = ob_problem(0.4, 0.6);
  o.variables[0] = parse_variable("linkage.OB=0.4:0.6:0.45");
  const Result r = run(Scenario{}, o);
  ASSERT_EQ(r.best.x.size(), 1u);
  EXPECT_NEAR(r.best.x[0], 0.6, kTol);
  EXPECT_TRUE(r.best.feasible);
  EXPECT_LT(r.best.objective, r.baseline.objective);  // minimised: -1e-3 capacity
  EXPECT_DOUBLE_EQ(r.best_scenario.crane.linkage.OB, r.best.x[0]);  // best.toml carries it
  EXPECT_DOUBLE_EQ(r.baseline_scenario.crane.linkage.OB, 0.5);
  // the paper's derived strokes: the working range's pressure is beyond relief, and says why
  EXPECT_GT(r.best.measures.value("working_range_peak_pressure"), 25e6);
  EXPECT_NE(r.message.find("beyond every relief setting (2.5e+07 Pa)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("give retracted_length and stroke"), std::string::npos) << r.message;

  // bounds that exclude the paper's value: the answer is still the upper one
  const Result low = run(Scenario{}, ob_problem(0.3, 0.45));
  ASSERT_EQ(low.best.x.size(), 1u);
  EXPECT_NEAR(low.best.x[0], 0.45, kTol);
}

class OptimizeDesignCli : public test::DirectoryTest {
 protected:
  OptimizeDesignCli() : DirectoryTest("jibsim_optimize_design_") {}
};

TEST_F(OptimizeDesignCli, TheCapacityObjectiveIsChartLoadsCapacityAtFullOutreach) {
  // `jibsim chart load` of the same geometry: the envelope row of the largest outreach
  const Outcome chart = jibsim("chart load --set linkage.OB=0.55 -o " + test::quoted((dir_ / "chart").string()));
  ASSERT_EQ(chart.code, 0) << chart.err;
  std::istringstream csv(read_text(dir_ / "chart" / "load_chart.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  std::vector<std::string> head;
  ASSERT_TRUE(split_csv(line, head));
  ASSERT_EQ(head[1], "outreach[m]");
  ASSERT_EQ(head[2], "capacity[kg]");
  double reach = -1.0, capacity = -1.0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    double r = 0.0, c = 0.0;
    ASSERT_TRUE(split_csv(line, f) && parse_double(f[1], r) && parse_double(f[2], c)) << line;
    if (r > reach || (r == reach && c > capacity)) reach = r, capacity = c;
  }

  // the optimiser's candidate at that value, on the chart's default grid
  Options o = ob_problem(0.4, 0.6);
  o.chart_grid = ChartGrid{};
  const Evaluation e = design_evaluation(o, 0.55);
  ASSERT_FALSE(e.failed) << e.note;
  EXPECT_EQ(e.measures.value("full_outreach_capacity"), capacity);  // to the bit: one code path
  EXPECT_EQ(e.objective, -1e-3 * capacity);
  EXPECT_GT(e.measures.value("working_range_peak_pressure"), 0.0);
}

TEST_F(OptimizeDesignCli, TheSameSearchThroughTheCommandLineWritesTheDesignMeasures) {
  const fs::path out = dir_ / "ob";
  const Outcome r = jibsim("optimize -o " + test::quoted(out.string()) +
                           " --vary linkage.OB=0.4:0.6 --objective -1e-3*full_outreach_capacity --starts 1"
                           " --max-evals 40 --chart-grid 21:21:3");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(out / "result.json"));
  EXPECT_EQ(j["variables"][0]["name"], "linkage.OB");
  EXPECT_EQ(j["variables"][0]["unit"], "m");
  EXPECT_DOUBLE_EQ(j["variables"][0]["baseline"].get<double>(), 0.5);
  EXPECT_NEAR(j["variables"][0]["best"].get<double>(), 0.6, 1e-3);
  EXPECT_GT(j["best"]["measures"]["full_outreach_capacity"].get<double>(),
            j["baseline"]["measures"]["full_outreach_capacity"].get<double>());
  EXPECT_TRUE(j["best"]["measures"]["cycle_time"].is_null());  // a design objective alone runs nothing
  const std::string conv = read_text(out / "convergence.csv");
  EXPECT_NE(conv.find("linkage.OB[m]"), std::string::npos);
  EXPECT_NE(conv.find("full_outreach_capacity[kg]"), std::string::npos);
  EXPECT_NE(read_text(out / "comparison.csv").find("working_range_peak_pressure,Pa,"), std::string::npos);
  EXPECT_NE(read_text(out / "comparison.md").find("- linkage.OB: 0.5 -> 0.6"), std::string::npos);
  // best.toml is the optimum's crane
  EXPECT_DOUBLE_EQ(io::load_scenario_file((out / "best.toml").string()).crane.linkage.OB,
                   j["variables"][0]["best"].get<double>());
  // and problem.toml reruns the same search
  const Outcome again = jibsim("optimize -o " + test::quoted((dir_ / "again").string()) + " --problem " +
                               test::quoted((out / "problem.toml").string()));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(read_text(dir_ / "again" / "convergence.csv"), conv);
}

TEST_F(OptimizeDesignCli, RefusedGeometriesAreFailedEvaluationsWithTheirReasonAndNoNaN) {
  // DF from 5 cm to 2 m: the four-bar E-D-F-G does not close, or the start pose lies
  // past the toggle, over part of the box
  const fs::path out = dir_ / "df";
  const Outcome r = jibsim("optimize -o " + test::quoted(out.string()) +
                           " --vary linkage.DF=0.05:2 --objective -1e-3*full_outreach_capacity --starts 2"
                           " --max-evals 30 --chart-grid 11:11:2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(out / "result.json"));
  ASSERT_GT(j["failed_evaluations"].get<long>(), 0);
  for (const nlohmann::json& f : j["failures"]) EXPECT_FALSE(f["note"].get<std::string>().empty());
  EXPECT_TRUE(j["feasible"].get<bool>());
  for (const char* file : {"convergence.csv", "comparison.csv", "comparison.md", "result.json", "best.toml"}) {
    std::string text = read_text(out / file);
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_EQ(text.find("nan"), std::string::npos) << file;
  }
  // a failed row: failed = 1 and the failed objective, never a number of a measure
  EXPECT_NE(read_text(out / "convergence.csv").find(fmt::format(",{},", kFailedObjective)), std::string::npos);
}

TEST_F(OptimizeDesignCli, BadDesignInputIsExit3NamingTheOptionAndValue) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--vary linkage.XY=0.4:0.6", "--vary linkage.XY=0.4:0.6: unknown parameter or key"},
      {"--vary linkage.OB=0.001:0.6", "--vary linkage.OB=0.001:0.6: bounds outside the plausible range"},
      {"--vary linkage.OB=0.6:0.4", "--vary linkage.OB=0.6:0.4: the lower bound must be below the upper bound"},
      {"--vary linkage.OB=0.5:0.5", "--vary linkage.OB=0.5:0.5: the lower bound must be below"},
      {"--vary cylinder1.spool[0].t=0:1", "--vary cylinder1.spool[0].t=0:1: unknown parameter or key"},
      {"--vary linkage.OB=0.4:0.6 --objective full_outreach_capacity",
       "--objective full_outreach_capacity: full_outreach_capacity is maximised: give it a negative weight"},
      {"--vary cylinder1.start=0:1 --objective -full_outreach_capacity",
       "--objective -full_outreach_capacity: a design measure of the load chart does not change with the valve"},
      {"--vary linkage.OB=0.4:0.6 --vary cylinder1.start=0:1 --objective -full_outreach_capacity",
       "--vary cylinder1.start=0:1: cylinder1.start does not change the load chart"},
      {"--vary linkage.OB=0.4:0.6 --objective -full_outreach_capacity --chart-grid 1:41:5",
       "--chart-grid 1:41:5: expected three whole numbers"},
      {"--vary linkage.OB=0.4:0.6 --vary linkage.OB=0.45:0.55", "--vary linkage.OB=0.45:0.55: linkage.OB is given twice"},
      {"--vary cylinder1.start=0:1 --fix linkage.OB=0.5", "--fix linkage.OB=0.5: expected cylinderN.PARAM"},
  };
  for (const auto& [args, message] : cases) {
    const Outcome r = jibsim("optimize -o " + test::quoted((dir_ / "bad").string()) + " " + args);
    EXPECT_EQ(r.code, 3) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << args;
  }
  // in a problem file: the file, the key and the spec
  test::write_text(dir_ / "p.toml", "format_version = 1\n[optimize]\nvary = [\"linkage.OB=0.6:0.4\"]\n"
                                    "objective = \"-1e-3*full_outreach_capacity\"\n");
  const Outcome p = jibsim("optimize -o " + test::quoted((dir_ / "bad").string()) + " --problem " +
                           test::quoted((dir_ / "p.toml").string()));
  EXPECT_EQ(p.code, 3) << p.err;
  EXPECT_NE(p.err.find("optimize.vary"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("linkage.OB=0.6:0.4"), std::string::npos) << p.err;
}

}  // namespace
}  // namespace jibsim::optimize
