// external_program.cpp - a private temporary directory (mkdtemp) and gnuplot run
// in it by fork and execve, so that no shell ever sees a file name or the script, and
// so that gnuplot dies with jibsim (PR_SET_PDEATHSIG).
#include "jibsim/report/external_program.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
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

#include "jibsim/util/error.hpp"

extern char** environ;

namespace jibsim::report {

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

// the file to execute: an executable path as given (made absolute, since the child runs
// in another directory), a bare name looked for in every PATH entry as execvp(3) does;
// "" when there is none
std::string resolve_program(const std::string& program) {
  if (program.find('/') != std::string::npos)
    return ::access(program.c_str(), X_OK) == 0 ? fs::absolute(program).string() : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string file = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(file.c_str(), X_OK) == 0) return fs::absolute(file).string();
  }
  return "";
}

// fork and exec `file NAME` in `dir`, with stdin from /dev/null and stdout, stderr to
// DIR/gnuplot.out, DIR/gnuplot.err; its pid, or -errno when it could not be started.
// The child is in a process group of its own (a terminal's Ctrl-C goes to jibsim, which
// ends it) and gets SIGKILL when jibsim dies (PR_SET_PDEATHSIG: even a SIGKILL of jibsim
// leaves no gnuplot behind; the signal follows the calling thread, which waits for the
// child). Between fork and exec the child makes only
// async-signal-safe calls; everything it needs is prepared here.
pid_t start_child(const std::string& file, const std::string& program, const fs::path& dir,
                  const std::string& name) {
  if (file.empty()) return -ENOENT;
  const std::string dir_path = dir.string();
  const std::string out_path = (dir / "gnuplot.out").string();
  const std::string err_path = (dir / "gnuplot.err").string();
  std::string arg0 = program, arg1 = name;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  const pid_t parent = ::getpid();

  // the child reports a failed exec through a pipe that the exec closes
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) return -errno;
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(report[0]);
    ::close(report[1]);
    return -err;
  }
  if (pid == 0) {
    // the child: it dies with jibsim (the check after prctl closes the race with an
    // early death), in its own group, in the directory, with its streams redirected
    int err = 0;
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
    ::setpgid(0, 0);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int errf = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (::chdir(dir_path.c_str()) != 0 || in < 0 || out < 0 || errf < 0 || ::dup2(in, 0) < 0 ||
        ::dup2(out, 1) < 0 || ::dup2(errf, 2) < 0)
      err = errno;
    if (err == 0) {
      ::execve(file.c_str(), argv, environ);
      err = errno;
    }
    while (::write(report[1], &err, sizeof err) < 0 && errno == EINTR) {
    }
    ::_exit(127);
  }

  // the parent: no report means the exec went through
  ::close(report[1]);
  int err = 0;
  ssize_t n;
  while ((n = ::read(report[0], &err, sizeof err)) < 0 && errno == EINTR) {
  }
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return -(err != 0 ? err : ECHILD);
  }
  return pid;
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
  if (resolve_program(program).empty()) throw not_found(program);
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
  const pid_t pid = start_child(resolve_program(program), program, dir, name);
  if (pid < 0) {
    const int err = -pid;
    if (err == ENOENT) throw not_found(program);
    throw InputError("gnuplot", "program", program, std::string("cannot be started: ") + std::strerror(err));
  }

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

}  // namespace jibsim::report
