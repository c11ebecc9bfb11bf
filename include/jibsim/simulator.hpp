// simulator.hpp - the crane as an immutable Model and a steppable Simulator that owns
// one run's data (STYLE item 1: model and workspace apart).
//
// A Model is a validated Scenario with what the run derives from it once (the chamber
// geometry of the compressible model). Nothing changes it; any number of Simulators, on
// any number of threads, may share one through a shared_ptr<const Model>.
//
// A Simulator integrates the model forward in time with SUNDIALS CVODE as simulate()
// does (simulate.hpp states the problem and the method): `advance_to(t)` integrates up
// to t, `state()` and `sample()` give the state and every output there, and
// `set_valve` changes a valve's opening from the current time on (a step, or a linear
// ramp), which is what a controller or the user's own code needs between two calls of
// `advance_to`. `reset()` goes back to t = 0 and the model's own schedules, reusing the
// solver's memory. The trajectory samples (every solver.output_dt) are recorded as the
// run passes them; a command never changes a sample already recorded. With
// SimulationOptions::sample_threads they are built on worker threads during a long
// advance_to, all of them there when it returns.
//
// Integration is not disturbed by where `advance_to` stops: CVODE takes its own steps
// (it stops exactly only at the corners of the valve schedules, at targets and at the
// geometric limits), and the state at an intermediate t comes from its interpolating
// polynomial. Only a command restarts CVODE at the current time (or, a ramp, lets it
// go on with its history). So a run advanced in
// many small pieces without commands gives the same samples as one advance_to(t_end),
// bit for bit, and so does simulate().
//
// Not thread-safe: one Simulator per thread; the Model is shared read-only.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jibsim/hydraulics.hpp"
#include "jibsim/scenario.hpp"
#include "jibsim/simulate.hpp"

namespace jibsim {

/// One command per valve (cylinders 1, 2, 3): an opening in [-1, 1], or nullopt to
/// leave that valve alone.
using ValveCommands = std::array<std::optional<double>, 3>;

/// A validated scenario and what a run derives from it once; immutable.
class Model {
 public:
  /// Validates `scenario` (validate(), scenario.hpp) and keeps it. Throws InputError
  /// naming `source` (a file path, or any label of the caller's).
  explicit Model(Scenario scenario, const std::string& source = "scenario");

  /// A model of a scenario that has already passed validate(); not checked again.
  static std::shared_ptr<const Model> of_validated(Scenario scenario);

  const Scenario& scenario() const { return scenario_; }
  const Crane& crane() const { return scenario_.crane; }
  /// Size of the state vector y: kStateSize or kCompressibleStateSize.
  int state_size() const { return state_size_; }
  /// The compressible model's chambers, resolved at the start pose (zero for the paper's model).
  const std::array<ChamberGeometry, 3>& chambers() const { return chambers_; }

 private:
  struct Unchecked {};
  Model(Scenario scenario, Unchecked);
  Scenario scenario_;
  int state_size_ = kStateSize;
  std::array<ChamberGeometry, 3> chambers_{};
};

class Simulator {
 public:
  /// A run of `model` at t = 0, its first sample recorded. `options` as for simulate();
  /// the stop flag is polled inside advance_to.
  explicit Simulator(std::shared_ptr<const Model> model, const SimulationOptions& options = {});
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const Model& model() const;
  const std::shared_ptr<const Model>& model_ptr() const;

  /// Integrates from time() to t [s], time() <= t <= solver.t_end. Returns the status:
  /// `running` when t was reached and the run goes on, `completed` once t_end is
  /// reached, else why the run ended early (then time() is where it ended). A run that
  /// has ended stays as it is. Throws InputError (source "simulator", key "t") for a t
  /// outside [time(), t_end] or not finite.
  RunStatus advance_to(double t);

  /// Current time [s].
  double time() const;
  /// The status so far: `running` until the run ends.
  const RunStatus& status() const;
  /// true once the run has ended (t_end reached, a limit, a solver failure, a stop).
  bool finished() const;

  /// The state y at time(): (alpha, beta, u3, nu, their rates, W) and, for the
  /// compressible model, pA1, pB1, pA2, pB2, pA3, pB3 [Pa] and the three spool openings.
  std::vector<double> state() const;
  /// Every output at time() (a row of trajectory.csv), loads included.
  Sample sample() const;
  /// The commanded spool opening of valve `cylinder` (0, 1, 2) at time() [-].
  double opening(int cylinder) const;

  /// From time() on, the spool of valve `cylinder` (0, 1, 2) runs linearly from its
  /// present opening to `opening` in [-1, 1] over `ramp` seconds (0: a step) and holds
  /// it; the rest of its schedule, and a target close still armed for it, are dropped.
  /// CVODE restarts here (a ramp, which keeps the opening continuous, may let it go
  /// on: SimulationOptions::ramp_continuation); a valve that closes by a step stops its
  /// rod by an impulse (docs/MODEL.md §7), as at a corner of a schedule. Throws InputError (source
  /// "simulator", key "cylinder", "opening" or "ramp") for values out of range, and
  /// (key "t") for a run that has ended.
  void set_valve(int cylinder, double opening, double ramp = 0.0);
  /// The same for every valve with a command, all from time() on, with one CVODE restart
  /// for them all (a controller's commands of one sampling instant). A step (ramp 0) to
  /// the opening a valve holds from now on (no corner ahead, no target armed) changes
  /// nothing; when every command is such a step, CVODE goes on without a restart.
  /// Checks every command before it changes anything.
  void set_valves(const ValveCommands& openings, double ramp = 0.0);

  /// Back to t = 0 with the model's own schedules and nothing recorded but the first
  /// sample; the solver's memory is reused. A reset run repeats the first bit for bit.
  void reset();
  /// The same with another model (its state size may differ: then the solver is rebuilt).
  void reset(std::shared_ptr<const Model> model);
  /// The same with other options too (another Jacobian or energy account: rebuilt).
  void reset(std::shared_ptr<const Model> model, const SimulationOptions& options);

  /// The samples recorded so far (every solver.output_dt up to time(), and the final
  /// time of a run that has ended).
  const std::vector<Sample>& samples() const;
  /// The solver's counters and the wall time so far.
  SolverStats stats() const;
  /// Each valve's spool schedule as followed up to now: the model's, with the closes at
  /// targets and the commands written in (a step is two points at one time, the later
  /// one holding from then on). Points later than time() are what is planned.
  std::array<std::vector<SpoolPoint>, 3> followed_schedules() const;

  /// Everything so far as simulate() returns it (samples copied).
  SimulationResult result() const;
  /// The same, the samples moved out; the simulator must be reset before further use.
  SimulationResult take_result();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jibsim
