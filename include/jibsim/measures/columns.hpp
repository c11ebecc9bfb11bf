// columns.hpp - the trajectory's columns (the rows of trajectory.csv: every output of a
// Sample by name and unit) and their extremes over a run.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "jibsim/ode/sample.hpp"

namespace jibsim {

/// The feature of a scenario a column belongs to: a scenario's trajectory.csv has the
/// planar columns, then one group per feature it has, in this order.
enum class ColumnGroup {
  planar,   ///< every scenario
  slewing,  ///< a scenario with a [slewing] table (docs/MODEL.md Part III)
  load_sensing,  ///< a scenario on the load-sensing supply (docs/MODEL.md Part V)
  vehicle,  ///< a scenario with a [vehicle] table (docs/MODEL.md Part IV): one reaction per support
  /// a scenario with a counterbalance valve (docs/MODEL.md §19a): one opening per such cylinder
  counterbalance,
};

/// One output column: its name, unit and accessor.
struct Column {
  std::string name;
  const char* unit;
  std::function<double(const Sample&)> get;
  /// The column jumps at valve instants (pressures, forces, accelerations, loads):
  /// its extremes leave those samples out (measures.hpp).
  bool jumps = false;
  /// Only a run under control.law = tip has it (docs/CONTROL.md); elsewhere NaN, an
  /// empty field in trajectory.csv.
  bool tip_law_only = false;
  ColumnGroup group = ColumnGroup::planar;
};
/// Every trajectory.csv column of the planar crane in order, `time` first.
const std::vector<Column>& trajectory_columns();
/// The columns of the scenario's trajectory.csv: trajectory_columns(), then the group of
/// each feature the scenario has (ColumnGroup). The list lives as long as the program.
const std::vector<Column>& trajectory_columns(const Scenario& s);
/// The column named `name` among every column a trajectory.csv can have, or null.
const Column* find_column(std::string_view name);

struct Extremum {
  double min, t_min, max, t_max;
};
/// Min and max of every column of trajectory_columns(), with their times; a column
/// that jumps at valve instants leaves those samples out.
std::vector<Extremum> column_extremes(const std::vector<Sample>& samples);
/// The same over the columns `cols` (trajectory_columns(s) of the run's scenario).
std::vector<Extremum> column_extremes(const std::vector<Sample>& samples, const std::vector<Column>& cols);

}  // namespace jibsim
