// metrics.hpp - numbers people read off a run: extremes of every output and
// the paper's table (reported values beside computed ones).
#pragma once

#include <string>
#include <vector>

#include "jibsim/simulate.hpp"

namespace jibsim {

/// One output column: its name, unit and accessor.
struct Column {
  const char* name;
  const char* unit;
  double (*get)(const Sample&);
};
/// Every trajectory.csv column in order, `time` first.
const std::vector<Column>& trajectory_columns();

struct Extremum {
  double min, t_min, max, t_max;
};
/// Min and max of every column of trajectory_columns(), with their times.
std::vector<Extremum> column_extremes(const std::vector<Sample>& samples);

/// One row of the paper's table.
struct PaperRow {
  std::string quantity;
  std::string unit;
  double reported;        ///< read off the paper's Fig. 4-7 (MODEL-NOTES)
  double computed;        ///< NaN when the run did not reach the window
  double at_time;         ///< time of the computed value where meaningful, else NaN [s]
  std::string role;       ///< "calibrated" (an input) or "predicted"
};

/// Steady rates as means over [window_start, window_end], start pressures (at
/// t = 0 once the valves open), steady pressures (means over the window), and the
/// largest |nu| with its time.
std::vector<PaperRow> paper_table(const std::vector<Sample>& samples, double window_start = 0.2,
                                  double window_end = 0.4);

/// Mean of a column over [t_a, t_b] by the trapezoidal rule on the samples, NaN
/// when the samples do not cover the window.
double window_mean(const std::vector<Sample>& samples, double (*get)(const Sample&), double t_a,
                   double t_b);

/// Value of a column at time t by linear interpolation between samples, NaN outside.
double interpolate(const std::vector<Sample>& samples, double (*get)(const Sample&), double t);

}  // namespace jibsim
