// support.hpp - what the tests that touch files or run the tool share: whole files
// read and written, a fresh temporary directory per test, and `jibsim ARGS` run
// through the shell with its exit code, stdout and stderr captured.
//
// Header-only: every test file that includes it gets its own inline copies.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "jibsim/util/text.hpp"

namespace jibsim::test {

/// The bytes of a file; "" when it is missing.
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Replaces a file with `text`.
inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// The rows of a CSV file after its header, split into fields; its header line into
/// `header` when given.
inline std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& path, std::string* header = nullptr) {
  const std::string text = read_text(path);
  std::vector<std::vector<std::string>> rows;
  std::size_t from = text.find('\n') + 1;
  if (header) *header = text.substr(0, from - 1);
  while (from < text.size()) {
    const std::size_t end = text.find('\n', from);
    std::vector<std::string> f;
    EXPECT_TRUE(split_csv(text.substr(from, end - from), f));
    rows.push_back(f);
    from = end + 1;
  }
  return rows;
}

/// `s` in single quotes, for a shell command line (s holds no single quote).
inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// How a run of the tool ended and what it printed.
struct Outcome {
  int code = -1;   ///< exit code, or -1 when a signal ended it
  int signal = 0;  ///< the signal that ended it, 0 when it exited
  std::string out, err;
};

/// The outcome of a child that ended with wait(2) status `status`, having
/// written its stdout and stderr to the files `out` and `err`.
inline Outcome outcome_of(int status, const std::filesystem::path& out, const std::filesystem::path& err) {
  Outcome r;
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

/// A test with a fresh directory dir_ = TMP/PREFIX<random>, removed with all it
/// holds after the test, and the tool run with its output captured there.
class DirectoryTest : public ::testing::Test {
 protected:
  explicit DirectoryTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / (prefix_ + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  /// Runs `ENV JIBSIM_BINARY ARGS` through /bin/sh (ARGS quoted for it), stdout
  /// and stderr to dir_/stdout.txt and dir_/stderr.txt.
  Outcome jibsim(const std::string& args, const std::string& env = "") const {
    return shell(env + (env.empty() ? "" : " ") + quoted(JIBSIM_BINARY) + " " + args);
  }

  /// Runs a /bin/sh command line, stdout and stderr to dir_/stdout.txt and dir_/stderr.txt.
  Outcome shell(const std::string& command) const {
    const std::filesystem::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = command + " >" + quoted(out.string()) + " 2>" + quoted(err.string());
    return outcome_of(std::system(cmd.c_str()), out, err);
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace jibsim::test
