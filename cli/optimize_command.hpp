// optimize_command.hpp - `jibsim optimize`: its options and how it hooks into the
// tool's command line (jibsim.cpp calls add_optimize_command before parsing and
// OptimizeCommand::run after).
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "jibsim/model/target_move.hpp"

namespace jibsim::cli {

/// `jibsim optimize [SCENARIO] -o DIR [--problem FILE] [--vary cylinderN.PARAM=LO:HI[:X0]]...
/// [--fix ...] [--objective EXPR] [--method M] [--max-pressure P] [--starts N] [--seed S]
/// [--max-evals N] [--max-time T] [--report] ...`. The defaults shown are those of
/// optimize::Options; an option counts only when `given` holds its key.
struct OptimizeOptions : ScenarioCommand {  ///< scenario_path empty: the problem file's, or the embedded paper scenario
  std::string problem_path;   ///< --problem; empty: none
  std::set<std::string> given;  ///< keys of io::problem_keys() given on the command line
  std::vector<std::string> vary, fix;
  std::string objective = "residual_sway";
  std::string method = "cobyla";
  double target_time = 5.0;
  std::string target;          ///< "ALPHA:BETA:U3"; empty: the base motion at target_time
  double max_pressure = 0.0;   ///< [Pa]; 0: none
  std::string pose_tolerance = "0.02";  ///< "T" or "TA:TB:TU"
  double settle = kSettleTime, t_end = 0.0;
  int starts = 4, threads = 0;
  std::uint64_t seed = 0;
  long max_evals = 400;
  double max_time = 0.0, xtol = 1e-4;
  std::string chart_grid;      ///< "A:G:U" points of the design measures' load chart
  bool report = false;
};

/// Runs the optimisation and writes DIR; exit 0 (converged or budget), 4
/// (infeasible), 128 + signal (interrupted). Throws InputError for bad input.
int optimize_command(const OptimizeOptions& options);

struct OptimizeCommand {
  CLI::App* app = nullptr;
  OptimizeOptions options;
  bool parsed() const { return app && app->parsed(); }
  int run() const { return optimize_command(options); }
};
/// Registers `optimize` on `app`; the object must outlive app.parse().
void add_optimize_command(CLI::App& app, OptimizeCommand& command);

}  // namespace jibsim::cli
