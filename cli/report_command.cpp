// report_command.cpp - `jibsim report DIR`: the figures and report.html of an
// existing output directory, and the `--report` flag of `jibsim run`.
//
// A missing or corrupt directory, or a gnuplot that cannot run, is an InputError:
// one line on stderr and exit code 3 (jibsim.cpp).
#include "report_command.hpp"

#include <fmt/format.h>

#include "console.hpp"
#include "output_directory.hpp"
#include "stop_signals.hpp"
#include "jibsim/report/report.hpp"

namespace jibsim::cli {

void add_report_command(CLI::App& app, ReportCommand& report, RunOptions& run) {
  report.app = app.add_subcommand(
      "report",
      "Write DIR/figures/ (the paper's Fig. 3-7, the cargo's path and outreach, the\n"
      "energy, and for the compressible model the chamber pressures and valve flows,\n"
      "as SVG and PNG, by gnuplot) and DIR/report.html (one self-contained page with\n"
      "the crane animated, the loads and the energy account) from DIR/trajectory.csv\n"
      "and DIR/summary.json of `jibsim run`.");
  report.app->add_option("dir", report.dir, "Output directory of `jibsim run -o DIR`")
      ->option_text("DIR")
      ->required();
  report.app->add_option("--max-frames", report.max_frames, "Most animation frames in the page")
      ->option_text("N [2000]")
      ->check(CLI::Range(std::size_t{2}, std::size_t{100000}));
  report.app->add_option("--max-points", report.max_points, "Most samples per figure after thinning")
      ->option_text("N [3000]")
      ->check(CLI::Range(std::size_t{10}, std::size_t{1000000}));

  // `run --report`: the same report once the run's files are written
  if (CLI::App* run_app = app.get_subcommand("run"))
    run_app->add_flag("--report", run.report,
                      "Also write DIR/figures/ and DIR/report.html (as `jibsim report DIR`)");
}

void write_run_report(const std::string& dir, std::size_t max_frames, std::size_t max_points) {
  report::ReportOptions options;
  options.max_frames = max_frames;
  options.figures.max_points = max_points;
  const report::ReportResult r = report::write_report(dir, options);
  fmt::print("wrote {} ({} frames of {} samples) and {} figure files in {}/figures\n", r.html_path,
             r.frames, r.samples, r.figure_paths.size(), dir);
  // the drawing must reproduce the simulated cylinder lengths
  constexpr double kDrawingTolerance = 1e-6;  // [m]; the CSV carries 10 significant digits
  if (r.max_u1_error > kDrawingTolerance || r.max_u2_error > kDrawingTolerance)
    print_stderr(
               "jibsim: warning: the drawn cylinders differ from the CSV's lengths by up to "
               "{:.3g} m (U1) and {:.3g} m (U2): was the CSV edited?\n",
               r.max_u1_error, r.max_u2_error);
}

int ReportCommand::run() const {
  StopSignals signals;  // SIGINT / SIGTERM end gnuplot: jibsim::Interrupted
  const OutputDirectory out(dir, OutputDirectory::Create::no);  // locked while the report is written
  write_run_report(dir, max_frames, max_points);
  return kExitOk;
}

}  // namespace jibsim::cli
