// sweep_command.hpp - `jibsim sweep` and `jibsim sweep-merge`: their options and
// how they hook into the tool's command line (jibsim.cpp calls add_sweep_commands
// before parsing and SweepCommands::run after).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace jibsim::cli {

/// `jibsim sweep [SCENARIO] -o DIR [--grid k=a:b:n]... [--random k=dist(a,b)]...
/// [--samples N] [--seed S] [--set k=v]... [--threads T] [--shard I/N] [--measures a,b,...]`
struct SweepOptions : ScenarioCommand {
  std::vector<std::string> grid, random;
  long samples = 0;
  std::uint64_t seed = 0;
  int threads = 0;            ///< 0: std::thread::hardware_concurrency()
  std::string shard = "0/1";  ///< 0-based I/N
  std::vector<std::string> measures;  ///< the measure columns; empty: all
};
int sweep_command(const SweepOptions& options);

/// `jibsim sweep-merge DIR... -o OUT`
struct SweepMergeOptions {
  std::vector<std::string> dirs;
  std::string output_dir;
};
int sweep_merge_command(const SweepMergeOptions& options);

/// The two subcommands registered on `app`; after parsing, `run` dispatches to
/// the one given (throws InputError like the other commands).
struct SweepCommands {
  CLI::App* sweep_app = nullptr;
  CLI::App* merge_app = nullptr;
  SweepOptions sweep;
  SweepMergeOptions merge;
  bool parsed() const { return sweep_app->parsed() || merge_app->parsed(); }
  int run() const { return sweep_app->parsed() ? sweep_command(sweep) : sweep_merge_command(merge); }
};
/// Registers both subcommands; the returned object must outlive app.parse().
void add_sweep_commands(CLI::App& app, SweepCommands& commands);

}  // namespace jibsim::cli
