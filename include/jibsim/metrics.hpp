// metrics.hpp - numbers people read off a run: extremes of every output and
// the paper's table (reported values beside computed ones).
#pragma once

#include <array>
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
  double reported;        ///< read off the paper's Fig. 4-7 (docs/MODEL.md §11)
  double computed;        ///< NaN when the run did not reach the window
  double at_time;         ///< time of the computed value where meaningful, else NaN [s]
  std::string role;       ///< "calibrated" (an input) or "predicted"
};

/// Steady rates as means over [window_start, window_end], start pressures (at
/// t = 0 once the valves open), steady pressures (means over the window), and the
/// largest |nu| with its time.
std::vector<PaperRow> paper_table(const std::vector<Sample>& samples, double window_start = 0.2,
                                  double window_end = 0.4);

/// Loads of one run: what a designer checks against the steel and the hydraulics.
struct CylinderLoads {
  double peak_force, t_peak_force;        ///< largest |F_i| and its time [N, s]
  double peak_pressure, t_peak_pressure;  ///< largest p_i and its time [Pa, s]
  double holding_before;  ///< static holding force at the start pose, cargo hanging still [N]
  double holding_after;   ///< the same at the final pose [N]
  double dynamic_coefficient;  ///< peak |F_i| / |holding_before| [-]
};
struct LoadSummary {
  std::array<CylinderLoads, 3> cylinders;
  double peak_reaction_O, t_peak_reaction_O;  ///< largest |R_O| [N, s]
  double static_reaction_O;                   ///< |R_O| of the start pose at rest [N]
  double peak_reaction_E, t_peak_reaction_E;  ///< largest |R_E| [N, s]
  double static_reaction_E;                   ///< |R_E| of the start pose at rest [N]
  double min_rope_tension, max_rope_tension;  ///< [N]
  /// First time the rope tension is negative [s], NaN if never: the model assumes a
  /// taut rope, so results after it are not physical.
  double t_rope_slack;
  double largest_sway, t_largest_sway;        ///< largest |nu| [rad, s]
  /// Time after which every valve stays closed [s]; NaN when some valve is open at the end.
  double t_all_closed;
  /// Largest |nu| after t_all_closed [rad] (NaN if never all closed).
  double residual_sway;
  /// Swing amplitude of the cargo at the end of the run from its energy with the
  /// boom held, acos(cos nu - l3 nu_dot^2 / (2 g)) [rad]; NaN while a valve is open.
  double residual_amplitude;
  double max_outreach, final_outreach;  ///< cargo x from the pivot O [m]
  double max_height, final_height;      ///< cargo y from the pivot O [m]
};

/// The static holding forces at a pose: every valve closed, the cargo hanging
/// still below the tip [N].
std::array<double, 3> holding_forces(const Scenario& s, double alpha, double beta, double u3);

/// Loads over a run (needs the samples). Peaks leave out samples taken at the very
/// instant a spool starts to open or ends closing: they hold the model's jump to
/// Pn A or its braking spike, which last microseconds.
LoadSummary load_summary(const Scenario& s, const SimulationResult& r);

/// The two chambers of one cylinder over a run (docs/HYDRAULICS.md §5), from the
/// samples; for the paper's model its equivalents (the working chamber at p).
struct ChamberSummary {
  double peak_pa, t_peak_pa, peak_pb, t_peak_pb;  ///< largest pressures, gauge [Pa, s]
  double min_pa, t_min_pa, min_pb, t_min_pb;      ///< smallest pressures, gauge [Pa, s]
  double peak_relief_flow;  ///< largest relief flow of both sides [m^3/s]
  double t_first_relief;    ///< first sample with a relief open [s], NaN if none opened
};
struct HydraulicSummary {
  std::array<ChamberSummary, 3> cylinders;
};

/// Gauge pressure of absolute vacuum [Pa]: the chamber pressures are gauge, like Pn.
inline constexpr double kVacuumGauge = -kAtmosphericPressure;

/// The chambers over a run; like load_summary it leaves out the samples at the very
/// instant a spool starts to open or ends closing (the paper's model jumps there).
HydraulicSummary hydraulic_summary(const Scenario& s, const SimulationResult& r);

/// Conditions of a run the model does not cover, one sentence each: a chamber of the
/// compressible model below absolute vacuum (no cavitation is modelled), a slack rope
/// (the model assumes it taut). Empty when there are none.
std::vector<std::string> model_warnings(const Scenario& s, const LoadSummary& loads,
                                        const HydraulicSummary& chambers);

/// Mean of a column over [t_a, t_b] by the trapezoidal rule on the samples, NaN
/// when the samples do not cover the window.
double window_mean(const std::vector<Sample>& samples, double (*get)(const Sample&), double t_a,
                   double t_b);

/// Value of a column at time t by linear interpolation between samples, NaN outside.
double interpolate(const std::vector<Sample>& samples, double (*get)(const Sample&), double t);

}  // namespace jibsim
