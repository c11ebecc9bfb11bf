// external_program.cpp - a private temporary directory (mkdtemp) and gnuplot run
// in it by posix_spawnp, so that no shell ever sees a file name or the script.
#include "io/external_program.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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
  pid_t pid = 0;
  const int err = ::posix_spawnp(&pid, file.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err == ENOENT)
    throw InputError("gnuplot", "program", program,
                     "not found; install the Debian package gnuplot-nox (scripts/setup.sh does)");
  if (err != 0)
    throw InputError("gnuplot", "program", program, std::string("cannot be started: ") + std::strerror(err));

  // how it ended
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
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
