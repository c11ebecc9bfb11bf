// test_readme.cpp - the commands README.md and the docs show print the numbers they quote.
//
// README.md, docs/*.md and examples/*/README.md mark the code blocks this test checks
// with a line `<!-- test_readme: ... -->` right above the fence (the other blocks are run
// by scripts/check_doc_blocks.py, CTest docs.code_blocks). In such a block a line
// "$ jibsim ARGS" is a command, run here in a fresh directory (relative -o DIRs land
// there; its scenarios/ is the repository's), and every line after it up to the next
// command is a line of its stdout, compared verbatim (trailing spaces aside): the quoted
// numbers are the printed ones. Every marked command runs as quoted, the optimiser's
// default budget too (about 15 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

namespace fs = std::filesystem;

namespace {

struct Check {
  std::string args;                 // after "jibsim "
  std::vector<std::string> lines;   // of its stdout
  int readme_line = 0;
};

std::string trim_right(std::string s) {
  s.erase(s.find_last_not_of(" \t\r") + 1);
  return s;
}

// the commands of every marked block, in the order of the file
std::vector<Check> marked_commands(const std::string& readme) {
  std::vector<Check> checks;
  std::istringstream in(readme);
  bool marked = false, inside = false;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (!inside && line.rfind("<!-- test_readme:", 0) == 0) {
      marked = true;
      continue;
    }
    if (line.rfind("```", 0) == 0) {
      inside = !inside && marked;
      marked = false;
      continue;
    }
    if (!inside) {
      marked = false;
      continue;
    }
    if (line.rfind("$ jibsim ", 0) == 0 || line == "$ jibsim") {
      checks.push_back({line.size() > 9 ? line.substr(9) : "", {}, n});
    } else if (!checks.empty()) {
      checks.back().lines.push_back(trim_right(line));
    } else {
      ADD_FAILURE() << "line " << n << ": a marked block must start with a \"$ jibsim\" line";
    }
  }
  return checks;
}

// the documents whose marked blocks are run: README.md, docs/*.md, examples/*/README.md
std::vector<fs::path> documents() {
  const fs::path root(JIBSIM_SOURCE_DIR);
  std::vector<fs::path> docs{"README.md"};
  std::vector<fs::path> more;
  for (const auto& e : fs::directory_iterator(root / "docs"))
    if (e.path().extension() == ".md") more.push_back(fs::relative(e.path(), root));
  for (const auto& e : fs::directory_iterator(root / "examples"))
    if (fs::exists(e.path() / "README.md")) more.push_back(fs::relative(e.path() / "README.md", root));
  std::sort(more.begin(), more.end());
  docs.insert(docs.end(), more.begin(), more.end());
  return docs;
}

class Readme : public jibsim::test::DirectoryTest {
 protected:
  Readme() : DirectoryTest("jibsim_readme_") {}
};

}  // namespace

TEST(ReadmeBlocks, TheMarkedBlocksAreFound) {
  // the run's two tables and the three optimize commands at least
  const std::vector<Check> checks = marked_commands(jibsim::test::read_text(fs::path(JIBSIM_SOURCE_DIR) / "README.md"));
  ASSERT_GE(checks.size(), 5u);
  for (const Check& c : checks) EXPECT_FALSE(c.lines.empty()) << "README.md:" << c.readme_line;
  // a block outside a marker is not taken, nor one whose command is not jibsim
  EXPECT_TRUE(marked_commands("```\n$ jibsim run\nx\n```\n").empty());
  const std::vector<Check> one = marked_commands("<!-- test_readme: -->\n```\n$ jibsim run -o a\nx  \ny\n```\n");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].args, "run -o a");
  EXPECT_EQ(one[0].lines, (std::vector<std::string>{"x", "y"}));
}

TEST_F(Readme, EveryMarkedCommandPrintsTheQuotedLines) {
  int k = 0, documents_with_blocks = 0;
  for (const fs::path& doc : documents()) {
    const std::vector<Check> checks = marked_commands(jibsim::test::read_text(fs::path(JIBSIM_SOURCE_DIR) / doc));
    documents_with_blocks += !checks.empty();
    for (const Check& c : checks) {
      SCOPED_TRACE(doc.string() + ":" + std::to_string(c.readme_line) + ": jibsim " + c.args);
      const fs::path cwd = dir_ / std::to_string(k++);
      fs::create_directories(cwd);
      // the shipped scenarios where a user who set up in the repository finds them
      fs::create_directory_symlink(fs::path(JIBSIM_SOURCE_DIR) / "scenarios", cwd / "scenarios");
      const jibsim::test::Outcome r = jibsim(c.args, "cd " + jibsim::test::quoted(cwd.string()) + " &&");
      ASSERT_EQ(r.code, 0) << r.err;
      std::set<std::string> printed;
      std::istringstream out(r.out);
      for (std::string line; std::getline(out, line);) printed.insert(trim_right(line));
      for (const std::string& line : c.lines) EXPECT_TRUE(printed.count(line)) << "not printed: " << line << "\n" << r.out;
    }
  }
  // README.md, docs/MODEL.md (the paper's table) and docs/STUDIES.md (a design optimum)
  EXPECT_GE(documents_with_blocks, 3);
}
