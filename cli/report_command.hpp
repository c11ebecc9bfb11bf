// report_command.hpp - `jibsim report DIR` and the `--report` flag of `jibsim run`:
// how they hook into the tool's command line (jibsim.cpp calls add_report_command
// before parsing and ReportCommand::run after; run_command.cpp calls
// write_run_report when the flag is given).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "run_command.hpp"

namespace jibsim::cli {

/// `jibsim report DIR [--max-frames N] [--max-points N]`
struct ReportCommand {
  CLI::App* app = nullptr;
  std::string dir;
  std::size_t max_frames = 2000;
  std::size_t max_points = 3000;

  bool parsed() const { return app && app->parsed(); }
  int run() const;  ///< writes the report; throws InputError for bad input
};

/// Registers `report` on `app` and the flag `--report` on its `run` subcommand
/// (stored in `run.report`).
void add_report_command(CLI::App& app, ReportCommand& report, RunOptions& run);

/// Writes DIR/figures/ and DIR/report.html and says so on stdout. Throws InputError.
void write_run_report(const std::string& dir, std::size_t max_frames = 2000,
                      std::size_t max_points = 3000);

}  // namespace jibsim::cli
