// test_cli.cpp - the jibsim tool end to end: exit codes, the two output files,
// messages for bad input that leave no files behind, and interruption.
//
// Each test runs the real binary (JIBSIM_BINARY) in a fresh temporary directory.
// Runs are kept short (t_end <= 0.5 s of simulated time) since each costs real time.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/scenario.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

using jibsim::test::Outcome;
using jibsim::test::quoted;
using jibsim::test::read_text;

// a measure as the run prints it: 4 significant digits
std::string fmt_measure(const nlohmann::json& v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v.get<double>());
  return text;
}

// a fresh directory per test, and the tool run in it
class Cli : public jibsim::test::DirectoryTest {
 protected:
  Cli() : DirectoryTest("jibsim_cli_") {}

  // true when DIR holds neither output nor any temporary file
  static bool no_outputs_in(const fs::path& dir) {
    if (!fs::exists(dir)) return true;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name == "trajectory.csv" || name == "summary.json" || name.find(".tmp.") != std::string::npos)
        return false;
    }
    return true;
  }
};

}  // namespace

TEST_F(Cli, HelpAndVersion) {
  Outcome r = jibsim("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("run"), std::string::npos);
  EXPECT_NE(r.out.find("calibrate"), std::string::npos);

  EXPECT_EQ(jibsim("run --help").code, 0);
  EXPECT_EQ(jibsim("calibrate --help").code, 0);

  r = jibsim("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind(std::string("jibsim ") + JIBSIM_VERSION, 0), 0u) << r.out;
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(jibsim("").code, 2);
  EXPECT_EQ(jibsim("frobnicate").code, 2);
  EXPECT_EQ(jibsim("run --no-such-option").code, 2);
  EXPECT_EQ(jibsim("calibrate --window abc").code, 2);
  EXPECT_EQ(jibsim("calibrate --target alpha_dot").code, 2);
}

TEST_F(Cli, RunWritesTrajectoryAndSummary) {
  const fs::path out = dir_ / "nested" / "out";
  const Outcome r = jibsim("run --set solver.t_end=0.5 -o " + quoted(out.string()));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("quantity"), std::string::npos);
  EXPECT_NE(r.out.find("steps"), std::string::npos);

  // the CSV: a header row and 501 samples every 1 ms
  const std::string csv = read_text(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("time[s],alpha[rad],beta[rad],u3[m],nu[rad]", 0), 0u) << csv.substr(0, 80);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 501);
  EXPECT_EQ(csv.find("nan"), std::string::npos);

  // the summary: valid JSON with the paper's table and no NaN
  const std::string text = read_text(out / "summary.json");
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j.contains("paper_table"));
  EXPECT_FALSE(j.at("paper_table").empty());
  EXPECT_EQ(j.at("status").at("reason"), "completed");
  EXPECT_EQ(j.at("scenario").at("solver").at("t_end"), 0.5);
  EXPECT_EQ(j.at("columns").at("p1"), "Pa");
  EXPECT_TRUE(j.at("extremes").contains("nu"));

  // nothing else left in the directory
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 2);
}

// the run's measures for any scenario; the paper's table for the paper's case (the
// embedded scenario, the shipped file, other solver settings) or with --compare-paper
TEST_F(Cli, RunPrintsItsMeasuresAndThePapersTableOnlyForThePapersCase) {
  const std::string out = " -o " + quoted((dir_ / "out").string());
  const std::string paper_file = quoted(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020.toml");
  const struct {
    std::string args;
    bool paper_table;
  } cases[] = {
      {"--set solver.t_end=0.3", true},
      {paper_file + " --set solver.t_end=0.3 --set solver.rtol=1e-7", true},
      {"--set solver.t_end=0.3 --set crane.m4=1000", false},
      {"--set solver.t_end=0.3 --set 'cylinder3.spool=[[0.0, 0.0]]'", false},
      {"--set solver.t_end=0.3 --set crane.m4=1000 --compare-paper", true},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome r = jibsim("run " + c.args + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.find("reported") != std::string::npos, c.paper_table) << r.out;
    EXPECT_EQ(r.out.find("calibrated") != std::string::npos, c.paper_table) << r.out;
    for (const char* name : {"largest_sway ", "residual_sway_amplitude ", "peak_pressure1..3 ", "peak_force1..3 ",
                             "dynamic_coefficient1..3 "})
      EXPECT_NE(r.out.find(name), std::string::npos) << name << "\n" << r.out;
  }

  // the printed values are the summary's measures; an absent one is "-" with its reason
  const Outcome r = jibsim("run --set solver.t_end=0.3 --set crane.m4=1000" + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir_ / "out" / "summary.json"));
  const nlohmann::json& m = summary.at("measures");
  EXPECT_NE(r.out.find(fmt_measure(m.at("largest_sway"))), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt_measure(m.at("peak_force1"))), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt_measure(m.at("dynamic_coefficient2"))), std::string::npos) << r.out;
  EXPECT_FALSE(m.contains("residual_sway_amplitude"));
  EXPECT_TRUE(summary.at("measures_absent").contains("residual_sway_amplitude"));
  EXPECT_NE(r.out.find("absent: cycle_time, residual_sway_amplitude"), std::string::npos) << r.out;

  // valves that close give the residual sway a value
  const std::string closing = "[[0.0, 0.0], [0.1, 1.0], [0.2, 1.0], [0.3, 0.0]]";
  const Outcome c = jibsim("run --set solver.t_end=0.5 --set 'cylinder1.spool=" + closing +
                           "' --set 'cylinder2.spool=" + closing + "' --set 'cylinder3.spool=" + closing + "'" + out);
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json mc = nlohmann::json::parse(read_text(dir_ / "out" / "summary.json")).at("measures");
  ASSERT_TRUE(mc.at("residual_sway_amplitude").is_number());
  EXPECT_NE(c.out.find(fmt_measure(mc.at("residual_sway_amplitude"))), std::string::npos) << c.out;
  EXPECT_EQ(c.out.find("absent: cycle_time"), std::string::npos) << c.out;
}

// the relief settings in use are the summary's; one at or below the supply is a warning
// of the compressible model, which has relief valves
TEST_F(Cli, ReliefSettingsFollowTheSupplyAndOneBelowItIsWarnedAbout) {
  const fs::path out = dir_ / "out";
  const std::string base = "run --set 'hydraulics.model=\"compressible\"' --set solver.t_end=0.2 -o " + quoted(out.string());
  Outcome r = jibsim(base + " --set hydraulics.pn=30e6");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(j.at("scenario").at("cylinder2").at("relief_pressure_a"), 37.5e6);
  EXPECT_EQ(r.err.find("relief_pressure"), std::string::npos) << r.err;

  r = jibsim(base + " --set cylinder2.relief_pressure_b=20e6");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("jibsim: warning: cylinder2.relief_pressure_b = 20 MPa is at or below the supply"),
            std::string::npos) << r.err;
  j = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(j.at("scenario").at("cylinder2").at("relief_pressure_b"), 20e6);
  bool warned = false;
  for (const auto& w : j.at("warnings")) warned |= w.get<std::string>().find("cylinder2.relief_pressure_b") == 0;
  EXPECT_TRUE(warned) << j.at("warnings").dump();
}

TEST_F(Cli, BadInputExitsThreeAndWritesNothing) {
  const fs::path out = dir_ / "out";
  const struct {
    std::string args;
    std::string named;  // what the message must name
  } cases[] = {
      {"--set crane.m9=1", "crane.m9"},
      {"--set crane.m1=-1", "crane.m1"},
      {"--set solver.t_end=0", "solver.t_end"},
      {"--set initial.nu=nan", "initial.nu"},
      {"--set linkage.DF=0.01 --set linkage.FG=0.01", "linkage"},
      {quoted((dir_ / "missing.toml").string()), "missing.toml"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome r = jibsim("run " + c.args + " -o " + quoted(out.string()));
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_EQ(r.err.rfind("jibsim: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << r.err;
    EXPECT_TRUE(no_outputs_in(out));
  }
}

TEST_F(Cli, UnwritableOutputDirectoryExitsThree) {
  // a path below a regular file can never be a directory
  std::ofstream(dir_ / "plain") << "x";
  Outcome r = jibsim("run --set solver.t_end=0.1 -o " + quoted((dir_ / "plain" / "out").string()));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("output"), std::string::npos) << r.err;

  r = jibsim("run --set solver.t_end=0.1 -o /proc/jibsim_x");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_FALSE(fs::exists("/proc/jibsim_x/trajectory.csv"));
}

TEST_F(Cli, CalibrateRefusesBadTargets) {
  Outcome r = jibsim("calibrate --target foo_dot=1 --target beta_dot=0.2 --target u3_dot=0.058");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("foo_dot"), std::string::npos) << r.err;

  // two targets for cylinder 1: the message names the flag and the second one
  r = jibsim("calibrate --target alpha_dot=0.077 --target u1_dot=0.1");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("--target"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cylinder 1"), std::string::npos) << r.err;

  r = jibsim("calibrate --window 0.4:0.2");
  EXPECT_EQ(r.code, 3) << r.err;
}

TEST_F(Cli, CalibrateASubsetOfTheCylinders) {
  // one target: cylinder 1 calibrated and pasted, the others kept and not pasted
  Outcome r = jibsim("calibrate --target alpha_dot=0.06");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
  const auto paste = r.out.find("lines to paste");
  ASSERT_NE(paste, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[cylinder1]", paste), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[cylinder2]", paste), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[cylinder3]", paste), std::string::npos) << r.out;
  // the kept flows are the scenario's, to every digit
  EXPECT_NE(r.out.find("0.0003012353741443583"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.00010559677575293606"), std::string::npos) << r.out;
  int kept = 0;
  for (auto at = r.out.find("(kept: no target)"); at != std::string::npos; at = r.out.find("(kept: no target)", at + 1))
    ++kept;
  EXPECT_EQ(kept, 2) << r.out;
  // no terminal: no progress line
  EXPECT_EQ(r.err.find("calibrate:"), std::string::npos) << r.err;

  // two targets given out of cylinder order
  r = jibsim("calibrate --target u3_dot=0.05 --target alpha_dot=0.07");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("[cylinder1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[cylinder3]"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[cylinder2]"), std::string::npos) << r.out;
}

TEST_F(Cli, CalibrateTheSlewingCranesSlewWithTheCylinders) {
  // the slew's rate phi_dot sets slewing.qmax, beside a cylinder's target
  const std::string scenario = quoted(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml");
  const fs::path out = dir_ / "cal";
  Outcome r = jibsim("calibrate " + scenario + " --target phi_dot=0.2 --target u3_dot=0.05 --window 2:4 -o " +
                     quoted(out.string()));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(out / "calibration.json"));
  EXPECT_TRUE(j["converged"].get<bool>());
  ASSERT_EQ(j["targets"].size(), 2u);
  EXPECT_EQ(j["targets"][1]["rate"], "phi_dot");  // in valve order: the slew after the cylinders
  EXPECT_EQ(j["targets"][1]["cylinder"], 4);
  EXPECT_EQ(j["targets"][1]["unit"], "rad/s");
  EXPECT_NEAR(j["targets"][1]["achieved"].get<double>(), 0.2, 1e-9);
  EXPECT_TRUE(j["slew"]["calibrated"].get<bool>());
  const double q = j["slew"]["qmax_m3_per_s"].get<double>();
  // fully open over the window, the slew turns at about qmax / D: (23)'s flow falls below
  // qmax only by the slew's small working pressure against pn
  const jibsim::Scenario base =
      jibsim::io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml");
  EXPECT_NEAR(q, 0.2 * base.slewing.drive.area, 1e-3 * 0.2 * base.slewing.drive.area);
  EXPECT_NE(r.out.find(fmt::format("[slewing]\nqmax = {:.17g}", q)), std::string::npos) << r.out;
  const jibsim::Scenario calibrated = jibsim::io::load_scenario_file((out / "calibrated.toml").string());
  EXPECT_EQ(calibrated.slewing.drive.qmax, q);
  EXPECT_EQ(calibrated.crane.cylinders[0].qmax, base.crane.cylinders[0].qmax);
  // calibrated.toml holds the flows: calibrating it again takes no iteration
  r = jibsim("calibrate " + quoted((out / "calibrated.toml").string()) +
             " --target phi_dot=0.2 --target u3_dot=0.05 --window 2:4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("converged after 0 iterations"), std::string::npos) << r.out;

  // the planar crane has no slew to calibrate
  r = jibsim("calibrate --target phi_dot=0.2");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("phi_dot=0.2: phi_dot is the slew's rate, and the scenario has no [slewing] table"),
            std::string::npos)
      << r.err;
}

TEST_F(Cli, CalibrateWritesTheCalibratedScenarioThatNeedsNoFurtherIteration) {
  const fs::path out = dir_ / "cal";
  Outcome r = jibsim("calibrate --target alpha_dot=0.06 -o " + quoted(out.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(out / "calibration.json"));
  EXPECT_TRUE(j["converged"].get<bool>());
  ASSERT_EQ(j["targets"].size(), 1u);
  EXPECT_EQ(j["targets"][0]["rate"], "alpha_dot");
  EXPECT_NEAR(j["targets"][0]["achieved"].get<double>(), 0.06, 1e-9);
  // the printed flow is the file's, to every digit, and the other two are kept
  const double q1 = j["cylinders"][0]["qmax_m3_per_s"].get<double>();
  EXPECT_NE(r.out.find(fmt::format("qmax = {:.17g}", q1)), std::string::npos) << r.out;
  EXPECT_FALSE(j["cylinders"][1]["calibrated"].get<bool>());
  EXPECT_EQ(j["cylinders"][1]["qmax_m3_per_s"].get<double>(), jibsim::Scenario{}.crane.cylinders[1].qmax);
  // calibrated.toml holds that flow: calibrating it again takes no iteration
  r = jibsim("calibrate " + quoted((out / "calibrated.toml").string()) + " --target alpha_dot=0.06");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("converged after 0 iterations"), std::string::npos) << r.out;
}

TEST_F(Cli, CalibrateThatDoesNotConvergeOffersNothingToPaste) {
  // the telescope's valve stays shut: no flow gives it a rate; with -o nothing is written
  const fs::path out = dir_ / "cal";
  const Outcome r =
      jibsim("calibrate --target u3_dot=0.058 --set 'cylinder3.spool=[[0.0, 0.0]]' -o " + quoted(out.string()));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_FALSE(fs::exists(out / "calibration.json"));
  EXPECT_FALSE(fs::exists(out / "calibrated.toml"));
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("NOT converged"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("lines to paste"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("qmax = "), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
}

TEST_F(Cli, InterruptedRunExits130AndWritesNothing) {
  // a long swing with all valves shut, interrupted soon after it starts
  const fs::path out = dir_ / "out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string o = out.string();
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(JIBSIM_BINARY, JIBSIM_BINARY, "run", "-o", o.c_str(), "--set", "solver.t_end=20000",
          "--set", "solver.output_dt=0.1", "--set", "initial.nu=0.3", "--set",
          "cylinder1.spool=[[0.0, 0.0]]", "--set", "cylinder2.spool=[[0.0, 0.0]]", "--set",
          "cylinder3.spool=[[0.0, 0.0]]", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // the output directory appears once the handlers are installed and the scenario is read
  for (int k = 0; k < 1000 && !fs::exists(out); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(no_outputs_in(out));
}

// `jibsim new`: a template that runs as the paper's case, never written over an
// existing file without --force
TEST_F(Cli, NewWritesATemplateAndKeepsAnExistingFile) {
  const fs::path file = dir_ / "my crane.toml";
  Outcome r = jibsim("new " + quoted(file.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = read_text(file);
  EXPECT_NE(text.find("name = 'my crane'"), std::string::npos);
  EXPECT_NE(text.find("# length of the first jib section [m]"), std::string::npos);

  // it runs, and as the paper's case it prints the paper's table
  r = jibsim("run " + quoted(file.string()) + " --set solver.t_end=0.3 -o " + quoted((dir_ / "out").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("reported"), std::string::npos) << r.out;

  // again: refused, naming the file, the file unchanged; --force replaces it
  jibsim::test::write_text(file, "# mine\n[crane]\nl1 = 5.0\n");
  r = jibsim("new " + quoted(file.string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find(file.string() + ": already exists; give --force"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(file), "# mine\n[crane]\nl1 = 5.0\n");
  r = jibsim("new --force " + quoted(file.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_text(file), text);

  // a directory, or a directory that does not exist: exit 3, nothing written
  r = jibsim("new " + quoted(dir_.string()));
  EXPECT_EQ(r.code, 3) << r.err;
  r = jibsim("new " + quoted((dir_ / "missing" / "my.toml").string()));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// one set of defaults: every writing command writes to ./out without -o, --settle is the
// same in study and optimize, --threads has one meaning
TEST_F(Cli, EveryWritingCommandDefaultsToOut) {
  const struct {
    const char* name;
    std::string args;
    const char* file;  // one of the files the command writes
  } commands[] = {
      {"run", "run --set solver.t_end=0.1", "summary.json"},
      {"study", "study combinations --strategies all-at-once", "study.csv"},
      {"sweep", "sweep --grid crane.m4=400:500:2 --set solver.t_end=0.1", "results.csv"},
      {"optimize", "optimize --vary cylinder1.start=0:0.5 --starts 1 --max-evals 2", "result.json"},
      {"chart", "chart levers --points 11", "lever_chart.csv"},
  };
  for (const auto& c : commands) {
    SCOPED_TRACE(c.name);
    const fs::path cwd = dir_ / c.name;
    fs::create_directories(cwd);
    const Outcome r = jibsim(c.args, "cd " + quoted(cwd.string()) + " &&");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(cwd / "out" / c.file));
  }

  // the same default and help for the options the commands share
  const std::string study = jibsim("study combinations --help").out, optimize = jibsim("optimize --help").out,
                    sweep = jibsim("sweep --help").out;
  EXPECT_NE(study.find("--settle S [3]"), std::string::npos) << study;
  EXPECT_NE(optimize.find("--settle S [3]"), std::string::npos) << optimize;
  for (const std::string* help : {&optimize, &sweep}) {
    EXPECT_NE(help->find("--threads T [0]"), std::string::npos) << *help;
    EXPECT_NE(help->find("0: one per hardware thread"), std::string::npos) << *help;
  }
  for (const std::string* help : {&study, &optimize, &sweep}) EXPECT_NE(help->find("-o,--output DIR [out]"), std::string::npos) << *help;
}

// a scenario with a [slewing] table: `run` writes the slewing crane's columns, `report`
// draws its run and `sweep` varies its keys; `study` and `optimize` refuse a slew that never shuts; the charts of the
// planar crane refuse it, exit 3 naming the table
TEST_F(Cli, RunsTheSlewingCraneThroughRunSweepStudyOptimizeAndCharts) {
  const std::string slew = " --set 'slewing.spool=[[0.0, 0.0], [0.2, 0.6]]'";
  const fs::path out = dir_ / "slew";
  Outcome r = jibsim("run --report --set solver.t_end=0.5" + slew + " -o " + quoted(out.string()));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("physical: yes"), std::string::npos) << r.out;
  const std::string csv = read_text(out / "trajectory.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* column : {",phi[rad],psi[rad],", ",torque_slew[N m],", ",rope_angle[rad],",
                             ",cargo_world_z[m],", ",bearing_tilting_moment[N m],"})
    EXPECT_NE(header.find(column), std::string::npos) << column << "\n" << header;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(j.at("columns").at("rope_angle"), "rad");
  EXPECT_GT(j.at("extremes").at("phi").at("max").get<double>(), 0.01);
  EXPECT_TRUE(fs::exists(out / "report.html"));
  // the slewing crane's measures, printed as summary.json has them
  EXPECT_GT(j.at("measures").at("largest_rope_angle").get<double>(), 0.0);
  EXPECT_GT(j.at("measures").at("peak_tilting_moment").get<double>(), 0.0);
  EXPECT_NE(r.out.find("peak_slewing_torque "), std::string::npos) << r.out;

  // the planar run has none of them
  r = jibsim("run --set solver.t_end=0.1 -o " + quoted((dir_ / "planar").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_text(dir_ / "planar" / "trajectory.csv").find("phi[rad]"), std::string::npos);
  EXPECT_EQ(read_text(dir_ / "planar" / "summary.json").find("rope_angle"), std::string::npos);
  EXPECT_EQ(r.out.find("peak_slewing_torque"), std::string::npos);

  // a sweep of a slewing key runs its cases
  r = jibsim("sweep --set solver.t_end=0.3 --grid slewing.j0=100:2000:2" + slew + " -o " + quoted((dir_ / "sweep").string()));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string results = read_text(dir_ / "sweep" / "results.csv");
  EXPECT_NE(results.find("slewing.j0[kg m^2]"), std::string::npos) << results.substr(0, 200);
  EXPECT_NE(results.find(",largest_rope_angle[rad],"), std::string::npos);
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 3);
  EXPECT_EQ(results.find("failed"), std::string::npos);

  // the study and the optimiser take the slew as a movement: one that never shuts is refused by name
  for (const std::string& command :
       {std::string("study combinations --target-time 1"), std::string("optimize --vary cylinder1.start=0:1")}) {
    SCOPED_TRACE(command);
    const fs::path dir = dir_ / "open_slew";
    r = jibsim(command + slew + " -o " + quoted(dir.string()));
    EXPECT_EQ(r.code, 3) << r.out << r.err;
    EXPECT_NE(r.err.find("slewing.spool = [[0, 0], [0.2, 0.6]]: the slew is a movement of the move"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "study.csv") || fs::exists(dir / "convergence.csv"));
  }
  // the charts take it: its jib plane (test_slewing_charts.cpp)
  const std::string grid = " --alpha-points 3 --gamma-points 3 --u3-points 2";
  for (const auto& [command, file] : {std::pair{"chart load" + grid, "load_chart.csv"},
                                      std::pair{std::string("chart levers --points 5"), "lever_chart.csv"},
                                      std::pair{"chart range" + grid, "range_outline.csv"}}) {
    SCOPED_TRACE(command);
    const fs::path dir = dir_ / "charts";
    r = jibsim(command + slew + " -o " + quoted(dir.string()));
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_TRUE(fs::exists(dir / file));
  }
}
