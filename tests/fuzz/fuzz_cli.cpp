// fuzz_cli.cpp - libFuzzer target for what the command line and a sweep directory feed
// the library besides scenario files: --set values on the paper's scenario,
// sweep axes (--grid, --random, --shard), optimiser specs (--vary, --fix, --objective)
// and journal rows of a sweep directory. Built with -DJIBSIM_FUZZ=ON beside
// fuzz_scenario.cpp.
//
// The first byte of the input picks the kind, the rest is split into lines, one value
// each (a journal is taken whole). Every parser may only return or throw
// jibsim::InputError with a message; anything else aborts and is a finding (another
// exception, a crash, a sanitizer report, a hang). An accepted sweep definition must
// also give its case count and the values of its first and last case without a throw,
// and the scenarios of those cases (their values through validate()) only an InputError.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "io/sweep_journal.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/studies/optimize.hpp"
#include "jibsim/io/sweep_shard.hpp"
#include "jibsim/studies/sweep.hpp"

namespace {

constexpr std::size_t kMaxLines = 16;     // values taken from one input [-]
constexpr std::size_t kJournalFields = 4;  // fields of a fuzzed journal row [-]

std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size() && out.size() < kMaxLines) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    out.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_cli: %s: %s\n", what, detail.c_str());
  std::abort();
}

// runs f; an InputError with a message is an answer, anything else a finding
template <typename F>
void only_input_errors(const char* where, F&& f) {
  try {
    f();
  } catch (const jibsim::InputError& e) {
    if (std::string_view(e.what()).empty()) finding("InputError without a message", where);
  } catch (const std::exception& e) {
    finding(where, e.what());
  } catch (...) {
    finding(where, "non-standard exception");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::vector<std::string> lines = lines_of(text);
  namespace sweep = jibsim::sweep;
  namespace optimize = jibsim::optimize;
  namespace io = jibsim::io;

  switch (data[0] % 4) {
    case 0:  // --set values on the embedded paper scenario
      only_input_errors("--set", [&] {
        (void)jibsim::io::parse_scenario(jibsim::io::embedded_paper_toml(), "<embedded paper2020>", lines);
      });
      break;
    case 1:  // sweep axes: --grid, --random, --shard, and the definition they make
      only_input_errors("sweep axes", [&] {
        sweep::Definition d;
        d.base_source = "<embedded paper2020>";
        d.base_toml = std::string(jibsim::io::embedded_paper_toml());
        for (const std::string& line : lines) {
          if (line.find('~') == 0) {
            long i = 0, n = 0;
            sweep::parse_shard(line.substr(1), i, n);
          } else if (line.find('(') != std::string::npos) {
            d.random.push_back(sweep::parse_random_axis(line));
            d.samples = 2;
          } else {
            d.grid.push_back(sweep::parse_grid_axis(line));
          }
        }
        io::parse_sweep_base(d);
        sweep::check(d);
        const long n = sweep::case_count(d);
        (void)sweep::case_values(d, 0);
        (void)sweep::case_values(d, n - 1);
        // the scenario of the first and the last case: its values meet validate() and the
        // plausible ranges as a sweep meets them (an InputError refuses the case)
        for (const long k : {0L, n - 1}) only_input_errors("sweep case", [&] { (void)sweep::case_scenario(d, k); });
      });
      break;
    case 2:  // optimiser specs: --vary, --fix, --objective
      for (const std::string& line : lines) {
        only_input_errors("--vary", [&] { (void)optimize::parse_variable(line); });
        only_input_errors("--fix", [&] { (void)optimize::parse_fixed(line); });
        only_input_errors("--objective", [&] { (void)optimize::parse_objective(line); });
      }
      break;
    default:  // a journal: its valid rows, whatever the bytes
      only_input_errors("journal rows", [&] {
        const io::RowFile f = io::read_rows(std::string(text), kJournalFields,
                                                  [](long k, const std::vector<std::string>&) { return k >= 0; });
        if (f.valid_bytes > text.size()) finding("journal", "valid prefix longer than the text");
        for (const auto& [k, line] : f.rows)
          if (line.find('\0') != std::string::npos) finding("journal", "a row with a NUL byte was kept");
      });
      break;
  }
  return 0;
}
