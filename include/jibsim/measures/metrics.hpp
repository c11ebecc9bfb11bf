// metrics.hpp - the trajectory's columns and their extremes, the paper's table
// (reported values beside the measures of measures.hpp) and the model's warnings.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "jibsim/ode/sample.hpp"

namespace jibsim {

class Measures;  // measures.hpp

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

/// One row of the paper's table: a measure beside the value the paper reports.
struct PaperRow {
  std::string quantity;   ///< for people
  std::string measure;    ///< the measure's name (measures.hpp)
  std::string unit;       ///< SI
  double reported;        ///< read off the paper's Fig. 4-7 (docs/MODEL.md §11)
  double computed;        ///< the measure; NaN when it is absent
  double at_time;         ///< time of the computed value where meaningful, else NaN [s]
  std::string role;       ///< "calibrated" (an input) or "predicted"
};

/// The paper's table on the measures of a run: the mean rates and pressures over
/// kPaperWindow, the start pressures and the largest sway with its time.
std::vector<PaperRow> paper_table(const Measures& m);

/// Gauge pressure of absolute vacuum [Pa]: the chamber pressures are gauge, like Pn.
inline constexpr double kVacuumGauge = -kAtmosphericPressure;

/// Conditions of a run the model does not cover, one sentence each: a chamber of the
/// compressible model below absolute vacuum (no cavitation is modelled), a slack rope
/// (the model assumes it taut). Empty when there are none.
std::vector<std::string> model_warnings(const Scenario& s, const Measures& m);

}  // namespace jibsim
