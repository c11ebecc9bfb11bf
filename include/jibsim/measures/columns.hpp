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
  /// Only a scenario with a [slewing] table has it (docs/MODEL.md Part III).
  bool slewing = false;
};
/// Every trajectory.csv column of the planar crane in order, `time` first.
const std::vector<Column>& trajectory_columns();
/// The columns of the scenario's trajectory.csv: trajectory_columns(), then for a
/// scenario with a [slewing] table the slewing crane's columns.
const std::vector<Column>& trajectory_columns(const Scenario& s);

struct Extremum {
  double min, t_min, max, t_max;
};
/// Min and max of every column of trajectory_columns(), with their times; a column
/// that jumps at valve instants leaves those samples out.
std::vector<Extremum> column_extremes(const std::vector<Sample>& samples);
/// The same over the columns `cols` (trajectory_columns(s) of the run's scenario).
std::vector<Extremum> column_extremes(const std::vector<Sample>& samples, const std::vector<Column>& cols);

}  // namespace jibsim
