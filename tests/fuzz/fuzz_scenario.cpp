// fuzz_scenario.cpp - libFuzzer target for the scenario parser and the --set overrides
// and for the optimisation problem files that add an [optimize] table to a
// scenario. Built only with -DJIBSIM_FUZZ=ON (clang, -fsanitize=fuzzer,address,undefined).
//
// The input is one scenario text. Its lines that start with "#set " are also taken as
// --set overrides ("#set initial.nu=0.3"); being TOML comments they leave the document
// as it is, so the seed corpus (tests/fuzz/corpus/, from scenarios/) stays valid TOML and
// the fuzzer mutates file and overrides together. A run may only ever end in a scenario
// or a jibsim::InputError; anything else aborts and is a finding:
//   - any other exception (toml++, nlohmann, std::) escaping the parser,
//   - a crash, a sanitizer report (address, undefined behaviour), or a hang,
//   - an accepted scenario whose resolved TOML (to_toml) does not parse back to the same
//     resolved TOML, or whose summary JSON (to_json) cannot be serialised.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/io/problem_toml.hpp"
#include "jibsim/io/scenario_toml.hpp"

namespace {

constexpr std::string_view kSetPrefix = "#set ";
constexpr std::size_t kMaxOverrides = 16;  // more lines than this stay comments only

// the "#set key=value" lines of the input, without the prefix
std::vector<std::string> overrides_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size() && out.size() < kMaxOverrides) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    if (line.substr(0, kSetPrefix.size()) == kSetPrefix)
      out.emplace_back(line.substr(kSetPrefix.size()));
    start = end + 1;
  }
  return out;
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> overrides = overrides_of(text);

  // a problem file (a scenario with [optimize]): a problem, or an InputError
  if (text.find("[optimize]") != std::string_view::npos) {
    try {
      (void)jibsim::io::parse_problem(text, "<fuzz problem>", overrides);
    } catch (const jibsim::InputError& e) {
      if (std::string_view(e.what()).empty()) finding("InputError without a message", "");
    } catch (const std::exception& e) {
      finding("exception other than InputError from parse_problem", e.what());
    } catch (...) {
      finding("non-standard exception from parse_problem", "");
    }
  }

  // parse and validate: a scenario, or an InputError with a message
  jibsim::Scenario scenario;
  try {
    scenario = jibsim::io::parse_scenario(text, "<fuzz>", overrides);
  } catch (const jibsim::InputError& e) {
    if (std::string_view(e.what()).empty()) finding("InputError without a message", "");
    return 0;
  } catch (const std::exception& e) {
    finding("exception other than InputError from parse_scenario", e.what());
  } catch (...) {
    finding("non-standard exception from parse_scenario", "");
  }

  // an accepted scenario writes out and reads back to the same resolved values
  try {
    const std::string resolved = jibsim::io::to_toml(scenario);
    const jibsim::Scenario again = jibsim::io::parse_scenario(resolved, "<fuzz resolved>");
    if (jibsim::io::to_toml(again) != resolved) finding("to_toml round trip differs", resolved);
    (void)jibsim::io::to_json(scenario).dump(2);  // summary.json's scenario block
  } catch (const std::exception& e) {
    finding("an accepted scenario does not round-trip", e.what());
  }
  return 0;
}
