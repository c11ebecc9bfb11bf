// console.hpp - messages to stderr that never throw, and the check that stdout took
// everything printed to it (docs/VERIFICATION.md, "The rules of robustness").
//
// fmt::print throws when the stream refuses a write; with stderr closed or full that
// happened inside main's error handler and ended the tool by std::terminate (exit 134
// instead of 3). A message that cannot be shown is lost, the exit code is not.
#pragma once

#include <cstdio>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace jibsim::cli {

/// Formats and writes to stderr; a failed write or format is ignored.
template <typename... T>
void print_stderr(fmt::format_string<T...> format, T&&... args) noexcept {
  try {
    const std::string text = fmt::format(format, std::forward<T>(args)...);
    std::fwrite(text.data(), 1, text.size(), stderr);
  } catch (...) {
    // nowhere left to say it
  }
}

/// Flushes stdout; false when it or an earlier write to it failed (errno tells why).
inline bool stdout_ok() { return std::fflush(stdout) == 0 && !std::ferror(stdout); }

}  // namespace jibsim::cli
