// simulator.hpp - the crane as an immutable Model, a steppable Simulator that owns one
// run's data, and simulate(), a whole run; the run's options, status, statistics and
// result.
//
// Problem: the state y (ode/sample.hpp) obeys M(q) q_ddot + h + G = Q (docs/MODEL.md).
// Between the corners of the spool schedules the right-hand side is smooth; the run
// stops exactly at every corner and restarts CVODE there. A cylinder whose valve is
// closed over a segment holds its rod: its relative coordinate (alpha for cylinder 1,
// gamma = beta - alpha for cylinder 2, u3 for cylinder 3) is held by a constraint whose
// multiplier is the holding force. Stiff (the drive characteristic's damping grows like
// 1/Q as a spool starts to open), so BDF with a dense Newton solver.
//
// A Model is a validated Scenario with what the run derives from it once (the chamber
// geometry of the compressible model). Nothing changes it; any number of Simulators, on
// any number of threads, may share one through a shared_ptr<const Model>.
//
// A Simulator integrates the model forward in time with SUNDIALS CVODE as simulate()
// does (the problem and the method above): `advance_to(t)` integrates up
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

#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/ode/sample.hpp"

namespace jibsim {
/// Why a run ended.
enum class StopReason {
  completed,       ///< reached t_end
  toggle,          ///< cylinder 2 reached the toggle position (dU2/dgamma = 0)
  lever_arm_lost,  ///< cylinder 1 lost its lever arm (dU1/dalpha = 0)
  linkage_open,    ///< the four-bar linkage nearly cannot close (triangle D-F-G almost flat)
  solver_failure,  ///< CVODE returned an error flag
  interrupted,     ///< the caller asked the run to stop
  running,         ///< not ended: a Simulator reached the time it was asked for 
};
const char* to_string(StopReason r);

struct RunStatus {
  StopReason reason = StopReason::completed;
  double t = 0.0;           ///< time at which the run ended [s]
  std::string cvode_flag;   ///< CVODE's flag name for solver_failure, else empty
  std::string message;      ///< one sentence for people
  /// completed, or (a Simulator between two advance_to) still running
  bool ok() const { return reason == StopReason::completed || reason == StopReason::running; }
};

/// CVODE's counters summed over all segments, and the wall time.
struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;        ///< right-hand-side evaluations, including those for Jacobians
  long jac_evals = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long convergence_failures = 0;  ///< nonlinear-solver convergence failures
  /// CVODE starts: the first, then one per schedule corner, target reached or command,
  /// except where it goes on (`continued`)
  long restarts = 0;
  /// Commands and ends of commanded ramps at which CVODE went on with the history of its
  /// steps instead of a restart (the opening continuous there, no valve changing state)
  long continued = 0;
  /// Kinetic energy taken out by the impulses that stop rods whose valves close
  /// while they move (a valve closed by a step; next to nothing after a ramp) [J].
  double lock_loss_J = 0.0;
  double wall_time_s = 0.0;  ///< [s]
};

/// Whether CVODE goes on with the history of its steps, instead of a restart, at a
/// ramped command and at the end of a commanded ramp, where the opening is continuous
/// and no valve changes its state (docs/CONTROL.md §6).
enum class RampContinuation {
  /// in the compressible model, where it takes 0.6 of the steps of a closed-loop run
  /// at a comparable accuracy (docs/CONTROL.md); not in the paper's drive, whose forces
  /// it leaves up to 1e-4 of their range off (against 1e-7 with restarts)
  automatic,
  always,
  never,
};

/// How to integrate: which Jacobian, and whether to keep the samples.
struct SimulationOptions {
  bool record_samples = true;
  bool analytic_jacobian = true;  ///< false: CVODE's difference quotients
  /// false: samples leave out the joint reactions, the rope tension and the energy
  /// (NaN there), for callers that need states, forces and pressures only (sweeps);
  /// such samples are never written as a trajectory.
  bool sample_loads = true;
  /// false: no energy account (SimulationResult::energy, the samples' cumulative
  /// energies and mechanical_energy_change are NaN), for callers that do not read it.
  bool energy_account = true;
  /// false: the samples leave out the cumulative energies (energy_supplied and
  /// energy_dissipated NaN) while the run keeps its energy account
  /// (SimulationResult::energy), for callers that read only the account's totals, as
  /// every measure does (sweeps); such samples are never written as a trajectory.
  bool sample_energy = true;
  RampContinuation ramp_continuation = RampContinuation::automatic;
  /// true: every measure of measures.hpp is taken during the integration
  /// (MeasureAccumulator, at every CVODE step from the solver's interpolant) into
  /// SimulationResult::measures; they need no samples and do not depend on output_dt.
  bool measure = true;
  /// Threads that turn the run's recorded states into samples (the outputs and loads of
  /// make_sample): 1 builds each on the integrating thread as the run reaches it; n > 1
  /// (0: every hardware thread) has the integrating thread only capture the state at
  /// each output time, and n - 1 worker threads build the samples meanwhile, all n at
  /// the end of advance_to (for an advance of 256 output times or more). The samples
  /// are the same to the bit. Batch runners, whose cases already use every core, keep 1;
  /// `jibsim run` asks for more only when a core looks free.
  int sample_threads = 1;
  /// Polled between output times; a run whose flag becomes true stops with
  /// StopReason::interrupted. May be null.
  const volatile bool* stop_flag = nullptr;
};

struct SimulationResult {
  std::vector<Sample> samples;  ///< every output_dt, plus the final time if it falls between
  RunStatus status;
  SolverStats stats;
  /// The energy account of each cylinder and its valve up to status.t: the time
  /// integrals of its EnergyFlows [J], integrated by CVODE beside the state. For the
  /// paper's model the working chamber takes the displaced flow A w at p:
  /// supply = Pn A w, throttling = (Pn - p) A w, work = F U_dot, the rest 0.
  std::array<EnergyFlows, 3> energy{};
  /// The same account of the slew drive and its valve (the slewing crane; zero else) [J].
  EnergyFlows slew_energy{};
  /// The load-sensing supply's pump line up to status.t (docs/MODEL.md §36): supply the
  /// pump's energy less what the sections drew, relief the main relief's, compression
  /// the pump line's oil; zero under the constant-pressure supply.
  EnergyFlows pump_energy{};
  /// Kinetic + potential energy at status.t minus that at t = 0 [J]; equals the
  /// cylinders' work minus SolverStats::lock_loss_J up to the integration error.
  double mechanical_energy_change = 0.0;
  /// Each valve's spool schedule as the run followed it: the scenario's, with the closes
  /// at targets and a Simulator's commands written in (a step is two points at one time,
  /// the later one holding from then on; points after status.t were never reached).
  std::array<std::vector<SpoolPoint>, 3> followed_schedules;
  /// Every measure of the run, taken during the integration (SimulationOptions::measure),
  /// else null; measure_run reads them.
  std::shared_ptr<const Measures> measures;
};

/// One command per valve (cylinders 1, 2, 3, then the slew valve of the slewing crane):
/// an opening in [-1, 1], or nullopt to leave that valve alone. The slew valve's entry
/// is for a slewing crane only (set_valves refuses it on the planar one).
using ValveCommands = std::array<std::optional<double>, 4>;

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
  /// The vehicle's support polygon (support_polygon; empty without a [vehicle] table).
  const std::vector<SupportEdge>& support_polygon() const { return support_polygon_; }

 private:
  struct Unchecked {};
  Model(Scenario scenario, Unchecked);
  Scenario scenario_;
  int state_size_ = kStateSize;
  std::array<ChamberGeometry, 3> chambers_{};
  std::vector<SupportEdge> support_polygon_;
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
  /// compressible model, pA1, pB1, pA2, pB2, pA3, pB3 [Pa] and the three spool openings;
  /// for the slewing crane phi, psi [rad], phi_dot, psi_dot [rad/s] (docs/MODEL.md (S16)).
  std::vector<double> state() const;
  /// Every output at time() (a row of trajectory.csv), loads included.
  Sample sample() const;
  /// The commanded spool opening of the valve of cylinder `cylinder` (1, 2, 3) at time() [-].
  double opening(int cylinder) const;
  /// The commanded spool opening of the slew valve at time() [-]. Throws InputError (source
  /// "simulator", key "valve") on the planar crane, which has none.
  double slew_opening() const;

  /// From time() on, the spool of the valve of cylinder `cylinder` (1, 2, 3) runs linearly from its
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

/// Integrates the scenario from t = 0 to solver.t_end: a Simulator advanced to t_end (or,
/// under a [control] law, run closed loop), one per calling thread, reset for each call
/// (so that a worker thread running many cases reuses the solver's memory). The scenario
/// must have passed `validate`. Never throws for solver trouble: that is in `status`.
SimulationResult simulate(const Scenario& scenario, const SimulationOptions& options = {});

/// Every measure of measure_table() for one run: the measures the run took during its
/// integration (SimulationResult::measures, from a Simulator), else those of its samples
/// taken as points (a trajectory built by hand). The request's loads and energy left out
/// are absent with its reason.
Measures measure_run(const Scenario& s, const SimulationResult& r, const MeasureRequest& request = {});

}  // namespace jibsim
