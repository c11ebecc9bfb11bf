// study_command.hpp - `jibsim study combinations`: its options and how it hooks
// into the tool's command line (jibsim.cpp calls add_study_command before parsing
// and StudyCommand::run after).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "jibsim/model/target_move.hpp"

namespace jibsim::cli {

/// `jibsim study combinations [SCENARIO] [-o DIR] [--set k=v]... [--target-alpha A]
/// [--target-beta B] [--target-u3 U] [--target-time T] [--ramp R] [--open-ramp R]
/// [--settle S] [--stagger D]... [--strategies NAME,...] [--threads T]`
struct StudyOptions : ScenarioCommand {
  /// the target pose; NaN: from the all-at-once motion at target_time [rad, rad, m]
  double target_alpha = std::numeric_limits<double>::quiet_NaN();
  double target_beta = std::numeric_limits<double>::quiet_NaN();
  double target_u3 = std::numeric_limits<double>::quiet_NaN();
  double target_time = 5.0;   ///< [s]
  double close_ramp = 0.1;    ///< [s]
  double open_ramp = 0.1;     ///< [s]
  double settle = kSettleTime;  ///< [s]
  std::vector<double> stagger{0.25, 0.5};  ///< [s]
  std::vector<std::string> strategies;     ///< empty: all
  int threads = 0;                         ///< 0: one per hardware thread
};
int study_command(const StudyOptions& options);

/// The `study` subcommand with its `combinations` subcommand; the object must
/// outlive app.parse().
struct StudyCommand {
  CLI::App* study_app = nullptr;
  CLI::App* combinations_app = nullptr;
  StudyOptions options;
  bool parsed() const { return combinations_app && combinations_app->parsed(); }
  int run() const { return study_command(options); }
};
void add_study_command(CLI::App& app, StudyCommand& command);

}  // namespace jibsim::cli
