// calibrate_command.hpp - `jibsim calibrate`: its options and how it hooks into the
// tool's command line (jibsim.cpp calls add_calibrate_command before parsing and
// CalibrateCommand::run after).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace jibsim::cli {

/// `jibsim calibrate [SCENARIO] [--set k=v]... [--target NAME=VALUE]... [--window A:B]`
struct CalibrateOptions : ScenarioInput {
  std::vector<std::string> targets;  ///< "NAME=VALUE"; empty: the paper's rates
  std::string window = "0.2:0.4";    ///< "START:END" [s]
  /// -o DIR: also write DIR/calibrated.toml and DIR/calibration.json when it
  /// converges; empty: print only
  std::string output_dir;
};
int calibrate_command(const CalibrateOptions& options);

/// The `calibrate` subcommand; the object must outlive app.parse().
struct CalibrateCommand {
  CLI::App* app = nullptr;
  CalibrateOptions options;
  bool parsed() const { return app && app->parsed(); }
  int run() const { return calibrate_command(options); }
};
void add_calibrate_command(CLI::App& app, CalibrateCommand& command);

}  // namespace jibsim::cli
