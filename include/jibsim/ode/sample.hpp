// sample.hpp - the state vector of a run and every output of one state (a row of
// trajectory.csv).
//
// The state is y = (q, q_dot, W): q = (alpha, beta, u3, nu), W the work done on the
// crane by the three cylinders [J]; the compressible model appends the six chamber
// pressures and the three spool openings, then p_P on the load-sensing supply (docs/MODEL.md).
#pragma once

#include <array>

#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/scenario.hpp"

namespace jibsim {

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
  // chambers (docs/MODEL.md §18): states of the compressible model; for the paper's
  // model the working chamber shows p and the rod's displacement flow A w, the other
  // chamber 0 (tank), relief 0
  std::array<double, 3> pa, pb;       ///< cap- and rod-side pressures [Pa]
  std::array<double, 3> qa, qb;       ///< flows into chambers A and B [m^3/s]
  std::array<double, 3> q_relief;     ///< relief-valve flows to tank [m^3/s]
  // energy since t = 0, summed over the cylinders (EnergyFlows, docs/MODEL.md §19)
  double energy_supplied;             ///< supply - tank: hydraulic energy put in [J]
  double energy_dissipated;           ///< EnergyFlows::dissipated(): turned into heat [J]
  // the slewing crane (docs/MODEL.md Part III): written only for a scenario with a
  // [slewing] table (trajectory_columns(const Scenario&)); NaN in the planar model
  double phi, psi;                    ///< slew angle, swing out of the boom plane [rad]
  double phi_dot, psi_dot;            ///< [rad/s]
  double phi_ddot, psi_ddot;          ///< [rad/s^2]
  double p_slew;                      ///< slew drive's working-chamber pressure of (23), T / D [Pa]
  double torque_slew;                 ///< slew drive's torque on the column (open) or holding torque (shut) [N m]
  double opening_slew;                ///< slew valve's spool opening [-]
  double flow_slew;                   ///< slew valve's flow (0 when shut) [m^3/s]
  /// the slew drive's chambers under the compressible model (docs/MODEL.md (S18)-(S23)):
  /// A turns phi positive, B negative; NaN otherwise
  double pa_slew, pb_slew;            ///< chamber pressures [Pa]
  double qa_slew, qb_slew;            ///< valve flows into chambers A and B [m^3/s]
  double q_relief_slew;               ///< relief-valve flows to tank [m^3/s]
  std::array<double, 3> cargo_world;  ///< cargo in the world frame (S2) [m]
  std::array<double, 3> tip_world;    ///< boom tip in the world frame (S2) [m]
  double rope_angle;                  ///< the rope's angle from the vertical (S13) [rad]
  /// the loads on the slewing bearing, BearingLoads of (S12) [N | N m]
  double bearing_axial_force, bearing_radial_force, bearing_lateral_force;
  double bearing_tilting_moment, bearing_lateral_moment, bearing_slewing_torque;
  // the load-sensing supply (docs/MODEL.md Part V); NaN under the constant-pressure one
  double pump_pressure;               ///< p_P, the pump line's pressure [Pa]
  double pump_flow;                   ///< Q_P, the pump's delivery [m^3/s]
  std::array<double, 3> flow_demand;  ///< q_max |metered opening|, what each section asks [m^3/s]
  std::array<double, 3> flow_granted; ///< the flow each section draws from the pump line [m^3/s]
  std::array<double, 3> compensator_drop;  ///< each compensator's pressure drop [Pa]
  /// the slew valve as the fourth section (a [slewing] table on the load-sensing supply);
  /// NaN otherwise
  double flow_demand_slew, flow_granted_slew;  ///< [m^3/s]
  double compensator_drop_slew;                ///< [Pa]
  /// the counterbalance valves' poppet openings x (docs/MODEL.md (19a.1)) [-]; NaN for a
  /// cylinder without one
  std::array<double, 3> cb_opening;
  // the stability against overturning (docs/MODEL.md Part IV): a scenario with a [vehicle]
  // table and the loads sampled; NaN otherwise
  double stability_margin;            ///< eta of (T10); +infinity when no edge is overturned [1]
  double stability_edge;              ///< k_eta of (T10), the edge of stability_margin; -1 with eta infinite [1]
  /// R_k of (T11)-(T12), the upward force of support k on the chassis, 0 for a lifted
  /// one; NaN past the scenario's supports [N]
  std::array<double, kMaxSupports> support_reaction;
  /// the ground projection of the whole machine's centre of gravity at rest, (T13)
  /// (machine_cg): the cargo below the tip, its weight times the stability factor;
  /// a scenario with a [vehicle] table, NaN otherwise [m]
  double machine_cg_x, machine_cg_y;
};

/// Evaluates every derived output of a Sample for one state (used by the
/// simulator and by tests). `work` is copied from the state; the energies since
/// t = 0, which a state alone does not give, are NaN. y has state_size(scenario) entries.
Sample evaluate_sample(const Scenario& scenario, double t, const double* y);

/// Number of entries in the state vector y of the paper's model.
inline constexpr int kStateSize = 9;
/// Hydraulic states the compressible model adds: pA, pB of each cylinder [Pa], then
/// the three spool openings [-] (which follow the schedule with a first-order lag).
inline constexpr int kHydraulicStates = 9;
/// Number of entries in the state vector y of the compressible model.
inline constexpr int kCompressibleStateSize = kStateSize + kHydraulicStates;

/// The slewing crane's states after the paper's nine: phi, psi [rad], phi_dot, psi_dot
/// [rad/s] at kSlewStates, kSlewStates + 1, ... (the planar nine keep their places).
inline constexpr int kSlewStates = kStateSize;
/// Number of entries in the state vector y of the slewing crane (the paper's drive).
inline constexpr int kSlewingStateSize = kStateSize + 4;

/// The slewing crane on the compressible model: the slewing crane's thirteen, then the
/// cylinders' hydraulic states (kHydraulicStates) at kSlewCylinderHydraulics, then the slew
/// drive's pA, pB [Pa] and its spool opening [-] at kSlewChambers, kSlewChambers + 1, + 2.
inline constexpr int kSlewCylinderHydraulics = kSlewingStateSize;
inline constexpr int kSlewChambers = kSlewCylinderHydraulics + kHydraulicStates;
/// Number of entries in the state vector y of the slewing crane on the compressible model.
inline constexpr int kSlewingCompressibleStateSize = kSlewChambers + 3;

/// The slewing crane on the load-sensing supply: the compressible slewing crane's states,
/// then the pump line's pressure p_P [Pa] (docs/MODEL.md §36a).
inline constexpr int kSlewPumpState = kSlewingCompressibleStateSize;
/// Number of entries in the state vector y of the slewing crane on the load-sensing supply.
inline constexpr int kSlewingLoadSensingStateSize = kSlewingCompressibleStateSize + 1;

/// The largest state vector of any model.
inline constexpr int kMaxStateSize = kSlewingLoadSensingStateSize;

/// Where the cylinders' hydraulic states begin in the state vector of a compressible
/// model of `state_size` entries.
inline constexpr int hydraulic_offset(int state_size) {
  return state_size >= kSlewingCompressibleStateSize ? kSlewCylinderHydraulics : kStateSize;
}

/// The load-sensing supply's pump pressure p_P [Pa] after the compressible model's
/// states (docs/MODEL.md Part V).
inline constexpr int kPumpState = kCompressibleStateSize;
/// Number of entries in the state vector y of the compressible model on the
/// load-sensing supply.
inline constexpr int kLoadSensingStateSize = kCompressibleStateSize + 1;

/// Where p_P is in the state vector of a load-sensing model of `state_size` entries: the
/// planar crane's kPumpState, the slewing crane's kSlewPumpState.
inline constexpr int pump_state(int state_size) {
  return state_size == kSlewingLoadSensingStateSize ? kSlewPumpState : kPumpState;
}

/// The EnergyFlows blocks of a run's energy account for a state of `state_size`
/// entries: the three cylinders', then the slew drive's (the slewing crane), then the pump
/// line's (the load-sensing supply).
inline constexpr int kMaxEnergyBlocks = 5;
inline int energy_blocks(int state_size) {
  if (state_size == kSlewingLoadSensingStateSize) return 5;
  return state_size == kSlewingStateSize || state_size == kLoadSensingStateSize ||
                 state_size == kSlewingCompressibleStateSize
             ? 4
             : 3;
}

/// kStateSize, kCompressibleStateSize, kLoadSensingStateSize, kSlewingStateSize,
/// kSlewingCompressibleStateSize or kSlewingLoadSensingStateSize, by the scenario's
/// [hydraulics] model and supply and [slewing] table.
inline int state_size(const Scenario& s) {
  if (s.slewing.enabled) {
    if (s.crane.hydraulics.load_sensing()) return kSlewingLoadSensingStateSize;
    return s.crane.hydraulics.compressible() ? kSlewingCompressibleStateSize : kSlewingStateSize;
  }
  if (s.crane.hydraulics.load_sensing()) return kLoadSensingStateSize;
  return s.crane.hydraulics.compressible() ? kCompressibleStateSize : kStateSize;
}

}  // namespace jibsim
