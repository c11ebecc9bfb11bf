// text.hpp - the text helpers every writer and reader shares: numbers read from a
// whole string, numbers written so that they read back exactly, CSV fields and
// HTML text.
//
// CSV convention (docs/MEASURES.md): a number that does not exist (NaN, a measure
// a run does not reach, a failed optimiser run) is an empty field, in every CSV
// jibsim writes; numbers are written in the shortest form that reads back to the
// same double (trajectory.csv: printf's %.10g, write_general10); text fields are
// quoted with "" for a quote inside.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace jibsim {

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

/// Room write_general10 needs: "-1.234567891e-308" and a margin [characters].
inline constexpr std::size_t kGeneral10Chars = 24;
/// printf's "%.10g" of x (10 significant digits of the exact value, rounded to
/// nearest, trailing zeros and a bare point dropped, the exponent form below 1e-4 and
/// from 1e10 on): the same characters as std::to_chars(first, last, x,
/// std::chars_format::general, 10), several times faster: one multiplication by an
/// exact power of ten, the exact route only where that could round wrong (docs/MEASURES.md).
/// Uses at most kGeneral10Chars characters from `first` (the text, then scratch past
/// its end); returns the end of the text.
char* write_general10(char* first, double x);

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

}  // namespace jibsim
