// optimize_command.cpp - `jibsim optimize`: valve timings by NLopt for a move to a
// target pose (jibsim/studies/optimize.hpp does the work). Reads the problem file of
// --problem (jibsim/io/problem_toml.hpp) and lays the options given on the command
// line over it, shows progress on a terminal, writes DIR/best.toml, problem.toml,
// convergence.csv, comparison.csv, comparison.md and result.json as one atomic set,
// and with --report also DIR/sway.svg and DIR/sway.png (nu(t) of the baseline and
// the optimum, gnuplot).
//
// Exit codes: 0 converged or budget spent (the best point is written either way),
// 2 usage, 3 bad input (bounds, objective, infeasible pressure limit, ...),
// 4 no feasible candidate found, 128 + signal when interrupted (best so far written).
#include "optimize_command.hpp"
#include "option_names.hpp"
#include "stop_signals.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "commands.hpp"
#include "output_directory.hpp"
#include "progress.hpp"
#include "console.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/report/external_program.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/io/problem_toml.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/io/optimize_output.hpp"
#include "jibsim/studies/optimize.hpp"

namespace jibsim::cli {

namespace {

namespace fs = std::filesystem;

// "A:B:C" or one number for all three
std::array<double, 3> parse_triple(const std::string& text, const char* option, bool allow_single) {
  std::array<double, 3> v{};
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string p; std::getline(in, p, ':');) parts.push_back(p);
  if (allow_single && parts.size() == 1 && parse_number(parts[0], v[0])) return {v[0], v[0], v[0]};
  if (parts.size() != 3 || !parse_number(parts[0], v[0]) || !parse_number(parts[1], v[1]) ||
      !parse_number(parts[2], v[2]))
    throw InputError(option, option + 2, text,
                     allow_single ? "expected one number or three, A:B:C" : "expected three numbers ALPHA:BETA:U3");
  return v;
}

// "A:G:U", three whole numbers: the grid of the design measures' load chart
ChartGrid parse_chart_grid(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string p; std::getline(in, p, ':');) parts.push_back(p);
  std::array<long, 3> n{};
  bool ok = parts.size() == 3;
  for (std::size_t k = 0; ok && k < 3; ++k) ok = parse_long(parts[k], n[k]) && n[k] >= 2 && n[k] <= 100000;
  if (!ok)
    throw InputError("optimize", "chart_grid", text,
                     "expected three whole numbers from 2 to 100000, ALPHA:GAMMA:U3 points, e.g. 41:41:5");
  return {int(n[0]), int(n[1]), int(n[2])};
}

// text inside a single-quoted gnuplot string
std::string gp_quote(const std::string& text) {
  std::string out;
  for (char c : text)
    if (c == '\'') out += "''";
    else if (static_cast<unsigned char>(c) >= 0x20) out += c;
  return out;
}

// nu(t) of the baseline and the optimum as SVG and PNG, drawn by gnuplot in a
// private temporary directory under `dir`
std::pair<std::string, std::string> sway_figure(const optimize::Result& r, const std::string& dir) {
  SimulationOptions so;
  const SimulationResult base = simulate(r.baseline_scenario, so);
  const SimulationResult best = simulate(r.best_scenario, so);
  const report::TemporaryDirectory temp(dir, ".optimize-figure");
  const fs::path& tmp = temp.path();

  // the script with the data inline, every 10th sample
  const double deg = 180.0 / M_PI;
  std::string script = fmt::format(
      "set terminal svg size 800,500 dynamic font 'DejaVu Sans,12'\n"
      "set output '{}'\n"
      "set title 'Cargo sway: simultaneous opening vs optimised valve timing'\n"
      "set xlabel 't [s]'\nset ylabel 'nu [deg]'\nset grid\nset key top right\n"
      "$base << EOD\n",
      gp_quote((tmp / "sway.svg").string()));
  for (std::size_t k = 0; k < base.samples.size(); k += 10)
    script += fmt::format("{} {}\n", base.samples[k].t, deg * base.samples[k].nu);
  script += "EOD\n$best << EOD\n";
  for (std::size_t k = 0; k < best.samples.size(); k += 10)
    script += fmt::format("{} {}\n", best.samples[k].t, deg * best.samples[k].nu);
  script += "EOD\n";
  const std::string plot = fmt::format(
      "set arrow 1 from {0},graph 0 to {0},graph 1 nohead dt 2 lc rgb '#1f77b4'\n"
      "set arrow 2 from {1},graph 0 to {1},graph 1 nohead dt 2 lc rgb '#d62728'\n"
      "plot $base with lines lw 1.5 lc rgb '#1f77b4' title 'simultaneous opening (all closed at {0:.2f} s)', "
      "$best with lines lw 1.5 lc rgb '#d62728' title 'optimum (all closed at {1:.2f} s)'\n",
      r.baseline.measures.value("cycle_time"), r.best.measures.value("cycle_time"));
  script += plot;
  script += fmt::format("set terminal pngcairo size 1000,625 font 'DejaVu Sans,11'\nset output '{}'\n",
                        gp_quote((tmp / "sway.png").string()));
  script += "replot\nunset output\n";

  // gnuplot without a shell, in the temporary directory
  report::run_gnuplot(report::gnuplot_program(), tmp, "sway.gp", script);
  return {report::read_file_bytes(tmp / "sway.svg"), report::read_file_bytes(tmp / "sway.png")};
}

// the options given on the command line over the problem file's (docs/STUDIES.md
// §3.7; optimize::layered_options); a key the command line sets is no
// longer the file's
optimize::Options merged_options(const OptimizeOptions& o, io::Problem& file) {
  optimize::OptionOverrides ov;
  ov.vary = o.vary;
  ov.fix = o.fix;
  const auto given = [&](const char* key) { return o.given.count(key) > 0; };
  if (given("objective")) ov.objective = o.objective;
  if (given("method")) ov.method = o.method;
  // either target option sets both: --target the pose, --target-time (or its default) the time
  if (given("target") || given("target_time")) ov.target_time = o.target_time;
  if (given("target")) {
    const std::array<double, 3> t = parse_triple(o.target, "--target", false);
    ov.target = optimize::TargetPose{t[0], t[1], t[2]};
  }
  if (given("max_pressure")) ov.max_pressure = o.max_pressure;
  if (given("pose_tolerance")) ov.pose_tolerance = parse_triple(o.pose_tolerance, "--pose-tolerance", true);
  if (given("settle")) ov.settle = o.settle;
  if (given("t_end")) ov.t_end = o.t_end;
  if (given("starts")) ov.starts = o.starts;
  if (given("seed")) ov.seed = o.seed;
  if (given("max_evals")) ov.max_evals = o.max_evals;
  if (given("max_time")) ov.max_time = o.max_time;
  if (given("xtol")) ov.xtol = o.xtol;
  if (given("chart_grid")) ov.chart_grid = parse_chart_grid(o.chart_grid);
  ov.threads = o.threads;
  std::set<std::string> replaced;
  optimize::Options opt = optimize::layered_options(file.options, ov, &replaced);
  for (const std::string& key : replaced) file.given.erase(key);
  return opt;
}

// the longest run of the search, the baseline probe of 2 T + 2 s (optimize.cpp), keeps
// every output row in memory: a target time whose probe would hold more than
// solver.max_samples rows is refused before anything is allocated
void check_target_time(const Scenario& base, const optimize::Options& opt) {
  if (opt.has_target || !(opt.target_time > 0.0)) return;  // the library words the rest
  const double longest = (double(base.solver.max_samples) - 1.0) * base.solver.output_dt;
  const double bound = std::floor(0.5 * (longest - 2.0) * 1e3) / 1e3;  // [s], to the millisecond below
  if (opt.target_time > bound)
    throw InputError("--target-time", "target_time", fmt::format("{}", opt.target_time),
                     fmt::format("must be at most {} s: the baseline run of 2 T + 2 s would keep more than "
                                 "solver.max_samples = {} rows at solver.output_dt = {} s",
                                 bound, base.solver.max_samples, base.solver.output_dt));
}

}  // namespace

int optimize_command(const OptimizeOptions& o) {
  StopSignals signals;

  // the problem: the file's (its scenario unless SCENARIO is given), the command line over it
  io::Problem file;
  if (!o.problem_path.empty())
    file = io::load_problem_file(o.problem_path, o.scenario_path.empty() ? o.overrides : std::vector<std::string>{});
  const Scenario base = o.problem_path.empty() || !o.scenario_path.empty()
                            ? load_scenario(o.scenario_path, o.overrides)
                            : file.base;
  optimize::Options opt = merged_options(o, file);
  opt.stop_flag = StopSignals::flag();
  try {
    check_target_time(base, opt);
    optimize::check(base, opt);
  } catch (const InputError& e) {
    throw file.attributed(e);
  }
  const OutputDirectory out(o.output_dir);  // locked until the command ends

  ProgressLine bar("optimize");
  if (bar.shown()) opt.progress = [&bar](long done, long total, double best) {
    bar.update(done, total, "evaluations", [&] {
      return "best " + (std::isfinite(best) ? fmt::format("{:.6g}", best) : std::string("(none feasible)"));
    });
  };
  const optimize::Result r = [&] {
    try {
      return optimize::run(base, opt);
    } catch (const InputError& e) {
      throw file.attributed(e);
    }
  }();
  bar.finish();

  // the outputs as one set
  const fs::path dir = o.output_dir;
  std::vector<io::OutputFile> files;
  if (!r.best.x.empty()) files.push_back({(dir / "best.toml").string(), io::to_toml(r.best_scenario)});
  files.push_back({(dir / "problem.toml").string(), io::problem_toml(base, opt, r)});
  files.push_back({(dir / "convergence.csv").string(), io::convergence_csv(r)});
  files.push_back({(dir / "comparison.csv").string(), io::comparison_csv(r)});
  files.push_back({(dir / "comparison.md").string(), io::comparison_markdown(r)});
  files.push_back({(dir / "result.json").string(), io::result_json(r)});
  if (o.report && !r.best.x.empty()) {
    const auto [svg, png] = sway_figure(r, o.output_dir);
    files.push_back({(dir / "sway.svg").string(), svg});
    files.push_back({(dir / "sway.png").string(), png});
  }
  io::write_files_atomically(files);

  // what happened
  fmt::print("jibsim: optimize: {} - {}\n", optimize::to_string(r.status), r.message);
  fmt::print("objective {}: baseline {}, optimum {} ({} evaluations, {:.1f} s)\n", opt.objective.text,
             short_number(r.baseline.objective), short_number(r.best.objective), r.history.size(), r.wall_time_s);
  if (optimize::needs_run(opt))
    fmt::print("residual_sway_amplitude {} rad -> {} rad, cycle_time {} s -> {} s\n",
               short_number(r.baseline.measures.value("residual_sway_amplitude")),
               short_number(r.best.measures.value("residual_sway_amplitude")),
               short_number(r.baseline.measures.value("cycle_time")), short_number(r.best.measures.value("cycle_time")));
  // the design measures and the design variables, baseline -> optimum
  if (optimize::needs_chart(opt))
    for (const MeasureInfo& m : measure_table())
      if (m.needs == MeasureNeeds::chart)
        fmt::print("{} {} {} -> {} {}\n", m.name, short_number(r.baseline.measures.value(m.name)), m.unit,
                   short_number(r.best.measures.value(m.name)), m.unit);
  for (std::size_t k = 0; k < r.variables.size() && k < r.best.x.size(); ++k)
    if (!r.variables[k].timing())
      fmt::print("{} {} -> {}\n", r.variables[k].key, short_number(optimize::design_value(r.baseline_scenario, r.variables[k].key)),
                 short_number(r.best.x[k]));
  fmt::print("wrote {}\n", o.output_dir);

  if (r.status == optimize::Status::interrupted) return StopSignals::exit_code();
  if (r.status == optimize::Status::infeasible) {
    print_stderr("jibsim: optimize: infeasible: {}\n", r.message);
    return kExitEndedEarly;
  }
  return kExitOk;
}

void add_optimize_command(CLI::App& app, OptimizeCommand& c) {
  OptimizeOptions& o = c.options;
  CLI::App* a = app.add_subcommand(
      "optimize",
      "Choose valve timings with NLopt for a move from the scenario's start pose to a\n"
      "target pose (default: where its own motion is at --target-time): each valve opens\n"
      "at its start over its opening ramp to its level and closes on its target over its\n"
      "closing ramp. Writes DIR/best.toml, convergence.csv, comparison.csv/.md, result.json.\n"
      "Without SCENARIO, the paper's case embedded in the binary is the base.");
  c.app = a;
  add_scenario_options(*a, o.scenario_path, o.overrides, "Base scenario file (TOML, format_version = 1)",
                       "Override a key of the base scenario");
  add_output_option(*a, o.output_dir);
  a->add_option("--problem", o.problem_path,
                "The problem in a file: a scenario file with an [optimize] table (the keys\n"
                "of the options below); options given here override it; see docs/STUDIES.md §3.7")
      ->option_text("FILE");
  a->add_option("--vary", o.vary,
                "A decision variable within bounds, optionally with the initial value of\n"
                "start 0: a valve's PARAM: start, open_ramp, close_ramp [s], level (0-1],\n"
                "close_shift [rad or m]; or a number of [crane], [linkage], [cylinderN]\n"
                "within its plausible range (SI); repeatable, e.g. --vary cylinder1.start=0:2\n"
                "--vary linkage.OB=0.4:0.6")
      ->option_text("cylinderN.PARAM|KEY=LO:HI[:X0]")
      ->allow_extra_args(false);
  a->add_option("--fix", o.fix, "A parameter held at a value other than the paper's, e.g. cylinder3.level=0.8")
      ->option_text("cylinderN.PARAM=VALUE")
      ->allow_extra_args(false);
  a->add_option("--objective", o.objective,
                "A measure or a weighted sum W*NAME+W*NAME (docs/MEASURES.md, SI):\n"
                "residual_sway_amplitude, residual_sway_peak, largest_sway [rad], cycle_time [s],\n"
                "largest_peak_pressure, peak_pressure[1-3] [Pa], largest_dynamic_coefficient,\n"
                "dynamic_coefficient[1-3] [-], final_alpha, final_beta [rad], final_u3 [m];\n"
                "design measures of the load chart: working_range_peak_pressure [Pa],\n"
                "full_outreach_capacity [kg], maximised by a negative weight (the objective\n"
                "is minimised), e.g. -1e-3*full_outreach_capacity; the slewing crane's\n"
                "largest_rope_angle, largest_lateral_sway, residual_rope_angle_peak [rad],\n"
                "peak_slewing_torque [N m]; the load-sensing supply's largest_pump_pressure [Pa],\n"
                "pump_saturated_time [s]")
      ->option_text("EXPR [residual_sway_amplitude]");
  a->add_option("--method", o.method,
                "cobyla (default), bobyqa, neldermead, sbplx (local); isres, direct, crs (global)")
      ->option_text("M [cobyla]");
  a->add_option("--target-time", o.target_time, "Target pose: the base motion at this time [s]")->option_text("T [5]");
  a->add_option("--target", o.target, "Target pose given directly [rad, rad, m]")->option_text("ALPHA:BETA:U3");
  a->add_option("--max-pressure", o.max_pressure, "Limit on every working pressure [Pa]")->option_text("P [none]");
  a->add_option("--pose-tolerance", o.pose_tolerance, "Final pose tolerance for alpha, beta [rad] and u3 [m]")
      ->option_text("T or TA:TB:TU [0.02]");
  a->add_option("--settle", o.settle, "Run time after the latest possible close [s]")
      ->option_text(fmt::format("S [{}]", kSettleTime));
  a->add_option("--t-end", o.t_end, "End of every run [s] instead of the automatic one")->option_text("T");
  a->add_option("--starts", o.starts, "Starting points (start 0 at X0 or the box centre)")->option_text("N [4]");
  add_threads_option(*a, o.threads, "each running one start at a time");
  a->add_option("--seed", o.seed, "Seed of the starting points and of NLopt")->option_text("S [0]")
      ->check(whole_number_in(0, INT64_MAX));  // NLopt's seed is below 2^63
  a->add_option("--max-evals", o.max_evals, "Simulations over all starts, split evenly")->option_text("N [400]");
  a->add_option("--max-time", o.max_time, "Wall-time budget [s]")->option_text("T [none]");
  a->add_option("--xtol", o.xtol, "Stop a start when its step is below XTOL times the box width")->option_text("X [1e-4]");
  a->add_option("--chart-grid", o.chart_grid,
                "Points of the load chart of the design measures in alpha, gamma, u3")
      ->option_text("A:G:U [41:41:5]");
  a->add_flag("--report", o.report, "Also draw DIR/sway.svg and DIR/sway.png with gnuplot");

  // which options of the problem were given; the variables come from --vary or the file
  a->callback([a, &o] {
    for (const std::string& key : io::problem_keys())
      if (a->count(option_flag("optimize", key)) > 0) o.given.insert(key);
    if (o.problem_path.empty() && o.vary.empty()) throw CLI::RequiredError("--vary");
  });
}

}  // namespace jibsim::cli
