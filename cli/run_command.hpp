// run_command.hpp - `jibsim run`: its options and how it hooks into the tool's
// command line (jibsim.cpp calls add_run_command before parsing and RunCommand::run
// after; add_report_command adds its --report flag).
#pragma once

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace jibsim::cli {

/// `jibsim run [SCENARIO] [-o DIR] [--set k=v]...`
struct RunOptions : ScenarioCommand {
  bool report = false;  ///< --report: also DIR/figures/ and DIR/report.html
  /// --compare-paper: print the paper's table for any scenario (without it, only for
  /// the paper's case: the embedded scenario's crane, initial state and control)
  bool compare_paper = false;
  /// --strict: a run that is not physical (summary.json "physical": false) exits with
  /// kExitNotPhysical once its files are written
  bool strict = false;
};
int run_command(const RunOptions& options);

/// The `run` subcommand; the object must outlive app.parse().
struct RunCommand {
  CLI::App* app = nullptr;
  RunOptions options;
  bool parsed() const { return app && app->parsed(); }
  int run() const { return run_command(options); }
};
void add_run_command(CLI::App& app, RunCommand& command);

}  // namespace jibsim::cli
