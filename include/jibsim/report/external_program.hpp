// external_program.hpp - the figures' gnuplot, run as a child process without a
// shell in a private temporary directory.
//
// The report, the study and the optimiser each write a gnuplot script with their
// data inline. The script goes into a directory that mkdtemp(3) made under the
// output directory; gnuplot runs there (fork and execve, stdin from /dev/null, its
// messages to files in that directory), and the directory is removed with all
// it holds however the run ends. gnuplot runs in a process group of its own (a
// terminal's Ctrl-C reaches only jibsim) and is killed when jibsim dies, even by
// SIGKILL (PR_SET_PDEATHSIG); while it runs the stop flag is polled, and
// once it is set the child is ended (SIGTERM, SIGKILL after a grace time) and waited
// for, and run_gnuplot throws jibsim::Interrupted.
#pragma once

#include <filesystem>
#include <string>

namespace jibsim::report {

/// A fresh directory PARENT/PREFIX.XXXXXX (mkdtemp(3): mode 0700, a name no other
/// process holds), removed with everything in it when the object goes. Throws
/// InputError(parent, "output", ...) when it cannot be made.
class TemporaryDirectory {
 public:
  TemporaryDirectory(const std::filesystem::path& parent, const std::string& prefix);
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  /// The directory, absolute.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The flag run_gnuplot polls while its child runs (the tool's SIGINT / SIGTERM flag);
/// nullptr: none. Set once per process, before any figure is drawn.
void set_stop_flag(const volatile bool* flag);

/// Throws the "not found" InputError of run_gnuplot when `program` is neither an
/// executable path nor on PATH, so that a command can refuse before its work.
void require_program(const std::string& program);

/// The gnuplot to run: `configured` when not empty, else $JIBSIM_GNUPLOT when set
/// and not empty, else "gnuplot" from PATH.
std::string gnuplot_program(const std::string& configured = "");

/// Writes `script` to DIR/NAME and runs `program NAME` in DIR without a shell:
/// stdin from /dev/null, stdout to DIR/gnuplot.out, stderr to DIR/gnuplot.err.
/// Returns when the program has exited with code 0. Throws
/// InputError(DIR/NAME, "output", ...) when the script cannot be written, and
/// InputError("gnuplot", "program", program, ...) when the program is not found,
/// cannot be started, or ends otherwise (its exit code or signal, with the last
/// lines of its messages). Throws jibsim::Interrupted when the stop flag is set
/// while it runs, after the child has ended.
void run_gnuplot(const std::string& program, const std::filesystem::path& dir, const std::string& name,
                 const std::string& script);

/// The last lines of what gnuplot wrote to stderr in `dir`, joined for a message.
std::string gnuplot_messages(const std::filesystem::path& dir);

/// The bytes of a file; "" when it is missing or cannot be read.
std::string read_file_bytes(const std::filesystem::path& path);

}  // namespace jibsim::report
