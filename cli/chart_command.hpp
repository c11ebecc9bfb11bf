// chart_command.hpp - `jibsim chart load`, `range`, `levers`, `stability` and `capacity`: their options and
// how they hook into the tool's command line (jibsim.cpp calls add_chart_commands
// before parsing and ChartCommands::run after).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "jibsim/studies/charts.hpp"

namespace jibsim::cli {

/// `jibsim chart load [SCENARIO] [-o DIR] [--set k=v]... [--alpha-points N]
/// [--gamma-points N] [--u3-points N] [--pose ALPHA:BETA:U3]...` and
/// `jibsim chart range [SCENARIO] [-o DIR] [--set k=v]... [--alpha-points N]
/// [--gamma-points N] [--u3-points N] [--sectors N] [--dynamic-factor K|move] [--report]` and
/// `jibsim chart levers [SCENARIO] [-o DIR] [--set k=v]... [--points N] [--report]` and
/// `jibsim chart stability [SCENARIO] [-o DIR] [--set k=v]... [--pose ALPHA:BETA:U3]...
/// [--slew PHI]... [--alpha-points N] [--gamma-points N] [--u3-points N] [--slew-points N]` and
/// `jibsim chart capacity [SCENARIO] [-o DIR] [--set k=v]... [--alpha-points N]
/// [--gamma-points N] [--u3-points N] [--sectors N] [--report]`
struct ChartOptions : ScenarioCommand {
  ChartGrid grid;
  std::vector<std::string> poses;  ///< "ALPHA:BETA:U3" [rad, rad, m]
  int lever_points = 201;          ///< rows per cylinder of `chart levers`
  int sectors = 72;                ///< sectors of direction of `chart range`'s outlines, of slew of `chart capacity`
  std::vector<std::string> slews;  ///< "PHI" of `chart stability` [rad]
  int slew_points = 12;            ///< slew angles of `chart stability` without --slew
  std::string dynamic_factor;      ///< a number >= 1, "move" (the standard move's), empty: 1
  bool report = false;             ///< also DIR/NAME.html (chart_report.hpp)
};
int chart_load_command(const ChartOptions& options);
int chart_levers_command(const ChartOptions& options);
int chart_range_command(const ChartOptions& options);
int chart_stability_command(const ChartOptions& options);
int chart_capacity_command(const ChartOptions& options);

/// The `chart` subcommand with `load`, `range`, `levers`, `stability` and `capacity`; the object must outlive
/// app.parse().
struct ChartCommands {
  CLI::App* load_app = nullptr;
  CLI::App* range_app = nullptr;
  CLI::App* levers_app = nullptr;
  CLI::App* stability_app = nullptr;
  CLI::App* capacity_app = nullptr;
  ChartOptions load, range, levers, stability, capacity;
  bool parsed() const {
    return (load_app && load_app->parsed()) || (range_app && range_app->parsed()) ||
           (levers_app && levers_app->parsed()) || (stability_app && stability_app->parsed()) ||
           (capacity_app && capacity_app->parsed());
  }
  int run() const {
    if (load_app->parsed()) return chart_load_command(load);
    if (range_app->parsed()) return chart_range_command(range);
    if (stability_app->parsed()) return chart_stability_command(stability);
    if (capacity_app->parsed()) return chart_capacity_command(capacity);
    return chart_levers_command(levers);
  }
};
void add_chart_commands(CLI::App& app, ChartCommands& command);

}  // namespace jibsim::cli
