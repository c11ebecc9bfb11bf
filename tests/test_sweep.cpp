// test_sweep.cpp - parameter sweeps (sweep.hpp and `jibsim sweep`): the cases a
// definition makes, identical rows whatever the threads or the shards, resuming
// after a stop or a kill without lost or duplicated rows, failed cases as rows,
// and the messages and exit codes of bad specs.
//
// Runs are short (solver.t_end = 0.5 s or less, a few cases) since each costs real time.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jibsim/io/sweep_shard.hpp"
#include "jibsim/studies/sweep.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace jibsim;

namespace {

using test::read_text;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// a results file without its last column (wall_time_s, which differs from run to run)
std::string without_wall_time(const std::string& text) {
  std::string out;
  for (const std::string& line : lines_of(text)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// the paper's case, short, with two grid axes and one random axis: 3 x 2 x 2 = 12 cases
sweep::Definition small_sweep() {
  sweep::Definition d;
  d.base_source = "<embedded paper2020>";
  d.base_toml = std::string(io::embedded_paper_toml());
  d.base_overrides = {"solver.t_end=0.3"};
  d.grid = {sweep::parse_grid_axis("crane.m4=300:700:3"), sweep::parse_grid_axis("crane.l3=0.6:1.0:2")};
  d.random = {sweep::parse_random_axis("initial.nu=uniform(0,0.1)")};
  d.samples = 2;
  d.seed = 42;
  io::parse_sweep_base(d);
  return d;
}

class Sweep : public test::DirectoryTest {
 protected:
  Sweep() : DirectoryTest("jibsim_sweep_") {}
};

}  // namespace

TEST(SweepCases, GridIsTheProductWithEndpointsExact) {
  sweep::Definition d = small_sweep();
  ASSERT_EQ(sweep::case_count(d), 12);
  // the first axis varies slowest, the random draw fastest
  EXPECT_EQ(sweep::case_values(d, 0)[0], 300.0);
  EXPECT_EQ(sweep::case_values(d, 0)[1], 0.6);
  EXPECT_EQ(sweep::case_values(d, 2)[1], 1.0);
  EXPECT_EQ(sweep::case_values(d, 4)[0], 500.0);
  EXPECT_EQ(sweep::case_values(d, 11)[0], 700.0);
  // every grid point sees the same random draws
  EXPECT_EQ(sweep::case_values(d, 0)[2], sweep::case_values(d, 6)[2]);
  EXPECT_NE(sweep::case_values(d, 0)[2], sweep::case_values(d, 1)[2]);
  EXPECT_EQ(sweep::case_overrides(d, 4)[0], "crane.m4=500");
}

TEST(SweepCases, RandomDrawsAreDeterministicAndInRange) {
  sweep::Definition d = small_sweep();
  d.grid.clear();
  d.random = {sweep::parse_random_axis("crane.m4=uniform(100, 200)"),
              sweep::parse_random_axis("initial.nu=normal(0.1,0.02)")};
  d.samples = 2000;
  sweep::Definition other = d;
  other.seed = 43;
  double mean = 0.0, var = 0.0;
  for (long k = 0; k < d.samples; ++k) {
    const std::vector<double> v = sweep::case_values(d, k);
    EXPECT_EQ(v, sweep::case_values(d, k));  // the same case gives the same values
    EXPECT_GE(v[0], 100.0);
    EXPECT_LT(v[0], 200.0);
    mean += v[1] / d.samples;
    var += (v[1] - 0.1) * (v[1] - 0.1) / d.samples;
  }
  // loose statistical checks: 2000 draws, 5 standard errors
  EXPECT_NEAR(mean, 0.1, 5 * 0.02 / std::sqrt(2000.0));
  EXPECT_NEAR(std::sqrt(var), 0.02, 0.02 * 0.1);
  EXPECT_NE(sweep::case_values(d, 0), sweep::case_values(other, 0));
  EXPECT_NE(sweep::definition_hash(d), sweep::definition_hash(other));
}

TEST(SweepCases, SpecParseErrorsNameTheProblem) {
  EXPECT_THROW(sweep::parse_grid_axis("crane.m4=1:2"), InputError);
  EXPECT_THROW(sweep::parse_grid_axis("crane.m4=1:x:3"), InputError);
  EXPECT_THROW(sweep::parse_grid_axis("crane.m4=1:2:0"), InputError);
  EXPECT_THROW(sweep::parse_grid_axis("=1:2:3"), InputError);
  EXPECT_THROW(sweep::parse_random_axis("crane.m4=uniform(2,1)"), InputError);
  EXPECT_THROW(sweep::parse_random_axis("crane.m4=normal(1,-1)"), InputError);
  EXPECT_THROW(sweep::parse_random_axis("crane.m4=cauchy(1,1)"), InputError);
  long i, n;
  EXPECT_THROW(sweep::parse_shard("2/2", i, n), InputError);
  EXPECT_THROW(sweep::parse_shard("1", i, n), InputError);
  sweep::parse_shard("1/4", i, n);
  EXPECT_EQ(i, 1);
  EXPECT_EQ(n, 4);
  try {
    sweep::parse_grid_axis("crane.m4=1:2:0");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("COUNT"), std::string::npos) << e.what();
  }
  // a key that is not a number of the format
  sweep::Definition d = small_sweep();
  d.grid.push_back(sweep::parse_grid_axis("crane.m44=1:2:2"));
  EXPECT_THROW(sweep::check(d), InputError);
}

TEST_F(Sweep, SameRowsWithOneAndTwoThreadsAndTwoMergedShards) {
  const sweep::Definition d = small_sweep();
  io::SweepOptions one;
  one.threads = 1;
  io::SweepOptions two;
  two.threads = 2;
  ASSERT_TRUE(io::run_sweep(d, (dir_ / "t1").string(), one).complete);
  ASSERT_TRUE(io::run_sweep(d, (dir_ / "t2").string(), two).complete);
  for (long i = 0; i < 2; ++i) {
    io::SweepOptions shard;
    shard.shard_index = i;
    shard.shard_count = 2;
    ASSERT_TRUE(io::run_sweep(d, (dir_ / ("s" + std::to_string(i))).string(), shard).complete);
  }
  EXPECT_EQ(io::merge_sweeps({(dir_ / "s1").string(), (dir_ / "s0").string()}, (dir_ / "m").string()), 12);

  const std::string rows = without_wall_time(read_text(dir_ / "t1" / "results.csv"));
  EXPECT_EQ(lines_of(rows).size(), 13u);
  EXPECT_EQ(rows, without_wall_time(read_text(dir_ / "t2" / "results.csv")));
  EXPECT_EQ(rows, without_wall_time(read_text(dir_ / "m" / "results.csv")));
  EXPECT_EQ(rows.find("input_error"), std::string::npos);
}

TEST_F(Sweep, StoppedSweepResumesWithNoLostOrDuplicatedRows) {
  const sweep::Definition d = small_sweep();
  const std::string dir = (dir_ / "r").string();

  // stop after 3 finished cases, then leave a partial line as a kill would
  io::SweepOptions opt;
  opt.threads = 2;
  opt.stop_after = 3;
  const io::SweepSummary first = io::run_sweep(d, dir, opt);
  EXPECT_FALSE(first.complete);
  EXPECT_GE(first.ran, 3);
  EXPECT_FALSE(fs::exists(fs::path(dir) / "results.csv"));
  { std::ofstream(fs::path(dir) / "journal.csv", std::ios::app) << "11,700,1,0.0"; }

  // the rerun does only the rest
  opt.stop_after = -1;
  const io::SweepSummary second = io::run_sweep(d, dir, opt);
  EXPECT_TRUE(second.complete);
  EXPECT_EQ(second.resumed, first.ran);
  EXPECT_EQ(second.resumed + second.ran, 12);

  // every case once, in order, the same rows as an uninterrupted sweep
  io::SweepOptions plain;
  ASSERT_TRUE(io::run_sweep(d, (dir_ / "plain").string(), plain).complete);
  EXPECT_EQ(without_wall_time(read_text(fs::path(dir) / "results.csv")),
            without_wall_time(read_text(dir_ / "plain" / "results.csv")));
  EXPECT_EQ(lines_of(read_text(fs::path(dir) / "journal.csv")).size(), 13u);

  // a third run finds nothing to do
  const io::SweepSummary third = io::run_sweep(d, dir, opt);
  EXPECT_EQ(third.ran, 0);
  EXPECT_TRUE(third.complete);
}

TEST_F(Sweep, KilledProcessResumesWithNoLostOrDuplicatedRows) {
  constexpr int kCases = 40;
  const std::string args = "sweep -o '" + (dir_ / "k").string() +
                           "' --set solver.t_end=0.5 --threads 1 --grid crane.m4=300:700:" +
                           std::to_string(kCases);
  const fs::path journal = dir_ / "k" / "journal.csv";

  // start the sweep, SIGKILL it once a few rows are in the journal
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = std::string("exec '") + JIBSIM_BINARY + "' " + args + " >/dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(journal) && lines_of(read_text(journal)).size() >= 4) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);

  // the rerun completes it: every case exactly once, in order
  ASSERT_EQ(jibsim(args).code, 0);
  const std::vector<std::string> rows = lines_of(read_text(dir_ / "k" / "results.csv"));
  ASSERT_EQ(rows.size(), kCases + 1u);
  for (int k = 0; k < kCases; ++k)
    EXPECT_EQ(rows[k + 1].substr(0, rows[k + 1].find(',')), std::to_string(k));
  EXPECT_EQ(lines_of(read_text(journal)).size(), kCases + 1u);
}

namespace {

// starts `jibsim ARGS` as a child process of its own (stdout, stderr to /dev/null)
pid_t start_jibsim(const std::string& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = std::string("exec '") + JIBSIM_BINARY + "' " + args + " >/dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// a field of /proc/PID/status in kB ("VmRSS", "VmHWM"), -1 when it cannot be read
long proc_status_kb(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  return -1;
}

// waits until the journal holds `rows` rows or `seconds` have passed; the largest
// resident set of the process seen meanwhile [kB]
long wait_for_rows(pid_t pid, const fs::path& journal, std::size_t rows, int seconds) {
  long peak = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    peak = std::max(peak, proc_status_kb(pid, "VmHWM"));
    if (fs::exists(journal) && lines_of(read_text(journal)).size() >= rows + 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::max(peak, proc_status_kb(pid, "VmHWM"));
}

}  // namespace

// the largest resident set [kB] of a sweep over `cases` cases of crane.m4, stopped by
// SIGTERM once its journal holds `rows` rows; its exit status in `status`
long peak_of_stopped_sweep(const fs::path& out, long long cases, std::size_t rows, int& status) {
  const pid_t pid = start_jibsim("sweep -o '" + out.string() +
                                 "' --set solver.t_end=0.05 --threads 2 --grid crane.m4=300:700:" +
                                 std::to_string(cases));
  if (pid <= 0) return -1;
  const long peak = wait_for_rows(pid, out / "journal.csv", rows, 60);
  kill(pid, SIGTERM);
  waitpid(pid, &status, 0);
  return peak;
}

TEST_F(Sweep, HugeGridRunsInBoundedMemoryAndResumesAfterSigterm) {
  // 10^12 cases: generated as they are run, never listed. "Memory independent of the case
  // count": the peak resident set equals that of a 1000-case sweep stopped after as many
  // rows. The bound allows for the kernel's page policy (transparent huge pages make the
  // same allocations cost more resident memory on some machines, equally in both runs);
  // a list of the cases would take at least 8 bytes per case, terabytes here.
  int status = 0;
  const long small = peak_of_stopped_sweep(dir_ / "small", 1000, 20, status);
  ASSERT_GT(small, 0);
  const long bound_kb = small + small / 4 + 8 * 1024;
  SCOPED_TRACE("transparent huge pages: " + read_text("/sys/kernel/mm/transparent_hugepage/enabled"));
  const fs::path journal = dir_ / "huge" / "journal.csv";

  // the first run: rows appear at once, memory stays bounded, SIGTERM ends it with 143
  const long peak1 = peak_of_stopped_sweep(dir_ / "huge", 1000000000000LL, 20, status);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_GT(peak1, 0);
  EXPECT_LT(peak1, bound_kb) << "peak resident set " << peak1 << " kB; of 1000 cases " << small << " kB";
  const std::vector<std::string> rows1 = lines_of(read_text(journal));
  ASSERT_GE(rows1.size(), 21u);
  EXPECT_FALSE(fs::exists(dir_ / "huge" / "results.csv"));

  // the rerun resumes: the first run's rows stay, no case runs twice
  const long peak2 = peak_of_stopped_sweep(dir_ / "huge", 1000000000000LL, rows1.size() + 20, status);
  ASSERT_GT(peak2, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_LT(peak2, bound_kb) << "peak resident set " << peak2 << " kB; of 1000 cases " << small << " kB";
  const std::vector<std::string> rows2 = lines_of(read_text(journal));
  ASSERT_GE(rows2.size(), rows1.size() + 20);
  std::set<long> cases;
  for (std::size_t i = 1; i < rows2.size(); ++i) {
    if (i < rows1.size()) EXPECT_EQ(rows2[i], rows1[i]);
    EXPECT_TRUE(cases.insert(std::stol(rows2[i].substr(0, rows2[i].find(',')))).second) << rows2[i];
  }
  // the cases done are the first ones (the workers take them in order)
  EXPECT_LT(*cases.rbegin(), static_cast<long>(cases.size()) + 2);
}

TEST_F(Sweep, FailedCasesAreRowsAndTheOthersComplete) {
  // DF = 0.01 and 0.2175: the linkage cannot close; a negative cargo mass is refused
  ASSERT_EQ(jibsim("sweep -o '" + (dir_ / "f").string() +
                   "' --set solver.t_end=0.3 --grid linkage.DF=0.01:0.425:3 --grid crane.m4=-500:500:2")
                .code,
            0);
  const std::vector<std::string> rows = lines_of(read_text(dir_ / "f" / "results.csv"));
  ASSERT_EQ(rows.size(), 7u);
  int input_errors = 0, completed = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].find(",input_error,") != std::string::npos) ++input_errors;
    if (rows[i].find(",completed,") != std::string::npos) ++completed;
  }
  EXPECT_EQ(input_errors, 5);
  EXPECT_EQ(completed, 1);  // DF = 0.425, m4 = 500
  EXPECT_NE(rows[2].find("cannot close"), std::string::npos) << rows[2];  // DF = 0.01, m4 = 500
  EXPECT_NE(rows[6].find(",completed,"), std::string::npos) << rows[6];
  // DF = 0.425, m4 = -500: named as the user gave it, the axis and the case's value
  EXPECT_NE(rows[5].find("\"--grid crane.m4=-500: must be in [1, 1e5] kg"), std::string::npos) << rows[5];
  EXPECT_EQ(rows[5].find("--set"), std::string::npos) << rows[5];
}

TEST(SweepCases, AVariedValueTheScenarioRefusesIsTheAxissError) {
  sweep::Definition d;
  d.base_toml = std::string(io::embedded_paper_toml());
  d.base_source = "<embedded>";
  d.base_overrides = {"solver.t_end=0.3"};
  io::parse_sweep_base(d);
  d.grid = {sweep::parse_grid_axis("crane.m4=-100:100:3")};
  d.random = {sweep::parse_random_axis("initial.nu=uniform(5,6)")};
  d.samples = 1;
  try {
    (void)sweep::case_scenario(d, 2);  // m4 = 100, nu refused: a random axis
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "sweep");
    EXPECT_EQ(e.key(), "random");
    EXPECT_EQ(e.value().rfind("initial.nu=5", 0), 0u) << e.value();
  }
  try {
    (void)sweep::case_scenario(d, 0);  // m4 = -100
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "sweep");
    EXPECT_EQ(e.key(), "grid");
    EXPECT_EQ(e.value(), "crane.m4=-100");
    EXPECT_EQ(e.problem().rfind("must be in [1, 1e5] kg", 0), 0u) << e.problem();
  }
}

// a sweep's cases are its base Scenario with the varied numbers set (CaseScenarios);
// each must be the Scenario that parsing the case's file whole gives, io::parse_scenario
// of the base text with the base and the case's overrides: every value (to_toml writes
// them all, round-trip exact) and every refusal. The keys that follow others when left
// out (J1-J3 the masses and lengths, the relief settings the supply pressure) must follow
// where the base leaves them out and stay where it writes them, even at the value they
// would follow to
void expect_cases_as_parsed_whole(const sweep::Definition& d) {
  const sweep::CaseScenarios cases(d);
  for (long k = 0; k < sweep::case_count(d); ++k) {
    std::vector<std::string> overrides = d.base_overrides;
    for (const std::string& o : sweep::case_overrides(d, k)) overrides.push_back(o);
    std::string whole, once;
    try {
      whole = io::to_toml(io::parse_scenario(d.base_toml, d.base_source, overrides));
    } catch (const InputError& e) {
      whole = std::string("refused: ") + e.problem();
    }
    try {
      once = io::to_toml(cases.scenario(k));
    } catch (const InputError& e) {
      once = std::string("refused: ") + e.problem();
    }
    ASSERT_EQ(once, whole) << "case " << k;
  }
}

TEST(SweepCases, CasesFromTheBaseParsedOnceEqualParsingEachCase) {
  sweep::Definition d;
  d.base_source = "<embedded paper2020>";
  d.base_toml = std::string(io::embedded_paper_toml());
  d.base_overrides = {"crane.J3=7.5"};  // given by an override: stays
  // l1 and m1 move J1, l2 and m2 J2, pn the relief settings; one m4 refused
  d.grid = {sweep::parse_grid_axis("crane.l1=3:4:3"), sweep::parse_grid_axis("hydraulics.pn=15e6:25e6:2"),
            sweep::parse_grid_axis("crane.m4=-100:400:2")};
  d.random = {sweep::parse_random_axis("crane.m1=uniform(100,300)"), sweep::parse_random_axis("crane.l2=normal(3,0.1)")};
  d.samples = 3;
  d.seed = 7;
  io::parse_sweep_base(d);
  expect_cases_as_parsed_whole(d);

  // the paper's text leaves J1 and the relief settings out: they follow each case
  const sweep::CaseScenarios from_text(d);
  // case k is grid point k / 3 (l1, pn, m4 in mixed radix, m4 fastest), draw k % 3
  const Scenario a = from_text.scenario(3), b = from_text.scenario(15);  // another l1
  EXPECT_NE(a.crane.l1, b.crane.l1);
  EXPECT_NE(a.crane.J1, b.crane.J1);
  EXPECT_EQ(a.crane.J3, 7.5);
  const Scenario c = from_text.scenario(9);  // another pn
  EXPECT_NE(a.crane.hydraulics.pn, c.crane.hydraulics.pn);
  EXPECT_NE(a.crane.cylinders[0].relief_pressure_a, c.crane.cylinders[0].relief_pressure_a);

  // a base written out whole (to_toml: J1 and the relief settings at the values they
  // follow to) keeps them in every case
  const Scenario written = io::parse_scenario(d.base_toml, d.base_source);
  d.base_toml = io::to_toml(written);
  d.base_source = "written.toml";
  d.base_overrides.clear();
  io::parse_sweep_base(d);
  expect_cases_as_parsed_whole(d);
  const sweep::CaseScenarios from_written(d);
  EXPECT_EQ(from_written.scenario(15).crane.J1, written.crane.J1);
  EXPECT_EQ(from_written.scenario(9).crane.cylinders[0].relief_pressure_a, written.crane.cylinders[0].relief_pressure_a);

  // and a follower varied itself
  d.grid = {sweep::parse_grid_axis("crane.J1=1000:3000:3"), sweep::parse_grid_axis("crane.l1=3:4:2")};
  d.base_toml = std::string(io::embedded_paper_toml());
  io::parse_sweep_base(d);
  expect_cases_as_parsed_whole(d);
}

TEST_F(Sweep, BadSpecsGiveExitCodesAndMessages) {
  const std::string out = " -o '" + (dir_ / "x").string() + "'";
  test::Outcome r;
  r = jibsim("sweep" + out + " --grid crane.m4=1:2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("KEY=START:STOP:COUNT"), std::string::npos) << r.err;
  r = jibsim("sweep" + out + " --random 'crane.m4=cauchy(1,2)' --samples 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown distribution"), std::string::npos) << r.err;
  r = jibsim("sweep" + out + " --shard 3/3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("0-based"), std::string::npos) << r.err;
  r = jibsim("sweep" + out + " --grid crane.mass=1:2:3");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("--grid crane.mass: not a numeric key"), std::string::npos) << r.err;
  r = jibsim("sweep" + out + " --random 'crane.m4=uniform(1,2)'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("--samples 0: the random axes need at least one sample"), std::string::npos) << r.err;
  r = jibsim("sweep" + out + " --set crane.m1=-1");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("crane.m1"), std::string::npos) << r.err;

  // a directory of another sweep, and shards that do not cover the sweep
  const std::string a = " -o '" + (dir_ / "a").string() + "' --set solver.t_end=0.2";
  ASSERT_EQ(jibsim("sweep" + a + " --grid crane.m4=300:700:2 --shard 0/2").code, 0);
  r = jibsim("sweep" + a + " --grid crane.m4=300:700:3 --shard 0/2");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("another sweep"), std::string::npos) << r.err;
  r = jibsim("sweep-merge '" + (dir_ / "a").string() + "' -o '" + (dir_ / "m").string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m" / "results.csv"));
}

TEST_F(Sweep, EveryMeasureEqualsAFullRunOfTheSameCase) {
  // 20 random paper-size cases: cargo mass, rope length and start sway drawn at once
  constexpr double kRelTol = 1e-6;  // both write every digit, so equal in practice
  constexpr int kCases = 20;
  const std::string sweep_dir = (dir_ / "sw").string();
  const test::Outcome sw = jibsim("sweep -o '" + sweep_dir +
                                  "' --threads 2 --random 'crane.m4=uniform(200,800)' --random "
                                  "'crane.l3=uniform(0.5,1.2)' --random 'initial.nu=uniform(-0.05,0.05)' --samples " +
                                  std::to_string(kCases) + " --seed 11");
  ASSERT_EQ(sw.code, 0) << sw.err;
  const std::vector<std::string> rows = lines_of(read_text(fs::path(sweep_dir) / "results.csv"));
  ASSERT_EQ(rows.size(), kCases + 1u);
  std::vector<std::string> head;
  ASSERT_TRUE(split_csv(rows[0], head));

  // every run measure of the vocabulary is a column, name[unit] (the load chart's design
  // measures are the optimiser's only; the slewing crane's and the load-sensing supply's
  // are left out for this planar constant-pressure base, and only those)
  for (const MeasureInfo& m : measure_table()) {
    const bool column = std::find(head.begin(), head.end(), unit_header(m.name, m.unit)) != head.end();
    if ((m.outputs & kInSweep) && (m.slewing || m.load_sensing)) EXPECT_FALSE(column) << m.name;
  }
  for (const MeasureInfo& m : measure_table())
    if ((m.outputs & kInSweep) && !m.slewing && !m.load_sensing) EXPECT_NE(std::find(head.begin(), head.end(), unit_header(m.name, m.unit)), head.end()) << m.name;

  for (int k = 0; k < kCases; ++k) {
    std::vector<std::string> f;
    ASSERT_TRUE(split_csv(rows[k + 1], f));
    ASSERT_EQ(f.size(), head.size());
    // the same case through `jibsim run`, its overrides as the row's inputs
    const std::string run_dir = (dir_ / ("run" + std::to_string(k))).string();
    const test::Outcome run = jibsim("run -o '" + run_dir + "' --set crane.m4=" + f[1] + " --set crane.l3=" + f[2] +
                                     " --set initial.nu=" + f[3]);
    ASSERT_EQ(run.code, 0) << run.err;
    const nlohmann::json summary = nlohmann::json::parse(read_text(fs::path(run_dir) / "summary.json"));
    const nlohmann::json& measures = summary["measures"];
    int compared = 0;
    for (std::size_t c = 0; c < head.size(); ++c) {
      const std::string name = head[c].substr(0, head[c].find('['));
      if (measure_index(name) < 0) continue;
      // absent in both, or present in both and equal
      ASSERT_EQ(f[c].empty(), !measures.contains(name) || measures[name].is_null()) << "case " << k << " " << name;
      if (f[c].empty()) continue;
      double v = 0.0;
      ASSERT_TRUE(parse_double(f[c], v)) << name << " = " << f[c];
      const double w = measures[name].get<double>();
      EXPECT_LE(std::abs(v - w), kRelTol * std::max(std::abs(w), 1e-300)) << "case " << k << " " << name << ": " << v
                                                                             << " vs " << w;
      ++compared;
    }
    // all but those no paper-size case reaches (rope slack, relief valves)
    EXPECT_GT(compared, 80) << "case " << k;
  }
}

TEST(SweepTolerance, EveryMeasureAtAtol1e11StaysWithin1e4OfRtol1e11) {
  // docs/MODEL.md §8, "Peaks at the start of an opening": 100
  // seeded random paper-like cases (seed 8), every measure against the same case at
  // rtol 1e-11 / atol 1e-13 (4e-8 from rtol 1e-12 on the worst peak). At rtol 1e-8
  // with atol 1e-11 every measure holds 1e-4; with the scenario's atol 1e-10 case 41's
  // first steps overshoot cylinder 3's pressure by 9.4e-4 (the speeds' absolute
  // tolerance times the drive's damping): the default holds 1e-3. Floors for values
  // that are themselves errors or ties: joules within 1e-4 of the cylinders' work (the
  // balance residuals are integration errors), seconds within 1e-4 of t_end (the time
  // of an extreme of a constant quantity is its first point)
  constexpr int kCases = 100;  // the study of docs/MODEL.md §8
  sweep::Definition d;
  d.base_source = "<embedded paper2020>";
  d.base_toml = std::string(io::embedded_paper_toml());
  d.random = {sweep::parse_random_axis("crane.m4=uniform(200,800)"), sweep::parse_random_axis("crane.l3=uniform(0.5,1.2)"),
              sweep::parse_random_axis("initial.nu=uniform(-0.05,0.05)")};
  d.samples = kCases;
  d.seed = 8;
  io::parse_sweep_base(d);
  const SimulationOptions no_samples{.record_samples = false};
  for (long k = 0; k < kCases; ++k) {
    const Scenario as_drawn = sweep::case_scenario(d, k);
    ASSERT_EQ(as_drawn.solver.rtol, 1e-8);
    ASSERT_EQ(as_drawn.solver.atol, 1e-10);
    Scenario reference = as_drawn, tight_atol = as_drawn;
    reference.solver.rtol = 1e-11;
    reference.solver.atol = 1e-13;
    tight_atol.solver.atol = 1e-11;
    const SimulationResult r = simulate(reference, no_samples), a = simulate(tight_atol, no_samples),
                           b = simulate(as_drawn, no_samples);
    ASSERT_TRUE(r.status.ok() && a.status.ok() && b.status.ok()) << k;
    const Measures &mr = *r.measures, &ma = *a.measures, &mb = *b.measures;
    const double joules = 1e-4 * std::abs(mr.value("cylinder_work")), seconds = 1e-4 * reference.solver.t_end;
    int compared = 0;
    for (std::size_t j = 0; j < measure_table().size(); ++j) {
      const MeasureInfo& info = measure_table()[j];
      ASSERT_EQ(mr.present(j), ma.present(j)) << "case " << k << " " << info.name;
      ASSERT_EQ(mr.present(j), mb.present(j)) << "case " << k << " " << info.name;
      if (!mr.present(j)) continue;
      const double floor = info.unit == "J" ? joules : info.unit == "s" ? seconds : 0.0;
      const double bound = 1e-4 * std::abs(mr.value(j)) + floor;
      EXPECT_LE(std::abs(ma.value(j) - mr.value(j)), bound)
          << "case " << k << " " << info.name << ": " << mr.value(j) << " at rtol 1e-11, " << ma.value(j)
          << " at atol 1e-11";
      EXPECT_LE(std::abs(mb.value(j) - mr.value(j)), 10.0 * bound)
          << "case " << k << " " << info.name << ": " << mr.value(j) << " at rtol 1e-11, " << mb.value(j)
          << " at the default";
      ++compared;
    }
    EXPECT_GT(compared, 80) << "case " << k;
  }
}

// the field of column `name` in each data row of a results.csv
std::vector<std::string> column(const std::vector<std::string>& rows, const std::string& name) {
  // fields split at commas outside quotes (the message is quoted)
  auto split = [](const std::string& line) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted)
        f.emplace_back();
      else
        f.back().push_back(c);
    }
    return f;
  };
  const std::vector<std::string> head = split(rows.at(0));
  const auto at = std::find(head.begin(), head.end(), name);
  std::vector<std::string> out;
  if (at == head.end()) return out;
  for (std::size_t r = 1; r < rows.size(); ++r) out.push_back(split(rows[r]).at(at - head.begin()));
  return out;
}

TEST_F(Sweep, RowsSayWhichToleranceTheCaseRanWith) {
  // the paper's scenario's own (1e-8, 1e-10), a --set, and the tolerance as an axis
  const std::string base = "--set solver.t_end=0.3 --measures largest_sway ";
  const std::string dirs[3] = {(dir_ / "tol_default").string(), (dir_ / "tol_set").string(),
                               (dir_ / "tol_axis").string()};
  ASSERT_EQ(jibsim("sweep -o '" + dirs[0] + "' " + base + "--grid crane.m4=300:700:2").code, 0);
  ASSERT_EQ(jibsim("sweep -o '" + dirs[1] + "' " + base +
                   "--set solver.rtol=1e-7 --set solver.atol=1e-9 --grid crane.m4=300:700:2")
                .code,
            0);
  ASSERT_EQ(jibsim("sweep -o '" + dirs[2] + "' " + base + "--grid solver.rtol=1e-8:1e-7:2").code, 0);
  auto rows = [&](int i) { return lines_of(read_text(fs::path(dirs[i]) / "results.csv")); };
  using V = std::vector<std::string>;
  EXPECT_EQ(column(rows(0), "rtol[1]"), (V{"1e-08", "1e-08"}));
  EXPECT_EQ(column(rows(0), "atol[SI]"), (V{"1e-10", "1e-10"}));
  EXPECT_EQ(column(rows(1), "rtol[1]"), (V{"1e-07", "1e-07"}));
  EXPECT_EQ(column(rows(1), "atol[SI]"), (V{"1e-09", "1e-09"}));
  EXPECT_EQ(column(rows(2), "rtol[1]"), column(rows(2), "solver.rtol[1]"));
  // a refused case has no tolerance of its own: empty fields
  ASSERT_EQ(jibsim("sweep -o '" + (dir_ / "tol_bad").string() + "' " + base + "--grid crane.m4=-1:300:2").code, 0);
  const V bad = column(lines_of(read_text(dir_ / "tol_bad" / "results.csv")), "rtol[1]");
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_EQ(bad[0], "");
  EXPECT_EQ(bad[1], "1e-08");
}

TEST_F(Sweep, MeasuresOptionChoosesTheColumnsInItsOrder) {
  const std::string out = (dir_ / "cols").string();
  const test::Outcome r = jibsim("sweep -o '" + out +
                                 "' --set solver.t_end=0.3 --grid crane.m4=300:700:2 --measures "
                                 "peak_pressure2,largest_sway --measures hydraulic_energy");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> rows = lines_of(read_text(fs::path(out) / "results.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            "case[1],crane.m4[kg],status[text],message[text],t_final[s],peak_pressure2[Pa],largest_sway[rad],"
            "hydraulic_energy[J],rtol[1],atol[SI],steps[1],rhs_evals[1],wall_time[s]");
  const test::Outcome bad = jibsim("sweep -o '" + (dir_ / "bad").string() + "' --measures peak_presure2");
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("--measures peak_presure2: not a measure"), std::string::npos) << bad.err;
}
