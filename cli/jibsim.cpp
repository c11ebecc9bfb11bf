// jibsim.cpp - the command-line tool: registers every command (NAME_command.hpp),
// parses the command line with CLI11 and runs the command it names.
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
#include <functional>
#include <new>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "calibrate_command.hpp"
#include "chart_command.hpp"
#include "commands.hpp"
#include "console.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/sim/simulator.hpp"
#include "new_command.hpp"
#include "optimize_command.hpp"
#include "option_names.hpp"
#include "report_command.hpp"
#include "run_command.hpp"
#include "stop_signals.hpp"
#include "study_command.hpp"
#include "sweep_command.hpp"

namespace jibsim::cli {

std::string scenario_source(const std::string& path) { return path.empty() ? "<embedded paper2020>" : path; }

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return path.empty() ? io::parse_scenario(io::embedded_paper_toml(), scenario_source(path), overrides)
                      : io::load_scenario_file(path, overrides);
}

Scenario load_vehicle_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s = load_scenario(path, overrides);
  require_vehicle(s, scenario_source(path));  // the stability charts: static, of the slewing crane on its vehicle
  return s;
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

// one command as main() dispatches it: whether the command line named it, its run, and
// what it keeps in memory (said when an allocation fails)
struct Dispatch {
  std::function<bool()> parsed;
  std::function<int()> run;
  const char* memory;
};
template <class Command>
Dispatch dispatch(const Command& command, const char* memory) {
  return {[&command] { return command.parsed(); }, [&command] { return command.run(); }, memory};
}

// what the commands keep in memory
constexpr const char* kRunMemory =
    "a run keeps every output row in memory, about 500 bytes each: shorten solver.t_end or raise solver.output_dt";
constexpr const char* kChartMemory =
    "a chart keeps every pose of its grid in memory: give fewer --alpha-points, --gamma-points, --u3-points or --points";
constexpr const char* kReportMemory = "the report reads the directory's trajectory.csv whole";
constexpr const char* kNewMemory = "the template is a few kilobytes; the system has no memory left";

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

  // every command, in the order of the help; `report` adds `run --report`
  RunCommand run;  // `run` (run_command.cpp)
  add_run_command(app, run);
  CalibrateCommand calibrate;  // `calibrate` (calibrate_command.cpp)
  add_calibrate_command(app, calibrate);
  NewCommand new_file;  // `new` (new_command.cpp)
  add_new_command(app, new_file);
  SweepCommands sweep;  // `sweep` and `sweep-merge` (sweep_command.cpp)
  add_sweep_commands(app, sweep);
  ReportCommand report;  // `report DIR` and `run --report` (report_command.cpp)
  add_report_command(app, report, run.options);
  StudyCommand study;  // `study combinations` (study_command.cpp)
  add_study_command(app, study);
  OptimizeCommand optimize;  // `optimize` (optimize_command.cpp)
  add_optimize_command(app, optimize);
  ChartCommands chart;  // `chart load`, `chart range`, `chart levers` (chart_command.cpp)
  add_chart_commands(app, chart);
  const Dispatch commands[] = {dispatch(run, kRunMemory),       dispatch(calibrate, kRunMemory),
                               dispatch(new_file, kNewMemory),  dispatch(sweep, kRunMemory),
                               dispatch(report, kReportMemory), dispatch(study, kRunMemory),
                               dispatch(optimize, kRunMemory),  dispatch(chart, kChartMemory)};
  const char* memory = kRunMemory;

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
    for (const Dispatch& command : commands)
      if (command.parsed()) {
        memory = command.memory;
        code = command.run();
        break;
      }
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
    // what did not fit is the input's size: what the command keeps in memory
    print_stderr("jibsim: error: out of memory: {}\n", memory);
    code = kExitBadInput;
  } catch (const std::exception& e) {
    // a write to stdout that fmt refused is the output's fault, not a bug
    if (std::ferror(stdout)) return finish_stdout(kExitOk);
    print_stderr("jibsim: internal error: {}\n", e.what());
    code = kExitInternal;
  }
  return finish_stdout(code);
}
