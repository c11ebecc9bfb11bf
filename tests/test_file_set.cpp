// test_file_set.cpp - output files written as a set, including streamed content:
// the streamed trajectory equals its text, and a writer that fails half-way leaves
// neither its file nor any other file of the set behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/file_set.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/simulate.hpp"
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
