// simulate.hpp - integrate a scenario with SUNDIALS CVODE and return the
// trajectory, the run status and the solver statistics.
//
// The state is y = (q, q_dot, W): q = (alpha, beta, u3, nu), W the work done on
// the crane by the three cylinders [J] (kept so that energy balance can be
// checked). Between the corners of the spool schedules the right-hand side is
// smooth; the run stops exactly at every corner and restarts CVODE there.
// A cylinder whose valve is closed over a segment holds its rod: its relative
// coordinate (alpha for cylinder 1, gamma = beta - alpha for cylinder 2, u3 for
// cylinder 3) is held by a constraint whose multiplier is the holding force.
//
// Problem class: stiff (the drive characteristic's damping grows like 1/Q as a
// spool starts to open), so BDF with a dense Newton solver. Thread-safe: each
// call owns its CVODE memory; the Scenario is only read.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "jibsim/hydraulics.hpp"
#include "jibsim/scenario.hpp"

namespace jibsim {

class Measures;  // measures.hpp

/// One row of the trajectory: states and derived outputs at time t (SI units).
struct Sample {
  double t;                           ///< [s]
  double alpha, beta, u3, nu;         ///< [rad, rad, m, rad]
  double alpha_dot, beta_dot, u3_dot, nu_dot;  ///< [rad/s, rad/s, m/s, rad/s]
  double alpha_ddot, beta_ddot, u3_ddot, nu_ddot;  ///< [rad/s^2, ..., m/s^2, ...]
  std::array<double, 3> u;            ///< cylinder lengths U1, U2, U3 [m]
  std::array<double, 3> u_dot;        ///< rod speeds [m/s]
  std::array<double, 3> f;            ///< force pushing each cylinder's ends apart [N]
  std::array<double, 3> p;            ///< working-chamber pressure of (23), d f / A [Pa]
  std::array<double, 3> opening;      ///< spool openings [-]
  std::array<double, 3> flow;         ///< valve flows Q_i (0 when closed) [m^3/s]
  double cargo_x, cargo_y;            ///< cargo position, origin at the pivot O [m]
  double tip_x, tip_y;                ///< boom-tip position [m]
  /// the commanded tip position: the point of control.path at t (control.law = tip,
  /// docs/CONTROL.md), else NaN [m]
  double tip_x_command, tip_y_command;
  double reaction_O_x, reaction_O_y;  ///< force of the column on the first section at O [N]
  double reaction_E_x, reaction_E_y;  ///< force of the first on the second section at E [N]
  double rope_tension;                ///< [N]
  double energy;                      ///< kinetic + potential energy (5)+(6) [J]
  double work;                        ///< work done by the cylinders since t = 0 [J]
  // chambers (docs/HYDRAULICS.md): states of the compressible model; for the paper's
  // model the working chamber shows p and the rod's displacement flow A w, the other
  // chamber 0 (tank), relief 0
  std::array<double, 3> pa, pb;       ///< cap- and rod-side pressures [Pa]
  std::array<double, 3> qa, qb;       ///< flows into chambers A and B [m^3/s]
  std::array<double, 3> q_relief;     ///< relief-valve flows to tank [m^3/s]
  // energy since t = 0, summed over the cylinders (EnergyFlows, docs/HYDRAULICS.md §6)
  double energy_supplied;             ///< supply - tank: hydraulic energy put in [J]
  double energy_dissipated;           ///< EnergyFlows::dissipated(): turned into heat [J]
};

/// Why a run ended.
enum class StopReason {
  completed,       ///< reached t_end
  toggle,          ///< cylinder 2 reached the toggle position (dU2/dgamma = 0)
  lever_arm_lost,  ///< cylinder 1 lost its lever arm (dU1/dalpha = 0)
  linkage_open,    ///< the four-bar linkage nearly cannot close (triangle D-F-G almost flat)
  solver_failure,  ///< CVODE returned an error flag
  interrupted,     ///< the caller asked the run to stop
  running,         ///< not ended: a Simulator reached the time it was asked for (simulator.hpp)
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
/// and no valve changes its state (docs/CONTROL.md, "Cost").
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
  /// `jibsim run` asks for more only when a core looks free (docs/PERFORMANCE.md, "The
  /// samples on worker threads").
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
  /// Kinetic + potential energy at status.t minus that at t = 0 [J]; equals the
  /// cylinders' work minus SolverStats::lock_loss_J up to the integration error.
  double mechanical_energy_change = 0.0;
  /// Each valve's spool schedule as the run followed it: the scenario's, with the closes
  /// at targets and a Simulator's commands written in (a step is two points at one time,
  /// the later one holding from then on; points after status.t were never reached).
  std::array<std::vector<SpoolPoint>, 3> followed_schedules;
  /// Every measure of the run, taken during the integration (SimulationOptions::measure),
  /// else null; measure_run (measures.hpp) reads them.
  std::shared_ptr<const Measures> measures;
};

/// Integrates the scenario from t = 0 to solver.t_end: a Simulator (simulator.hpp)
/// advanced to t_end, one per calling thread, reset for each call (so that a worker
/// thread running many cases reuses the solver's memory). The scenario must have passed
/// `validate`. Never throws for solver trouble: that is in `status`.
SimulationResult simulate(const Scenario& scenario, const SimulationOptions& options = {});

/// Evaluates every derived output of a Sample for one state (used by the
/// simulator and by tests). `work` is copied from the state; the energies since
/// t = 0, which a state alone does not give, are NaN. y has state_size(scenario) entries.
Sample evaluate_sample(const Scenario& scenario, double t, const double* y);

/// Closing margin of the four-bar linkage (1 - |cos FDG|) at which a run stops
/// [-]: nearer the flat position the lever arm dU2/dgamma grows without bound and
/// the drive's stiffness with it.
inline constexpr double kLinkageMarginStop = 1e-3;

/// Number of entries in the state vector y of the paper's model.
inline constexpr int kStateSize = 9;
/// Hydraulic states the compressible model adds: pA, pB of each cylinder [Pa], then
/// the three spool openings [-] (which follow the schedule with a first-order lag).
inline constexpr int kHydraulicStates = 9;
/// Number of entries in the state vector y of the compressible model.
inline constexpr int kCompressibleStateSize = kStateSize + kHydraulicStates;

/// kStateSize or kCompressibleStateSize, by the scenario's [hydraulics] model.
inline int state_size(const Scenario& s) {
  return s.crane.hydraulics.compressible() ? kCompressibleStateSize : kStateSize;
}

}  // namespace jibsim
