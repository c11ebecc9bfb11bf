// output_directory.hpp - the directory a command writes to: created if missing,
// checked writable, and locked while the command runs, so that two commands never
// write one directory at once (docs/VERIFICATION.md, "The rules of robustness").
//
// The lock is flock(2) on the directory itself (no lock file to leave behind); the
// descriptor is close-on-exec, so a child such as gnuplot never holds it. A second
// command that finds the directory locked is refused at once with an InputError. The
// directories this object created are removed again when they are still empty at its
// end (a refusal or an interruption after the directory was made leaves nothing).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace jibsim::cli {

class OutputDirectory {
 public:
  enum class Create { yes, no };
  enum class Lock { yes, no };  ///< no: a directory inside one already locked

  /// Creates DIR with its parents (Create::yes) or requires it to exist (Create::no),
  /// checks it can be written to, and locks it. Throws InputError(DIR, "output", ...).
  explicit OutputDirectory(const std::string& dir, Create create = Create::yes, Lock lock = Lock::yes);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::filesystem::path> created_;  ///< made here, outermost first
  int fd_ = -1;                                 ///< the locked directory
};

}  // namespace jibsim::cli
