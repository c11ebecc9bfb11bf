// control.hpp - closed-loop runs: a controller called at a fixed period with the
// measured sample, its valve commands applied until the next call.
//
// Sampled data, as a crane's controller runs: at t_k = k T (k = 0, 1, ...; T the
// control period) the controller sees the time and the Sample there (states, rates,
// the rope angle nu and nu_dot, tip_x/tip_y, pressures) and returns one command per
// valve. A command is an opening in [-1, 1] applied from t_k by Simulator::set_valves,
// as a step or as a linear ramp from the present opening (ControlLoop::ramp <= T),
// and held until the next call. std::nullopt leaves a valve alone: a valve that was
// never commanded follows its spool schedule (and its target close); one that was
// commanded keeps its last command. So the valves a controller drives ignore their
// schedules from its first command on. The commands of one instant restart the solver
// once; none when every valve already holds the opening it is commanded.
//
// The built-in laws of the [control] table are in control_laws.hpp; their equations
// in docs/CONTROL.md. Thread safety: as for the Simulator, one run per thread; a
// controller keeps its own state (integrals) and must not be shared by two runs at once.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>

#include "jibsim/sim/simulator.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {

// ValveCommands (one optional opening per valve) is declared in simulator.hpp.

/// A controller object: called at every t_k with the sample there.
class Controller {
 public:
  virtual ~Controller() = default;
  /// The commands from time t [s] on, for the measured sample s (s.t == t).
  virtual ValveCommands command(double t, const Sample& s) = 0;
  /// Back to the state before the first call (integrals zero); called at the start of
  /// every closed-loop run.
  virtual void reset() {}
};

/// A controller as a callable.
using ControlFunction = std::function<ValveCommands(double t, const Sample& s)>;

/// The sampling of a closed-loop run.
struct ControlLoop {
  double period = 0.01;  ///< T [s], > 0
  double ramp = 0.0;     ///< each command's ramp [s], 0 = a step, at most T
};

/// Runs `sim` (at t = 0, freshly made or reset) closed-loop to solver.t_end: at every
/// t_k the controller's commands, then advance_to(min(t_{k+1}, t_end)). Ends early as
/// advance_to does (a limit, a solver failure, the stop flag). Throws InputError
/// (source "control") for a period or ramp out of range, and passes on the
/// InputError of set_valve for a command outside [-1, 1].
void run_closed_loop(Simulator& sim, Controller& controller, const ControlLoop& loop);

/// A whole closed-loop run of `model` as simulate() returns an open-loop one (statuses
/// as in simulator.hpp; the commands are in the samples' openings and in
/// followed_schedules).
SimulationResult simulate_closed_loop(std::shared_ptr<const Model> model, Controller& controller,
                                      const ControlLoop& loop,
                                      const SimulationOptions& options = {});
/// The same with a callable.
SimulationResult simulate_closed_loop(std::shared_ptr<const Model> model, ControlFunction controller,
                                      const ControlLoop& loop,
                                      const SimulationOptions& options = {});

/// Runs `sim` closed-loop with the built-in law of its model's [control] table
/// (control_laws.hpp); simulate() calls it for a scenario whose control is enabled.
void run_scenario_control(Simulator& sim);

}  // namespace jibsim
