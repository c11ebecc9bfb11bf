// scenario_toml.hpp - scenario files (TOML, format_version = 1) to Scenario and back.
//
// Strict and typed: an unknown table or key, a wrong type, a
// non-finite value or a failed physical check is an InputError naming the
// file, the dotted key and the value. Every key is optional; a missing one
// keeps the default of the structs in crane.hpp / scenario.hpp (the paper's
// case). Inertias J1-J3 that are not given follow the slender-rod formulas of
// the resolved masses and lengths. Overrides "key=value" (from --set) are
// applied to the parsed document before conversion, so they obey the same rules.
#pragma once

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/model/scenario.hpp"

namespace jibsim::io {

/// The text of scenarios/paper2020.toml, embedded at build time.
std::string_view embedded_paper_toml();

/// Parses and validates a scenario. `source` names the file in messages. A
/// top-level table named `extra_table` (e.g. "optimize" in a problem file) is
/// left to the caller; any other unknown table is refused as usual.
Scenario parse_scenario(std::string_view toml_text, const std::string& source,
                        const std::vector<std::string>& overrides = {},
                        std::string_view extra_table = {});

/// `s`, a scenario parse_scenario gave for `source`, with one more override "key=value":
/// what parse_scenario of its text with its overrides and this one gives (the keys that
/// follow others and were not given follow again), without parsing the earlier overrides
/// again. `overridden` names the keys the earlier overrides set: a value of theirs that
/// the checks refuse is reported as an override's. Throws InputError as parse_scenario does.
Scenario with_override(const Scenario& s, const std::string& source, const std::string& override_text,
                       const std::set<std::string>& overridden = {});

/// Refuses a scenario text that is empty, binary (NUL bytes) or holds no key (only
/// whitespace, comments or a byte-order mark), as a file is refused: InputError naming
/// `source`, the reason naming `what` ("file", "text").
void check_scenario_text(std::string_view text, const std::string& source, std::string_view what = "file");

/// The text of an input file; refuses missing, unreadable, empty, binary or
/// oversized (> 1 MiB) files with an InputError naming the path.
std::string read_input_file(const std::string& path);

/// Reads a file and parses it; refuses missing, unreadable, empty, binary or
/// oversized (> 1 MiB) files with an InputError.
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// The resolved scenario (every value used) as a TOML document that parse_scenario accepts.
std::string to_toml(const Scenario& s);

/// A float as TOML text that reads back exactly (shortest round-trip form, always a float).
std::string toml_number(double x);
/// A string as a quoted TOML string that reads back as the same text (any text: quotes,
/// backslashes, newlines and other control characters escaped).
std::string toml_string(const std::string& text);

/// A scenario file to start a crane of one's own from (`jibsim new`): every key of the
/// format with, in a comment above it, its meaning, unit and plausible range
/// (plausible_ranges.hpp), and the value of `example`; J1-J3 and the relief settings are
/// written as comments when `example`'s values are those they follow when left out.
/// parse_scenario of the text gives `example` back.
std::string scenario_template(const Scenario& example);

/// The resolved scenario as JSON, same structure as the TOML tables.
nlohmann::json to_json(const Scenario& s);

}  // namespace jibsim::io
