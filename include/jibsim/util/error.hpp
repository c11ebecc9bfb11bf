// error.hpp - the project's exception for bad user input.
//
// An InputError names where the bad value came from, the key and the offending
// value, so that every message a user sees can say: file: key = value: what is
// wrong. Broken internal invariants are asserts, and solver failures are a
// RunStatus, never this type.
//
// The source is one of: a file path; kOverrideSource for a scenario override
// ("key=value" laid over the file, key the dotted scenario key); or the name of
// the library call whose options are bad ("optimize", "sweep", "study",
// "calibrate"), key then being the option's own name (the key of the problem
// file where there is one: "max_evals", "grid"). The library speaks no command
// line: the tool turns these into messages with its flag names.
#pragma once

#include <stdexcept>
#include <string>

namespace jibsim {

/// The source of an error in a scenario override.
inline constexpr const char* kOverrideSource = "override";

class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string key, std::string value, std::string problem);

  const std::string& source() const { return source_; }  ///< file path, kOverrideSource or a call
  const std::string& key() const { return key_; }        ///< dotted key, e.g. "crane.m1"
  const std::string& value() const { return value_; }    ///< the value as given
  const std::string& problem() const { return problem_; }

 private:
  std::string source_, key_, value_, problem_;
};

/// A command's work stopped by its stop flag (SIGINT / SIGTERM in the tool) at a point
/// where nothing can be kept: the tool answers 128 + the signal. What was written before
/// stays; temporaries go as the exception unwinds.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace jibsim
