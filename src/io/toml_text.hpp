// toml_text.hpp - what the readers of TOML files (scenario_toml.cpp, problem_toml.cpp)
// share that needs toml++ in its signature: a value as the user wrote it, for messages.
#pragma once

#include <string>

#include <toml++/toml.h>

namespace jibsim::io {

/// A value as the user wrote it, cut to a length that fits a message; "{...}" for a table.
std::string node_text(const toml::node& n);

}  // namespace jibsim::io
