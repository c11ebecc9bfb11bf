// metrics.hpp - the trajectory's columns and their extremes, the paper's table
// (reported values beside the measures of measures.hpp) and the model's warnings.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "jibsim/simulate.hpp"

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

/// The loads of one run in the shape the optimiser reads (src/optimize.cpp), every
/// field a measure of measure_run (measures.hpp) under its vocabulary name.
struct CylinderLoads {
  double peak_force, t_peak_force;        ///< peak_force_i, t_peak_force_i [N, s]
  double peak_pressure, t_peak_pressure;  ///< peak_pressure_i (largest |p_i|) [Pa, s]
  double holding_before;       ///< holding_force_before_i [N]
  double holding_after;        ///< holding_force_after_i [N]
  double dynamic_coefficient;  ///< dynamic_coefficient_i [-]
};
struct LoadSummary {
  std::array<CylinderLoads, 3> cylinders;
  double static_reaction_O, static_reaction_E;  ///< [N]
  double largest_sway;        ///< [rad]
  double t_all_closed;        ///< cycle_time [s], NaN when absent
  double residual_sway;       ///< residual_sway_peak [rad], NaN when absent
  double residual_amplitude;  ///< residual_sway_amplitude [rad], NaN when absent
  double final_outreach, final_height;  ///< [m]
};
/// The LoadSummary view of measure_run(s, r).
LoadSummary load_summary(const Scenario& s, const SimulationResult& r);

/// Gauge pressure of absolute vacuum [Pa]: the chamber pressures are gauge, like Pn.
inline constexpr double kVacuumGauge = -kAtmosphericPressure;

/// Conditions of a run the model does not cover, one sentence each: a chamber of the
/// compressible model below absolute vacuum (no cavitation is modelled), a slack rope
/// (the model assumes it taut). Empty when there are none.
std::vector<std::string> model_warnings(const Scenario& s, const Measures& m);

// the measure functions sweep.cpp and optimize.cpp call, declared as in measures.hpp
// until they read the measures themselves
/// window_mean over [t_a, t_b] (measures.hpp).
double window_mean(const std::vector<Sample>& samples, double (*get)(const Sample&), double t_a, double t_b);
double interpolate(const std::vector<Sample>& samples, double (*get)(const Sample&), double t);
std::array<double, 3> holding_forces(const Scenario& s, double alpha, double beta, double u3);

}  // namespace jibsim
