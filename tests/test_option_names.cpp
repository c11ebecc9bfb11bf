// test_option_names.cpp - the library speaks no command line: no flag name in
// src/ or include/, its option errors carry the option key, value and reason, and
// the tool's one table (cli/option_names.cpp) words them with its flags.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "jibsim/util/error.hpp"
#include "jibsim/io/problem_toml.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/studies/optimize.hpp"
#include "jibsim/studies/sweep.hpp"
#include "option_names.hpp"

namespace {

namespace fs = std::filesystem;
using namespace jibsim;

// the error `f` throws; a failure when it throws none
template <class F>
InputError error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return InputError("", "", "", "");
}

TEST(OptionNames, NoFlagNameInTheLibrary) {
  // every source and header of the library, line by line, for a string that starts with "--
  const std::string quote_dashes = std::string("\"") + "--";
  int files = 0;
  for (const char* dir : {"src", "include"})
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(JIBSIM_SOURCE_DIR) / dir)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      ++files;
      std::ifstream in(entry.path());
      int n = 0;
      for (std::string line; std::getline(in, line);) {
        ++n;
        if (line.find(quote_dashes) != std::string::npos)
          ADD_FAILURE() << entry.path().string() << ":" << n << ": a flag name in the library: " << line;
      }
    }
  EXPECT_GT(files, 40) << "the scan found too few files under " << JIBSIM_SOURCE_DIR;
}

TEST(OptionNames, EveryKeyOfAProblemFileHasAFlag) {
  for (const std::string& key : io::problem_keys()) EXPECT_FALSE(cli::option_flag("optimize", key).empty()) << key;
}

TEST(OptionNames, AnOptionErrorCarriesItsKeyAndValueAndTheToolNamesTheFlag) {
  // an optimiser option
  optimize::Options o;
  o.variables = {optimize::parse_variable("cylinder1.start=0:1")};
  o.max_evals = 3;
  const InputError budget = error_of([&] { optimize::check(Scenario{}, o); });
  EXPECT_EQ(budget.source(), "optimize");
  EXPECT_EQ(budget.key(), "max_evals");
  EXPECT_EQ(budget.value(), "3");
  EXPECT_EQ(cli::cli_message(budget), "--max-evals 3: must allow at least one evaluation per start (4 starts)");

  // a sweep axis
  const InputError grid = error_of([] { sweep::parse_grid_axis("crane.m4=x:2:3"); });
  EXPECT_EQ(grid.source(), "sweep");
  EXPECT_EQ(grid.key(), "grid");
  EXPECT_EQ(grid.value(), "crane.m4=x:2:3");
  EXPECT_EQ(cli::cli_message(grid), "--grid crane.m4=x:2:3: START is not a finite number");

  // a scenario override keeps the scenario key
  const InputError set = error_of([] { io::parse_scenario(io::embedded_paper_toml(), "paper", {"crane.m9=1"}); });
  EXPECT_EQ(set.source(), kOverrideSource);
  EXPECT_EQ(set.key(), "crane.m9");
  EXPECT_EQ(cli::cli_message(set), "--set: crane.m9 = 1: unknown key");

  // a file's error is the library's own message
  const InputError file("case.toml", "crane.m1", "-1", "must be positive");
  EXPECT_EQ(cli::cli_message(file), file.what());
}

}  // namespace
