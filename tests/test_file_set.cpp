// test_file_set.cpp - output files written as a set, including streamed content:
// the streamed trajectory equals its text, and a writer that fails half-way leaves
// neither its file nor any other file of the set behind; the trajectory's text is the
// same for any number of threads, and every cell is printf's %.10g of its value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "jibsim/io/writers.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"
#include "support.hpp"

namespace jibsim {
namespace {

namespace fs = std::filesystem;

class FileSet : public test::DirectoryTest {
 protected:
  FileSet() : DirectoryTest("jibsim_file_set_") {}
};

TEST_F(FileSet, StreamedTrajectoryEqualsItsTextOverManyPieces) {
  // 3 s at 0.5 ms: about 6000 rows of 600 bytes, several of the writer's 1 MB pieces
  Scenario s;
  s.solver.t_end = 3.0;
  s.solver.output_dt = 5e-4;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const std::string text = io::trajectory_csv(r.samples);
  ASSERT_GT(text.size(), 3u << 20);
  int pieces = 0;
  io::trajectory_csv_writer(r.samples)([&](std::string_view) { ++pieces; });
  EXPECT_GE(pieces, 3);

  const fs::path csv = dir_ / "trajectory.csv";
  io::write_files_atomically({{csv.string(), io::trajectory_csv_writer(r.samples)}});
  EXPECT_EQ(test::read_text(csv), text);
}

TEST(TrajectoryCsv, TheSameTextForAnyNumberOfThreads) {
  // 2.5 s at 1 ms: 2501 rows, ten pieces of 256 rows; one to seven threads
  Scenario s;
  s.solver.t_end = 2.5;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const std::string one = io::trajectory_csv(r.samples, 1);
  for (const int threads : {2, 3, 4, 7, 0}) {
    EXPECT_EQ(io::trajectory_csv(r.samples, threads), one) << threads << " threads";
    std::string streamed;
    io::trajectory_csv_writer(r.samples, threads)([&](std::string_view piece) { streamed += piece; });
    EXPECT_EQ(streamed, one) << threads << " threads";
  }
}

TEST(TrajectoryCsv, AnEmitThatFailsStopsEveryThread) {
  // the third piece cannot be written: the failure comes back, no thread is left waiting
  Scenario s;
  s.solver.t_end = 2.5;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  for (const int threads : {1, 2, 3}) {
    int calls = 0;
    auto emit = [&](std::string_view) {
      if (++calls == 3) throw std::runtime_error("disk full");
    };
    EXPECT_THROW(io::trajectory_csv_writer(r.samples, threads)(emit), std::runtime_error) << threads;
    EXPECT_EQ(calls, 3) << threads << " threads";
  }
}

TEST(TrajectoryCsv, EveryCellIsPrintfsTenDigitsOfItsValue) {
  // the rows against snprintf("%.10g") of every column, -0 as "0", NaN as an empty cell
  Scenario s;
  s.solver.t_end = 1.5;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  std::istringstream text(io::trajectory_csv(r.samples, 2));
  std::string line;
  std::getline(text, line);  // the header
  const std::vector<Column>& cols = trajectory_columns();
  for (const Sample& sample : r.samples) {
    ASSERT_TRUE(std::getline(text, line));
    std::string expected;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) expected += ',';
      const double v = cols[c].get(sample);
      char cell[64];
      std::snprintf(cell, sizeof cell, "%.10g", v == 0.0 ? 0.0 : v);
      if (std::isfinite(v)) expected += cell;
    }
    ASSERT_EQ(line, expected) << "t = " << sample.t;
  }
  EXPECT_FALSE(std::getline(text, line));
}

TEST_F(FileSet, AWriterThatFailsHalfWayLeavesNothing) {
  const fs::path a = dir_ / "a.txt", b = dir_ / "b.csv";
  io::ContentWriter failing = [](const std::function<void(std::string_view)>& emit) {
    emit("first piece\n");
    throw std::runtime_error("out of memory in the middle");
  };
  EXPECT_THROW(io::write_files_atomically({{a.string(), std::string("whole\n")}, {b.string(), failing}}),
               std::runtime_error);
  // neither file, and no temporary left in the directory
  EXPECT_TRUE(fs::is_empty(dir_)) << fs::directory_iterator(dir_)->path();
}

}  // namespace
}  // namespace jibsim
