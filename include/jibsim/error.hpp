// error.hpp - the project's exception for bad user input (STYLE item 5).
//
// An InputError names where the bad value came from (a file, or "--set"),
// the dotted key and the offending value, so that every message a user sees
// can say: file: key = value: what is wrong. Broken internal invariants are
// asserts, and solver failures are a RunStatus, never this type.
#pragma once

#include <stdexcept>
#include <string>

namespace jibsim {

class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string key, std::string value, std::string problem);

  const std::string& source() const { return source_; }  ///< file path or "--set"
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
