// error.cpp - the message of an InputError: "source: key = value: problem".
#include "jibsim/util/error.hpp"

namespace jibsim {

namespace {
std::string compose(const std::string& source, const std::string& key, const std::string& value,
                    const std::string& problem) {
  std::string m = source;
  if (!key.empty()) m += ": " + key;
  if (!value.empty()) m += " = " + value;
  m += ": " + problem;
  return m;
}
}  // namespace

InputError::InputError(std::string source, std::string key, std::string value, std::string problem)
    : std::runtime_error(compose(source, key, value, problem)),
      source_(std::move(source)),
      key_(std::move(key)),
      value_(std::move(value)),
      problem_(std::move(problem)) {}

}  // namespace jibsim
