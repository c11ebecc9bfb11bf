// run_command.cpp - `jibsim run`: load a scenario, simulate it, write
// trajectory.csv and summary.json as one atomic set, print the run's measures (and
// the paper's table for the paper's case or with --compare-paper).
//
// SIGINT and SIGTERM during the run set the simulator's stop flag; the run then
// ends as "interrupted", nothing is written, and the exit code is 128 + signal.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

#include "commands.hpp"
#include "console.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/report/external_program.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"
#include "output_directory.hpp"
#include "report_command.hpp"
#include "stop_signals.hpp"

namespace jibsim::cli {

namespace {

namespace fs = std::filesystem;

// rows of cells as aligned text: the first row is the header; the columns in
// `numeric` are right-aligned, the others left-aligned
void print_aligned(const std::vector<std::vector<std::string>>& cells, const std::vector<bool>& numeric) {
  std::vector<std::size_t> width(cells.front().size(), 0);
  for (const auto& row : cells)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : cells) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) line += "  ";
      line += numeric[c] ? fmt::format("{:>{}}", row[c], width[c]) : fmt::format("{:<{}}", row[c], width[c]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    fmt::print("{}\n", line);
  }
}

// the paper's table: its reported values beside the computed ones
void print_paper_table(const std::vector<PaperRow>& rows) {
  std::vector<std::vector<std::string>> cells{
      {"quantity", "unit", "reported", "computed", "at t [s]", "role"}};
  for (const PaperRow& r : rows)
    cells.push_back({r.quantity, r.unit, short_number(r.reported), short_number(r.computed),
                     short_number(r.at_time), r.role});
  print_aligned(cells, {false, false, true, true, true, false});
}

// the same physical case as the paper's: crane, initial state and control equal to
// the embedded scenario's (the name and the solver settings may differ)
bool is_paper_case(const Scenario& s) {
  Scenario paper = load_scenario("", {});
  paper.name = s.name;
  paper.solver = s.solver;
  return io::to_toml(paper) == io::to_toml(s);
}

// a measure's value, or "-" when it is absent
std::string value_text(const Measures& m, const std::string& name, double scale = 1.0) {
  return m.absent_reason(name).empty() ? short_number(m.value(name) * scale) : "-";
}

// the run's measures for any scenario, by their names in summary.json (SI, with
// degrees, MPa and kN for people); an absent one with its reason. The rows in the order
// printed: the sway and the cycle, then the slewing crane's, the load-sensing pump's and the
// vehicle's (docs/MEASURES.md); a scenario prints those that apply to it (measure_applies)
void print_run_table(const Measures& m, const Scenario& scenario) {
  constexpr double kDeg = 180.0 / M_PI;
  struct Row {
    const char* name;
    const char* t_name;  // the measure of its instant, "" for none
    double people_scale;
    const char* people_unit;  // "" for none
    // the measure whose scenarios print the row, when not its own: cylinder_work, a
    // measure of every run, is printed beside the efficiency it divides
    const char* printed_with = nullptr;
  };
  static const Row kRows[] = {
      {"largest_sway", "t_largest_sway", kDeg, "deg"},
      {"cycle_time", "", 1.0, ""},
      {"residual_sway_amplitude", "", kDeg, "deg"},
      {"residual_sway_peak", "", kDeg, "deg"},
      {"largest_rope_angle", "t_largest_rope_angle", kDeg, "deg"},
      {"largest_lateral_sway", "", kDeg, "deg"},
      {"residual_rope_angle_peak", "", kDeg, "deg"},
      {"peak_slewing_torque", "t_peak_slewing_torque", 1e-3, "kN m"},
      {"peak_tilting_moment", "t_peak_tilting_moment", 1e-3, "kN m"},
      {"largest_pump_pressure", "t_largest_pump_pressure", 1e-6, "MPa"},
      {"pump_saturated_time", "", 1.0, ""},
      {"pump_energy", "", 1e-3, "kJ"},
      {"cylinder_work", "", 1e-3, "kJ", "hydraulic_efficiency"},
      {"hydraulic_efficiency", "", 100.0, "%"},
      {"smallest_stability_margin", "t_smallest_stability_margin", 1.0, ""},
      {"smallest_stability_margin_edge", "", 1.0, ""},
      {"first_lift_off", "", 1.0, ""},
      {"first_lift_off_support", "", 1.0, ""},
      {"largest_support_reaction", "t_largest_support_reaction", 1e-3, "kN"},
      {"largest_support_reaction_support", "", 1.0, ""},
  };
  const std::vector<MeasureInfo>& table = measure_table();
  auto unit = [&](const std::string& name) { return table[measure_index(name)].unit; };

  std::vector<std::vector<std::string>> cells{{"measure", "unit", "value", "at t [s]", "for people"}};
  std::vector<std::pair<std::string, std::string>> absent;  // reason, names
  for (const Row& r : kRows) {
    const MeasureInfo& info = table[measure_index(r.name)];
    if (!measure_applies(table[measure_index(r.printed_with ? r.printed_with : r.name)], scenario)) continue;
    const std::string name = r.name, people_unit = r.people_unit;
    const std::string& why = m.absent_reason(name);
    if (!why.empty()) {
      auto same = std::find_if(absent.begin(), absent.end(), [&](const auto& a) { return a.first == why; });
      if (same == absent.end()) absent.push_back({why, name});
      else same->second += ", " + name;
    }
    cells.push_back({name, info.unit, value_text(m, name), *r.t_name == '\0' ? "" : value_text(m, r.t_name),
                     people_unit.empty() || !why.empty()
                         ? ""
                         : fmt::format("{} {}", short_number(m.value(name) * r.people_scale), people_unit)});
  }
  print_aligned(cells, {false, false, true, true, true});
  for (const auto& [why, names] : absent) fmt::print("absent: {} ({})\n", names, why);

  // per cylinder: peaks with their times, holding forces, dynamic coefficients
  fmt::print("\n");
  std::vector<std::vector<std::string>> cyl{{"per cylinder", "unit", "1", "2", "3", "for people"}};
  auto per_cylinder = [&](const std::string& stem, double people_scale, const std::string& people_unit) {
    std::vector<std::string> r{stem + "1..3", unit(stem + "1")};
    std::string people;
    for (const char* i : {"1", "2", "3"}) {
      r.push_back(value_text(m, stem + i));
      if (!people_unit.empty()) people += (people.empty() ? "" : " / ") + value_text(m, stem + i, people_scale);
    }
    r.push_back(people_unit.empty() ? "" : people + " " + people_unit);
    cyl.push_back(r);
  };
  per_cylinder("peak_pressure", 1e-6, "MPa");
  per_cylinder("t_peak_pressure", 1.0, "");
  per_cylinder("peak_force", 1e-3, "kN");
  per_cylinder("t_peak_force", 1.0, "");
  per_cylinder("holding_force_before", 1e-3, "kN");
  per_cylinder("dynamic_coefficient", 1.0, "");
  print_aligned(cyl, {false, false, true, true, true, false});
}

// the slewing crane's run: the extremes of its columns (summary.json "extremes"), SI with
// degrees and kN m for people
void print_slewing_table(const nlohmann::json& extremes) {
  constexpr double kDeg = 180.0 / M_PI;
  std::vector<std::vector<std::string>> cells{{"slewing", "unit", "min", "max", "for people"}};
  const auto row = [&](const char* name, const char* unit, double scale, const char* people) {
    const nlohmann::json& e = extremes.at(name);
    const auto text = [](const nlohmann::json& v, double k) { return v.is_number() ? short_number(v.get<double>() * k) : "-"; };
    cells.push_back({name, unit, text(e.at("min"), 1.0), text(e.at("max"), 1.0),
                     text(e.at("min"), scale) + " / " + text(e.at("max"), scale) + " " + people});
  };
  row("phi", "rad", kDeg, "deg");
  row("psi", "rad", kDeg, "deg");
  row("torque_slew", "N m", 1e-3, "kN m");
  row("bearing_lateral_moment", "N m", 1e-3, "kN m");
  print_aligned(cells, {false, false, true, true, true});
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

// true when another core is likely free for the samples (the 1-minute load average
// below the hardware threads): worker threads build them faster only then; on busy
// cores they are slower than the integrating thread alone
bool likely_free_core() {
  double load = 0.0;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 1 && getloadavg(&load, 1) == 1 && load < double(hw);
}

}  // namespace

void add_run_command(CLI::App& app, RunCommand& command) {
  RunOptions& run = command.options;
  command.app = app.add_subcommand(
      "run",
      "Simulate a scenario and write DIR/trajectory.csv and DIR/summary.json.\n"
      "Without SCENARIO, the paper's case embedded in the binary is run.");
  add_scenario_options(*command.app, run.scenario_path, run.overrides, "Scenario file (TOML, format_version = 1)",
                       "Override a key, e.g. --set initial.nu=0.3");
  add_output_option(*command.app, run.output_dir);
  command.app->add_flag("--compare-paper", run.compare_paper,
                        "Print the paper's table (reported beside computed values) for any scenario;\n"
                        "without it the table is printed only for the paper's case");
  command.app->add_flag("--strict", run.strict,
                        "Exit with code 6 when the run is not physical (a slack rope, a chamber below\n"
                        "vacuum, a pressure above a relief setting, a force beyond a cylinder's rating);\n"
                        "the files are written either way");
}

int run_command(const RunOptions& options) {
  // stop requests count from here on: SIGINT / SIGTERM end the run, nothing is written
  StopSignals signals;

  // the scenario and the output directory, both checked before the run
  const Scenario scenario = load_scenario(options.scenario_path, options.overrides);
  if (options.report) report::require_program(report::gnuplot_program());  // before the run, not after
  const OutputDirectory out(options.output_dir);  // locked until the command ends
  const std::string csv_path = (fs::path(options.output_dir) / "trajectory.csv").string();
  const std::string json_path = (fs::path(options.output_dir) / "summary.json").string();

  // the run, interruptible by SIGINT / SIGTERM
  SimulationOptions sim_options;
  sim_options.stop_flag = StopSignals::flag();
  sim_options.sample_threads = likely_free_core() ? 0 : 1;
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
      {csv_path, io::trajectory_csv_writer(result.samples, trajectory_columns(scenario))},
      {json_path, io::summary_text(summary)},
  });
  remove_stale_report(options.output_dir);

  // physical or not, first of what the run shows (summary.json "physical")
  const bool physical = summary.value("physical", true);
  if (physical) {
    fmt::print("jibsim: physical: yes ({})\n", physical_checks(scenario.vehicle.enabled));
  } else {
    const nlohmann::json& reasons = summary["physical_reasons"];
    fmt::print("jibsim: physical: NO, {} condition{} the model does not cover:\n", reasons.size(),
               reasons.size() == 1 ? "" : "s");
    for (const auto& w : reasons) fmt::print("  - {}\n", w.get<std::string>());
  }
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

  // the run's measures; the paper's table for the paper's case or on request; the
  // solver's effort
  const Measures measures = measure_run(scenario, result);
  print_run_table(measures, scenario);
  if (scenario.slewing.enabled) {
    fmt::print("\n");
    print_slewing_table(summary.at("extremes"));
  }
  if (options.compare_paper || is_paper_case(scenario)) {
    fmt::print("\nthe paper's table (docs/MODEL.md §11):\n");
    print_paper_table(paper_table(measures));
  }
  const SolverStats& s = result.stats;
  fmt::print(
      "\nsolver: {} steps, {} rhs evals, {} jac evals, {} error-test failures, "
      "{} convergence failures, {} restarts, wall time {:.3f} s\n",
      s.steps, s.rhs_evals, s.jac_evals, s.error_test_failures, s.convergence_failures,
      s.restarts, s.wall_time_s);

  // the energy account in one line (summary.json "energy" has it per cylinder)
  EnergyFlows energy = total(result.energy);
  if (scenario.slewing.enabled) energy += result.slew_energy;  // the fourth drive's
  const double input = energy.input(), heat = energy.dissipated();
  // the heat's share of the supply only where the supply gave something (no valve open: none)
  const std::string share = input > 0.0 ? fmt::format(" ({:.0f} %)", 100.0 * heat / input) : "";
  if (std::isfinite(input) && std::isfinite(heat) && std::isfinite(energy.work))
    fmt::print("energy: {:.4g} kJ from the supply, {:.4g} kJ{} turned into heat, {:.4g} kJ of work on the crane\n",
               input * 1e-3, heat * 1e-3, share, energy.work * 1e-3);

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
  if (options.strict && !physical) {
    print_stderr("jibsim: --strict: the run is not physical (summary.json \"physical\": false)\n");
    return kExitNotPhysical;
  }
  return kExitOk;
}

}  // namespace jibsim::cli
