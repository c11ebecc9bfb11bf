// optimize.hpp - valve timing and crane design optimisation:
// per-valve start times, opening and closing ramps, opening levels and close-target
// shifts, and any number of the crane, linkage or cylinder tables of the scenario
// (linkage.OB, crane.l1, cylinder1.area, ...), chosen by NLopt so that the cargo
// reaches a target pose with the least residual sway (or another objective), within
// pressure and pose constraints, or so that the load chart is best.
//
// Design variables. A scenario key is set in the base scenario as --set would set it
// (with_numbers: its checks, J1-J3 following the lengths and masses); its bounds lie
// within the key's plausible range (plausible_ranges.hpp). A candidate the scenario
// checks refuse (a stroke that no longer holds the start pose, ...) or whose start pose
// lies outside the chart's working range (past the toggle, a linkage that does not
// close) is a failed evaluation with the reason in its note, never an error.
//
// Design objectives. The measures of kind MeasureNeeds::chart (measures.hpp):
// full_outreach_capacity [kg] and working_range_peak_pressure [Pa], of the load chart
// (charts.hpp) of the candidate over `chart_grid`. The objective is always minimised:
// a measure better when larger (full_outreach_capacity, the only one) takes a negative
// weight, e.g. -1e-3*full_outreach_capacity, every other a weight >= 0. The dynamic
// coefficient of the standard move is the run measure largest_dynamic_coefficient of
// the move every candidate is simulated for. An objective of design measures alone,
// without a pressure limit, simulates nothing: the pose constraints are then met by
// definition (-1) and the run's measures are absent.
//
// Every candidate is one scenario: the base crane and start pose, each valve
// opened toward the target at `start` over `open_ramp` to `level`, and closed by a
// TargetClose on its own coordinate (cylinder 1 on alpha*, cylinder 2 on
// u2* = U2(beta* - alpha*), cylinder 3 on u3*, each plus `close_shift`) over
// `close_ramp`. Reaching the pose is therefore structural; the final pose is still
// checked against a tolerance, because a closing ramp lets each link run on past
// its target by about rate * ramp / 2. On the slewing crane (a [slewing] table) the
// slew valve runs the scenario's own slew schedule (target_move.hpp,
// slew_schedule_from) started at `slewing.start`, its one decision variable; the
// slewing crane's measures are objective terms there.
//
// Constraints are g <= 0, scaled to be dimensionless: peak pressure / limit - 1
// and |final - target| / tolerance - 1 for alpha, beta and u3. COBYLA and ISRES
// take them as NLopt inequality constraints; the other methods minimise the
// objective plus kPenaltyWeight * sum(max(g, 0)). A candidate whose run ends early
// or whose valves do not all close before t_end is "failed": objective
// kFailedObjective and every constraint +1 (NLopt sees twice the largest |objective| of
// the start instead when that is larger, so that a failure never looks better).
//
// Multi-start: start 0 is the given initial point (the box centre by default),
// the others are uniform in the box from a counter-based generator of the seed.
// Each start runs whole on one thread with its own NLopt instance and NLopt seed,
// so a run with an evaluation budget is reproducible whatever the thread count.
// Everything is SI; bad options throw InputError("optimize", KEY, value, reason) with
// KEY the option's name in Options (and in the [optimize] table of a problem file).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "jibsim/studies/charts.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jibsim/model/target_move.hpp"

namespace jibsim::optimize {

/// The timing of one valve.
struct ValveTiming {
  double start = 0.0;        ///< time the spool starts to open [s]
  double open_ramp = 0.1;    ///< opening time of the spool [s]
  double close_ramp = 0.1;   ///< closing time once the target is crossed [s]
  double level = 1.0;        ///< spool opening held between the ramps, (0, 1] [-]
  double close_shift = 0.0;  ///< close target minus the target coordinate [rad or m]
};
/// The paper's simultaneous opening: every valve as ValveTiming{}. The cylinders'
/// valves, then the slew's (kSlewValve), of which only `start` is used: the slew runs
/// the scenario's schedule from it.
using Timings = std::array<ValveTiming, kValves>;

/// Which field of a ValveTiming a decision variable sets.
enum class Parameter { start, open_ramp, close_ramp, level, close_shift };
const char* to_string(Parameter p);

/// One decision variable: `NAME=LO:HI` or `NAME=LO:HI:X0`, NAME a valve's parameter
/// (cylinderN.PARAM) or a number of the scenario's crane, linkage or cylinder tables.
struct Variable {
  int cylinder = 0;  ///< 0, 1, 2, or kSlewValve for slewing.start (a valve's parameter)
  Parameter parameter = Parameter::start;
  std::string key;   ///< the scenario key ("linkage.OB"); empty for a valve's parameter
  double lo = 0.0, hi = 0.0;
  double x0 = 0.0;        ///< initial value of start 0
  bool has_x0 = false;    ///< false: the centre of [lo, hi]
  std::string spec;       ///< as given
  bool timing() const { return key.empty(); }  ///< a valve's parameter
  std::string name() const;  ///< "cylinder1.start", "linkage.OB"
};

/// Parses a variable spec; bad syntax, an unknown name, lo >= hi, non-finite numbers
/// or bounds outside the range of the parameter throw InputError("optimize", "vary",
/// spec, ...). Valve ranges: start in [0, 60] s, ramps in [1e-3, 10] s, level in (0, 1],
/// close_shift within +-0.5 (rad or m); a scenario key's: its plausible range. The
/// scenario keys are the numbers of [crane], [linkage] and [cylinderN] as
/// numeric_keys() names them, without the points of a list (the spools are the
/// timings').
Variable parse_variable(const std::string& spec);

/// "cylinder1.start", "slewing.start": the name of a parameter of one valve.
std::string parameter_name(int cylinder, Parameter p);

/// A parameter held at a value other than the baseline's: `cylinderN.PARAM=VALUE`.
struct Fixed {
  int cylinder = 0;  ///< 0, 1, 2, or kSlewValve
  Parameter parameter = Parameter::start;
  double value = 0.0;
  std::string spec;          ///< as given
  std::string name() const;  ///< "cylinder3.level"
};
/// Parses a fixed-value spec; same ranges as parse_variable; throws
/// InputError("optimize", "fix", spec, ...).
Fixed parse_fixed(const std::string& spec);
/// Sets the fixed value in the timings.
void apply_fixed(const Fixed& f, Timings& timings);

/// The objective, minimised: a weighted sum of measures (measures.hpp, docs/MEASURES.md), by
/// their names and in SI: those of measure_names(), e.g. residual_sway_amplitude,
/// largest_sway [rad], cycle_time [s], largest_peak_pressure, peak_pressure1..3 [Pa],
/// largest_dynamic_coefficient, dynamic_coefficient1..3 [-]. The older names
/// residual_sway, residual_peak, peak_pressure (MPa) and dynamic_coefficient are refused
/// with the new name. Weights are >= 0, except that a measure better when larger
/// (maximised(), full_outreach_capacity) needs a weight < 0; a bare `-NAME` is -1*NAME.
struct Term {
  double weight = 1.0;
  std::string name;
  std::size_t measure = 0;  ///< index of `name` in measure_table()
};
struct Objective {
  std::vector<Term> terms;
  std::string text;  ///< as given
};
/// "residual_sway_amplitude" or "1*residual_sway_amplitude+0.1*cycle_time"; throws
/// InputError("optimize", "objective", text, ...).
Objective parse_objective(const std::string& text);
/// The measures the objective maximises with a negative weight: full_outreach_capacity.
bool maximised(std::string_view measure);
/// The names parse_objective accepts: the measures of measure_table() that the
/// optimiser's outputs carry (kInOptimize), in the table's order.
const std::vector<std::string>& measure_names();

/// NLopt algorithms offered: local (derivative-free) cobyla (default), bobyqa,
/// neldermead, sbplx; global isres, direct (DIRECT-L), crs (CRS2 with local mutation).
enum class Method { cobyla, bobyqa, neldermead, sbplx, isres, direct, crs };
/// The methods' names, in the order of Method.
const std::vector<std::string>& method_names();
const char* to_string(Method m);
/// "cobyla" -> Method::cobyla; throws InputError("optimize", "method", text, ...).
Method parse_method(const std::string& text);
bool is_global(Method m);
/// true for methods that take the constraints natively (cobyla, isres).
bool takes_constraints(Method m);

/// The target pose.
struct TargetPose {
  double alpha = 0.0, beta = 0.0, u3 = 0.0;  ///< [rad, rad, m]
};

struct Options {
  std::vector<Variable> variables;
  Timings fixed;                 ///< values of every parameter not varied
  Objective objective = parse_objective("residual_sway_amplitude");
  Method method = Method::cobyla;
  /// Target: where the simultaneous opening (every valve opened over 0.1 s at t = 0,
  /// the paper's motion) is at target_time, unless `target` is given.
  double target_time = 5.0;
  bool has_target = false;
  TargetPose target;
  double max_pressure = 0.0;     ///< pressure limit [Pa]; 0: none
  /// Final-pose tolerances for alpha, beta [rad] and u3 [m].
  std::array<double, 3> pose_tolerance{0.02, 0.02, 0.02};
  double settle = kSettleTime;   ///< run time beyond the latest possible close [s]
  double t_end = 0.0;            ///< end of every run [s]; 0: from the bounds and settle
  int starts = 4;                ///< multi-start count
  int threads = 0;               ///< 0: min(starts, hardware threads)
  std::uint64_t seed = 0;
  long max_evals = 400;          ///< total simulations over all starts; split evenly
  double max_time = 0.0;         ///< wall-time budget [s]; 0: none
  double xtol = 1e-4;            ///< stop when a step is below xtol * (hi - lo)
  /// The load chart's grid of the design measures (charts.hpp; jibsim chart load's default).
  ChartGrid chart_grid;
  /// Polled in every evaluation; when true every start stops. May be null.
  const volatile bool* stop_flag = nullptr;
  /// Called after every evaluation with (evaluations done, budget, best objective
  /// so far or NaN), from one thread at a time.
  std::function<void(long, long, double)> progress;
};

/// Options laid over a base problem (a problem file's options, or the defaults):
/// what the command line or a Python call gives on top of it (docs/STUDIES.md §3.7,
/// "Problem files"). An option left empty keeps the base's value.
struct OptionOverrides {
  /// "NAME=LO:HI[:X0]": replaces the base's variable of that name, or adds one.
  std::vector<std::string> vary;
  /// "NAME=VALUE": holds the parameter, taking it out of the base's variables;
  /// a name also in `vary` is refused.
  std::vector<std::string> fix;
  std::optional<std::string> objective, method;
  /// Either sets the target pose: target_time alone the base motion at that time,
  /// target the pose itself.
  std::optional<double> target_time;
  std::optional<TargetPose> target;
  std::optional<double> max_pressure;               ///< [Pa]
  std::optional<std::array<double, 3>> pose_tolerance;  ///< [rad, rad, m]
  std::optional<double> settle, t_end, max_time, xtol;  ///< [s, s, s, -]
  std::optional<int> starts, threads;
  std::optional<std::uint64_t> seed;
  std::optional<long> max_evals;
  std::optional<ChartGrid> chart_grid;
};

/// `base` with the overrides laid over it. `replaced`, when given, receives the keys
/// of problem_keys() (io/problem_toml.hpp) whose base value the overrides replaced;
/// both target keys when either target option is given. Throws InputError("optimize",
/// "vary" / "fix" / "objective" / "method", ...) for a bad specification.
Options layered_options(Options base, const OptionOverrides& overrides,
                        std::set<std::string>* replaced = nullptr);

inline constexpr double kPenaltyWeight = 10.0;
inline constexpr double kFailedObjective = 1e3;
/// Constraint names, in the order of Evaluation::constraints.
inline constexpr std::array<const char*, 4> kConstraintNames{"pressure", "pose_alpha",
                                                             "pose_beta", "pose_u3"};

/// One evaluated candidate.
struct Evaluation {
  int start = 0;        ///< which start
  long index = 0;       ///< evaluation number within its start, from 1
  std::vector<double> x;
  bool failed = false;  ///< run ended early or a valve did not close
  std::string note;     ///< why it failed; else empty
  /// The measures of the run (measure_run without loads and energy); every one
  /// absent when the run failed.
  Measures measures;
  double objective = kFailedObjective;  ///< the weighted sum (no penalty)
  std::array<double, 4> constraints{1, 1, 1, 1};  ///< g <= 0 feasible
  bool feasible = false;  ///< not failed and every g <= kFeasibilityTolerance
};
inline constexpr double kFeasibilityTolerance = 1e-6;

/// Why a start ended: NLopt's result in words.
struct StartResult {
  int start = 0;
  std::string nlopt_result;  ///< e.g. "XTOL_REACHED", "MAXEVAL_REACHED"
  bool budget = false;       ///< stopped by the evaluation or time budget
  long evaluations = 0;
};

/// How an optimisation ended: converged (every start stopped by its tolerances),
/// budget (some start hit the evaluation or time budget), infeasible (no feasible
/// candidate), interrupted (the stop flag).
enum class Status { converged, budget, infeasible, interrupted };
/// "converged", "budget", "infeasible", "interrupted" (result.json's status).
const char* to_string(Status s);

struct Result {
  Status status = Status::converged;
  std::string message;          ///< one sentence for people
  TargetPose start_pose, target;
  double u2_target = 0.0;       ///< [m]
  double t_end = 0.0;           ///< of every run [s]
  std::vector<Variable> variables;
  Timings best_timings, baseline_timings;
  Evaluation best;              ///< the best feasible candidate (the best failed-free one if none)
  Evaluation baseline;          ///< the paper's simultaneous opening, same target and t_end
  Scenario best_scenario, baseline_scenario;
  std::vector<Evaluation> history;  ///< every evaluation, ordered by (start, index)
  std::vector<StartResult> starts;
  double wall_time_s = 0.0;
};

/// The target pose of the options (explicit, or the base motion at target_time).
/// Throws InputError("optimize", "target_time", ...) when the base run ends before it.
TargetPose target_pose(const Scenario& base, const Options& options);

/// The scenario of one set of timings: see the file comment. A valve whose
/// coordinate already sits at its target stays shut. Throws InputError from validate.
Scenario timed_scenario(const Scenario& base, const TargetPose& target, const Timings& timings,
                        double t_end);

/// The parameters not varied whose fixed value differs from the baseline's
/// (ValveTiming{}), in cylinder and parameter order: what the fixed values have set.
std::vector<Fixed> fixed_values(const Options& options);

/// Timings with the decision variables set to x.
Timings timings_at(const Options& options, const std::vector<double>& x);

/// The base scenario with the scenario-key variables set to x (with_numbers, source
/// "optimize"); throws the InputError of a scenario the checks refuse.
Scenario design_scenario(const Scenario& base, const Options& options, const std::vector<double>& x);

/// The value of a number of the scenario by its key ("linkage.OB"), as for_each_number
/// names it; NaN for a key that is not one.
double design_value(const Scenario& s, const std::string& key);

/// The objective or the constraints read a run: a term that is not a design measure,
/// or a pressure limit.
bool needs_run(const Options& options);
/// The objective has a design measure (MeasureNeeds::chart).
bool needs_chart(const Options& options);

/// Simulates one scenario (when needs_run) and takes its load chart (when needs_chart),
/// and measures it against the options (objective and constraints); never throws for a
/// failed run or a start pose outside the chart's working range.
Evaluation evaluate(const Scenario& scenario, const TargetPose& target, const Options& options);

/// Checks the options against the base scenario: variables given once, timing bounds
/// that give valid scenarios, a design objective with a scenario-key variable and, without
/// a run to read, no valve timing variable, a chart grid of at least 2 points a coordinate, a pressure limit above the static holding pressure
/// at the start and target poses (else the problem is infeasible), budgets > 0,
/// a seed below 2^63 (a TOML integer, so that problem.toml can carry it), a finite target
/// pose, and (when the objective needs a run) a scenario without a [control] law.
/// Throws InputError.
void check(const Scenario& base, const Options& options);

/// Runs the optimisation. Throws InputError for bad options. Its files are written
/// by jibsim/io/optimize_output.hpp.
Result run(const Scenario& base, const Options& options);

}  // namespace jibsim::optimize
