// option_names.hpp - the tool's words for the library's errors: the one table from
// the option keys of the library calls (optimize::Options, sweep::Definition, the
// calibration request) to the flags of the command line, and the message of an
// InputError as the user of the command line reads it.
#pragma once

#include <string>

#include "jibsim/util/error.hpp"

namespace jibsim::cli {

/// The flag of option `key` of library call `call`: ("optimize", "max_evals") ->
/// "--max-evals"; empty when the command line has no such flag.
std::string option_flag(const std::string& call, const std::string& key);

/// The message of `e` in the command line's words: an option's error names its flag
/// and the value as given ("--max-evals 3: must allow ..."), a scenario override's
/// "--set" ("--set: crane.m4 = -1: ..."); any other error is e.what().
std::string cli_message(const InputError& e);

}  // namespace jibsim::cli
