// sweep_command.cpp - `jibsim sweep`: run many cases of one scenario on a thread
// pool into DIR (sweep.json, journal.csv, results.csv), resumable and shardable;
// `jibsim sweep-merge`: join shard directories. The work is in the library
// (jibsim/studies/sweep.hpp); this file parses, shows progress and prints.
//
// Exit codes: 0 every case of the shard has a row and at least one completed (failed
// cases are rows, not errors), 2 usage (a malformed --grid, --random or --shard), 3 bad
// input (unknown key, bad base scenario, a directory of another sweep, shards that do
// not fit; every case of the shard refused as input_error), 4 every case of the shard
// failed, not all of them refused (results.csv is written and says why), 130 / 143
// interrupted by SIGINT / SIGTERM (rerun the same command to resume).
#include "sweep_command.hpp"
#include "stop_signals.hpp"

#include <csignal>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "commands.hpp"
#include "output_directory.hpp"
#include "option_names.hpp"
#include "progress.hpp"
#include "console.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/sweep_shard.hpp"
#include "jibsim/studies/sweep.hpp"

namespace jibsim::cli {

namespace {

// CLI11 checks: a malformed spec is a usage error (exit 2) with the library's message
template <class Parse>
CLI::Validator spec_check(Parse parse, const char* name) {
  return CLI::Validator(
      [parse](const std::string& text) -> std::string {
        try {
          parse(text);
        } catch (const InputError& e) {
          return e.problem();
        }
        return {};
      },
      "", name);
}

}  // namespace

int sweep_command(const SweepOptions& o) {
  StopSignals signals;

  // the definition: the base scenario as text, its overrides and the varied keys
  sweep::Definition d;
  if (o.scenario_path.empty()) {
    d.base_source = "<embedded paper2020>";
    d.base_toml = std::string(io::embedded_paper_toml());
  } else {
    io::load_scenario_file(o.scenario_path);  // its checks and messages for the file itself
    std::ifstream in(o.scenario_path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    d.base_source = o.scenario_path;
    d.base_toml = text.str();
  }
  d.base_overrides = o.overrides;
  for (const std::string& g : o.grid) d.grid.push_back(sweep::parse_grid_axis(g));
  for (const std::string& r : o.random) d.random.push_back(sweep::parse_random_axis(r));
  d.samples = o.samples;
  d.seed = o.seed;
  d.measures = o.measures;
  io::parse_sweep_base(d);
  sweep::check(d);

  // the runner, with a progress bar when stderr is a terminal
  io::SweepOptions run;
  sweep::parse_shard(o.shard, run.shard_index, run.shard_count);
  run.threads = o.threads;
  run.stop_flag = StopSignals::flag();
  run.describe = [](const InputError& e) { return cli_message(e); };  // "--grid crane.m4=-100: ..."
  ProgressLine bar("sweep");
  if (bar.shown()) run.progress = [&bar](long done, long total, long failed) {
    bar.update(done, total, "cases", [&] { return fmt::format("{} failed", failed); });
  };
  const OutputDirectory out(o.output_dir);  // locked until the command ends
  const io::SweepSummary s = io::run_sweep(d, o.output_dir, run);
  bar.finish();

  if (!s.complete) {
    const int sig = StopSignals::exit_code() - 128;
    print_stderr(
               "jibsim: sweep interrupted: {} of {} cases of shard {} done; rerun the same "
               "command to resume\n",
               s.resumed + s.ran, s.shard_cases, o.shard);
    return 128 + sig;
  }
  fmt::print("jibsim: sweep {}: shard {}, {} cases ({} resumed, {} run), {} not completed; "
             "wrote {}/results.csv in {:.3f} s\n",
             sweep::definition_hash(d), o.shard, s.shard_cases, s.resumed, s.ran, s.failed,
             o.output_dir, s.wall_time_s);
  // a sweep of which no case completed is no result
  if (s.shard_cases > 0 && s.failed == s.shard_cases) {
    const bool refused = s.refused == s.shard_cases;
    print_stderr("jibsim: {}: every case of shard {} {} ({} of {}); the status and message columns of "
                 "{}/results.csv say why\n",
                 refused ? "error" : "sweep failed", o.shard, refused ? "was refused as input_error" : "failed",
                 s.failed, s.shard_cases, o.output_dir);
    return refused ? kExitBadInput : kExitEndedEarly;
  }
  return kExitOk;
}

int sweep_merge_command(const SweepMergeOptions& o) {
  const OutputDirectory out(o.output_dir);  // locked until the command ends
  const long rows = io::merge_sweeps(o.dirs, o.output_dir);
  fmt::print("jibsim: merged {} directories, {} cases; wrote {}/results.csv\n", o.dirs.size(),
             rows, o.output_dir);
  return kExitOk;
}

void add_sweep_commands(CLI::App& app, SweepCommands& c) {
  SweepOptions& o = c.sweep;
  c.sweep_app = app.add_subcommand(
      "sweep",
      "Run many cases of a scenario: the product of the --grid axes, each with the\n"
      "--samples draws of the --random axes. One row per case in DIR/results.csv;\n"
      "rerunning the same command after an interruption resumes it.\n"
      "Without SCENARIO, the paper's case embedded in the binary is the base.");
  CLI::App* s = c.sweep_app;
  add_scenario_options(*s, o.scenario_path, o.overrides, "Base scenario file (TOML, format_version = 1)",
                       "Override a key of the base, e.g. --set solver.t_end=5");
  add_output_option(*s, o.output_dir, "Sweep directory");
  s->add_option("--grid", o.grid,
                "A grid axis: COUNT values from START to STOP inclusive; repeatable, the\n"
                "cases are the product of the axes (the first varies slowest)")
      ->option_text("KEY=START:STOP:COUNT")
      ->allow_extra_args(false)
      ->check(spec_check(sweep::parse_grid_axis, "grid"));
  s->add_option("--random", o.random,
                "A random axis, KEY=uniform(A,B) or KEY=normal(MU,SIGMA); repeatable")
      ->option_text("KEY=DIST(A,B)")
      ->allow_extra_args(false)
      ->check(spec_check(sweep::parse_random_axis, "random"));
  s->add_option("--samples", o.samples, "Random draws per grid point")->option_text("N [0]");
  s->add_option("--seed", o.seed, "Seed of the random draws (same seed, same cases)")
      ->option_text("S [0]")
      ->check(whole_number_in(0, UINT64_MAX));
  add_threads_option(*s, o.threads, "each running one case at a time");
  s->add_option("--shard", o.shard,
                "Run only the cases k with k mod N == I; 0-based, 0 <= I < N\n"
                "(Slurm: --array=0-(N-1) with $SLURM_ARRAY_TASK_ID/N, N fixed by the sweep,\n"
                "not the size of the submitted array: examples/slurm_sweep.sh)")
      ->option_text("I/N [0/1]")
      ->check(spec_check([](const std::string& t) { long i, n; sweep::parse_shard(t, i, n); }, "shard"));

  s->add_option("--measures", o.measures,
                "The measure columns of the rows, in this order, by their names in\n"
                "docs/MEASURES.md (comma-separated or repeated); default: every measure")
      ->option_text("NAME[,NAME...]")
      ->delimiter(',')
      ->allow_extra_args(false);

  c.merge_app = app.add_subcommand(
      "sweep-merge",
      "Join the shard directories of one sweep into OUT/results.csv (case order);\n"
      "they must come from the same sweep definition and cover every case once.");
  c.merge_app->add_option("dirs", c.merge.dirs, "Shard directories")->option_text("DIR...")->required();
  c.merge_app->add_option("-o,--output", c.merge.output_dir, "Merged directory")
      ->option_text("OUT")
      ->required();
}

}  // namespace jibsim::cli
