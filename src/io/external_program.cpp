// external_program.cpp - a private temporary directory (mkdtemp) and gnuplot run
// in it by posix_spawnp, so that no shell ever sees a file name or the script.
#include "io/external_program.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <signal.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "jibsim/error.hpp"

extern char** environ;

namespace jibsim::io {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMessageLines = 6;  // lines of gnuplot's stderr quoted in an error
constexpr long kPollNanoseconds = 10'000'000;  // how often a running child is looked at [ns]
constexpr int kGracePolls = 100;               // polls from SIGTERM to SIGKILL (1 s)

std::atomic<const volatile bool*> g_stop_flag{nullptr};

bool stop_requested() {
  const volatile bool* flag = g_stop_flag.load();
  return flag && *flag;
}

void pause_one_poll() {
  const timespec ts{0, kPollNanoseconds};
  ::nanosleep(&ts, nullptr);
}

// the child's end, waited for; false while it runs
bool reaped(pid_t pid, int& status) {
  const pid_t r = ::waitpid(pid, &status, WNOHANG);
  return r == pid || (r < 0 && errno != EINTR);
}

// a child that must go: asked with SIGTERM, then killed, and reaped either way
void end_child(pid_t pid) {
  int status = 0;
  ::kill(pid, SIGTERM);
  for (int k = 0; k < kGracePolls; ++k, pause_one_poll())
    if (reaped(pid, status)) return;
  ::kill(pid, SIGKILL);
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

// the error for a program that cannot be found
InputError not_found(const std::string& program) {
  return InputError("gnuplot", "program", program,
                    "not found; install the Debian package gnuplot-nox (scripts/setup.sh does)");
}

// the last `max_lines` non-empty lines of `text`, one per line after the first
std::string tail_lines(const std::string& text, std::size_t max_lines) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  const std::size_t from = lines.size() > max_lines ? lines.size() - max_lines : 0;
  std::string out;
  for (std::size_t i = from; i < lines.size(); ++i) out += (out.empty() ? "" : "\n  ") + lines[i];
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// the directory

TemporaryDirectory::TemporaryDirectory(const fs::path& parent, const std::string& prefix) {
  std::string pattern = (fs::absolute(parent) / (prefix + ".XXXXXX")).string();
  if (!::mkdtemp(pattern.data()))
    throw InputError(parent.string(), "output", "",
                     std::string("cannot create a temporary directory: ") + std::strerror(errno));
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

// ---------------------------------------------------------------------------------------
// the program

void set_stop_flag(const volatile bool* flag) { g_stop_flag.store(flag); }

void require_program(const std::string& program) {
  // a path is taken as it is; a bare name is looked for in every PATH entry
  if (program.find('/') != std::string::npos) {
    if (::access(program.c_str(), X_OK) != 0) throw not_found(program);
    return;
  }
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (::access(((dir.empty() ? "." : dir) + "/" + program).c_str(), X_OK) == 0) return;
  throw not_found(program);
}

std::string gnuplot_program(const std::string& configured) {
  if (!configured.empty()) return configured;
  const char* env = std::getenv("JIBSIM_GNUPLOT");
  return env && *env ? env : "gnuplot";
}

void run_gnuplot(const std::string& program, const fs::path& dir, const std::string& name,
                 const std::string& script) {
  // the script
  {
    std::ofstream out(dir / name, std::ios::binary);
    out << script;
    if (!out) throw InputError((dir / name).string(), "output", "", "cannot write the gnuplot script");
  }

  // the child: in the directory, stdin empty, its messages to files there
  const std::string out_path = (dir / "gnuplot.out").string();
  const std::string err_path = (dir / "gnuplot.err").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // a relative path names a program from here, not from the directory it runs in
  const std::string file =
      program.find('/') != std::string::npos ? fs::absolute(program).string() : program;
  std::string script_arg = name;
  char* argv[] = {const_cast<char*>(program.c_str()), script_arg.data(), nullptr};
  // in a process group of its own: a terminal's Ctrl-C goes to jibsim, which ends it
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  const int err = ::posix_spawnp(&pid, file.c_str(), &actions, &attr, argv, environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (err == ENOENT) throw not_found(program);
  if (err != 0)
    throw InputError("gnuplot", "program", program, std::string("cannot be started: ") + std::strerror(err));

  // how it ended, or a stop request that ends it
  int status = 0;
  for (; !reaped(pid, status); pause_one_poll())
    if (stop_requested()) {
      end_child(pid);
      throw Interrupted("gnuplot ended before drawing its figure");
    }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string messages = gnuplot_messages(dir);
    throw InputError("gnuplot", "program", program,
                     fmt::format("failed ({}){}",
                                 WIFEXITED(status) ? fmt::format("exit code {}", WEXITSTATUS(status))
                                                   : fmt::format("signal {}", WTERMSIG(status)),
                                 messages.empty() ? "" : ":\n  " + messages));
  }
}

std::string gnuplot_messages(const fs::path& dir) {
  return tail_lines(read_file_bytes(dir / "gnuplot.err"), kMessageLines);
}

std::string read_file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace jibsim::io
