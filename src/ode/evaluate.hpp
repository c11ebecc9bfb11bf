// evaluate.hpp (internal) - the equations of motion at one state, with every
// intermediate quantity the outputs need.
//
// Solves M q_ddot + h + G = Q_open + Q_hold, where Q_open comes from the open
// cylinders by virtual work (docs/MODEL.md §5; §10, deviation 3) and Q_hold are the
// multipliers of the closed cylinders' constraints. The constraints are written in the relative
// coordinates z = (alpha, gamma = beta - alpha, u3, nu), q = T z: a closed cylinder
// fixes one z_k, since U1, U2, U3 are monotone functions of alpha, gamma, u3
// between the lever-arm losses at which a run stops.
#pragma once

#include <array>
#include <span>

#include <Eigen/Cholesky>

#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/ode/sample.hpp"
#include "jibsim/model/scenario.hpp"
#include "model/segments.hpp"

namespace jibsim {

/// The slewing crane's part of an evaluation (zero in the planar model).
struct SlewEvaluation {
  double phi = 0.0, psi = 0.0;            ///< [rad]
  double phi_dot = 0.0, psi_dot = 0.0;    ///< [rad/s]
  double phi_ddot = 0.0, psi_ddot = 0.0;  ///< [rad/s^2]
  double torque = 0.0;   ///< the slew drive's torque (open) or holding torque (shut) [N m]
  double opening = 0.0;  ///< the slew valve's spool opening [-]
  double flow = 0.0;     ///< the slew valve's flow, 0 when shut [m^3/s]
  double dtorque_dspeed = 0.0;  ///< d torque / d phi_dot of an open slew drive, else 0 [N m s]
  // the compressible model only (zero for the paper's): the rotary actuator's chambers
  double pa = 0.0, pb = 0.0;  ///< chamber pressures, A turning phi positive, B negative [Pa]
  double qa = 0.0, qb = 0.0;  ///< valve flows into the chambers [m^3/s]
  double q_relief = 0.0;      ///< relief flows to tank [m^3/s]
  EnergyFlows flows{};        ///< power flows of the drive and its valve [W]
  /// the fourth section of the load-sensing supply (§36a; 0 otherwise): its flow from the
  /// pump line [m^3/s] and its compensator's drop [Pa]
  double q_supply = 0.0, compensator_drop = 0.0;
  /// time derivatives of its states: pA, pB [Pa/s], the spool opening [1/s]
  std::array<double, 3> hyd_dot{};
  /// the factorisation the six accelerations were solved with (held rows and columns
  /// identity), which the Jacobian solves with again
  Eigen::LDLT<Mat6> mass_z;
};

struct Evaluation {
  Vec4 q, q_dot, q_ddot;  ///< (alpha, beta, u3, nu); the slewing coordinates in `slew`
  MechanicsTerms terms;
  /// the factorisation the accelerations were solved with: the mass matrix in z with
  /// the held coordinates' rows and columns replaced by identity ones (every coordinate
  /// free in the compressible model); the Jacobian solves with it again
  Eigen::LDLT<Mat4> mass_z;
  Cylinder1Kinematics k1;
  Cylinder2Kinematics k2;
  std::array<double, 3> lever;    ///< dU_i/dz_i: dU1/dalpha, dU2/dgamma, 1 [m/rad | -]
  std::array<double, 3> u;        ///< U_i [m]
  std::array<double, 3> u_dot;    ///< [m/s]
  std::array<double, 3> force;    ///< F_i: drive force (open) or holding force (closed) [N]
  std::array<double, 3> dforce_dspeed;  ///< dF_i/dU_i_dot of an open cylinder, else 0 [N s/m]
  std::array<double, 3> opening;  ///< [-]
  std::array<double, 3> flow;     ///< [m^3/s], 0 when closed
  double power;                   ///< sum F_i U_i_dot, and the slew's torque phi_dot [W]
  SlewEvaluation slew;
  // the compressible model only (zero for the paper's)
  std::array<double, 3> pa, pb;    ///< chamber pressures, cap and rod side [Pa]
  std::array<double, 3> qa, qb;    ///< valve flows into the chambers [m^3/s]
  std::array<double, 3> q_relief;  ///< relief flows to tank [m^3/s]
  std::array<EnergyFlows, 3> flows;  ///< power flows of each cylinder and valve [W]
  /// time derivatives of the hydraulic states: pA1, pB1, pA2, pB2, pA3, pB3 [Pa/s],
  /// then the three spool openings [1/s]
  std::array<double, kHydraulicStates> hyd_dot;
  // the load-sensing supply only (docs/MODEL.md Part V; 0 otherwise)
  double pump_pressure = 0.0;       ///< p_P [Pa]
  double load_pressure = 0.0;       ///< p_LS, the highest load pressure [Pa]
  int load_section = -1;            ///< the section whose load sets p_LS: 0-2, 3 the slew, -1 none
  double pump_flow = 0.0;           ///< Q_P [m^3/s]
  double pump_relief = 0.0;         ///< Q_R, the main relief's flow [m^3/s]
  double pump_pressure_dot = 0.0;   ///< dp_P/dt [Pa/s]
  std::array<double, 3> q_supply{};  ///< each section's flow from the pump line [m^3/s]
  std::array<double, 3> compensator_drop{};  ///< [Pa]
  /// the counterbalance valves' openings x (docs/MODEL.md (19a.1)); 0 without one [-]
  std::array<double, 3> cb_opening{};
  EnergyFlows pump_line{};          ///< the pump line's power flows [W]
};

/// The spool openings of the three cylinders' valves and the slew valve (kSlewValve, 0
/// in the planar model) at one instant [-], in [-1, 1].
using Openings = std::array<double, kValves>;

/// The openings the scenario's own spool schedules give at time t [-].
Openings scheduled_openings(const Scenario& s, double t);

/// Chamber geometry of the three cylinders, resolved at the scenario's start pose.
std::array<ChamberGeometry, 3> chamber_geometries(const Scenario& s);

/// The compressible model at time t and state y (size kCompressibleStateSize: the
/// paper's nine, then pA1, pB1, pA2, pB2, pA3, pB3 [Pa], then the spool openings [-];
/// kLoadSensingStateSize on the load-sensing supply, then p_P [Pa]; the slewing crane's
/// kSlewingCompressibleStateSize, sample.hpp, with the slew drive's chambers (S18)-(S23),
/// and kSlewingLoadSensingStateSize on the load-sensing supply, p_P last, the slew the
/// fourth section, docs/MODEL.md §36a).
/// No constraint: a closed valve traps its chambers' oil and the oil holds the rod.
void evaluate_compressible(const Scenario& s, const std::array<ChamberGeometry, 3>& geo, double t,
                           const double* y, Evaluation& e);
/// The same with the commanded spool openings given (a simulator's valve commands) instead
/// of the scenario's schedules at t.
void evaluate_compressible(const Scenario& s, const std::array<ChamberGeometry, 3>& geo,
                           const Openings& commanded_opening, const double* y, Evaluation& e);

/// The sections of the load-sensing valve bank at the state of `e` (whose openings and
/// chamber pressures are filled), in `out`: the three cylinders', then the slew drive's on
/// the slewing crane (docs/MODEL.md §36a).
std::span<const SectionState> valve_bank(const Scenario& s, const Evaluation& e, std::array<SectionState, 4>& out);

/// Initial hydraulic states of the compressible model: the chamber pressures that hold
/// the start pose still with every valve closed (holding forces from the closed-valve
/// evaluation, the unloaded chamber at tank pressure), then the spool openings at t = 0.
/// y_mech: the paper's nine states, or the slewing crane's thirteen.
std::array<double, kHydraulicStates> initial_hydraulic_states(
    const Scenario& s, const std::array<ChamberGeometry, 3>& geo, const double* y_mech);
/// The slew drive's initial states on the compressible model: the chamber pressures that
/// hold the closed-valve slewing torque of the start state y_mech (the slewing crane's
/// thirteen; at rest in the plane pA = pB = p_T), then its spool opening at t = 0.
std::array<double, 3> initial_slew_states(const Scenario& s, const double* y_mech);

/// Evaluates the model for the valve states `open` (0 closed, +1 or -1 open in that
/// sense) at time t and state y (y = q, q_dot, W; then phi, psi, phi_dot, psi_dot for
/// the slewing crane, whose six coordinates it solves for when s.slewing.enabled:
/// docs/MODEL.md §26).
void evaluate(const Scenario& s, const ValveStates& open, double t, const double* y,
              Evaluation& e);
/// The same with the spool openings given instead of the scenario's schedules at t.
void evaluate(const Scenario& s, const ValveStates& open, const Openings& opening,
              const double* y, Evaluation& e);

/// Analytic Jacobian df/dy of the right-hand side y' = f(t, y) at the state of `e`
/// (which `evaluate` filled for the same open, t and y), row-major [9][9]. The
/// mechanics terms are differentiated exactly by dual numbers, the cylinder
/// forces with the analytic derivatives of the linkage and of (23).
void rhs_jacobian(const Scenario& s, const ValveStates& open, const Evaluation& e,
                  double (&J)[9][9]);

/// Analytic Jacobian df/dy of the slewing crane's right-hand side at the state of `e`
/// (which `evaluate` filled for the same open and y), row-major [13][13]: as
/// `rhs_jacobian`, with M, h, G of the six coordinates by dual numbers and the slew
/// drive's torque (23) along phi_dot.
void rhs_jacobian_slewing(const Scenario& s, const ValveStates& open, const Evaluation& e,
                          double (&J)[kSlewingStateSize][kSlewingStateSize]);

/// Analytic Jacobian df/dy of the compressible model's right-hand side at the state of
/// `e` (which `evaluate_compressible` filled with the same geometries), row-major
/// [19][19]: the constant-pressure supply fills the leading 18 x 18 block (the rest 0),
/// the load-sensing supply all of it, p_P the last state. The mechanics as in
/// `rhs_jacobian`; each cylinder's force and pressure rates by `chamber_partials`,
/// chained through U(z), U_dot = lever z_dot and the lever's slope; a spool with a lag
/// adds -1 / tau on its diagonal; on the load-sensing supply every P edge's slopes in
/// p_P and in p_LS, the latter along the states of the section that sets p_LS
/// (docs/MODEL.md §35), and the row of (35.1).
void rhs_jacobian_compressible(const Scenario& s, const std::array<ChamberGeometry, 3>& geo,
                               const Evaluation& e,
                               double (&J)[kLoadSensingStateSize][kLoadSensingStateSize]);

/// Analytic Jacobian df/dy of the slewing crane's right-hand side on the compressible
/// model at the state of `e` (which `evaluate_compressible` filled with the same
/// geometries), row-major [26][26]: the constant-pressure supply fills the leading 25 x 25
/// block in the layout (S23) (the rest 0), the load-sensing supply all of it, p_P the last
/// state. The mechanics as in `rhs_jacobian_slewing` with every coordinate free, the
/// cylinders' forces and pressure rates as in `rhs_jacobian_compressible`, the slew
/// drive's torque and pressure rates by `chamber_partials` of its rotary geometry along
/// phi, phi_dot and its own states; on the load-sensing supply the four sections' P edges
/// and the row of (35.1) as in `rhs_jacobian_compressible` (§36a).
void rhs_jacobian_compressible_slewing(
    const Scenario& s, const std::array<ChamberGeometry, 3>& geo, const Evaluation& e,
    double (&J)[kSlewingLoadSensingStateSize][kSlewingLoadSensingStateSize]);

/// q = T z with z = (alpha, beta - alpha, u3, nu).
Mat4 relative_to_absolute();

/// Velocity after valves close abruptly: the held relative rates become zero by an
/// impulse along the held coordinates only (momentum is kept in the free ones).
Vec4 lock_velocities(const Scenario& s, const ValveStates& open, const Vec4& q,
                     const Vec4& q_dot);
/// The same for the slewing crane's six coordinates q = (alpha, beta, u3, nu, phi, psi):
/// a shut slew valve holds phi as a closed cylinder valve holds its coordinate.
Vec6 lock_velocities(const Scenario& s, const ValveStates& open, const Vec6& q, const Vec6& q_dot);

/// The six coordinates and their rates of a slewing crane's state y.
Vec6 slewing_coordinates(const double* y);
Vec6 slewing_rates(const double* y);

}  // namespace jibsim
