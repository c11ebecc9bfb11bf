// test_robustness.cpp - hostile inputs and faults (docs/VERIFICATION.md, "Hostile inputs
// and faults"): deep keys, closed and full standard streams,
// empty and odd paths, locked and stale output directories, signals while gnuplot or
// a study runs, and command-line numbers out of range.
//
// Every test runs the real binary (JIBSIM_BINARY) as a user would and checks the exit
// code, the message and the files left behind.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "support.hpp"

namespace fs = std::filesystem;

namespace {

using jibsim::test::Outcome;
using jibsim::test::outcome_of;
using jibsim::test::quoted;
using jibsim::test::read_text;
using jibsim::test::write_text;

// a run short enough for a test: 0.2 s of the paper's motion
const std::string kShort = "--set solver.t_end=0.2";
// a run that goes on until it is stopped: every valve shut, the cargo swinging
const std::vector<std::string> kEndless = {
    "--set", "solver.t_end=20000", "--set", "solver.output_dt=0.1", "--set", "initial.nu=0.3",
    "--set", "cylinder1.spool=[[0.0, 0.0]]", "--set", "cylinder2.spool=[[0.0, 0.0]]",
    "--set", "cylinder3.spool=[[0.0, 0.0]]"};

class Robustness : public jibsim::test::DirectoryTest {
 protected:
  Robustness() : DirectoryTest("jibsim_robust_") {}

  // `jibsim ARGS` with the shell redirections REDIRECT instead of the captured ones;
  // what it wrote to a captured stream is in the outcome
  Outcome jibsim_raw(const std::string& args, const std::string& redirect) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = quoted(JIBSIM_BINARY) + " " + args + " " + redirect;
    return outcome_of(std::system(cmd.c_str()), out, err);
  }
  std::string out_file() const { return quoted((dir_ / "stdout.txt").string()); }
  std::string err_file() const { return quoted((dir_ / "stderr.txt").string()); }

  // the names in a directory, "" when there is none
  static std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    if (fs::is_directory(dir, ec))
      for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    return names;
  }

  // `jibsim ARGS...` started in a process group of its own, stdout and stderr to files
  pid_t start(const std::vector<std::string>& args, const std::string& env_gnuplot = "") const {
    const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
    const pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      if (!env_gnuplot.empty()) setenv("JIBSIM_GNUPLOT", env_gnuplot.c_str(), 1);
      std::freopen(out.c_str(), "w", stdout);
      std::freopen(err.c_str(), "w", stderr);
      std::vector<char*> argv{const_cast<char*>(JIBSIM_BINARY)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(JIBSIM_BINARY, argv.data());
      std::_Exit(127);
    }
    setpgid(pid, pid);
    return pid;
  }

  // waits for a path to appear, at most `seconds`
  static bool wait_for(const fs::path& p, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!fs::exists(p)) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  // the exit code of a started child, -128 - signal when a signal ended it
  static int wait_exit(pid_t pid) {
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -128 - WTERMSIG(status);
  }

  // a stand-in for gnuplot: a shell script that writes its pid to DIR/gnuplot.pid and
  // then does `body`
  fs::path fake_gnuplot(const std::string& body) const {
    const fs::path p = dir_ / "fake-gnuplot";
    write_text(p, "#!/bin/sh\necho $$ > " + quoted((dir_ / "gnuplot.pid").string()) + "\n" + body + "\n");
    fs::permissions(p, fs::perms::owner_all);
    return p;
  }
  bool gnuplot_still_runs() const {
    const std::string pid = read_text(dir_ / "gnuplot.pid");
    return !pid.empty() && ::kill(std::stoi(pid), 0) == 0;
  }
};

// true when no name in the list holds `part`
bool none_holds(const std::vector<std::string>& names, const std::string& part) {
  for (const std::string& n : names)
    if (n.find(part) != std::string::npos) return false;
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// keys of tens of thousands of parts are refused before toml++ recurses into them

TEST_F(Robustness, DottedKeyOf40000PartsIsRefused) {
  std::string key = "a";
  for (int i = 0; i < 40000; ++i) key += ".a";
  const fs::path out = dir_ / "out";
  for (const std::string& text : {key + " = 1\n", "format_version = 1\n[" + key + "]\n"}) {
    write_text(dir_ / "case.toml", text);
    const Outcome r = jibsim("run " + quoted((dir_ / "case.toml").string()) + " -o " + quoted(out.string()));
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("case.toml: a.a.a.a"), std::string::npos) << r.err.substr(0, 300);
    EXPECT_NE(r.err.find("a dotted key of 40001 parts at line"), std::string::npos) << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 300u) << "the key is cut in the message";
    EXPECT_FALSE(fs::exists(out));
  }
  // the same in an inline table given to --set
  const Outcome r = jibsim("run -o " + quoted(out.string()) + " --set " + quoted("crane.m1={" + key + "=1}"));
  EXPECT_EQ(r.code, 3) << r.err.substr(0, 300);
  EXPECT_EQ(r.err.rfind("jibsim: error: --set: a.a.a", 0), 0u) << r.err.substr(0, 300);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Robustness, KeysOfTheFormatAndFloatsPassTheBound) {
  // dots in strings, comments and numbers are no key parts
  write_text(dir_ / "case.toml",
             "format_version = 1\nname = \"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r\" # a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q\n"
             "[crane]\nm1 = 350.0\n[cylinder1]\nspool = [[0.0, 0.0], [0.1, 1.0], [0.2, 0.5], [0.3, 0.25], [0.4, 0.125],"
             " [0.5, 0.0625], [0.6, 0.0], [0.7, 0.0], [0.8, 0.0], [0.9, 0.0], [1.0, 0.0], [1.1, 0.0], [1.2, 0.0],"
             " [1.3, 0.0], [1.4, 0.0], [1.5, 0.0], [1.6, 0.0], [1.7, 0.0]]\n"
             "[solver]\nt_end = 0.2\n");
  const Outcome r = jibsim("run " + quoted((dir_ / "case.toml").string()) + " -o " + quoted((dir_ / "out").string()));
  EXPECT_EQ(r.code, 0) << r.err;
}

// ---------------------------------------------------------------------------------------
// a closed or full stderr keeps the exit code; a full stdout is an error

TEST_F(Robustness, ClosedOrFullStderrKeepsTheExitCode) {
  const std::string out = quoted((dir_ / "out").string());
  for (const std::string& redirect : {std::string("2>&-"), std::string("2>/dev/full")}) {
    SCOPED_TRACE(redirect);
    // bad input, a run that ends early, and a good run
    EXPECT_EQ(jibsim_raw("run --set crane.m1=-1 -o " + out, ">/dev/null " + redirect).code, 3);
    EXPECT_EQ(jibsim_raw("run --set solver.max_steps=5 -o " + out, ">/dev/null " + redirect).code, 4);
    EXPECT_EQ(jibsim_raw("run " + kShort + " -o " + out, ">/dev/null " + redirect).code, 0);
  }
}

TEST_F(Robustness, FullOrClosedStdoutIsAnErrorExit) {
  const std::string out = quoted((dir_ / "out").string());
  Outcome r = jibsim_raw("run " + kShort + " -o " + out, ">/dev/full 2>" + err_file());
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: <stdout>: write failed: No space left on device\n");
  r = jibsim_raw("run " + kShort + " -o " + out, ">&- 2>" + err_file());
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err.rfind("jibsim: error: <stdout>: write failed: ", 0), 0u) << r.err;
  // help text too
  r = jibsim_raw("--help", ">/dev/full 2>" + err_file());
  EXPECT_EQ(r.code, 3) << r.err;
}

// ---------------------------------------------------------------------------------------
// one writer per output directory; nothing left by a refused or stopped command

TEST_F(Robustness, SecondCommandOnALockedDirectoryIsRefused) {
  const fs::path out = dir_ / "out";
  std::vector<std::string> args{"run", "-o", out.string()};
  args.insert(args.end(), kEndless.begin(), kEndless.end());
  const pid_t first = start(args);
  ASSERT_TRUE(wait_for(out, 10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  // the second run is refused at once and leaves the first one's directory alone
  const Outcome r = jibsim("run " + kShort + " -o " + quoted(out.string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: " + out.string() +
                       ": output: another jibsim command is writing to this directory; wait for it to end "
                       "or choose another\n");
  EXPECT_TRUE(fs::is_directory(out));

  // the first, stopped, leaves no empty directory either
  kill(first, SIGTERM);
  EXPECT_EQ(wait_exit(first), 143);
  EXPECT_FALSE(fs::exists(out)) << "the stopped run's empty directory is removed";
}

TEST_F(Robustness, RefusedOptimizeLeavesNoDirectory) {
  const fs::path out = dir_ / "deep" / "opt";
  for (const std::string& bad : {"--target-time 0", "--target-time -1", "--target 3:3:9"}) {
    SCOPED_TRACE(bad);
    const Outcome r = jibsim("optimize -o " + quoted(out.string()) +
                             " --vary cylinder1.start=0:0.5 --max-evals 8 --starts 1 " + bad);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "deep")) << "the directories made for it are gone";
  }
}

TEST_F(Robustness, TargetTimeBeyondTheRowLimitIsRefusedBeforeAllocating) {
  const fs::path out = dir_ / "opt";
  for (const std::string& t : {"1e6", "3e4"}) {
    const Outcome r = jibsim("optimize -o " + quoted(out.string()) + " --vary cylinder1.start=0:0.5 --target-time " + t);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("--target-time: target_time = " + std::string(t == std::string("1e6") ? "1000000" : "30000") +
                         ": must be at most 9998.999 s: the baseline run of 2 T + 2 s would keep more than "
                         "solver.max_samples = 20000000 rows at solver.output_dt = 0.001 s"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

// ---------------------------------------------------------------------------------------
// sweep-merge into a directory that holds another sweep

// ---------------------------------------------------------------------------------------
// no stale report beside new results; a report that cannot be made

TEST_F(Robustness, NewRunRemovesTheOldReport) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out / "figures");
  write_text(out / "report.html", "<html>an earlier run</html>");
  write_text(out / "figures" / "fig3_angles.svg", "<svg/>");
  write_text(out / "figures" / "fig3_angles.png", "png");
  const Outcome r = jibsim("run " + kShort + " -o " + quoted(out.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "report.html"));
  EXPECT_FALSE(fs::exists(out / "figures"));
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
}

TEST_F(Robustness, ReportWithoutGnuplotWritesNothing) {
  const fs::path out = dir_ / "out";
  const Outcome r = jibsim("run " + kShort + " --report -o " + quoted(out.string()), "JIBSIM_GNUPLOT=/nonexistent/gnuplot");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: gnuplot: program = /nonexistent/gnuplot: not found; install the Debian "
                   "package gnuplot-nox (scripts/setup.sh does)\n");
  EXPECT_FALSE(fs::exists(out));
  // not on PATH either
  const Outcome p = jibsim("run " + kShort + " --report -o " + quoted(out.string()), "PATH=/nonexistent");
  EXPECT_EQ(p.code, 3) << p.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Robustness, FailingReportAfterTheRunExitsFive) {
  const fs::path out = dir_ / "out";
  const fs::path gp = fake_gnuplot("echo 'plot: broken' >&2\nexit 1");
  const Outcome r = jibsim("run " + kShort + " --report -o " + quoted(out.string()), "JIBSIM_GNUPLOT=" + quoted(gp.string()));
  EXPECT_EQ(r.code, 5);
  EXPECT_NE(r.err.find("gnuplot: program = " + gp.string() + ": failed (exit code 1):\n  plot: broken\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("jibsim: the run's files are written, the report is not\n"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "report.html"));
  EXPECT_TRUE(none_holds(names_in(out), ".tmp"));
}

// ---------------------------------------------------------------------------------------
// signals while gnuplot runs or hangs, and during a study

TEST_F(Robustness, SignalWhileGnuplotHangsEndsItAndCleansUp) {
  // a gnuplot that ignores SIGTERM and never ends; SIGTERM to jibsim alone, then SIGINT
  // to the whole process group as a terminal's Ctrl-C does
  const fs::path gp = fake_gnuplot("trap '' TERM INT\nwhile :; do sleep 0.05; done");
  for (const int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(sig);
    const fs::path out = dir_ / ("out" + std::to_string(sig));
    fs::remove(dir_ / "gnuplot.pid");
    const pid_t pid = start({"run", "--set", "solver.t_end=0.2", "--report", "-o", out.string()}, gp.string());
    ASSERT_TRUE(wait_for(dir_ / "gnuplot.pid", 30.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto t0 = std::chrono::steady_clock::now();
    if (sig == SIGTERM) kill(pid, sig);
    else kill(-pid, sig);
    EXPECT_EQ(wait_exit(pid), 128 + sig);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(seconds, 5.0) << "SIGTERM, a grace second, SIGKILL";
    EXPECT_FALSE(gnuplot_still_runs());
    EXPECT_NE(read_text(dir_ / "stderr.txt").find("jibsim: interrupted: "), std::string::npos)
        << read_text(dir_ / "stderr.txt");
    // the run's files are written; no report and no temporary directory
    EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
    EXPECT_FALSE(fs::exists(out / "report.html"));
    EXPECT_TRUE(none_holds(names_in(out), ".figures.tmp"));
  }
}

TEST_F(Robustness, InterruptedStudyExitsWithTheSignalAndLeavesNothing) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    const fs::path out = dir_ / ("study" + std::to_string(sig));
    const pid_t pid = start({"study", "combinations", "-o", out.string(), "--settle", "200"});
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    kill(pid, sig);
    EXPECT_EQ(wait_exit(pid), 128 + sig);
    EXPECT_NE(read_text(dir_ / "stderr.txt").find("jibsim: interrupted: "), std::string::npos)
        << read_text(dir_ / "stderr.txt");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(none_holds(names_in(dir_), ".study-figure"));
  }
}

// ---------------------------------------------------------------------------------------
// file names and files that hold no scenario

TEST_F(Robustness, EmptyFileNameIsNoSuchFile) {
  const std::string out = quoted((dir_ / "out").string());
  for (const std::string& cmd : std::vector<std::string>{"run '' -o " + out, "calibrate ''", "run -o ''",
                                                         "study combinations '' -o " + out}) {
    SCOPED_TRACE(cmd);
    const Outcome r = jibsim(cmd);
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err.rfind("jibsim: error: '': no such file or directory (an empty name for ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }
}

TEST_F(Robustness, FileWithoutAnyKeyIsRefusedLikeAnEmptyOne) {
  const fs::path out = dir_ / "out";
  for (const std::string& text : {std::string(" \n\t\r\n"), std::string("# only a comment\n"),
                                  std::string("\xEF\xBB\xBF"), std::string("\xEF\xBB\xBF  # c\n\n")}) {
    write_text(dir_ / "case.toml", text);
    const Outcome r = jibsim("run " + quoted((dir_ / "case.toml").string()) + " -o " + quoted(out.string()));
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err, "jibsim: error: " + (dir_ / "case.toml").string() +
                         ": file holds no key (only whitespace, comments or a byte-order mark)\n");
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(Robustness, SymlinkLoopAndTrailingSlashSayWhatTheyAre) {
  fs::create_symlink(dir_ / "loop_b", dir_ / "loop_a");
  fs::create_symlink(dir_ / "loop_a", dir_ / "loop_b");
  write_text(dir_ / "file.toml", "format_version = 1\n");
  const std::string out = quoted((dir_ / "out").string());
  Outcome r = jibsim("run " + quoted((dir_ / "loop_a").string()) + " -o " + out);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: " + (dir_ / "loop_a").string() +
                       ": cannot be opened: Too many levels of symbolic links\n");
  r = jibsim("run " + quoted((dir_ / "file.toml").string() + "/") + " -o " + out);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: " + (dir_ / "file.toml").string() + "/: cannot be opened: Not a directory\n");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Robustness, NegativeRetractedLengthNamesItsKey) {
  const Outcome r = jibsim("run -o " + quoted((dir_ / "out").string()) + " --set cylinder1.retracted_length=-5");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: --set: cylinder1.retracted_length = -5: must be in [0, 50] m (a cylinder no longer than a jib section)\n");
}

// ---------------------------------------------------------------------------------------
// command-line numbers out of range, with a readable bound

TEST_F(Robustness, SeedOutOfRangeIsRefused) {
  const std::string out = quoted((dir_ / "sweep").string());
  for (const std::string& seed : {"-1", "99999999999999999999999", "1.5", "+3"}) {
    SCOPED_TRACE(seed);
    const Outcome r = jibsim("sweep -o " + out + " --grid crane.m4=400:500:2 --seed " + quoted(seed));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("expected a whole number from 0 to 18446744073709551615"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "sweep"));
  }
  const Outcome r = jibsim("optimize -o " + out + " --vary cylinder1.start=0:1 --seed 9223372036854775808");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected a whole number from 0 to 9223372036854775807"), std::string::npos) << r.err;
}

TEST_F(Robustness, ThreadsOutOfRangeGiveAReadableBound) {
  const std::string out = quoted((dir_ / "sweep").string());
  for (const std::string& cmd : {"sweep -o " + out + " --grid crane.m4=400:500:2 --threads -2",
                                 "optimize -o " + out + " --vary cylinder1.start=0:1 --threads -2",
                                 "sweep -o " + out + " --grid crane.m4=400:500:2 --threads 5000"}) {
    SCOPED_TRACE(cmd);
    const Outcome r = jibsim(cmd);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("expected a whole number from 0 to 1024"), std::string::npos) << r.err;
    EXPECT_LT(r.err.size(), 200u) << r.err;
  }
}

// ---------------------------------------------------------------------------------------
// sweep directories: a merge into another sweep, damaged or edited journal rows

namespace {

// `sweep` of two short cases (crane.m4 = 400, 500) into DIR with extra arguments
std::string two_case_sweep(const fs::path& dir, const std::string& extra = "") {
  return "sweep -o " + quoted(dir.string()) + " --grid crane.m4=400:500:2 --set solver.t_end=0.1 --threads 1 " + extra;
}

}  // namespace

TEST_F(Robustness, SweepMergeIntoAnotherSweepIsRefused) {
  ASSERT_EQ(jibsim(two_case_sweep(dir_ / "s0", "--shard 0/2")).code, 0);
  ASSERT_EQ(jibsim(two_case_sweep(dir_ / "s1", "--shard 1/2")).code, 0);
  ASSERT_EQ(jibsim("sweep -o " + quoted((dir_ / "other").string()) + " --grid crane.m4=300:350:2 --set solver.t_end=0.1").code, 0);
  const std::string other_json = read_text(dir_ / "other" / "sweep.json");
  const std::string shards = quoted((dir_ / "s0").string()) + " " + quoted((dir_ / "s1").string());

  // another sweep's directory, and a shard's own
  Outcome r = jibsim("sweep-merge " + shards + " -o " + quoted((dir_ / "other").string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("other: sweep.json = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": the directory holds another sweep (hash "), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir_ / "other" / "sweep.json"), other_json);
  r = jibsim("sweep-merge " + shards + " -o " + quoted((dir_ / "s0").string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("the directory holds shard 0/2 of this sweep; merge into a new directory"), std::string::npos) << r.err;

  // a new directory, and the same merge again into it
  EXPECT_EQ(jibsim("sweep-merge " + shards + " -o " + quoted((dir_ / "m").string())).code, 0);
  EXPECT_EQ(jibsim("sweep-merge " + shards + " -o " + quoted((dir_ / "m").string())).code, 0);
}

TEST_F(Robustness, DamagedOrEditedJournalRowsAreRerun) {
  const fs::path dir = dir_ / "sw";
  ASSERT_EQ(jibsim(two_case_sweep(dir)).code, 0);
  const std::string journal = read_text(dir / "journal.csv");
  const std::string results = read_text(dir / "results.csv");
  const auto row1 = journal.find("\n1,500,completed,");
  ASSERT_NE(row1, std::string::npos) << journal;

  // NUL bytes in the status, then a varied value that is not its case's
  const std::string nul = journal.substr(0, row1) + "\n1,500,com" + std::string(3, '\0') + "pleted," +
                          journal.substr(row1 + std::string("\n1,500,completed,").size());
  const std::string edited = journal.substr(0, row1) + "\n1,450," + journal.substr(row1 + std::string("\n1,500,").size());
  for (const std::string& bad : {nul, edited}) {
    write_text(dir / "journal.csv", bad);
    fs::remove(dir / "results.csv");
    const Outcome r = jibsim(two_case_sweep(dir));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("2 cases (1 resumed, 1 run)"), std::string::npos) << r.out;
    const std::string now = read_text(dir / "results.csv");
    EXPECT_EQ(now.find('\0'), std::string::npos);
    EXPECT_NE(now.find("\n1,500,completed,"), std::string::npos) << now;
    EXPECT_EQ(now.find("\n1,450,"), std::string::npos) << now;
  }
}

// ---------------------------------------------------------------------------------------
// implausible magnitudes are refused with their range (docs/SCENARIO.md, "Plausible ranges")

TEST_F(Robustness, TimesTooShortToResolveAreRefusedAndTheShortestReachesTEnd) {
  const fs::path out = dir_ / "out";
  Outcome r = jibsim("run --set solver.t_end=1e-12 --set solver.output_dt=1e-12 -o " + quoted(out.string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err.rfind("jibsim: error: --set: solver.t_end = 1e-12: must be in [0.001, 1e5] s (", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = jibsim("run --set solver.t_end=1e-3 --set solver.output_dt=1e-10 -o " + quoted(out.string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err.rfind("jibsim: error: --set: solver.output_dt = 1e-10: must be in [1e-6, 1e5] s (", 0), 0u)
      << r.err;
  EXPECT_FALSE(fs::exists(out));

  // the shortest accepted run ends at t_end exactly, on the grid or between two points
  for (const auto& [t_end, dt, rows] : {std::tuple{"1e-3", "1e-3", 2}, {"1e-3", "1e-6", 1001}, {"1.05e-3", "1e-4", 12}}) {
    SCOPED_TRACE(std::string(t_end) + " " + dt);
    r = jibsim(std::string("run --set solver.t_end=") + t_end + " --set solver.output_dt=" + dt + " -o " +
               quoted(out.string()));
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string csv = read_text(out / "trajectory.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), rows + 1) << "a header and the rows";
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    EXPECT_EQ(std::stod(last.substr(0, last.find(','))), std::stod(t_end)) << last.substr(0, 40);
    EXPECT_NE(r.out.find(std::string("completed at t = ") + (std::string(t_end) == "1e-3" ? "0.001" : "0.00105") + " s"),
              std::string::npos)
        << r.out;
  }
}

TEST_F(Robustness, ImplausibleRopeLengthIsRefusedWithTheBound) {
  const fs::path out = dir_ / "out";
  const Outcome r = jibsim("run --set crane.l3=1e-12 -o " + quoted(out.string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err.rfind("jibsim: error: --set: crane.l3 = 1e-12: must be in [0.1, 50] m (rope from tip to cargo", 0), 0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line";
  EXPECT_FALSE(fs::exists(out));
  // from a file, the file is named
  write_text(dir_ / "case.toml", "format_version = 1\n[crane]\nl3 = 60.0\n");
  const Outcome f = jibsim("run " + quoted((dir_ / "case.toml").string()) + " -o " + quoted(out.string()));
  EXPECT_EQ(f.code, 3);
  EXPECT_EQ(f.err.rfind("jibsim: error: " + (dir_ / "case.toml").string() + ": crane.l3 = 60: must be in [0.1, 50] m (", 0),
            0u)
      << f.err;
  EXPECT_FALSE(fs::exists(out));
}

// ---------------------------------------------------------------------------------------
// a gnuplot ends with jibsim, even when jibsim is killed by SIGKILL

namespace {

// true while a process runs (a zombie has ended: only its parent's wait is missing)
bool process_runs(pid_t pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return false;
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

}  // namespace

TEST_F(Robustness, KilledRunLeavesNoGnuplotBehind) {
  // the real gnuplot, told to pause 60 s before its script, through a wrapper that
  // records its pid and then becomes gnuplot (exec keeps the pid)
  const fs::path gp = fake_gnuplot("exec gnuplot -e 'pause 60' \"$@\"");
  const fs::path out = dir_ / "out";
  const pid_t pid = start({"run", "--set", "solver.t_end=0.2", "--report", "-o", out.string()}, gp.string());
  ASSERT_TRUE(wait_for(dir_ / "gnuplot.pid", 30.0));
  const pid_t gnuplot = std::stoi(read_text(dir_ / "gnuplot.pid"));
  std::string comm;
  for (int k = 0; k < 200 && comm != "gnuplot\n"; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    comm = read_text("/proc/" + std::to_string(gnuplot) + "/comm");
  }
  ASSERT_EQ(comm, "gnuplot\n") << "gnuplot is installed (scripts/setup.sh) and runs";

  // SIGKILL: jibsim cannot clean up, gnuplot must still end
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), -128 - SIGKILL);
  bool gone = false;
  for (int k = 0; k < 500 && !gone; ++k) {
    gone = !process_runs(gnuplot);
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "gnuplot " << gnuplot << " outlived the jibsim that started it";
  if (!gone) kill(gnuplot, SIGKILL);
}

// ---------------------------------------------------------------------------------------
// every command that writes a directory refuses one another command holds

namespace {

// the arguments of each writing command, DIR standing for the directory
struct WritingCommand {
  const char* name;
  std::string args;
};
const std::vector<WritingCommand>& writing_commands() {
  static const std::vector<WritingCommand> commands{
      {"run", "run --set solver.t_end=0.2 -o DIR"},
      {"run --report", "run --set solver.t_end=0.2 --report -o DIR"},
      {"sweep", "sweep --grid crane.m4=400:500:2 --set solver.t_end=0.1 -o DIR"},
      {"sweep-merge", "sweep-merge SHARD0 SHARD1 -o DIR"},
      {"study combinations", "study combinations -o DIR"},
      {"optimize", "optimize --vary cylinder1.start=0:0.5 --max-evals 4 --starts 1 -o DIR"},
      {"report", "report DIR"},
  };
  return commands;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST_F(Robustness, EveryWritingCommandRefusesALockedDirectory) {
  // two shards to merge, made before the lock
  ASSERT_EQ(jibsim(two_case_sweep(dir_ / "s0", "--shard 0/2")).code, 0);
  ASSERT_EQ(jibsim(two_case_sweep(dir_ / "s1", "--shard 1/2")).code, 0);
  for (const WritingCommand& c : writing_commands()) {
    SCOPED_TRACE(c.name);
    // a directory with a run in it (what `report` needs), held as another command holds it
    const fs::path dir = dir_ / "locked";
    fs::remove_all(dir);
    ASSERT_EQ(jibsim("run --set solver.t_end=0.2 -o " + quoted(dir.string())).code, 0);
    const std::string csv = read_text(dir / "trajectory.csv");
    const std::vector<std::string> before = names_in(dir);
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);

    std::string args = replaced(c.args, "DIR", quoted(dir.string()));
    args = replaced(args, "SHARD0", quoted((dir_ / "s0").string()));
    args = replaced(args, "SHARD1", quoted((dir_ / "s1").string()));
    const Outcome r = jibsim(args);
    ::close(fd);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_EQ(r.err, "jibsim: error: " + dir.string() +
                         ": output: another jibsim command is writing to this directory; wait for it to end or "
                         "choose another\n");
    EXPECT_EQ(names_in(dir), before) << "nothing added or removed";
    EXPECT_EQ(read_text(dir / "trajectory.csv"), csv) << "nothing rewritten";
  }
}

// ---------------------------------------------------------------------------------------
// charts: bounded up front, stopped by a signal while they compute

TEST_F(Robustness, HugeChartGridsAreRefusedAtOnceNamingTheOptionAndTheMemory) {
  const std::string out = quoted((dir_ / "out").string());
  struct Case {
    std::string args, flag;
  };
  for (const Case& c : std::vector<Case>{
           {"chart levers --points 100000000", "--points 100000000: 300000000 rows would need about "},
           {"chart load --alpha-points 2000 --gamma-points 2000", "--alpha-points 2000: 20000000 poses would need about "},
           {"chart range --u3-points 3000 --alpha-points 900", "--u3-points 3000: 110700000 poses would need about "},
           {"optimize --vary linkage.OB=0.4:0.6 --objective=-1e-3*full_outreach_capacity --chart-grid 100000:100000:5",
            "--chart-grid 100000:100000:5: 50000000000 poses would need about "}}) {
    SCOPED_TRACE(c.args);
    const Outcome r = jibsim(c.args + " -o " + out);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_EQ(r.err.rfind("jibsim: error: " + c.flag, 0), 0u) << r.err;
    EXPECT_NE(r.err.find(" GB of memory"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("solver.t_end"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }
}

// true once the process has a handler for `sig` (its SigCgt mask in /proc)
bool catches(pid_t pid, int sig) {
  const std::string status = read_text("/proc/" + std::to_string(pid) + "/status");
  const std::size_t at = status.find("SigCgt:");
  if (at == std::string::npos) return false;
  const unsigned long long mask = std::stoull(status.substr(at + 7), nullptr, 16);
  return (mask >> (sig - 1)) & 1ULL;
}

TEST_F(Robustness, SignalWhileAChartComputesStopsItAndWritesNothing) {
  // grids within the bound that take seconds: stopped at a pose, not at their end
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"chart", "load", "--alpha-points", "1000", "--gamma-points", "850", "--u3-points", "2"},
           {"chart", "levers", "--points", "850000"}}) {
    SCOPED_TRACE(args[1]);
    const fs::path out = dir_ / ("chart_" + args[1]);
    std::vector<std::string> full = args;
    full.insert(full.end(), {"-o", out.string()});
    const pid_t pid = start(full);
    for (int k = 0; k < 1000 && !catches(pid, SIGTERM); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, SIGTERM);
    EXPECT_EQ(wait_exit(pid), 143);
    const std::string err = read_text(dir_ / "stderr.txt");
    EXPECT_EQ(err.rfind("jibsim: interrupted: the chart stopped after ", 0), 0u) << err;
    EXPECT_FALSE(fs::exists(out)) << "nothing written, no directory left";
  }
}

// ---------------------------------------------------------------------------------------
// what a writer replaces: only a regular file

TEST_F(Robustness, NewForceReplacesOnlyARegularFile) {
  fs::create_symlink(dir_ / "loop_b", dir_ / "loop_a");
  fs::create_symlink(dir_ / "loop_a", dir_ / "loop_b");
  fs::create_symlink(dir_ / "missing" / "x.toml", dir_ / "dangling.toml");
  write_text(dir_ / "target.toml", "kept\n");
  fs::create_symlink(dir_ / "target.toml", dir_ / "link.toml");
  ASSERT_EQ(::mkfifo((dir_ / "fifo.toml").c_str(), 0644), 0);
  fs::create_directories(dir_ / "dir.toml");
  struct Case {
    std::string name, kind;
  };
  for (const Case& c : std::vector<Case>{{"loop_a", "a symbolic link"},
                                         {"dangling.toml", "a symbolic link"},
                                         {"link.toml", "a symbolic link"},
                                         {"fifo.toml", "a FIFO"},
                                         {"dir.toml", "a directory"}}) {
    SCOPED_TRACE(c.name);
    const fs::path p = dir_ / c.name;
    const fs::file_type before = fs::symlink_status(p).type();
    const Outcome r = jibsim("new --force " + quoted(p.string()));
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err, "jibsim: error: " + p.string() + ": output: is " + c.kind + "; only a regular file is replaced\n");
    EXPECT_EQ(fs::symlink_status(p).type(), before) << "left as it was";
  }
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  EXPECT_EQ(read_text(dir_ / "target.toml"), "kept\n");
  // (no device of the system here: a jibsim that replaced it would break the machine)
  // a regular file is replaced with --force
  EXPECT_EQ(jibsim("new --force " + quoted((dir_ / "target.toml").string())).code, 0);
  EXPECT_NE(read_text(dir_ / "target.toml").find("format_version = 1"), std::string::npos);
}

TEST_F(Robustness, OutputsNeverReplaceALinkOrAFifo) {
  // a run's set, a chart's set and a sweep's journal: refused, nothing of the set written
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  fs::create_symlink(dir_ / "elsewhere.csv", out / "trajectory.csv");
  Outcome r = jibsim("run -o " + quoted(out.string()) + " " + kShort);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: " + (out / "trajectory.csv").string() +
                       ": output: is a symbolic link; only a regular file is replaced\n");
  EXPECT_EQ(names_in(out), std::vector<std::string>{"trajectory.csv"});
  EXPECT_FALSE(fs::exists(dir_ / "elsewhere.csv"));

  const fs::path sweep = dir_ / "sweep";
  fs::create_directories(sweep);
  ASSERT_EQ(jibsim("sweep -o " + quoted(sweep.string()) + " --grid crane.m4=100:200:2 " + kShort).code, 0);
  fs::remove(sweep / "journal.csv");
  fs::remove(sweep / "results.csv");
  ASSERT_EQ(::mkfifo((sweep / "journal.csv").c_str(), 0644), 0);
  r = jibsim("sweep -o " + quoted(sweep.string()) + " --grid crane.m4=100:200:2 " + kShort);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("journal.csv: output: is a FIFO; only a regular file is replaced"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------------------
// names and strings that the file format must carry

TEST_F(Robustness, NewWithALineBreakInTheNameWritesAFileItsRunReads) {
  const fs::path p = dir_ / "new\nline.toml";
  ASSERT_EQ(jibsim("new " + quoted(p.string())).code, 0);
  const std::string text = read_text(p);
  EXPECT_EQ(text.rfind("# new\\x0Aline.toml - a scenario", 0), 0u) << text.substr(0, 80);
  const Outcome r = jibsim("run " + quoted(p.string()) + " -o " + quoted((dir_ / "out").string()) + " " + kShort);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read_text(dir_ / "out" / "summary.json").find(R"("name": "new\nline")"), std::string::npos);
  // a name that is not UTF-8: its bytes escaped in the comment, the file still TOML
  const fs::path q = dir_ / "\xFF.toml";
  ASSERT_EQ(jibsim("new " + quoted(q.string())).code, 0);
  EXPECT_EQ(read_text(q).rfind("# \\xFF.toml - a scenario", 0), 0u) << read_text(q).substr(0, 80);
  EXPECT_EQ(jibsim("run " + quoted(q.string()) + " -o " + quoted((dir_ / "out").string()) + " " + kShort).code, 0);
}

TEST_F(Robustness, SetReadsAMultiLineStringAsTheFileDoes) {
  for (const std::string& value : {std::string("\"\"\"a\nb\"\"\""), std::string("'''a\nb'''")}) {
    SCOPED_TRACE(value);
    const fs::path out = dir_ / "out";
    const pid_t pid = start({"run", "-o", out.string(), "--set", "solver.t_end=0.2", "--set", "name=" + value});
    ASSERT_EQ(wait_exit(pid), 0) << read_text(dir_ / "stderr.txt");
    EXPECT_NE(read_text(out / "summary.json").find(R"("name": "a\nb",)"), std::string::npos)
        << read_text(out / "summary.json").substr(0, 400);
  }
}

// ---------------------------------------------------------------------------------------
// sweeps: array elements, and a sweep of which no case completes

TEST_F(Robustness, SweepAxisOverAnArrayElementIsRefusedAtOnce) {
  const std::string tip = quoted(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_tip_control.toml");
  for (const std::string& axis : {std::string("--grid control.kp[0]=0:5:3"), std::string("--grid control.ki[1]=0:1:2"),
                                  std::string("--random 'control.kp[2]=uniform(0,1)' --samples 2")}) {
    SCOPED_TRACE(axis);
    const Outcome r = jibsim("sweep " + tip + " -o " + quoted((dir_ / "out").string()) + " " + axis);
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("not a numeric key of the scenario format"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }
  // as --set: the element is no key of its own
  const Outcome r = jibsim("run " + tip + " -o " + quoted((dir_ / "out").string()) + " --set 'control.kp[0]=2'");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: --set: control.kp[0] = 2: unknown key\n");
}

TEST_F(Robustness, SweepOfWhichNoCaseCompletesIsNotExitZero) {
  // every case refused: bad input; every case ended early: exit 4; results.csv says why
  struct Case {
    std::string grid;
    int code;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {"crane.m4=-5:-1:3", 3, "jibsim: error: every case of shard 0/1 was refused as input_error (3 of 3)"},
           {"solver.max_steps=1:3:3", 4, "jibsim: sweep failed: every case of shard 0/1 failed (3 of 3)"}}) {
    SCOPED_TRACE(c.grid);
    const fs::path out = dir_ / ("sweep" + std::to_string(c.code));
    const Outcome r = jibsim("sweep -o " + quoted(out.string()) + " --grid " + c.grid + " " + kShort);
    EXPECT_EQ(r.code, c.code) << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << r.err;
    EXPECT_TRUE(fs::exists(out / "results.csv"));
  }
  // one case completed: a result
  EXPECT_EQ(jibsim("sweep -o " + quoted((dir_ / "mixed").string()) + " --grid crane.m4=-5:100:2 " + kShort).code, 0);
}

// ---------------------------------------------------------------------------------------
// messages that name what was wrong

TEST_F(Robustness, CalibrationWindowPastTEndIsRefusedUpFront) {
  for (const std::string& window : {std::string("0.2:1e6"), std::string("0.2:20")}) {
    SCOPED_TRACE(window);
    const Outcome r = jibsim("calibrate --target alpha_dot=0.05 --window " + window);
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find(": ends after solver.t_end = 10 s: the window must lie in the scenario's run"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("out of memory"), std::string::npos) << r.err;
  }
  // a window whose runs would keep more rows than solver.max_samples
  const Outcome r = jibsim("calibrate --target alpha_dot=0.05 --window 9.9999999:10 --set solver.max_samples=100000");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("rows, above solver.max_samples = 100000"), std::string::npos) << r.err;
}

TEST_F(Robustness, ClosedValvesPrintNoShareOfNothing) {
  const Outcome r = jibsim("run -o " + quoted((dir_ / "out").string()) + " " + kShort +
                           " --set 'cylinder1.spool=[[0.0, 0.0]]' --set 'cylinder2.spool=[[0.0, 0.0]]'"
                           " --set 'cylinder3.spool=[[0.0, 0.0]]'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("energy: 0 kJ from the supply, 0 kJ turned into heat"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

TEST_F(Robustness, ANonFiniteArrayElementIsNamed) {
  const std::string tip = quoted(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_tip_control.toml");
  const std::string out = quoted((dir_ / "out").string());
  struct Case {
    std::string set, message;
  };
  for (const Case& c : std::vector<Case>{
           {"control.path=[[0.0, 4.9, -3.9], [1.0, nan, -3.0]]", "--set: control.path[1].x = nan: expected a finite number"},
           {"control.path=[[0.0, 4.9, -3.9], [inf, 4.0, -3.0]]", "--set: control.path[1].t = inf: expected a finite number"},
           {"control.kp=[1.0, nan, 1.0]", "--set: control.kp[1] = nan: expected a finite number"},
           {"cylinder1.spool=[[0.0, 0.0], [1.0, nan]]", "--set: cylinder1.spool[1].opening = nan: expected a finite number"}}) {
    SCOPED_TRACE(c.set);
    const Outcome r = jibsim("run " + tip + " -o " + out + " --set " + quoted(c.set));
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err, "jibsim: error: " + c.message + "\n");
  }
  // in a file: the file, the element and its value
  write_text(dir_ / "case.toml", "format_version = 1\n[control]\nlaw = \"tip\"\npath = [[0.0, 4.9, -3.9], [1.0, 4.0, nan]]\n");
  const Outcome r = jibsim("run " + quoted((dir_ / "case.toml").string()) + " -o " + out);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: " + (dir_ / "case.toml").string() + ": control.path[1].y = nan: expected a finite number\n");
}

TEST_F(Robustness, OptimizeOfAControlledScenarioNamesTheLaw) {
  const std::string tip = quoted(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_tip_control.toml");
  const Outcome r = jibsim("optimize " + tip + " --vary cylinder1.start=0:2 -o " + quoted((dir_ / "out").string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err.rfind("jibsim: error: optimize: control.law = tip: the scenario's control law drives the valves", 0), 0u)
      << r.err;
  EXPECT_EQ(r.err.find("--target"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// ---------------------------------------------------------------------------------------
// a report of files of two runs

TEST_F(Robustness, ReportOfFilesOfTwoRunsIsRefused) {
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(jibsim("run -o " + quoted(a.string()) + " --set solver.t_end=1").code, 0);
  ASSERT_EQ(jibsim("run -o " + quoted(b.string()) + " --set solver.t_end=0.4 --set initial.nu=0.1").code, 0);
  const std::string own = read_text(a / "trajectory.csv");
  fs::copy_file(b / "trajectory.csv", a / "trajectory.csv", fs::copy_options::overwrite_existing);
  Outcome r = jibsim("report " + quoted(a.string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "jibsim: error: " + (a / "trajectory.csv").string() +
                       ": 401 rows, while status.samples of summary.json is 1001: it and " +
                       (a / "summary.json").string() + " are not of the same run; run again into an empty directory\n");
  EXPECT_FALSE(fs::exists(a / "report.html"));
  EXPECT_FALSE(fs::exists(a / "figures"));
  // as many rows, another start
  ASSERT_EQ(jibsim("run -o " + quoted(b.string()) + " --set solver.t_end=1 --set initial.nu=0.1").code, 0);
  fs::copy_file(b / "trajectory.csv", a / "trajectory.csv", fs::copy_options::overwrite_existing);
  r = jibsim("report " + quoted(a.string()));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("trajectory.csv: its first row has nu = 0.1, while scenario.initial.nu of summary.json is 0"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(a / "report.html"));
  // its own files: a report
  write_text(a / "trajectory.csv", own);
  EXPECT_EQ(jibsim("report " + quoted(a.string())).code, 0);
}
