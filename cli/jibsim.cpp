// jibsim.cpp - the command-line tool: parses the command line with CLI11 and
// dispatches to `run` or `calibrate` (run_command.cpp, calibrate_command.cpp).
//
// Exit codes: 0 success, 2 usage error, 3 bad input (the message names the
// source, key and value), 4 the run ended early or calibration did not converge,
// 130 / 143 interrupted by SIGINT / SIGTERM, 1 an internal error.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "chart_command.hpp"
#include "commands.hpp"
#include "console.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "sweep_command.hpp"
#include "report_command.hpp"
#include "study_command.hpp"
#include "optimize_command.hpp"
#include "option_names.hpp"
#include "stop_signals.hpp"

namespace jibsim::cli {

std::string scenario_source(const std::string& path) { return path.empty() ? "<embedded paper2020>" : path; }

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty())
    return io::parse_scenario(io::embedded_paper_toml(), scenario_source(path), overrides);
  return io::load_scenario_file(path, overrides);
}

bool parse_number(const std::string& text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [end, err] = std::from_chars(first, last, value);
  return err == std::errc() && end == last && first != last && std::isfinite(value);
}

CLI::Validator whole_number_in(std::uint64_t lo, std::uint64_t hi) {
  const auto check = [lo, hi](const std::string& text) -> std::string {
    std::uint64_t v = 0;
    const char* last = text.data() + text.size();
    const auto [end, err] = std::from_chars(text.data(), last, v);
    if (text.empty() || err != std::errc() || end != last || v < lo || v > hi)
      return fmt::format("expected a whole number from {} to {}", lo, hi);
    return {};
  };
  return CLI::Validator(check, fmt::format("{}..{}", lo, hi), "whole number");
}

std::string short_number(double x) {
  if (!std::isfinite(x)) return "-";
  return fmt::format("{:.4g}", x);
}

void add_scenario_options(CLI::App& app, std::string& scenario_path, std::vector<std::string>& overrides,
                          const std::string& scenario_help, const std::string& set_help) {
  app.add_option("scenario", scenario_path, scenario_help)->option_text("SCENARIO");
  app.add_option("--set", overrides, set_help)->option_text("KEY=VALUE")->allow_extra_args(false);
}

void add_output_option(CLI::App& app, std::string& output_dir, const std::string& what) {
  output_dir = kDefaultOutputDir;
  app.add_option("-o,--output", output_dir, what + ", created if missing")
      ->option_text(fmt::format("DIR [{}]", kDefaultOutputDir));
}

void add_threads_option(CLI::App& app, int& threads, const std::string& each) {
  threads = 0;
  app.add_option("--threads", threads, "Worker threads, " + each + "; 0: one per hardware thread")
      ->option_text("T [0]")
      ->check(whole_number_in(0, kMaxThreads));
}

namespace {

// CLI11 check for "NAME=VALUE" with a numeric value (a syntax error is exit 2)
std::string check_target(const std::string& text) {
  const auto eq = text.find('=');
  double v;
  if (eq == std::string::npos || eq == 0 || !parse_number(text.substr(eq + 1), v))
    return "expected NAME=VALUE with a number, e.g. alpha_dot=0.077";
  return {};
}

// CLI11 check for "START:END" in seconds
std::string check_window(const std::string& text) {
  const auto colon = text.find(':');
  double a, b;
  if (colon == std::string::npos || !parse_number(text.substr(0, colon), a) ||
      !parse_number(text.substr(colon + 1), b))
    return "expected START:END in seconds, e.g. 0.2:0.4";
  return {};
}

// an empty file or directory name (`run ""`) names nothing: refused as a missing file,
// never taken for "no file given"
void refuse_empty_paths(const CLI::App& app) {
  static const char* const kPathOptions[] = {"scenario", "--output", "--problem", "dir", "dirs", "file"};
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const CLI::Option* opt : sub->get_options())
      for (const char* name : kPathOptions)
        if (opt->get_name() == name)
          for (const std::string& r : opt->results())
            if (r.empty())
              throw jibsim::InputError("''", "", "", fmt::format("no such file or directory (an empty name for {})", name));
    refuse_empty_paths(*sub);  // `study combinations`
  }
}

// the exit code once stdout has taken what was printed: a full or closed stdout
// (> /dev/full) turns a success into exit 3, since the text was lost
int finish_stdout(int code) {
  errno = 0;
  if (stdout_ok() || code != kExitOk) return code;
  const int err = errno;
  print_stderr("jibsim: error: <stdout>: write failed: {}\n",
               err != 0 ? std::strerror(err) : "the stream refused a write");
  return kExitBadInput;
}

}  // namespace

}  // namespace jibsim::cli

int main(int argc, char** argv) {
  using namespace jibsim::cli;

  // the command line
  CLI::App app{
      "jibsim - simulates the hydraulic loader crane of Loveikin et al. (2020):\n"
      "the jib system with three cylinders and a swinging cargo."};
  app.set_version_flag("--version", std::string("jibsim ") + JIBSIM_VERSION,
                       "Print the version and exit");
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_app = app.add_subcommand(
      "run",
      "Simulate a scenario and write DIR/trajectory.csv and DIR/summary.json.\n"
      "Without SCENARIO, the paper's case embedded in the binary is run.");
  add_scenario_options(*run_app, run.scenario_path, run.overrides, "Scenario file (TOML, format_version = 1)",
                       "Override a key, e.g. --set initial.nu=0.3");
  add_output_option(*run_app, run.output_dir);
  run_app->add_flag("--compare-paper", run.compare_paper,
                    "Print the paper's table (reported beside computed values) for any scenario;\n"
                    "without it the table is printed only for the paper's case");
  run_app->add_flag("--strict", run.strict,
                    "Exit with code 6 when the run is not physical (a slack rope, a chamber below\n"
                    "vacuum, a pressure above a relief setting, a force beyond a cylinder's rating);\n"
                    "the files are written either way");

  CalibrateOptions cal;
  CLI::App* cal_app = app.add_subcommand(
      "calibrate",
      "Find the valve flows qmax so that the mean rates over the window equal the\n"
      "targets (default: the paper's steady speeds); cylinders without a target keep\n"
      "their flows.");
  add_scenario_options(*cal_app, cal.scenario_path, cal.overrides, "Scenario file (TOML, format_version = 1)",
                       "Override a key, e.g. --set crane.m4=400");
  cal_app
      ->add_option("--target", cal.targets,
                   "A mean rate to match, at most one per cylinder (alpha_dot or u1_dot,\n"
                   "beta_dot or u2_dot, u3_dot); one to three replace the defaults\n"
                   "alpha_dot=0.077 beta_dot=0.2 u3_dot=0.058 [rad/s, rad/s, m/s]")
      ->option_text("NAME=VALUE")
      ->allow_extra_args(false)
      ->check(CLI::Validator(check_target, "NAME=VALUE", "target"));
  cal_app->add_option("--window", cal.window, "Averaging window [s]")
      ->option_text("A:B [0.2:0.4]")
      ->check(CLI::Validator(check_window, "A:B", "window"));
  cal_app->add_option("-o,--output", cal.output_dir,
                      "Also write DIR/calibrated.toml (the scenario with the calibrated flows)\n"
                      "and DIR/calibration.json when it converges; without it, print only")
      ->option_text("DIR");

  NewOptions new_file;
  CLI::App* new_app = app.add_subcommand(
      "new",
      "Write a scenario file to start your own crane from: every key with its meaning,\n"
      "unit and plausible range, the paper's values as the example.");
  new_app->add_option("file", new_file.path, "The scenario file to write (TOML)")->option_text("FILE")->required();
  new_app->add_flag("--force", new_file.force, "Replace FILE if it exists");

  SweepCommands sweep;  // `sweep` and `sweep-merge` (sweep_command.cpp)
  add_sweep_commands(app, sweep);
  ReportCommand report;  // `report DIR` and `run --report` (report_command.cpp)
  add_report_command(app, report, run);
  StudyCommand study;  // `study combinations` (study_command.cpp)
  add_study_command(app, study);
  OptimizeCommand optimize;  // `optimize` (optimize_command.cpp)
  add_optimize_command(app, optimize);
  ChartCommands chart;  // `chart load`, `chart levers` (chart_command.cpp)
  add_chart_commands(app, chart);

  int code = kExitUsage;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // help and version are "errors" with code 0; anything else is a usage error
    code = app.exit(e) == 0 ? kExitOk : kExitUsage;
    return finish_stdout(code);
  }

  // the subcommand; bad input becomes one line on stderr and exit code 3
  try {
    refuse_empty_paths(app);
    if (run_app->parsed()) code = run_command(run);
    else if (cal_app->parsed()) code = calibrate_command(cal);
    else if (new_app->parsed()) code = new_command(new_file);
    else if (sweep.parsed()) code = sweep.run();
    else if (report.parsed()) code = report.run();
    else if (study.parsed()) code = study.run();
    else if (optimize.parsed()) code = optimize.run();
    else if (chart.parsed()) code = chart.run();
  } catch (const jibsim::Interrupted& e) {
    print_stderr("jibsim: interrupted: {}; temporaries removed\n", e.what());
    code = StopSignals::exit_code();
  } catch (const jibsim::InputError& e) {
    // an error that a stop request caused (a run cut short) is the interruption
    if (StopSignals::requested()) {
      print_stderr("jibsim: interrupted: {}\n", cli_message(e));
      return finish_stdout(StopSignals::exit_code());
    }
    print_stderr("jibsim: error: {}\n", cli_message(e));
    code = kExitBadInput;
  } catch (const std::bad_alloc&) {
    // a run keeps its whole trajectory: what did not fit is the input's size
    print_stderr("jibsim: error: out of memory: shorten solver.t_end or raise solver.output_dt "
                 "(a run keeps every output row in memory, about 500 bytes each)\n");
    code = kExitBadInput;
  } catch (const std::exception& e) {
    // a write to stdout that fmt refused is the output's fault, not a bug
    if (std::ferror(stdout)) return finish_stdout(kExitOk);
    print_stderr("jibsim: internal error: {}\n", e.what());
    code = kExitInternal;
  }
  return finish_stdout(code);
}
