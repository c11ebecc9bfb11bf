// run_command.cpp - `jibsim run`: load a scenario, simulate it, write
// trajectory.csv and summary.json as one atomic set, print the paper's table.
//
// SIGINT and SIGTERM during the run set the simulator's stop flag; the run then
// ends as "interrupted", nothing is written, and the exit code is 128 + signal.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "console.hpp"
#include "jibsim/error.hpp"
#include "io/external_program.hpp"
#include "io/file_set.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/measures.hpp"
#include "jibsim/metrics.hpp"
#include "jibsim/simulate.hpp"
#include "output_directory.hpp"
#include "report_command.hpp"
#include "stop_signals.hpp"

namespace jibsim::cli {

namespace {

namespace fs = std::filesystem;

// the paper's table as aligned text
void print_paper_table(const std::vector<PaperRow>& rows) {
  std::vector<std::vector<std::string>> cells{
      {"quantity", "unit", "reported", "computed", "at t [s]", "role"}};
  for (const PaperRow& r : rows)
    cells.push_back({r.quantity, r.unit, short_number(r.reported), short_number(r.computed),
                     short_number(r.at_time), r.role});

  // widths from the longest cell of each column; text left, numbers right
  std::vector<std::size_t> width(cells.front().size(), 0);
  for (const auto& row : cells)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : cells) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const bool numeric = c >= 2 && c <= 4;
      if (c) line += "  ";
      line += numeric ? fmt::format("{:>{}}", row[c], width[c])
                      : fmt::format("{:<{}}", row[c], width[c]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    fmt::print("{}\n", line);
  }
}

// a report of an earlier run in DIR (report.html, figures/*.svg|png) would look like
// the report of the files just written: it goes, and figures/ with it when emptied
void remove_stale_report(const fs::path& dir) {
  std::error_code ec;
  fs::remove(dir / "report.html", ec);
  const fs::path figures = dir / "figures";
  if (!fs::is_directory(figures, ec)) return;
  for (const auto& entry : fs::directory_iterator(figures, ec)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".svg" || ext == ".png") fs::remove(entry.path(), ec);
  }
  fs::remove(figures, ec);  // only when empty
}

// the measures a designer looks at first, by their names in summary.json (SI, with
// degrees and MPa for people); an absent one with its reason
void print_key_measures(const Measures& m) {
  fmt::print("\n");
  auto line = [&](const std::string& name, const std::string& people) {
    const std::string& why = m.absent_reason(name);
    if (!why.empty()) {
      fmt::print("{}: absent ({})\n", name, why);
      return;
    }
    const MeasureInfo& info = measure_table()[measure_index(name)];
    fmt::print("{} = {} {}{}\n", name, short_number(m.value(name)), info.unit, people);
  };
  auto deg = [&](const char* name) { return fmt::format(" ({:.2f} deg)", m.value(name) * 180.0 / M_PI); };
  line("largest_sway", deg("largest_sway") + fmt::format(" at t = {} s", short_number(m.value("t_largest_sway"))));
  line("cycle_time", "");
  line("residual_sway_amplitude", deg("residual_sway_amplitude"));
  for (const char* n : {"1", "2", "3"}) {
    const std::string p = std::string("peak_pressure") + n;
    line(p, fmt::format(" ({:.3f} MPa) at t = {} s", m.value(p) * 1e-6, short_number(m.value("t_" + p))));
  }
}

}  // namespace

int run_command(const RunOptions& options) {
  // stop requests count from here on: SIGINT / SIGTERM end the run, nothing is written
  StopSignals signals;

  // the scenario and the output directory, both checked before the run
  const Scenario scenario = load_scenario(options.scenario_path, options.overrides);
  if (options.report) io::require_program(io::gnuplot_program());  // before the run, not after
  const OutputDirectory out(options.output_dir);  // locked until the command ends
  const std::string csv_path = (fs::path(options.output_dir) / "trajectory.csv").string();
  const std::string json_path = (fs::path(options.output_dir) / "summary.json").string();

  // the run, interruptible by SIGINT / SIGTERM
  SimulationOptions sim_options;
  sim_options.stop_flag = StopSignals::flag();
  const SimulationResult result = simulate(scenario, sim_options);

  // interrupted: nothing is written
  if (StopSignals::requested() || result.status.reason == StopReason::interrupted) {
    const int sig = StopSignals::exit_code() - 128;
    print_stderr("jibsim: interrupted at t = {} s; no output written\n",
               short_number(result.status.t));
    return 128 + sig;
  }

  // both files as one set: either both new ones appear or neither
  const nlohmann::json summary = io::summary_json(scenario, result);
  io::write_files_atomically({
      {csv_path, io::trajectory_csv_writer(result.samples)},
      {json_path, summary.dump(2) + "\n"},
  });
  remove_stale_report(options.output_dir);

  // what happened
  const RunStatus& st = result.status;
  if (st.ok())
    fmt::print("jibsim: {}: completed at t = {} s ({} samples)\n", scenario.name,
               short_number(st.t), result.samples.size());
  else
    fmt::print("jibsim: {}: run ended early at t = {} s ({}{}): {}\n", scenario.name,
               short_number(st.t), to_string(st.reason),
               st.cvode_flag.empty() ? "" : ", " + st.cvode_flag, st.message);
  fmt::print("wrote {} and {}\n\n", csv_path, json_path);

  // the paper's table, the sway and peaks under their measure names, the solver's effort
  const Measures measures = measure_run(scenario, result);
  print_paper_table(paper_table(measures));
  print_key_measures(measures);
  const SolverStats& s = result.stats;
  fmt::print(
      "\nsolver: {} steps, {} rhs evals, {} jac evals, {} error-test failures, "
      "{} convergence failures, {} restarts, wall time {:.3f} s\n",
      s.steps, s.rhs_evals, s.jac_evals, s.error_test_failures, s.convergence_failures,
      s.restarts, s.wall_time_s);

  // the energy account in one line (summary.json "energy" has it per cylinder)
  const EnergyFlows energy = total(result.energy);
  const double input = energy.input(), heat = energy.dissipated();
  if (std::isfinite(input) && std::isfinite(heat) && std::isfinite(energy.work))
    fmt::print("energy: {:.4g} kJ from the supply, {:.4g} kJ ({:.0f} %) turned into heat, {:.4g} kJ of work on the crane\n",
               input * 1e-3, heat * 1e-3, input > 0.0 ? 100.0 * heat / input : NAN, energy.work * 1e-3);

  // what the model does not cover, if the run got there
  for (const auto& w : summary["warnings"]) print_stderr("jibsim: warning: {}\n", w.get<std::string>());

  // --report: the figures and report.html from the files just written; a failure
  // here keeps them (exit 5), an interruption is the caller's
  if (options.report) {
    try {
      write_run_report(options.output_dir);
    } catch (const InputError& e) {
      if (StopSignals::requested()) throw;
      print_stderr("jibsim: error: {}\njibsim: the run's files are written, the report is not\n", e.what());
      return kExitReportFailed;
    }
  }

  if (!st.ok()) {
    print_stderr("jibsim: run ended early at t = {} s: {}\n", short_number(st.t),
               st.message);
    return kExitEndedEarly;
  }
  return kExitOk;
}

}  // namespace jibsim::cli
