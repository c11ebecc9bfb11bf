// test_optimize_problem.cpp - problem files for `jibsim optimize --problem FILE`
// (jibsim/io/problem_toml.hpp): a file equal to a command line gives the same search,
// the problem.toml an optimisation writes reads back into the same problem and reruns
// to the identical best value, options given on the command line override the file
// (--vary by variable name, --fix taking a variable out), and every class of bad
// input names the file, the key and the value, exits with 3 and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/io/problem_toml.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace jibsim::io {
namespace {

using test::Outcome;
using test::quoted;
using test::read_text;
using test::write_text;

// the test configuration of test_optimize.cpp, cut to a small budget
constexpr const char* kStartTimes =
    "[optimize]\n"
    "vary = [\"cylinder1.start=0:2\", \"cylinder2.start=0:2\", \"cylinder3.start=0:2\"]\n"
    "max_evals = 12\n"
    "starts = 2\n"
    "seed = 7\n";
constexpr const char* kStartTimesOptions =
    "--vary cylinder1.start=0:2 --vary cylinder2.start=0:2 --vary cylinder3.start=0:2"
    " --max-evals 12 --starts 2 --seed 7";

class ProblemFile : public test::DirectoryTest {
 protected:
  ProblemFile() : DirectoryTest("jibsim_problem_") {}

  // writes dir_/NAME with `text` and returns its path
  std::string file(const std::string& name, const std::string& text) const {
    write_text(dir_ / name, text);
    return (dir_ / name).string();
  }
  // `jibsim optimize -o dir_/OUT ARGS` on two threads
  Outcome optimize(const std::string& out, const std::string& args) const {
    return jibsim("optimize -o " + quoted((dir_ / out).string()) + " --threads 2 " + args);
  }
  nlohmann::json result(const std::string& out) const {
    return nlohmann::json::parse(read_text(dir_ / out / "result.json"));
  }
  Problem written(const std::string& out) const { return load_problem_file((dir_ / out / "problem.toml").string()); }
};

TEST_F(ProblemFile, AFileEqualToACommandLineGivesTheSameSearch) {
  const std::string problem = file("p.toml", std::string("format_version = 1\n") + kStartTimes);
  const Outcome a = optimize("file", "--problem " + quoted(problem));
  ASSERT_EQ(a.code, 0) << a.err;
  const Outcome b = optimize("cli", kStartTimesOptions);
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(result("file")["objective"], result("cli")["objective"]);
  EXPECT_EQ(read_text(dir_ / "file" / "convergence.csv"), read_text(dir_ / "cli" / "convergence.csv"));
  // the command line needs --vary only without a problem file
  EXPECT_EQ(jibsim("optimize -o " + quoted((dir_ / "none").string())).code, 2);
}

TEST_F(ProblemFile, TheWrittenProblemRerunsToTheIdenticalBestValue) {
  // a problem that touches every kind of key: a changed crane, a fixed value, a
  // weighted objective, a pressure limit, per-coordinate tolerances, an explicit x0
  const Outcome first =
      optimize("first", "--set crane.m4=450 --vary cylinder1.start=0:2:0.4 --vary cylinder2.start=0:2"
                        " --fix cylinder3.level=0.9 --objective '1*residual_sway_amplitude+0.01*cycle_time'"
                        " --max-pressure 14e6 --pose-tolerance 0.03:0.02:0.025 --target-time 4.5"
                        " --max-evals 8 --starts 2 --seed 3");
  ASSERT_EQ(first.code, 0) << first.err;
  const Outcome again = optimize("again", "--problem " + quoted((dir_ / "first" / "problem.toml").string()));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(result("again")["objective"].get<double>(), result("first")["objective"].get<double>());
  EXPECT_EQ(read_text(dir_ / "again" / "convergence.csv"), read_text(dir_ / "first" / "convergence.csv"));
  // and writes the same problem again
  EXPECT_EQ(read_text(dir_ / "again" / "problem.toml"), read_text(dir_ / "first" / "problem.toml"));

  // what it holds
  const Problem p = written("first");
  EXPECT_DOUBLE_EQ(p.base.crane.m4, 450.0);
  ASSERT_EQ(p.options.variables.size(), 2u);
  EXPECT_EQ(p.options.variables[0].spec, "cylinder1.start=0:2:0.4");
  EXPECT_DOUBLE_EQ(p.options.fixed[2].level, 0.9);
  EXPECT_EQ(p.options.objective.text, "1*residual_sway_amplitude+0.01*cycle_time");
  EXPECT_DOUBLE_EQ(p.options.max_pressure, 14e6);
  EXPECT_DOUBLE_EQ(p.options.pose_tolerance[2], 0.025);
  EXPECT_DOUBLE_EQ(p.options.target_time, 4.5);
  EXPECT_FALSE(p.options.has_target);
  EXPECT_EQ(p.options.seed, 3u);
  EXPECT_EQ(p.given.size(), problem_keys().size() - 1);  // every key but target (target_time is given)
}

TEST_F(ProblemFile, TheCommandLineOverridesTheFile) {
  const std::string problem = file("p.toml",
                                   "format_version = 1\n[crane]\nm4 = 450.0\n"
                                   "[optimize]\n"
                                   "vary = [\"cylinder1.start=0:2\", \"cylinder2.start=0:2\", \"cylinder3.start=0:2\"]\n"
                                   "max_evals = 12\nstarts = 2\nseed = 7\ntarget_time = 4.0\n");
  const Outcome r = optimize("o", "--problem " + quoted(problem) +
                                      " --vary cylinder1.start=0:1 --vary cylinder3.open_ramp=0.05:1"
                                      " --fix cylinder2.start=0.5 --max-evals 4 --target 0.0:-0.4:1.2"
                                      " --set crane.m4=480");
  ASSERT_EQ(r.code, 0) << r.err;
  const Problem p = written("o");
  // --vary replaces the file's variable in its place or adds one; --fix takes one out
  ASSERT_EQ(p.options.variables.size(), 3u);
  EXPECT_EQ(p.options.variables[0].spec, "cylinder1.start=0:1");
  EXPECT_EQ(p.options.variables[1].spec, "cylinder3.start=0:2");
  EXPECT_EQ(p.options.variables[2].spec, "cylinder3.open_ramp=0.05:1");
  EXPECT_DOUBLE_EQ(p.options.fixed[1].start, 0.5);
  // one value each: the command line's; the rest the file's
  EXPECT_EQ(p.options.max_evals, 4);
  EXPECT_EQ(result("o")["evaluations"].get<long>(), 4);
  EXPECT_EQ(p.options.starts, 2);
  EXPECT_EQ(p.options.seed, 7u);
  // --target replaces the file's target_time; --set applies to the file's scenario
  EXPECT_TRUE(p.options.has_target);
  EXPECT_DOUBLE_EQ(p.options.target.beta, -0.4);
  EXPECT_DOUBLE_EQ(p.base.crane.m4, 480.0);

  // a SCENARIO on the command line replaces the file's scenario tables
  const std::string scenario = file("s.toml", "format_version = 1\n[crane]\nm4 = 300.0\n");
  ASSERT_EQ(optimize("s", quoted(scenario) + " --problem " + quoted(problem) + " --max-evals 2").code, 0);
  EXPECT_DOUBLE_EQ(written("s").base.crane.m4, 300.0);
  EXPECT_DOUBLE_EQ(written("s").options.target_time, 4.0);

  // a parameter cannot be varied and fixed on the command line
  const Outcome both = optimize("b", "--problem " + quoted(problem) + " --vary cylinder2.open_ramp=0.1:1"
                                      " --fix cylinder2.open_ramp=0.5");
  EXPECT_EQ(both.code, 3);
  EXPECT_NE(both.err.find("--fix cylinder2.open_ramp=0.5: this parameter is also in vary"), std::string::npos)
      << both.err;
}

// one bad problem: the lines of [optimize] (with one variable unless they give
// `vary`; the whole file after format_version when they start with a table header
// or with `optimize`), the key and value the message must name
struct BadProblem {
  const char* name;
  const char* text;
  const char* key;
  const char* value;
  const char* words;
};

void PrintTo(const BadProblem& b, std::ostream* os) { *os << b.name; }

std::string problem_text(const BadProblem& b) {
  const std::string text = b.text;
  const bool whole = text.rfind('[', 0) == 0 || text.rfind("optimize", 0) == 0;
  const std::string vary = text.find("vary") == std::string::npos ? "vary = [\"cylinder1.start=0:2\"]\n" : "";
  return "format_version = 1\n" + (whole ? text : "[optimize]\n" + vary + text);
}

const std::vector<BadProblem>& bad_problems() {
  static const std::vector<BadProblem> cases{
      // unknown keys and tables
      {"UnknownKey", "max_eval = 10\n", "optimize.max_eval", "10", "unknown key"},
      {"UnknownTable", "[optimise]\nvary = []\n", "optimise", "", "unknown table"},
      {"NoOptimizeTable", "[crane]\nm4 = 400.0\n", "optimize", "", "no [optimize] table"},
      {"OptimizeNotATable", "optimize = 3\n", "optimize", "3", "expected a table"},
      // wrong types
      {"VaryNotAnArray", "vary = \"cylinder1.start=0:2\"\n", "optimize.vary", "'cylinder1.start=0:2'", "array of strings"},
      {"VaryEntryNotAString", "vary = [\"cylinder1.start=0:2\", 3]\n", "optimize.vary", "3", "expected a string"},
      {"StartsNotAnInteger", "starts = 2.5\n", "optimize.starts", "2.5", "integer"},
      {"SeedNegative", "seed = -1\n", "optimize.seed", "-1", "integer from 0"},
      {"MaxEvalsZero", "max_evals = 0\n", "optimize.max_evals", "0", "integer from 1"},
      {"PressureAString", "max_pressure = \"12 MPa\"\n", "optimize.max_pressure", "'12 MPa'", "expected a number"},
      {"PressureInfinite", "max_pressure = inf\n", "optimize.max_pressure", "inf", "finite"},
      {"ObjectiveNotAString", "objective = 1\n", "optimize.objective", "1", "expected a string"},
      {"TargetTwoNumbers", "target = [0.5, -0.5]\n", "optimize.target", "[ 0.5, -0.5 ]", "three numbers"},
      {"ToleranceFourNumbers", "pose_tolerance = [0.5, 0.5, 0.5, 0.5]\n",
       "optimize.pose_tolerance", "[ 0.5, 0.5, 0.5, 0.5 ]", "a number or three"},
      // bad specs, by the optimiser's own parsers
      {"BoundsReversed", "vary = [\"cylinder1.start=2:1\"]\n", "optimize.vary", "cylinder1.start=2:1",
       "lower bound must be below"},
      {"UnknownParameter", "vary = [\"cylinder1.speed=0:1\"]\n", "optimize.vary", "cylinder1.speed=0:1",
       "unknown parameter"},
      {"FixOutOfRange", "fix = [\"cylinder3.level=1.5\"]\n", "optimize.fix", "cylinder3.level=1.5", "physical range"},
      {"UnknownMeasure", "objective = \"sway\"\n", "optimize.objective", "sway", "unknown measure"},
      // contradictions within the file
      {"VariableTwice", "vary = [\"cylinder1.start=0:2\", \"cylinder1.start=0:1\"]\n", "optimize.vary",
       "cylinder1.start=0:1", "given twice"},
      {"VariedAndFixed", "fix = [\"cylinder1.start=1\"]\n", "optimize.fix",
       "cylinder1.start=1", "either varied or fixed"},
      {"TargetTwice", "target = [0.0, -0.4, 1.2]\ntarget_time = 4.0\n", "optimize.target_time", "4.0", "not both"},
      // the scenario tables of a problem file are read as strictly as a scenario file
      {"BadScenarioKey", "[crane]\nm4 = \"heavy\"\n[optimize]\nvary = [\"cylinder1.start=0:2\"]\n", "crane.m4",
       "'heavy'", "expected a number"},
  };
  return cases;
}

class BadProblemFile : public ProblemFile, public ::testing::WithParamInterface<BadProblem> {};

TEST_P(BadProblemFile, IsAnInputErrorNamingTheFileTheKeyAndTheValue) {
  const BadProblem& b = GetParam();
  try {
    parse_problem(problem_text(b), "bad.toml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "bad.toml") << e.what();
    EXPECT_EQ(e.key(), b.key) << e.what();
    EXPECT_EQ(e.value(), b.value) << e.what();
    EXPECT_NE(e.problem().find(b.words), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Problem, BadProblemFile, ::testing::ValuesIn(bad_problems()),
                         [](const auto& info) { return std::string(info.param.name); });

// values that are well-formed but refused by optimize::check, and a syntax error,
// through the tool: exit 3, the file and key named, nothing written
TEST_F(ProblemFile, ValuesRefusedLaterStillNameTheFileAndWriteNothing) {
  struct Case {
    std::string lines, message;
  };
  const std::vector<Case> cases{
      {"method = \"newton\"\n", "p.toml: optimize.method = newton: unknown method"},
      {"starts = 4\nmax_evals = 2\n", "p.toml: optimize.max_evals = 2: must allow at least one evaluation per start"},
      {"max_pressure = 1e6\n", "p.toml: optimize.max_pressure = 1000000: infeasible: cylinder 1 needs"},
      {"settle = -1.0\n", "p.toml: optimize.settle = -1: must be a positive time"},
      {"vary = []\n", "--vary: no decision variables"},
      {"max_evals = [\n", "p.toml: (syntax): TOML syntax error at line"},
  };
  for (const Case& c : cases) {
    const bool has_vary = c.lines.rfind("vary", 0) == 0;
    const std::string problem = file("p.toml", "format_version = 1\n[optimize]\n" +
                                                   std::string(has_vary ? "" : "vary = [\"cylinder1.start=0:2\"]\n") +
                                                   c.lines);
    const Outcome r = optimize("out", "--problem " + quoted(problem));
    EXPECT_EQ(r.code, 3) << c.lines << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.lines;
  }
  // a value the command line gives is named by its option, even with a file
  const std::string problem = file("p.toml", std::string("format_version = 1\n") + kStartTimes);
  const Outcome r = optimize("out", "--problem " + quoted(problem) + " --method newton");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("--method newton: unknown method"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace jibsim::io
