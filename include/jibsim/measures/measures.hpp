// measures.hpp - every number a run reports about itself, each defined once.
//
// A measure is one named scalar of a run in SI units: the largest sway, the cycle
// time, the peak |pressure| of cylinder 2, the mean rate over the paper's window...
// Each has one function here, and measure_table() lists them all with unit,
// one-line definition and the outputs that carry them (docs/MEASURES.md prints the
// same table). The names are the vocabulary of every output: summary.json
// "measures", the CSV headers (`name[unit]`), study.csv and the optimiser's
// objective terms use them verbatim; a per-cylinder name ends in the cylinder's
// number (peak_pressure1).
//
// Valve instants. A sample taken at the very instant a spool starts to open or
// ends closing (at_valve_instant) holds the paper's model's jump of (23): Pn A at
// zero rod speed, or the braking spike of a rod still moving as its flow vanishes.
// It lasts microseconds and moves no state. The rule, for every measure alike:
// extremes of quantities that jump there (pressures, forces, accelerations, joint
// reactions, rope tension, chamber pressures and flows) leave such samples out;
// the states (sway, pose) are continuous and take every sample; window means and
// values at a stated instant (start_pressure at t = 0, final values) take the
// samples as they are.
//
// In continuous time. A run's measures are taken during the integration, not from
// its output samples (MeasureAccumulator): the simulator feeds every CVODE step, and
// the accumulator evaluates the solver's interpolating polynomial inside it. An
// extreme is the best over the step's ends and its midpoint, refined by a bounded
// 1-D search (Brent's method) wherever the parabola through those three points puts a
// new running extreme inside the step; a first instant (rope slack, first relief,
// the start of the settled stretch) is found by bisection between the evaluated
// points around it; the window means by Simpson's rule on each step (three-point
// Gauss-Legendre on the steps the window's ends cut); the window's end values and
// the valve close times (corners of the schedules, where CVODE stops) are exact
// points. So the measures do not depend on solver.output_dt. The valve-instant rule
// is the same in continuous time: a point whose opening is below kInstantOpening
// while the valve passes flow is left out of the extremes of jumping quantities
// (the jump of (23) is a single instant: just after it the pressure is continuous).
// The functions of single measures below take samples as points, linear between
// them, through the same trackers; measure_run feeds samples to the accumulator when
// a result carries no measures of its own (a trajectory built by hand, a file).
//
// Absent measures. A measure the run does not reach (no valve closes, the run ends
// before the window, the rope never goes slack, loads not sampled) is absent with
// a reason, never a number from another definition; Measures::value gives NaN for
// it, and writers put null in JSON and an empty field in CSV.
//
// The functions are pure functions of the samples, the scenario and the energy
// account, thread-safe; a MeasureAccumulator belongs to one run (one thread).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/ode/sample.hpp"

namespace jibsim {

// ---------------------------------------------------------------------------------------
// the table

/// The outputs that carry a measure, as bits.
enum MeasureOutput : unsigned {
  kInSummary = 1u << 0,   ///< summary.json "measures" (and the report)
  kInSweep = 1u << 1,     ///< sweep results.csv / journal.csv
  kInStudy = 1u << 2,     ///< study.csv and study.json
  kInOptimize = 1u << 3,  ///< optimize --objective terms, convergence.csv, comparison.csv
};

/// What a measure needs from the run beyond states, forces and pressures.
enum class MeasureNeeds {
  states,  ///< any samples (also SimulationOptions::sample_loads = false)
  loads,   ///< joint reactions and rope tension (SimulationOptions::sample_loads)
  energy,  ///< the energy account (SimulationOptions::energy_account)
  chart,   ///< not a run's: the load chart of the scenario's crane (charts.hpp), the
           ///< design measures of `jibsim optimize`; measure_run leaves them absent
};

/// One row of the vocabulary.
struct MeasureInfo {
  std::string name;        ///< e.g. "peak_pressure1"
  std::string unit;        ///< SI, "1" for a ratio
  std::string definition;  ///< one line for people
  unsigned outputs;        ///< MeasureOutput bits
  MeasureNeeds needs;
  /// Only a scenario with a [slewing] table has it (docs/MODEL.md Part III): the
  /// outputs of a planar run leave it out.
  bool slewing = false;
  /// Only a scenario on the load-sensing supply has it (docs/MODEL.md Part V): the
  /// outputs of a constant-pressure run leave it out.
  bool load_sensing = false;
  /// Only a scenario with a [vehicle] table has it (docs/MODEL.md Part IV).
  bool vehicle = false;
};
/// The measure is one of the scenario's: the planar ones of every run, the slewing
/// crane's of its runs, the vehicle's of a run with a [vehicle] table, the load-sensing
/// supply's only on that supply.
inline bool measure_applies(const MeasureInfo& m, const Scenario& s) {
  return (!m.slewing || s.slewing.enabled) && (!m.vehicle || s.vehicle.enabled) &&
         (!m.load_sensing || s.crane.hydraulics.load_sensing());
}

/// Every measure, in the order outputs list them.
const std::vector<MeasureInfo>& measure_table();
/// Index of a name in measure_table(), -1 when it is not a measure.
int measure_index(std::string_view name);

/// The CSV header of a column: `name[unit]` (docs/MEASURES.md), e.g. "p1[Pa]".
std::string unit_header(std::string_view name, std::string_view unit);

/// The window of the paper's steady values: the motion after the 0.1 s opening
/// ramp and before the links slow down [s].
struct TimeWindow {
  double start, end;  ///< [s]
};
inline constexpr TimeWindow kPaperWindow{0.2, 0.4};

// ---------------------------------------------------------------------------------------
// one function per measure

/// An opening below this, while the valve passes flow, is a valve instant: little
/// more than the flow floor passes. Not 0: a grid time that rounding puts a few
/// 1e-11 s before the end of a closing ramp sees an opening of 1e-11 and the
/// spike (7.6 MPa against 5.6 MPa in cylinder 2 of the paper's motion closed at
/// targets); 1e-6 is 0.1 us of a 0.1 s ramp [-].
inline constexpr double kInstantOpening = 1e-6;
/// The sample is at the instant a spool starts to open or ends closing.
bool at_valve_instant(const Sample& m);

/// An extreme with its time; both NaN when no sample qualifies.
struct Peak {
  double value = std::numeric_limits<double>::quiet_NaN();
  double t = std::numeric_limits<double>::quiet_NaN();  ///< [s]
};

/// largest |nu| [rad] and its time, over every sample.
Peak largest_sway(const std::vector<Sample>& samples);

/// Valve i's spool opening in the sample [1]: opening[i] for a cylinder, opening_slew
/// for the slew valve (NaN in the planar model, where there is none).
double valve_opening(const Sample& m, int i);
/// Every valve the crane has is closed (opening 0) in the sample.
bool all_valves_closed(const Sample& m);

/// The instant valve i (0 to kValves - 1) is shut for good [s]: the end of its closing ramp,
/// found from the last two samples on the ramp (exact for a linear ramp), else the
/// first sample after it is closed; NaN while it is open at the last sample;
/// `if_never` when it never opened or does not exist (the slew valve of a planar crane).
double valve_close_time(const std::vector<Sample>& samples, int i, double if_never = 0.0);
/// The instant after which every valve stays closed, the largest valve_close_time
/// (0 when no valve ever opens) [s]; NaN when one is open at the end or there are
/// no samples.
double cycle_time(const std::vector<Sample>& samples);

/// Swing amplitude of the cargo from its energy with the boom held:
/// acos(cos nu - l3 nu_dot^2 / (2 g)) [rad], the pendulum's energy integral with
/// the tip still (docs/MEASURES.md); meaningful only while every valve is closed.
double sway_amplitude(double l3, double g, double nu, double nu_dot);
/// sway_amplitude at the last sample, NaN unless it lies at or after cycle_time [rad].
double residual_sway_amplitude(const Crane& crane, const std::vector<Sample>& samples, double cycle_time);
/// Largest |nu| over the samples at or after cycle_time [rad], NaN if cycle_time is.
double residual_sway_peak(const std::vector<Sample>& samples, double cycle_time);

/// Closed-loop control (docs/CONTROL.md). The distance of the boom tip from the
/// commanded tip position, the path's point at the sample's time [m]; NaN unless
/// control.law = tip (the trajectory's tip_error column).
double tip_error(const Sample& m);
/// Largest tip_error and its time; NaN unless control.law is tip [m, s].
Peak tip_error_max(const ControlSettings& control, const std::vector<Sample>& samples);
/// Root mean square of tip_error over the run, trapezoidal rule in time; NaN unless
/// control.law is tip or with fewer than two samples [m].
double tip_error_rms(const ControlSettings& control, const std::vector<Sample>& samples);
/// The first sample time from which every later sample is within control.settle_tolerance
/// of the final command: the tip's distance from the path's last point (tip law, not
/// before the path's last time), the largest distance of alpha, gamma = beta - alpha and
/// u3 from their targets (joint law) [s]. NaN for open loop, or when the last sample is
/// outside the band.
double settling_time(const ControlSettings& control, const std::vector<Sample>& samples);
/// The end of a controlled run's commanded motion, from which its residual sway counts:
/// the path's last time (tip; NaN when the run ends before it), settling_time (joint) [s].
double controlled_motion_end(const ControlSettings& control, const std::vector<Sample>& samples);

/// Largest |value| over the samples outside valve instants, and its time.
Peak peak_abs(const std::vector<Sample>& samples, double (*get)(const Sample&, int), int i);
/// Largest / smallest value over the samples outside valve instants, and its time.
Peak max_of(const std::vector<Sample>& samples, double (*get)(const Sample&, int), int i);
Peak min_of(const std::vector<Sample>& samples, double (*get)(const Sample&, int), int i);

/// largest |p_i| and its time [Pa, s]
Peak peak_pressure(const std::vector<Sample>& samples, int i);
/// largest |F_i| and its time [N, s]
Peak peak_force(const std::vector<Sample>& samples, int i);
/// largest |R_O|, |R_E| and their times [N, s]
Peak peak_reaction_O(const std::vector<Sample>& samples);
Peak peak_reaction_E(const std::vector<Sample>& samples);
/// First sample outside valve instants with a negative rope tension [s], NaN if none.
double rope_slack_time(const std::vector<Sample>& samples);
/// First sample with a relief valve of cylinder i open [s], NaN if none.
double first_relief_time(const std::vector<Sample>& samples, int i);

/// The static holding forces at a pose: every valve closed, the cargo hanging
/// still below the tip [N].
std::array<double, 3> holding_forces(const Scenario& s, double alpha, double beta, double u3);
/// |R_O| and |R_E| at the start pose at rest, every valve closed [N].
std::array<double, 2> static_reactions(const Scenario& s);

// ---------------------------------------------------------------------------------------

/// Value of a column at time t by linear interpolation between samples, NaN outside.
double interpolate(const std::vector<Sample>& samples, double (*get)(const Sample&), double t);
/// Mean of a column over the window by the trapezoidal rule on the samples (every
/// sample), NaN when the samples do not cover the window.
double window_mean(const std::vector<Sample>& samples, double (*get)(const Sample&), TimeWindow w);
/// Mean rate of a coordinate over the window, its change divided by the window's
/// length, NaN when the samples do not cover the window.
double window_rate(const std::vector<Sample>& samples, double (*position)(const Sample&), TimeWindow w);

// ---------------------------------------------------------------------------------------
// all of them for one run

/// The measures of one run, by name or by index into measure_table().
class Measures {
 public:
  Measures();
  /// Sets a value; a non-finite value is absent with `reason_if_nan`.
  void set(std::string_view name, double value, std::string_view reason_if_nan);
  void set_absent(std::string_view name, std::string_view reason);
  /// SI value, NaN when absent. Asserts that the name is a measure.
  double value(std::string_view name) const;
  double value(std::size_t index) const { return values_[index]; }
  /// Why it is absent; empty when present.
  const std::string& absent_reason(std::string_view name) const;
  const std::string& absent_reason(std::size_t index) const { return reasons_[index]; }
  bool present(std::size_t index) const { return reasons_[index].empty(); }

 private:
  std::vector<double> values_;
  std::vector<std::string> reasons_;
};

/// What the run sampled, so that measures it could not take are absent with a
/// reason instead of a number.
struct MeasureRequest {
  bool loads = true;   ///< the samples carry joint reactions and rope tension
  bool energy = true;  ///< the result carries the energy account
  std::string not_computed = "not computed";  ///< reason for the measures left out
};


}  // namespace jibsim
