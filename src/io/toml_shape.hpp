// toml_shape.hpp - a bound on the shape of a TOML text, checked before toml++ reads it.
//
// toml++ follows a dotted key (`a.b.c = 1`, `[a.b.c]`, `{a.b = 1}`) by recursion with
// no limit of its own, so a key of some ten thousand parts overflows the stack
// (docs/VERIFICATION.md, "Hostile inputs and faults"). Its nesting of arrays and inline
// tables is bounded already (TOML_MAX_NESTED_VALUES = 256, a syntax error).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace jibsim::io {

/// Most dot-separated parts of one key; every key of the formats has at most 2.
inline constexpr std::size_t kMaxKeyParts = 16;

/// Refuses a text holding a key of more than kMaxKeyParts parts, outside strings and
/// comments, with InputError(source, KEY (cut), "", "a dotted key of N parts at line L
/// ..."). Reads the text once, without recursion.
void check_toml_shape(std::string_view text, const std::string& source);

}  // namespace jibsim::io
