// calibrate_command.cpp - `jibsim calibrate`: find the valve flows qmax of the
// three cylinders that give target mean rates, and print them with the lines to
// paste into a scenario file.
//
// Each target belongs to one cylinder: alpha_dot or u1_dot to cylinder 1,
// beta_dot or u2_dot to cylinder 2, u3_dot to cylinder 3. The targets are put in
// cylinder order before jibsim::calibrate sees them.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "console.hpp"
#include "jibsim/calibrate.hpp"
#include "jibsim/error.hpp"

namespace jibsim::cli {

namespace {

constexpr double kLitresPerMinute = 1000.0 * 60.0;  // 1 m^3/s in L/min

struct RateName {
  const char* name;
  int cylinder;  // 0, 1, 2
  const char* unit;
};
constexpr std::array<RateName, 5> kRates{{
    {"alpha_dot", 0, "rad/s"},
    {"u1_dot", 0, "m/s"},
    {"beta_dot", 1, "rad/s"},
    {"u2_dot", 1, "m/s"},
    {"u3_dot", 2, "m/s"},
}};

const RateName* find_rate(const std::string& name) {
  for (const RateName& r : kRates)
    if (name == r.name) return &r;
  return nullptr;
}

// "--target NAME=VALUE" x 3 into one target per cylinder, in cylinder order
std::array<RateTarget, 3> parse_targets(const std::vector<std::string>& texts) {
  if (texts.size() != 3) {
    std::string given;
    for (const std::string& t : texts) given += (given.empty() ? "" : " ") + t;
    throw InputError("--target", "target", given,
                     fmt::format("expected exactly three targets, one per cylinder (got {})",
                                 texts.size()));
  }
  std::array<std::optional<RateTarget>, 3> by_cylinder;
  for (const std::string& text : texts) {
    // the syntax was checked by CLI11; here the meaning
    const auto eq = text.find('=');
    const std::string name = text.substr(0, eq);
    const std::string value_text = text.substr(eq + 1);
    double value = 0.0;
    if (!parse_number(value_text, value))
      throw InputError("--target", name, value_text, "expected a number");
    const RateName* rate = find_rate(name);
    if (!rate)
      throw InputError("--target", name, value_text,
                       "unknown rate (known: alpha_dot, beta_dot, u3_dot, u1_dot, u2_dot)");
    if (by_cylinder[rate->cylinder])
      throw InputError("--target", name, value_text,
                       fmt::format("a second target for cylinder {}; give one per cylinder",
                                   rate->cylinder + 1));
    by_cylinder[rate->cylinder] = RateTarget{name, value};
  }
  return {*by_cylinder[0], *by_cylinder[1], *by_cylinder[2]};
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

const char* unit_of(const std::string& rate) {
  const RateName* r = find_rate(rate);
  return r ? r->unit : "";
}

}  // namespace

int calibrate_command(const CalibrateOptions& options) {
  // the scenario, the targets and the window
  const Scenario scenario = load_scenario(options.scenario_path, options.overrides);
  CalibrationRequest req;
  if (!options.targets.empty()) req.targets = parse_targets(options.targets);
  parse_window(options.window, req);

  const CalibrationResult result = calibrate(scenario, req);

  // the achieved rates beside the targets
  fmt::print("jibsim calibrate: {}: mean rates over {}-{} s, {} after {} iterations ({} runs)\n",
             scenario.name, short_number(req.window_start), short_number(req.window_end),
             result.converged ? "converged" : "NOT converged", result.iterations,
             result.simulations);
  fmt::print("\n  {:<10}  {:<6}  {:>14}  {:>14}  {:>10}\n", "rate", "unit", "target", "achieved",
             "rel. error");
  for (std::size_t k = 0; k < 3; ++k) {
    const RateTarget& t = req.targets[k];
    const double achieved = result.achieved[k];
    const double rel = t.value != 0.0 ? (achieved - t.value) / t.value : achieved;
    fmt::print("  {:<10}  {:<6}  {:>14.8g}  {:>14.8g}  {:>10.2e}\n", t.rate, unit_of(t.rate),
               t.value, achieved, rel);
  }

  // the valve flows in SI and in L/min
  fmt::print("\n  {:<10}  {:>24}  {:>10}\n", "valve", "qmax [m^3/s]", "[L/min]");
  for (std::size_t k = 0; k < 3; ++k)
    fmt::print("  cylinder{}   {:>24.17g}  {:>10.4f}\n", k + 1, result.qmax[k],
               result.qmax[k] * kLitresPerMinute);

  // the lines for the scenario file
  fmt::print("\nlines to paste into the scenario:\n");
  for (std::size_t k = 0; k < 3; ++k)
    fmt::print("[cylinder{}]\nqmax = {:.17g}\n", k + 1, result.qmax[k]);

  if (!result.converged) {
    print_stderr("jibsim: calibration did not converge: {}\n", result.message);
    return kExitEndedEarly;
  }
  return kExitOk;
}

}  // namespace jibsim::cli
