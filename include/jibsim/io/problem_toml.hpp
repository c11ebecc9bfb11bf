// problem_toml.hpp - optimisation problem files for `jibsim optimize --problem FILE`:
// a scenario file (format_version = 1, its tables the base scenario) with one more
// table, [optimize], that holds what the command line of `jibsim optimize` would:
//
//   [optimize]
//   vary = ["cylinder1.start=0:2", "cylinder2.start=0:2:0.5"]   # in this order
//   fix = ["cylinder3.level=0.8"]
//   objective = "residual_sway + 0.01*cycle_time"
//   max_pressure = 12e6                                          # [Pa]
//   starts = 2
//   seed = 7
//   max_evals = 80
//   chart_grid = [41, 41, 5]     # the load chart of design objectives (linkage.OB=...)
//
// Strict like a scenario file: an unknown key, a wrong type or a
// bad spec is an InputError naming the file, the dotted key ("optimize.vary") and
// the value. Every key of [optimize] is optional and keeps the default of
// optimize::Options; `given` records which the file sets, so that the command line
// can override them. problem_toml writes a problem back that parse_problem reads
// into the same problem. See docs/STUDIES.md §3.7.
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "jibsim/util/error.hpp"
#include "jibsim/studies/optimize.hpp"
#include "jibsim/model/scenario.hpp"

namespace jibsim::io {

/// The keys of [optimize], in the order problem_toml writes them.
const std::vector<std::string>& problem_keys();

/// One problem file read.
struct Problem {
  std::string source;          ///< the file, for messages
  Scenario base;               ///< its scenario tables (the paper's case where absent)
  optimize::Options options;   ///< [optimize]; optimize::Options' defaults where absent
  std::set<std::string> given; ///< the keys of [optimize] the file sets

  /// `e` with this file and "optimize.KEY" as its source and key when it is about
  /// an option of optimize whose value came from the file (KEY in `given`); else `e`.
  InputError attributed(const InputError& e) const;
};

/// Parses a problem file: the scenario tables with `overrides` (--set) as
/// parse_scenario does, and [optimize], which must be there. Throws InputError.
Problem parse_problem(std::string_view toml_text, const std::string& source,
                      const std::vector<std::string>& overrides = {});

/// Reads a file (as read_input_file) and parses it.
Problem load_problem_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// problem.toml: the base scenario and every option of [optimize] (defaults
/// included), which load_problem_file reads back into the same problem. The target
/// pose and run length the options resolved to in `r` are added as comments.
std::string problem_toml(const Scenario& base, const optimize::Options& options, const optimize::Result& r);

}  // namespace jibsim::io
