// scenario.hpp - one simulation case: a crane, its initial state, the valve
// schedules (inside the crane's cylinders) and the solver settings.
//
// Defaults are the paper's case (p. 183 of the paper; docs/MODEL.md §11). A Scenario
// is plain data; `validate` checks every physical constraint that does not need
// the simulator (every number in its plausible range first) and throws InputError
// naming the key and the value.
#pragma once

#include <set>
#include <string>

#include "jibsim/model/control_settings.hpp"
#include "jibsim/model/crane.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/model/stability.hpp"

namespace jibsim {

/// Initial state of (alpha, beta, u3, nu), of the slewing crane's (phi, psi), and their
/// rates; phi, psi and their rates are read only with a [slewing] table.
struct InitialState {
  double alpha = -0.3;     ///< [rad]
  double beta = -1.2;      ///< [rad]
  double u3 = 1.0;         ///< telescope extension [m]
  double nu = 0.0;         ///< rope angle from the vertical [rad]
  double alpha_dot = 0.0;  ///< [rad/s]
  double beta_dot = 0.0;   ///< [rad/s]
  double u3_dot = 0.0;     ///< [m/s]
  double nu_dot = 0.0;     ///< [rad/s]
  double phi = 0.0;        ///< slew angle about the vertical axis [rad]
  double psi = 0.0;        ///< cargo's swing out of the boom plane [rad]
  double phi_dot = 0.0;    ///< [rad/s]
  double psi_dot = 0.0;    ///< [rad/s]
};

/// Integration settings for CVODE.
struct SolverSettings {
  double t_end = 10.0;      ///< end of the run [s]
  double rtol = 1e-8;       ///< relative tolerance [-]
  double atol = 1e-10;      ///< absolute tolerance, same for every state [SI]
  double output_dt = 1e-3;  ///< spacing of the trajectory samples [s]
  long max_steps = 500000;  ///< CVODE steps allowed between two outputs [-]
  /// Largest number of trajectory rows a run may produce [-]; a scenario asking for
  /// more (t_end / output_dt + 1) is refused before it starts.
  long max_samples = 20'000'000;
};

/// The [slewing] table's defaults, for the paper's crane (docs/SCENARIO.md, "[slewing]"):
/// not enabled, the slew valve shut.
Slewing paper_slewing();

/// The [vehicle] table's defaults, for the paper's crane (docs/SCENARIO.md, "[vehicle]"):
/// not enabled; a light truck on two outriggers and its rear wheels.
Vehicle paper_vehicle();

struct Scenario {
  std::string name = "paper2020";  ///< shown in outputs and plot titles
  Crane crane;
  InitialState initial;
  SolverSettings solver;
  ControlSettings control;  ///< closed-loop control; law none: open loop (control_settings.hpp)
  /// the slewing crane; enabled when the file has a [slewing] table or a slewing.* key
  /// is set, else the planar model and every slewing key unused
  Slewing slewing = paper_slewing();
  /// the vehicle the slewing crane stands on (stability.hpp); enabled when the file has a
  /// [vehicle] table or a vehicle.* key is set, which needs the slewing crane
  Vehicle vehicle = paper_vehicle();
  /// The keys that follow others when left out (J1-J3, the relief settings;
  /// scenario_keys.hpp) which the scenario's file gave: they keep their value when the
  /// keys they follow change (with_numbers). A Scenario built in code gives none.
  std::set<std::string> given_followers;
};

/// The paper's case with the calibrated valve flows: the scenario embedded in the
/// binary, identical to scenarios/paper2020.toml.
Scenario paper_scenario();

/// Checks what can be checked without integrating: every number within its plausible
/// range (plausible_ranges.hpp; docs/SCENARIO.md, "Plausible ranges"), then the relations
/// between keys: increasing spool schedules, solver settings and the size of the output, a linkage
/// that closes at the initial pose, a cylinder-2 lever arm at the initial pose, zero
/// initial rates where a valve is closed at t = 0, a start inside the strokes, the
/// [vehicle] table (check_vehicle; it needs a [slewing] table) and the [control] table (validate_control). `source` names the file for the messages.
/// Throws InputError.
void validate(const Scenario& s, const std::string& source);

}  // namespace jibsim
