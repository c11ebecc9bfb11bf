// columns.hpp - the trajectory's columns (the rows of trajectory.csv: every output of a
// Sample by name and unit) and their extremes over a run.
#pragma once

#include <string>
#include <vector>

#include "jibsim/ode/sample.hpp"

namespace jibsim {

/// One output column: its name, unit and accessor.
struct Column {
  const char* name;
  const char* unit;
  double (*get)(const Sample&);
  /// The column jumps at valve instants (pressures, forces, accelerations, loads):
  /// its extremes leave those samples out (measures.hpp).
  bool jumps = false;
  /// Only a run under control.law = tip has it (docs/CONTROL.md); elsewhere NaN, an
  /// empty field in trajectory.csv.
  bool tip_law_only = false;
};
/// Every trajectory.csv column in order, `time` first.
const std::vector<Column>& trajectory_columns();

struct Extremum {
  double min, t_min, max, t_max;
};
/// Min and max of every column of trajectory_columns(), with their times; a column
/// that jumps at valve instants leaves those samples out.
std::vector<Extremum> column_extremes(const std::vector<Sample>& samples);

}  // namespace jibsim
