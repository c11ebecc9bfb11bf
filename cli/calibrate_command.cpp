// calibrate_command.cpp - `jibsim calibrate`: find the valve flows qmax of one to
// three cylinders that give target mean rates (the others keep their flows), and
// print them with the lines to paste into a scenario file when it converged; with
// -o DIR also the calibrated scenario and the calibration as JSON.
//
// Each target belongs to one valve (jibsim::rate_cylinder): alpha_dot or u1_dot
// to cylinder 1, beta_dot or u2_dot to cylinder 2, u3_dot to cylinder 3, phi_dot to
// the slewing crane's slew drive. The targets are put in valve order before
// jibsim::calibrate sees them.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "calibrate_command.hpp"

#include "commands.hpp"
#include "console.hpp"
#include "jibsim/studies/calibrate.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/calibrate_output.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "output_directory.hpp"
#include "progress.hpp"

namespace jibsim::cli {

namespace {

constexpr double kLitresPerMinute = 1000.0 * 60.0;  // 1 m^3/s in L/min

// CLI11 check for "NAME=VALUE" with a numeric value (a syntax error is exit 2)
std::string check_target(const std::string& text) {
  const auto eq = text.find('=');
  double v;
  if (eq == std::string::npos || eq == 0 || !parse_number(text.substr(eq + 1), v))
    return "expected NAME=VALUE with a number, e.g. alpha_dot=0.077";
  return {};
}

// CLI11 check for "START:END" in seconds
std::string check_window(const std::string& text) {
  const auto colon = text.find(':');
  double a, b;
  if (colon == std::string::npos || !parse_number(text.substr(0, colon), a) ||
      !parse_number(text.substr(colon + 1), b))
    return "expected START:END in seconds, e.g. 0.2:0.4";
  return {};
}

// "--target NAME=VALUE" (one to three) into targets in cylinder order; what they
// mean (known rates, one per cylinder) is checked by jibsim::calibrate
std::vector<RateTarget> parse_targets(const std::vector<std::string>& texts) {
  std::vector<RateTarget> targets;
  for (const std::string& text : texts) {
    // the syntax was checked by CLI11
    const auto eq = text.find('=');
    const std::string name = text.substr(0, eq);
    const std::string value_text = text.substr(eq + 1);
    double value = 0.0;
    if (!parse_number(value_text, value)) throw InputError("--target", name, value_text, "expected a number");
    targets.push_back({name, value});
  }
  order_by_cylinder(targets);
  return targets;
}

// "A:B" into the window; the form was checked by CLI11
void parse_window(const std::string& text, CalibrationRequest& req) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || !parse_number(text.substr(0, colon), req.window_start) ||
      !parse_number(text.substr(colon + 1), req.window_end))
    throw InputError("--window", "window", text, "expected START:END in seconds, e.g. 0.2:0.4");
  if (!(req.window_start < req.window_end))
    throw InputError("--window", "window", text, "the start must come before the end");
}

}  // namespace

void add_calibrate_command(CLI::App& app, CalibrateCommand& command) {
  CalibrateOptions& cal = command.options;
  CLI::App* a = command.app = app.add_subcommand(
      "calibrate",
      "Find the valve flows qmax so that the mean rates over the window equal the\n"
      "targets (default: the paper's steady speeds); cylinders without a target keep\n"
      "their flows.");
  add_scenario_options(*a, cal.scenario_path, cal.overrides, "Scenario file (TOML, format_version = 1)",
                       "Override a key, e.g. --set crane.m4=400");
  a->add_option("--target", cal.targets,
                "A mean rate to match, at most one per cylinder (alpha_dot or u1_dot,\n"
                "beta_dot or u2_dot, u3_dot; phi_dot, the slew's, on the slewing crane);\n"
                "they replace the defaults\n"
                "alpha_dot=0.077 beta_dot=0.2 u3_dot=0.058 [rad/s, rad/s, m/s]")
      ->option_text("NAME=VALUE")
      ->allow_extra_args(false)
      ->check(CLI::Validator(check_target, "NAME=VALUE", "target"));
  a->add_option("--window", cal.window, "Averaging window [s]")
      ->option_text("A:B [0.2:0.4]")
      ->check(CLI::Validator(check_window, "A:B", "window"));
  a->add_option("-o,--output", cal.output_dir,
                "Also write DIR/calibrated.toml (the scenario with the calibrated flows)\n"
                "and DIR/calibration.json when it converges; without it, print only")
      ->option_text("DIR");
}

int calibrate_command(const CalibrateOptions& options) {
  // the scenario, the targets and the window
  const Scenario scenario = load_scenario(options.scenario_path, options.overrides);
  CalibrationRequest req;
  if (!options.targets.empty()) req.targets = parse_targets(options.targets);
  parse_window(options.window, req);
  std::optional<OutputDirectory> out;  // checked and locked before the search
  if (!options.output_dir.empty()) out.emplace(options.output_dir);

  // the search, with a progress line on a terminal (the number of runs is not known
  // ahead: Newton's iterations and their step halvings)
  ProgressLine bar("calibrate");
  if (bar.shown()) req.progress = [&bar](int simulations, int iterations, double largest_error) {
    bar.update(simulations, 0, "runs", [&] {
      return fmt::format("iteration {}, largest relative error {}", iterations + 1,
                         std::isfinite(largest_error) ? fmt::format("{:.2e}", largest_error) : std::string("-"));
    });
  };
  const CalibrationResult result = calibrate(scenario, req);
  bar.finish();

  // the achieved rates beside the targets
  fmt::print("jibsim calibrate: {}: mean rates over {}-{} s, {} after {} iterations ({} runs)\n",
             scenario.name, short_number(req.window_start), short_number(req.window_end),
             result.converged ? "converged" : "NOT converged", result.iterations,
             result.simulations);
  fmt::print("\n  {:<10}  {:<6}  {:>14}  {:>14}  {:>10}\n", "rate", "unit", "target", "achieved",
             "rel. error");
  std::array<bool, kValves> calibrated{};
  for (std::size_t k = 0; k < req.targets.size(); ++k) {
    const RateTarget& t = req.targets[k];
    calibrated[rate_cylinder(t.rate)] = true;
    const double achieved = k < result.achieved.size() ? result.achieved[k] : NAN;
    const double rel = (achieved - t.value) / t.value;
    fmt::print("  {:<10}  {:<6}  {:>14.8g}  {:>14.8g}  {:>10.2e}\n", t.rate, rate_unit(t.rate),
               t.value, achieved, rel);
  }

  // the valve flows in SI and in L/min; a cylinder without a target keeps its flow
  fmt::print("\n  {:<10}  {:>24}  {:>10}\n", "valve", "qmax [m^3/s]", "[L/min]");
  for (std::size_t k = 0; k < 3; ++k)
    fmt::print("  cylinder{}   {:>24.17g}  {:>10.4f}{}\n", k + 1, result.qmax[k],
               result.qmax[k] * kLitresPerMinute, calibrated[k] ? "" : "  (kept: no target)");
  if (scenario.slewing.enabled)
    fmt::print("  slew        {:>24.17g}  {:>10.4f}{}\n", result.qmax[kSlewValve],
               result.qmax[kSlewValve] * kLitresPerMinute, calibrated[kSlewValve] ? "" : "  (kept: no target)");

  // not converged: the flows are no answer, and nothing is offered to paste or written
  if (!result.converged) {
    print_stderr("jibsim: calibration did not converge: {}; the flows above are the last iterate, "
                 "not a calibration{}\n", result.message, out ? "; nothing written" : "");
    return kExitEndedEarly;
  }

  // the calibrated scenario and the calibration, as one set
  if (out) {
    Scenario calibrated_scenario = scenario;
    for (std::size_t k = 0; k < 3; ++k) calibrated_scenario.crane.cylinders[k].qmax = result.qmax[k];
    if (scenario.slewing.enabled) calibrated_scenario.slewing.drive.qmax = result.qmax[kSlewValve];
    const std::filesystem::path dir(options.output_dir);
    io::write_files_atomically({
        {(dir / "calibrated.toml").string(), io::to_toml(calibrated_scenario)},
        {(dir / "calibration.json").string(), io::calibration_json(scenario, req, result).dump(2) + "\n"},
    });
    fmt::print("\nwrote {0}/calibrated.toml (the scenario with these flows) and {0}/calibration.json\n",
               options.output_dir);
  }

  // the lines for the scenario file: the calibrated cylinders only
  fmt::print("\nlines to paste into the scenario:\n");
  for (std::size_t k = 0; k < 3; ++k)
    if (calibrated[k]) fmt::print("[cylinder{}]\nqmax = {:.17g}\n", k + 1, result.qmax[k]);
  if (calibrated[kSlewValve]) fmt::print("[slewing]\nqmax = {:.17g}\n", result.qmax[kSlewValve]);
  return kExitOk;
}

}  // namespace jibsim::cli
