// commands.hpp - what the subcommands of the jibsim tool share: the exit codes, the
// scenario and output options, and how a scenario is found. Each command has its own
// NAME_command.hpp: its options, a struct with parsed() and run(), and the function
// that registers it on the command line (add_run_command, add_sweep_commands, ...).
//
// The tool is thin: it parses the command line, calls the library and prints. Bad
// input anywhere is a jibsim::InputError, turned into exit code 3 by main(); usage
// errors are CLI11's and give exit code 2.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "jibsim/model/scenario.hpp"

namespace jibsim::cli {

/// Exit codes of the tool (docs/VERIFICATION.md, "The rules of robustness").
enum ExitCode : int {
  kExitOk = 0,          ///< success
  kExitInternal = 1,    ///< a bug: an unexpected exception
  kExitUsage = 2,       ///< the command line does not parse
  kExitBadInput = 3,    ///< an InputError: bad scenario, override or output directory
  kExitEndedEarly = 4,  ///< the run ended before t_end / calibration did not converge
  kExitReportFailed = 5,  ///< `run --report`: the run's files are written, the report failed
  /// `run --strict`: the run's files are written, and the run is not physical (a slack
  /// rope, a chamber below vacuum, a pressure above relief, a force beyond the rating)
  kExitNotPhysical = 6,
};

/// Most worker threads a command takes (--threads) [-].
inline constexpr std::uint64_t kMaxThreads = 1024;

/// The directory every writing command (run, study, sweep, optimize, chart) writes to
/// when -o is not given.
inline constexpr const char* kDefaultOutputDir = "out";

/// The scenario a command reads: one definition for the options of every command
/// (the structs below and in the *_command.hpp files derive from it).
struct ScenarioInput {
  std::string scenario_path;           ///< SCENARIO; empty: the embedded paper scenario
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, in the order given
};

/// A scenario read and a directory written.
struct ScenarioCommand : ScenarioInput {
  std::string output_dir = kDefaultOutputDir;  ///< -o DIR
};

/// The name messages give the scenario at `path`: the path, or "<embedded paper2020>".
std::string scenario_source(const std::string& path);

/// The scenario file at `path` with the overrides, or the embedded paper scenario
/// when `path` is empty. Throws InputError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides);

/// As load_scenario, for the commands that use the stability (`chart stability`, `chart
/// capacity`): a slewing crane accepted, a [vehicle] table required (InputError naming
/// the key `vehicle` else).
Scenario load_vehicle_scenario(const std::string& path, const std::vector<std::string>& overrides);

/// Parses a whole string as a finite number; false when it is not one.
bool parse_number(const std::string& text, double& value);

/// CLI11 check for a whole number from `lo` to `hi` written as digits only (no sign, so
/// "-1" is not wrapped into an unsigned 2^64 - 1); the bound is in the message.
CLI::Validator whole_number_in(std::uint64_t lo, std::uint64_t hi);

/// A number for people: 4 significant digits, "-" when it is not finite.
std::string short_number(double x);

/// The SCENARIO positional and the repeatable `--set KEY=VALUE` every command that
/// loads a scenario takes (load_scenario), with their help lines.
void add_scenario_options(CLI::App& app, std::string& scenario_path, std::vector<std::string>& overrides,
                          const std::string& scenario_help, const std::string& set_help);

/// `-o,--output DIR`, the same for every writing command: created if missing, default
/// kDefaultOutputDir (`what` says what goes there, e.g. "Output directory").
void add_output_option(CLI::App& app, std::string& output_dir, const std::string& what = "Output directory");

/// `--threads T`, the same for every command that runs simulations in parallel: worker
/// threads, 0 (the default) one per hardware thread, at most kMaxThreads; `each` says what
/// one thread does, e.g. "one simulation at a time".
void add_threads_option(CLI::App& app, int& threads, const std::string& each);

}  // namespace jibsim::cli
