// text.hpp - the text helpers every writer and reader shares: numbers read from a
// whole string, numbers written so that they read back exactly, CSV fields and
// HTML text.
//
// CSV convention (docs/MEASURES.md): a number that does not exist (NaN, a measure
// a run does not reach, a failed optimiser run) is an empty field, in every CSV
// jibsim writes; numbers are written in the shortest form that reads back to the
// same double; text fields are quoted with "" for a quote inside.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace jibsim::io {

/// `text` without leading and trailing blanks and tabs.
std::string trim(std::string_view text);

/// The whole of `text` (blanks around allowed, a leading '+' too) as a finite double;
/// false for anything else.
bool parse_double(const std::string& text, double& x);
/// The whole of `text` (blanks around allowed) as a long; false for anything else.
bool parse_long(const std::string& text, long& x);

/// The shortest text that reads back to x exactly; integral values have no point
/// (TOML readers here take them for floats too).
std::string number_text(double x);

/// A CSV number field: number_text(x), empty when x is not finite.
std::string csv_number(double x);
/// A JSON number, null when x is not finite (the JSON side of the same convention).
nlohmann::json json_number(double x);
/// A CSV text field, always quoted; line breaks become spaces.
std::string csv_quoted(const std::string& s);
/// The fields of one CSV line (quoted fields with "" escapes); false if malformed.
bool split_csv(const std::string& line, std::vector<std::string>& fields);

/// `text` safe inside HTML element text and quoted attribute values alike: & < > " '
/// become &amp; &lt; &gt; &quot; &#39;.
std::string html_escape(std::string_view text);

}  // namespace jibsim::io
