// study.hpp - the combination study: one start pose, one target pose,
// and the standard ways of getting from one to the other with the three valves
// (each link alone, one after another, pairs at once, all at once, staggered
// starts), each simulated to rest and compared by cycle time, sway and loads.
//
// A strategy is a list of stages; the valves of a stage open (each after its own
// delay from the stage's start) when every valve of the stage before has closed.
// Every valve closes on its own target by a ramp (crane.hpp, TargetClose):
// cylinder 1 on alpha*, cylinder 2 on u2* = U2(beta* - alpha*) (it drives gamma =
// beta - alpha only, so the pose ends at the target whatever cylinder 1 does
// before or after), cylinder 3 on u3*. A later stage's opening time is read off
// a run of the stages before it: valves of later stages are shut until then, so
// that run is exactly the start of the full one, and no iteration is needed.
//
// On the slewing crane (a scenario with a [slewing] table) the slew is a fourth
// movement: the slew valve's schedule of the scenario, started when its stage starts
// and over when the schedule's last point has shut the valve. The strategies are then
// built over the four movements the same way (docs/STUDIES.md §2.4).
//
// By default the target pose is where the all-at-once motion (every valve opened
// over the opening ramp at t = 0, the paper's case) is at t = 5 s.
//
// Everything is SI. Bad options and unreachable targets throw InputError with
// source "study" and the option's name as key.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "jibsim/measures/measures.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jibsim/model/target_move.hpp"

namespace jibsim::study {

/// The pose to reach: the three driven coordinates.
struct TargetPose {
  double alpha = 0.0;  ///< alpha* [rad]
  double beta = 0.0;   ///< beta* [rad]
  double u3 = 0.0;     ///< u3* [m]
  /// Time of the all-at-once motion the pose was taken from; NaN when given [s].
  double from_time = std::numeric_limits<double>::quiet_NaN();
};

/// What the study runs.
struct Options {
  /// The target pose is where the all-at-once motion is at this time [s] ...
  double target_time = 5.0;
  /// ... unless given here, coordinate by coordinate [rad, rad, m].
  std::optional<double> target_alpha, target_beta, target_u3;
  double close_ramp = 0.1;  ///< spool closing time when a link reaches its target [s]
  double open_ramp = 0.1;   ///< spool opening time, the paper's 0.1 s [s]
  double settle = kSettleTime;  ///< run time after the last valve has closed [s]
  /// Delays between the valve openings of the staggered strategies (1, then 2
  /// after d, then 3 after 2 d, then the slew after 3 d) [s].
  std::vector<double> stagger_delays{0.25, 0.5};
  /// Names or kinds of the strategies to run (see strategy_names()); empty: all.
  std::vector<std::string> strategies;
  /// Polled by every run; once true the study throws jibsim::Interrupted. nullptr: none.
  const volatile bool* stop_flag = nullptr;
  /// Worker threads, each running one strategy at a time (0 or less: every hardware
  /// thread). The strategies share nothing, so the result is the same for any count.
  int threads = 0;
  /// Called after each strategy with the strategies done and their total, one call at
  /// a time, from the worker that finished it. May be empty.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// One valve of a stage: which movement (the cylinders 0, 1, 2; the slew kSlewValve),
/// opened this long after the stage starts [s].
struct StageValve {
  int cylinder = 0;
  double delay = 0.0;
};

/// The families of strategies.
/// `triple` (three at once, then the fourth) only with four movements.
enum class StrategyKind { single, sequential, pair, simultaneous, staggered, triple };
/// "single", "sequential", "pair", "simultaneous", "staggered", "triple" (study.csv's kind).
const char* to_string(StrategyKind k);

/// A way of moving the links: stages run one after another.
struct Strategy {
  std::string name;   ///< e.g. "seq-2-1-3"
  StrategyKind kind = StrategyKind::single;
  std::string description;  ///< one line for people
  std::vector<std::vector<StageValve>> stages;
};

/// The movements of a scenario's study: 3, the cylinders; 4 with a [slewing] table, the
/// slew the fourth.
int movements(const Scenario& s);

/// The standard strategies with these stagger delays over `movements` (3 or 4)
/// movements: each alone, every order one after another, every group of at least
/// two and fewer than all at once with the rest at once after it (for three: the
/// three pairs with the third link after), all at once, and the staggered starts.
std::vector<Strategy> standard_strategies(const std::vector<double>& stagger_delays, int movements = 3);

/// The names and kinds `Options::strategies` accepts.
std::vector<std::string> strategy_names(const std::vector<double>& stagger_delays, int movements = 3);

/// The outcome of one strategy.
struct StrategyResult {
  Strategy strategy;
  RunStatus status;  ///< of the last run of the strategy
  bool all_closed = false;  ///< every valve that opened reached its target and closed
  std::string note;  ///< why the strategy fell short (run ended, valve never closed); else empty
  /// When each valve (the cylinders', then the slew's) starts to open, NaN if never [s]
  std::array<double, kValves> open_time;
  std::array<double, kValves> close_time;  ///< when each valve is shut again, NaN if never [s]
  /// The whole target pose reached: every link within its closing ramp's travel (for
  /// single-link strategies always false: they move one link only).
  bool target_reached = false;
  std::array<double, 3> final_error;  ///< final alpha - alpha*, beta - beta*, u3 - u3* [rad, rad, m]
  std::array<double, 3> tolerance;    ///< the ramp's travel for alpha, beta, u3 [rad, rad, m]
  /// Every measure of the final run (measures.hpp), read by name; cycle_time and the
  /// residual sway after it are absent when the strategy did not close every valve
  /// it opened.
  Measures measures;
  double t_end;               ///< end of the final run [s]
  int runs = 0;               ///< simulations this strategy needed
};

struct StudyResult {
  Options options;
  int movements = 3;  ///< 3, or 4 on the slewing crane (movements())
  Scenario base;      ///< the scenario the study ran from: which measures apply (measure_applies)
  TargetPose start;   ///< the scenario's initial pose
  TargetPose target;
  std::string target_source;  ///< how the target was set, for people
  double u2_target;   ///< U2(beta* - alpha*), the close value of cylinder 2 [m]
  std::vector<StrategyResult> rows;  ///< one per strategy, in the order run
};

/// Checks the options (names the option as key) and that the target pose can be
/// reached from the start pose: alpha* inside the lever-arm range of cylinder 1,
/// no toggle of cylinder 2 and a closing linkage between gamma_0 and gamma*, u3*
/// above -l2/2; on the slewing crane a slew schedule that starts and ends shut and
/// opens in between. Throws InputError.
void check(const Scenario& base, const Options& options, const TargetPose& target);

/// The target pose of the options: the explicit values, the rest from the
/// all-at-once motion at options.target_time. Throws InputError.
TargetPose target_pose(const Scenario& base, const Options& options);

/// The scenario of one strategy: base crane and start pose, valves opened at
/// `open_time` (NaN: shut throughout) with the opening sign toward the target,
/// closing on their targets; on the slewing crane the slew valve runs the base's slew
/// schedule from open_time[kSlewValve] (NaN: shut); run until t_end.
Scenario strategy_scenario(const Scenario& base, const TargetPose& target,
                           const std::array<double, kValves>& open_time, double open_ramp,
                           double close_ramp, double t_end);

/// Runs the study. Throws InputError for bad options or targets; a strategy whose
/// run fails is a row with its status, not an exception.
StudyResult run_study(const Scenario& base, const Options& options);

}  // namespace jibsim::study
