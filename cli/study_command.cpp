// study_command.cpp - `jibsim study combinations`: load the scenario, run the
// combination study (jibsim/studies/study.hpp), write DIR/study.csv, DIR/study.md,
// DIR/study.json and DIR/figures/study_comparison.{svg,png} as one atomic set,
// and print the table's main columns.
//
// Exit codes: 0 the study ran (a strategy whose run ended early is a row, not an
// error), 2 usage, 3 bad input (scenario, option, unreachable target, output
// directory, gnuplot missing).
#include "study_command.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output_directory.hpp"
#include "progress.hpp"
#include "stop_signals.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/report/study_output.hpp"
#include "jibsim/studies/study.hpp"

namespace jibsim::cli {

namespace {

namespace fs = std::filesystem;

// "a,b,c" and repeated options into one list of names
std::vector<std::string> split_names(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const std::string& g : given) {
    std::stringstream in(g);
    for (std::string name; std::getline(in, name, ',');)
      if (!name.empty()) out.push_back(name);
  }
  return out;
}

}  // namespace

int study_command(const StudyOptions& o) {
  StopSignals signals;  // SIGINT / SIGTERM: jibsim::Interrupted, nothing written
  const Scenario base = load_scenario(o.scenario_path, o.overrides);
  const OutputDirectory out(o.output_dir);  // locked from before the study until the command ends

  // the study's options; a target coordinate not given comes from the all-at-once motion
  study::Options so;
  so.target_time = o.target_time;
  if (std::isfinite(o.target_alpha)) so.target_alpha = o.target_alpha;
  if (std::isfinite(o.target_beta)) so.target_beta = o.target_beta;
  if (std::isfinite(o.target_u3)) so.target_u3 = o.target_u3;
  so.close_ramp = o.close_ramp;
  so.open_ramp = o.open_ramp;
  so.settle = o.settle;
  so.stagger_delays = o.stagger;
  so.strategies = split_names(o.strategies);
  so.stop_flag = StopSignals::flag();
  so.threads = o.threads;
  ProgressLine bar("study");
  if (bar.shown())
    so.progress = [&bar](std::size_t done, std::size_t total) {
      bar.update(static_cast<long>(done), static_cast<long>(total), "strategies", [] { return std::string(); });
    };
  const study::StudyResult r = study::run_study(base, so);
  bar.finish();

  // the files, all or none
  const OutputDirectory figures((fs::path(o.output_dir) / "figures").string(), OutputDirectory::Create::yes,
                                OutputDirectory::Lock::no);
  const report::StudyFigure fig = report::study_figure(r, "", o.output_dir);
  const fs::path d(o.output_dir);
  io::write_files_atomically({
      {(d / "study.csv").string(), report::study_csv(r)},
      {(d / "study.md").string(), report::study_markdown(r)},
      {(d / "study.json").string(), report::study_json(r).dump(2) + "\n"},
      {(d / "study.html").string(), report::study_html(r, fig.svg)},
      {(d / "figures" / "study_comparison.svg").string(), fig.svg},
      {(d / "figures" / "study_comparison.pdf").string(), fig.pdf},
      {(d / "figures" / "study_comparison.png").string(), fig.png},
  });

  // the main columns for people
  fmt::print("target pose ({}): alpha* = {:.4f} rad, beta* = {:.4f} rad, u3* = {:.4f} m\n\n", r.target_source,
             r.target.alpha, r.target.beta, r.target.u3);
  fmt::print("{:<16} {:>9} {:>8} {:>13} {:>13} {:>8} {:>10}  {}\n", "strategy", "cycle [s]", "reached",
             "res. sway[deg]", "max sway[deg]", "max k_i", "R_O [kN]", "status");
  constexpr double kDeg = 180.0 / M_PI;
  for (const study::StrategyResult& w : r.rows) {
    const Measures& m = w.measures;
    fmt::print("{:<16} {:>9} {:>8} {:>13} {:>13} {:>8} {:>10}  {}{}\n", w.strategy.name,
               short_number(m.value("cycle_time")),
               w.strategy.kind == study::StrategyKind::single ? (r.movements > 3 ? "alone" : "one link")
                                                              : (w.target_reached ? "yes" : "NO"),
               short_number(m.value("residual_sway_amplitude") * kDeg), short_number(m.value("largest_sway") * kDeg),
               short_number(m.value("largest_dynamic_coefficient")), short_number(m.value("peak_reaction_O") * 1e-3),
               to_string(w.status.reason), w.note.empty() ? "" : " (" + w.note + ")");
  }
  fmt::print("\nwrote {0}/study.csv, {0}/study.md, {0}/study.json, {0}/study.html (the table and the figure "
             "in one page) and {0}/figures/study_comparison.svg, .pdf and .png\n",
             o.output_dir);
  return kExitOk;
}

void add_study_command(CLI::App& app, StudyCommand& c) {
  StudyOptions& o = c.options;
  c.study_app = app.add_subcommand("study", "Studies that run many simulations of one scenario.");
  c.study_app->require_subcommand(1);
  CLI::App* s = c.combinations_app = c.study_app->add_subcommand(
      "combinations",
      "From the start pose of the scenario to one target pose by the standard strategies:\n"
      "each link alone, one after another (all 6 orders), pairs at once, all at once, and\n"
      "staggered starts; with a [slewing] table the slew's schedule is a fourth movement.\n"
      "Writes DIR/study.csv, study.md, study.json, figures/study_comparison.*\n"
      "Without SCENARIO, the paper's case embedded in the binary is the base.");
  const auto finite = CLI::Validator(
      [](const std::string& text) -> std::string {
        double v;
        return parse_number(text, v) ? std::string() : std::string("expected a finite number");
      },
      "NUMBER", "finite");
  add_scenario_options(*s, o.scenario_path, o.overrides, "Scenario file (TOML, format_version = 1)",
                       "Override a key of the scenario, e.g. --set crane.m4=400");
  add_output_option(*s, o.output_dir);
  s->add_option("--target-alpha", o.target_alpha, "Target alpha* [rad]")->option_text("A")->check(finite);
  s->add_option("--target-beta", o.target_beta, "Target beta* [rad]")->option_text("B")->check(finite);
  s->add_option("--target-u3", o.target_u3, "Target u3* [m]")->option_text("U")->check(finite);
  s->add_option("--target-time", o.target_time,
                "Targets not given are the pose of the all-at-once motion at this time [s]")
      ->option_text("T [5]")
      ->check(finite);
  s->add_option("--ramp", o.close_ramp, "Closing ramp of a valve at its target [s]")->option_text("R [0.1]")->check(finite);
  s->add_option("--open-ramp", o.open_ramp, "Opening ramp of a valve [s]")->option_text("R [0.1]")->check(finite);
  s->add_option("--settle", o.settle, "Run time after the last valve has closed [s]")
      ->option_text(fmt::format("S [{}]", kSettleTime))
      ->check(finite);
  s->add_option("--stagger", o.stagger, "Delays of the staggered strategies, repeatable [s]")
      ->option_text("D [0.25 0.5]")
      ->allow_extra_args(false)
      ->check(finite);
  s->add_option("--strategies", o.strategies,
                "Only these strategies or kinds (comma-separated): single, sequential, pair,\n"
                "simultaneous, staggered, or names such as all-at-once, seq-1-2-3")
      ->option_text("NAME,...")
      ->allow_extra_args(false);
  add_threads_option(*s, o.threads, "each running one strategy at a time");
}

}  // namespace jibsim::cli
