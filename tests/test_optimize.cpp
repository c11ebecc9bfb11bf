// test_optimize.cpp - valve timing optimisation: on the paper's crane the
// optimised start times leave a tenth of the simultaneous opening's residual sway,
// best.toml rerun by `jibsim run` reproduces the objective, a spent budget returns
// the best point with status "budget", the search is the same on one thread or two,
// and bad bounds, objectives and infeasible pressure limits are refused clearly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/io/optimize_output.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/studies/optimize.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace jibsim::optimize {
namespace {

using test::Outcome;
using test::read_text;

// the paper's move (start pose to the pose of the simultaneous opening at 5 s) with
// the three start times as the decision variables
Options start_time_problem(long max_evals, int starts) {
  Options o;
  for (const char* spec : {"cylinder1.start=0:2", "cylinder2.start=0:2", "cylinder3.start=0:2"})
    o.variables.push_back(parse_variable(spec));
  o.max_evals = max_evals;
  o.starts = starts;
  o.threads = 2;
  o.seed = 7;
  return o;
}

class OptimizeCli : public test::DirectoryTest {
 protected:
  OptimizeCli() : DirectoryTest("jibsim_optimize_") {}
};

TEST_F(OptimizeCli, StartTimesCutTheResidualSwayTenfoldAndBestTomlReproducesTheObjective) {
  const fs::path out = dir_ / "opt";
  const Outcome opt = jibsim("optimize -o '" + out.string() +
                             "' --vary cylinder1.start=0:2 --vary cylinder2.start=0:2 --vary cylinder3.start=0:2"
                             " --max-evals 80 --starts 2 --threads 2 --seed 7");
  ASSERT_EQ(opt.code, 0) << opt.err;
  const nlohmann::json r = nlohmann::json::parse(read_text(out / "result.json"));
  const double baseline = r["baseline"]["measures"]["residual_sway_amplitude"];
  const double best = r["objective"];
  EXPECT_GT(baseline, 0.1);  // the simultaneous opening swings the cargo by ~13 degrees
  EXPECT_LT(best, 0.1 * baseline) << "baseline " << baseline << " rad, optimum " << best << " rad";
  EXPECT_TRUE(r["feasible"].get<bool>());
  EXPECT_TRUE(r["status"] == "budget" || r["status"] == "converged") << r["status"];

  // `jibsim run best.toml` leaves the same swing amplitude
  const Outcome run = jibsim("run '" + (out / "best.toml").string() + "' -o '" + (dir_ / "rerun").string() + "'");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json s = nlohmann::json::parse(read_text(dir_ / "rerun" / "summary.json"));
  const double rerun = s["measures"]["residual_sway_amplitude"];
  EXPECT_NEAR(rerun, best, 1e-6 * best);

  // the other outputs: one convergence row per evaluation, both sides of the comparison
  const std::string csv = read_text(out / "convergence.csv");
  EXPECT_EQ(static_cast<long>(std::count(csv.begin(), csv.end(), '\n')), r["evaluations"].get<long>() + 1);
  EXPECT_EQ(csv.rfind("start[1],evaluation[1],index[1],cylinder1.start[s],", 0), 0u);
  const std::string md = read_text(out / "comparison.md");
  EXPECT_NE(md.find("| residual_sway_amplitude | rad |"), std::string::npos);
  EXPECT_NE(read_text(out / "comparison.csv").find("cycle_time,s,"), std::string::npos);
}

// the slewing crane: the slew's start is a variable like a valve's, the slewing crane's
// measures are objective terms, and best.toml repeats the reported objective
TEST_F(OptimizeCli, ThePumpsSaturationIsAnObjectiveTermOnTheLoadSensingCrane) {
  // The paper's move on one load-sensing pump of 90 L/min: all three valves at once ask
  // 92.6 L/min, and the pump runs at its flow limit for a second while the line builds
  // pressure. The quickest schedule that keeps the pump off its limit staggers the starts.
  const fs::path out = dir_ / "opt";
  const std::string scenario = std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_load_sensing.toml";
  const Outcome opt = jibsim("optimize '" + scenario + "' -o '" + out.string() +
                             "' --target-time 2 --vary cylinder1.start=0:3:0 --vary cylinder2.start=0:3:0.5"
                             " --vary cylinder3.start=0:3:0 --objective cycle_time+10*pump_saturated_time"
                             " --max-evals 60 --starts 2 --seed 3");
  ASSERT_EQ(opt.code, 0) << opt.out << opt.err;
  const nlohmann::json r = nlohmann::json::parse(read_text(out / "result.json"));
  EXPECT_TRUE(r["feasible"].get<bool>());
  const nlohmann::json& base = r["baseline"]["measures"];
  const double base_saturated = base["pump_saturated_time"];
  EXPECT_GT(base_saturated, 0.5);  // [s]
  // the objective of the baseline is its measures' sum
  EXPECT_NEAR(r["baseline_objective"].get<double>(), base["cycle_time"].get<double>() + 10.0 * base_saturated, 1e-12);

  // `jibsim run best.toml` gives the reported objective, with the pump off its limit
  // for all but a twentieth of the baseline's time
  const Outcome run = jibsim("run '" + (out / "best.toml").string() + "' -o '" + (dir_ / "rerun").string() + "'");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json m = nlohmann::json::parse(read_text(dir_ / "rerun" / "summary.json"))["measures"];
  const double best = r["objective"];
  EXPECT_NEAR(m["cycle_time"].get<double>() + 10.0 * m["pump_saturated_time"].get<double>(), best, 1e-6 * best);
  EXPECT_LT(m["pump_saturated_time"].get<double>(), base_saturated / 20.0);
  EXPECT_LT(best, 0.5 * r["baseline_objective"].get<double>());
  const nlohmann::json rerun = nlohmann::json::parse(read_text(dir_ / "rerun" / "summary.json"));
  EXPECT_TRUE(rerun["physical"].get<bool>()) << rerun["physical_reasons"].dump();

  // on the constant-pressure supply the pump's measures do not exist
  const Outcome bad = jibsim("optimize -o '" + (dir_ / "planar").string() +
                             "' --vary cylinder2.start=0:1 --objective pump_saturated_time");
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("pump_saturated_time is a measure of the load-sensing supply"), std::string::npos) << bad.err;
}

TEST_F(OptimizeCli, TheSlewsStartIsAVariableAndTheRopeAngleAnObjectiveOnTheSlewingCrane) {
  const fs::path out = dir_ / "opt";
  const std::string scenario = std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml";
  const Outcome opt = jibsim("optimize '" + scenario + "' -o '" + out.string() +
                             "' --set 'slewing.spool=[[0.0, 0.0], [0.5, 1.0], [1.0, 0.0]]' --target=-0.3:-1.2:1.2"
                             " --vary slewing.start=0:2:0 --vary cylinder3.start=0:2:0"
                             " --objective residual_rope_angle_peak --max-evals 30 --starts 1 --seed 3");
  ASSERT_EQ(opt.code, 0) << opt.out << opt.err;
  const nlohmann::json r = nlohmann::json::parse(read_text(out / "result.json"));
  const double baseline = r["baseline_objective"], best = r["objective"];
  EXPECT_TRUE(r["feasible"].get<bool>());
  // the search starts at the baseline (both valves at 0) and improves on it
  EXPECT_LT(best, baseline);
  const std::string csv = read_text(out / "convergence.csv");
  EXPECT_EQ(csv.rfind("start[1],evaluation[1],index[1],slewing.start[s],cylinder3.start[s],objective[1],", 0), 0u)
      << csv.substr(0, 200);
  EXPECT_NE(csv.find("residual_rope_angle_peak[rad]"), std::string::npos);
  const std::string first = csv.substr(csv.find('\n') + 1);
  const std::vector<std::string> cells = [&] {
    std::vector<std::string> c;
    std::stringstream in(first.substr(0, first.find('\n')));
    for (std::string x; std::getline(in, x, ',');) c.push_back(x);
    return c;
  }();
  ASSERT_GT(cells.size(), 6u);
  EXPECT_EQ(std::stod(cells[5]), baseline);  // the first evaluation: the baseline's schedule

  // the printed schedule: the slew's from the best start
  const double start = r["variables"][0]["best"];
  EXPECT_NE(read_text(out / "comparison.md").find(fmt::format("- slew: the scenario's schedule from {:.4g} s", start)),
            std::string::npos);
  const Scenario b = io::load_scenario_file((out / "best.toml").string());
  ASSERT_EQ(b.slewing.drive.spool.points.size(), 4u);
  EXPECT_EQ(b.slewing.drive.spool.points[1].t, start);
  EXPECT_EQ(b.slewing.drive.spool.points[3].t, start + 1.0);

  // `jibsim run best.toml` gives the reported objective
  const Outcome run = jibsim("run '" + (out / "best.toml").string() + "' -o '" + (dir_ / "rerun").string() + "'");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json s = nlohmann::json::parse(read_text(dir_ / "rerun" / "summary.json"));
  EXPECT_NEAR(s["measures"]["residual_rope_angle_peak"].get<double>(), best, 1e-6 * best);

  // on the planar crane neither the slew nor its measures exist
  Outcome bad = jibsim("optimize -o '" + (dir_ / "planar").string() + "' --vary slewing.start=0:1");
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("slewing.start=0:1: the scenario has no [slewing] table"), std::string::npos) << bad.err;
  bad = jibsim("optimize -o '" + (dir_ / "planar").string() +
               "' --vary cylinder1.start=0:1 --objective peak_slewing_torque");
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("peak_slewing_torque is a measure of the slewing crane"), std::string::npos) << bad.err;
  bad = jibsim("optimize '" + scenario + "' -o '" + (dir_ / "level").string() + "' --vary slewing.level=0.5:1");
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("its one parameter is slewing.start"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "planar" / "convergence.csv"));
}

TEST(Optimize, BestScenarioParsedBackGivesTheReportedObjective) {
  const Scenario base = paper_scenario();
  Options o = start_time_problem(12, 1);
  const Result r = run(base, o);
  ASSERT_FALSE(r.best.x.empty());
  const Scenario again = io::parse_scenario(io::to_toml(r.best_scenario), "best.toml");
  const Evaluation e = evaluate(again, r.target, o);
  EXPECT_NEAR(e.objective, r.best.objective, 1e-6 * std::abs(r.best.objective));
  // the best is the least feasible objective of the history
  for (const Evaluation& h : r.history)
    if (h.feasible) EXPECT_GE(h.objective, r.best.objective);
}

TEST(Optimize, ASpentBudgetReturnsTheBestPointWithStatusBudget) {
  Options o = start_time_problem(4, 1);
  const Result r = run(paper_scenario(), o);
  EXPECT_EQ(r.status, Status::budget) << r.message;
  ASSERT_EQ(r.history.size(), 4u);
  ASSERT_EQ(r.starts.size(), 1u);
  EXPECT_EQ(r.starts[0].nlopt_result, "MAXEVAL_REACHED");
  EXPECT_TRUE(r.best.feasible);
  for (const Evaluation& h : r.history) EXPECT_GE(h.objective, r.best.objective);
  EXPECT_EQ(r.best_scenario.crane.cylinders[0].close_at.coordinate, TargetCoordinate::alpha);
  EXPECT_EQ(r.best_scenario.crane.cylinders[1].close_at.coordinate, TargetCoordinate::u2);
}

TEST(Optimize, SameSeedSameSearchOnOneThreadOrTwo) {
  Options o = start_time_problem(8, 2);
  o.method = Method::isres;  // stochastic: NLopt's generator is seeded per start
  o.threads = 1;
  const Result one = run(paper_scenario(), o);
  o.threads = 2;
  const Result two = run(paper_scenario(), o);
  EXPECT_EQ(io::convergence_csv(one), io::convergence_csv(two));
}

// an error of optimize about option `key`, whose message holds `words`
void expect_input_error(const std::function<void()>& f, const std::string& key, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "accepted; expected an error about " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "optimize") << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(Optimize, BadBoundsAreRefused) {
  expect_input_error([] { parse_variable("cylinder1.start=2:1"); }, "vary", "lower bound must be below");
  expect_input_error([] { parse_variable("cylinder1.start=1:1"); }, "vary", "lower bound must be below");
  expect_input_error([] { parse_variable("cylinder2.start=0:inf"); }, "vary", "finite");
  expect_input_error([] { parse_variable("cylinder2.start=0:nan"); }, "vary", "finite");
  expect_input_error([] { parse_variable("cylinder1.start=-1:1"); }, "vary", "physical range");
  expect_input_error([] { parse_variable("cylinder3.level=0:1"); }, "vary", "physical range");
  expect_input_error([] { parse_variable("cylinder3.level=0.5:1.5"); }, "vary", "physical range");
  expect_input_error([] { parse_variable("cylinder1.close_ramp=0:1"); }, "vary", "physical range");
  expect_input_error([] { parse_variable("cylinder4.start=0:1"); }, "vary", "cylinderN.PARAM");
  expect_input_error([] { parse_variable("cylinder1.speed=0:1"); }, "vary", "unknown parameter");
  expect_input_error([] { parse_variable("cylinder1.start=0:1:2"); }, "vary", "within LO:HI");
  Options o = start_time_problem(10, 1);
  o.variables.push_back(parse_variable("cylinder1.start=0:1"));
  expect_input_error([&] { check(paper_scenario(), o); }, "vary", "given twice");
  const Variable v = parse_variable("cylinder2.close_ramp=0.05:0.5:0.2");
  EXPECT_EQ(v.cylinder, 1);
  EXPECT_EQ(v.parameter, Parameter::close_ramp);
  EXPECT_DOUBLE_EQ(v.x0, 0.2);
}

TEST(Optimize, FixedValuesShareTheVariablesKeyAndRangeChecks) {
  const Fixed f = parse_fixed("cylinder3.level=0.8");
  EXPECT_EQ(f.cylinder, 2);
  EXPECT_EQ(f.parameter, Parameter::level);
  EXPECT_DOUBLE_EQ(f.value, 0.8);
  expect_input_error([] { parse_fixed("cylinder3.level"); }, "fix", "cylinderN.PARAM=VALUE");
  expect_input_error([] { parse_fixed("cylinder4.level=0.8"); }, "fix", "cylinderN.PARAM");
  expect_input_error([] { parse_fixed("cylinder1.speed=1"); }, "fix", "unknown parameter");
  expect_input_error([] { parse_fixed("cylinder3.level=0.5:1"); }, "fix", "finite number");
  expect_input_error([] { parse_fixed("cylinder3.level=nan"); }, "fix", "finite number");
  expect_input_error([] { parse_fixed("cylinder3.level=0"); }, "fix", "physical range");
  expect_input_error([] { parse_fixed("cylinder1.close_shift=0.6"); }, "fix", "physical range");
}

TEST(Optimize, MethodsParseOnceToTheirEnum) {
  // every name back to itself, in the order of Method
  for (std::size_t k = 0; k < method_names().size(); ++k) {
    const Method m = parse_method(method_names()[k]);
    EXPECT_EQ(static_cast<std::size_t>(m), k);
    EXPECT_EQ(to_string(m), method_names()[k]);
  }
  EXPECT_TRUE(is_global(Method::direct));
  EXPECT_FALSE(is_global(Method::cobyla));
  EXPECT_TRUE(takes_constraints(Method::isres));
  EXPECT_FALSE(takes_constraints(Method::bobyqa));
  expect_input_error([] { parse_method("newton"); }, "method", "unknown method");
  expect_input_error([] { parse_method("COBYLA"); }, "method", "unknown method");
}

TEST(Optimize, ObjectivesParseAsWeightedSums) {
  const Objective o = parse_objective("1*residual_sway_amplitude + 0.1*cycle_time+2e-6*peak_pressure2");
  ASSERT_EQ(o.terms.size(), 3u);
  EXPECT_EQ(o.terms[0].name, "residual_sway_amplitude");
  EXPECT_DOUBLE_EQ(o.terms[1].weight, 0.1);
  EXPECT_EQ(o.terms[2].name, "peak_pressure2");
  EXPECT_DOUBLE_EQ(o.terms[2].weight, 2e-6);
  expect_input_error([] { parse_objective("sway"); }, "objective", "unknown measure");
  // a term is the measure's index in the one table, found once
  for (const Term& t : o.terms) EXPECT_EQ(measure_table()[t.measure].name, t.name);
  // every measure the optimiser's outputs carry is an objective term
  // (a maximised one with a negative weight, and only so)
  for (const MeasureInfo& m : measure_table())
    if (m.outputs & kInOptimize) EXPECT_NO_THROW(parse_objective((maximised(m.name) ? "-" : "") + m.name)) << m.name;
  expect_input_error([] { parse_objective("full_outreach_capacity"); }, "objective", "negative weight");
  EXPECT_DOUBLE_EQ(parse_objective("cycle_time-2e-3*full_outreach_capacity").terms[1].weight, -2e-3);
  EXPECT_DOUBLE_EQ(parse_objective("-full_outreach_capacity").terms[0].weight, -1.0);
  // the names before the one vocabulary are refused with the new one
  expect_input_error([] { parse_objective("residual_sway"); }, "objective", "use residual_sway_amplitude");
  expect_input_error([] { parse_objective("residual_peak"); }, "objective", "use residual_sway_peak");
  expect_input_error([] { parse_objective("1e-3*peak_pressure"); }, "objective", "use largest_peak_pressure");
  expect_input_error([] { parse_objective("-1*cycle_time"); }, "objective", "weight");
  expect_input_error([] { parse_objective(""); }, "objective", "empty");
}

TEST(Optimize, APressureLimitBelowTheHoldingPressureIsInfeasible) {
  Options o = start_time_problem(10, 1);
  o.max_pressure = 5e6;  // cylinder 1 holds the jib at ~8 MPa
  expect_input_error([&] { check(paper_scenario(), o); }, "max_pressure", "infeasible");
}

TEST_F(OptimizeCli, BadInputExitsWithCode3) {
  Outcome r = jibsim("optimize -o '" + (dir_ / "a").string() + "' --vary cylinder1.open_ramp=0.5:0.1");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("lower bound must be below"), std::string::npos);
  r = jibsim("optimize -o '" + (dir_ / "a").string() + "' --vary cylinder1.start=0:1 --max-pressure 1e6");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("infeasible"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "a" / "best.toml"));
}

}  // namespace
}  // namespace jibsim::optimize
