// hydraulics.hpp - the paper's drive characteristic (23) with valve flow (24), and
// the compressible two-chamber cylinder with its 4/3 valve (docs/MODEL.md Part II).
//
// With w the rod speed in the commanded direction and Q the valve flow,
// s = 1 - A w / Q and the force along the commanded direction is
//     F = Pn A phi(s),   phi(s) = sgn(s) sqrt(|s|)   (docs/MODEL.md §6; §10, deviation 10)
// A negative phi is the braking force of the meter-out side. Near s = 0, where
// sqrt has an infinite slope, phi is replaced by the odd cubic that meets
// sqrt in value and slope at |s| = eps, with eps = (p_band / Pn)^2 so that the
// band is |p| < p_band in working-chamber pressure. Q = Qmax * opening(t)
// replaces (24), whose orifice data the paper does not give (item 8).
#pragma once

#include <array>

#include "jibsim/model/crane.hpp"

namespace jibsim {

/// phi(s) and its derivative, smoothed on |s| < eps (eps > 0).
struct DriveValue {
  double phi;      ///< [-]
  double dphi_ds;  ///< [-]
};
DriveValue drive_characteristic(double s, double eps);

/// Force of one open cylinder along its two ends (positive pushing them apart) [N],
/// and its derivative with respect to the rod speed dU/dt [N s/m].
struct CylinderForce {
  double force;          ///< F_i [N]
  double dforce_dspeed;  ///< dF_i / dU_i_dot [N s/m]
  double flow;           ///< Q_i, the valve flow used [m^3/s]
};

/// The metering opening of a spool with overlap `deadband` in [0, 1) at spool opening
/// `opening` in [-1, 1] (docs/MODEL.md (23b)): 0 on |opening| <= deadband, else
/// sgn(opening) (|opening| - deadband) / (1 - deadband), so that the edge opens at the
/// end of the overlap and passes Qmax fully open [-]. `opening` itself when deadband is
/// 0. `slope` receives its derivative (0 inside the overlap, 1 / (1 - deadband) beyond).
double metered_opening(double opening, double deadband, double* slope = nullptr);

/// The flow fraction of a spool's flow curve at |opening| = a in (deadband, 1]
/// (docs/MODEL.md (23d)): the monotone cubic Hermite interpolant through (deadband, 0),
/// the curve's points and (1, 1), with the weighted harmonic mean of the neighbouring
/// secants as the slope at an inner knot and the secant at the two ends [-]. `slope`
/// receives d fraction / d a. The curve is a valid one (validate, scenario.hpp).
double flow_fraction(const FlowCurve& curve, double deadband, double a, double* slope = nullptr);

/// The metering opening of a cylinder's (or the slew drive's) valve at spool opening
/// `opening`: (23b) with its overlap, and past it its flow curve (23d) when it has one,
/// sgn(opening) flow_fraction(|opening|) [-]. `slope` receives its derivative.
double metered_opening(double opening, const Cylinder& cyl, double* slope = nullptr);

/// The spool opening that meters through the valve's flow curve what `opening` meters
/// through the linear metering (23b): sgn(opening) a with flow_fraction(a) = the linear
/// metering of |opening| (docs/MODEL.md (23f)), so that a command computed for the linear
/// metering passes its flow on a valve with a flow curve [-]. `opening` itself without a
/// curve or inside the overlap.
double linear_metering_opening(double opening, const Cylinder& cyl);

/// true when a spool at `opening` lies inside its overlap `deadband`: |opening| <=
/// deadband (opening == 0 without overlap), a closed valve (docs/MODEL.md (23b)).
inline bool inside_overlap(double opening, double deadband) {
  return deadband > 0.0 ? (opening <= deadband && opening >= -deadband) : opening == 0.0;
}

/// The relief settings the paper's drive is capped at for a spool open in `sense`
/// (docs/MODEL.md (23c)): `drive` of the working chamber (relief_pressure_a when the rod
/// is driven along +U, the cap side; relief_pressure_b along -U), `brake` of the other
/// chamber, which holds the braking pressure of a negative phi [Pa].
struct ReliefSettings {
  double drive, brake;  ///< [Pa], > 0
};
ReliefSettings paper_relief(const Cylinder& cyl, int sense);

/// The working-chamber pressure `p` of (23) capped by the relief valves (docs/MODEL.md
/// (23c)): p itself on [-brake + band/2, drive - band/2], exactly `drive` for p >=
/// drive + band/2 and -brake for p <= -brake - band/2, between them a quadratic blend
/// (C1, never beyond the settings) [Pa]. `slope` receives dp_capped/dp in [0, 1].
double relief_capped_pressure(double p, const ReliefSettings& relief, double band, double* slope = nullptr);

/// (23) for cylinder `cyl` with valve opening `opening` in [-1, 1], open in `sense`
/// (+1 along `direction`, -1 the other way, with `reverse_area`; the sign of the
/// segment, so that it is known while the opening is still 0 at a ramp's start),
/// and rod speed `u_dot` [m/s]. The opening is metered through the spool's overlap
/// (23b) and the pressure capped by the relief settings (23c): with no overlap and the
/// pressure below the settings' blend, (23) as the paper has it.
CylinderForce open_cylinder_force(const Cylinder& cyl, const Hydraulics& hyd, double opening,
                                  int sense, double u_dot);

/// The working-chamber pressure of (23) for a cylinder force [Pa]: p = d F / A,
/// with d = +1 (extend) or -1 (retract) for sense +1 (or a closed valve), reversed
/// with the reverse area for sense -1. It equals Pn while an open rod is at rest.
double working_pressure(const Cylinder& cyl, double force, int sense = 1);

/// The paper's model read as one working chamber: the pressure p of `working_pressure`
/// and the flow A w the chamber takes in at rod speed `u_dot` [m/s] (the displaced
/// volume per time; negative when the rod is pushed back). `drive` is the sense in
/// which that chamber drives the rod along U (Cylinder::drive_sign).
struct WorkingChamber {
  double pressure;  ///< [Pa]
  double flow;      ///< [m^3/s]
  double drive;     ///< +1 or -1
};
WorkingChamber working_chamber(const Cylinder& cyl, double force, int sense, double u_dot);

// ---------------------------------------------------------------------------------------
// the compressible model: per cylinder a cap-side chamber A (its volume grows as U
// extends) and a rod-side chamber B, each with its pressure as a state,
//     dpA/dt = K(pA) / V_A (Q_A - A_A dU/dt),   dpB/dt = K(pB) / V_B (Q_B + A_B dU/dt),
//     V_A = V_A0 + A_A x,  V_B = V_B0 + A_B (stroke - x),  x = U - U_retracted,
// and the force F = pA A_A - pB A_B - friction + end stops along U.

/// Atmospheric pressure, the zero of the gauge pressures [Pa].
inline constexpr double kAtmosphericPressure = 101'325.0;

/// Bulk modulus of the oil with its undissolved air at gauge pressure `p` [Pa]: with
/// K_l = effective_bulk_modulus(), air fraction x0 at atmospheric pressure p0 and the
/// absolute pressure P = p + p0, the air takes the volume share
///     phi = x0 p0 / ((1 - x0) P + x0 p0)   (isothermal)
/// and 1/K = (1 - phi)/K_l + phi/P, so K -> P as P -> 0: the oil cannot be drawn below
/// vacuum. K_l when x0 = 0. `slope` receives dK/dp [-] (0 below P = 1 Pa, where P is
/// held at 1 Pa).
double mixture_bulk_modulus(const Hydraulics& hyd, double p, double* slope = nullptr);

/// The chamber geometry of one cylinder, with the defaults resolved.
struct ChamberGeometry {
  double area_a;       ///< A_A, cap side [m^2]
  double area_b;       ///< A_B, rod side [m^2]
  double u_retracted;  ///< U at x = 0 [m]
  double stroke;       ///< [m]
  /// the slew drive's rotary actuator (docs/MODEL.md (S20)): both chambers of constant
  /// volume, V_A = dead_volume_a and V_B = dead_volume_b, and no end stops (u_retracted
  /// and stroke unused); the areas are the displacement D [m^3/rad]
  bool rotary = false;
};

/// Resolves areas, retracted length and stroke for a cylinder whose length at the
/// start pose is `u_start` [m] (Cylinder's doc comments give the defaults).
ChamberGeometry chamber_geometry(const Cylinder& cyl, double u_start);

/// The slew drive's chambers under the compressible model: A turns phi positive, B
/// negative, each of area `drive.area` (the displacement D) and of constant volume.
ChamberGeometry rotary_geometry(const Cylinder& drive);

/// The smooth, odd orifice characteristic sgn(r) sqrt(|r|) of a relative pressure
/// drop r = dp / dp_nominal, replaced on |dp| < band by the cubic of
/// `drive_characteristic` (continuous in value and slope) [-]; `slope` receives its
/// derivative with respect to dp [1/Pa].
double orifice_characteristic(double dp, double dp_nominal, double band, double* slope = nullptr);

/// C1 ramp: 0 for d <= 0, d^2 / (2 w) on (0, w), d - w / 2 beyond [same unit as d];
/// `slope` receives its derivative in [0, 1], `curvature` its second derivative
/// (1 / w on (0, w), else 0: the value of the side the branches above take at a corner).
double smooth_ramp(double d, double w, double* slope = nullptr, double* curvature = nullptr);

/// Friction force of a rod moving at `u_dot` [m/s], opposing the motion [N]:
///     c_v U_dot + (F_c + (F_s - F_c) exp(-(U_dot / v_st)^2)) tanh(U_dot / v_s),
/// viscous, Coulomb and the Stribeck peak (none when static_friction is 0);
/// `slope` receives its derivative with respect to U_dot [N s/m].
double friction_force(const Cylinder& cyl, const Hydraulics& hyd, double u_dot,
                      double* slope = nullptr);

/// Power flows of one cylinder and its valve: rates [W] in ChamberState, their time
/// integrals [J] in SimulationResult. With the net flows the pressure rates imply,
///     supply - tank = throttling + relief + leakage + compression + friction
///                     + stop_damping + stop_spring + work
/// holds identically (docs/MODEL.md §19).
struct EnergyFlows {
  double supply;        ///< p_n times the flow drawn from the supply line
  double tank;          ///< p_T times the flow returned to tank (metering edges, reliefs)
  double throttling;    ///< pressure drop times flow over the valve's metering edges
  double relief;        ///< (p - p_T) times the relief flows
  double leakage;       ///< (p_A - p_B) times the leakage across the piston
  double compression;   ///< p V / K(p) dp/dt of both chambers: into the oil's elasticity
  double friction;      ///< friction force times rod speed, dissipated
  double stop_damping;  ///< end-stop damper force times rod speed, dissipated
  double stop_spring;   ///< rate of the elastic energy of the end-stop springs
  double work;          ///< F dU/dt: to the crane
  /// pressure drop times flow over the load-sensing sections' compensators (0 under the
  /// constant-pressure supply, docs/MODEL.md §36)
  double compensation;
  /// pressure drop across the counterbalance valves' poppets times their flow (0 without
  /// a counterbalance valve, docs/MODEL.md §19a)
  double counterbalance;

  /// The terms in the order above, for integration as one vector.
  static constexpr int kTerms = 12;
  void to_array(double* out) const;
  static EnergyFlows from_array(const double* in);
  EnergyFlows& operator+=(const EnergyFlows& o);
  /// throttling + relief + leakage + friction + stop_damping + compensation + counterbalance:
  /// turned into heat
  double dissipated() const {
    return throttling + relief + leakage + friction + stop_damping + compensation + counterbalance;
  }
  /// supply - tank: the hydraulic power (energy) put in
  double input() const { return supply - tank; }
};

/// The flows of the three cylinders added up.
EnergyFlows total(const std::array<EnergyFlows, 3>& cylinders);

/// What a load-sensing section's valve is fed with (docs/MODEL.md Part V): the pump
/// line's pressure p_P and the highest load pressure p_LS [Pa].
struct SectionSupply {
  double pump_pressure;  ///< p_P [Pa]
  double load_sensing;   ///< p_LS [Pa]
};

/// Flows, pressure rates and force of one cylinder of the compressible model.
struct ChamberState {
  double force;     ///< F along U, pushing the ends apart [N]
  double pa_dot;    ///< dpA/dt [Pa/s]
  double pb_dot;    ///< dpB/dt [Pa/s]
  double qa;        ///< valve flow into chamber A [m^3/s]
  double qb;        ///< valve flow into chamber B [m^3/s]
  double q_relief;  ///< flow through both relief valves to tank [m^3/s]
  double q_leak;    ///< internal leakage A -> B [m^3/s]
  double f_stop;    ///< force of the end stops [N]
  /// flow drawn from the supply (both P edges) [m^3/s]: the section's granted flow
  double q_supply;
  /// the load-sensing section's compensator drop across the open P edge [Pa]; 0 under
  /// the constant-pressure supply
  double compensator_drop;
  /// x of the counterbalance valve (docs/MODEL.md (19a.1)); 0 without one [-]
  double cb_opening;
  EnergyFlows power;  ///< [W]
};

/// The compressible model of one cylinder at spool opening `opening` in [-1, 1]
/// (positive: along `direction`), length `u` [m], rod speed `u_dot` [m/s] and chamber
/// pressures `pa`, `pb` [Pa]. `ls` non-null: the P edges fed by a load-sensing section
/// (docs/MODEL.md (32.3)-(32.6)) instead of the constant pressure pn.
ChamberState chamber_state(const Cylinder& cyl, const Hydraulics& hyd, const ChamberGeometry& geo,
                           double opening, double u, double u_dot, double pa, double pb,
                           const SectionSupply* ls = nullptr);

/// Partial derivatives of one output of `chamber_state` with respect to its inputs.
struct ChamberSensitivity {
  double opening;  ///< per unit spool opening [unit of the output]
  double u;        ///< per metre of length U [unit / m]
  double u_dot;    ///< per rod speed [unit s / m]
  double pa, pb;   ///< per chamber pressure [unit / Pa]
  /// per pump pressure p_P and per load-sensing pressure p_LS [unit / Pa] (0 under the
  /// constant-pressure supply)
  double p_pump, p_ls;
};

/// The partials of the force and of both pressure rates of `chamber_state` at the same
/// inputs, exact: every piece of the model is C1 (the laminar band, the ramps, tanh and
/// exp), except the metering edges in the opening at opening = 0, where the value for
/// an opening towards `direction` (opening -> 0+) is given.
struct ChamberPartials {
  ChamberSensitivity force;   ///< of F [N]
  ChamberSensitivity pa_dot;  ///< of dpA/dt [Pa/s]
  ChamberSensitivity pb_dot;  ///< of dpB/dt [Pa/s]
  ChamberSensitivity q_supply;  ///< of the flow drawn from the supply [m^3/s]
};
ChamberPartials chamber_partials(const Cylinder& cyl, const Hydraulics& hyd,
                                 const ChamberGeometry& geo, double opening, double u,
                                 double u_dot, double pa, double pb,
                                 const SectionSupply* ls = nullptr);

/// The counterbalance valve's poppet opening x (docs/MODEL.md (19a.1)) at the holding
/// chamber's pressure `p_hold` and the pilot (the other chamber's) pressure `p_pilot`
/// [Pa]: with d = (p_hold + psi p_pilot - p_crack) / dp_open, x = R(d + w/2, w) -
/// R(d - 1 + w/2, w), R the ramp of smooth_ramp, w = laminar_pressure / dp_open: d itself
/// on [w/2, 1 - w/2], exactly 0 below -w/2 and 1 beyond 1 + w/2, C1 [-]. `d_hold` and
/// `d_pilot` receive its partials [1/Pa].
double counterbalance_opening(const Cylinder& cyl, const Hydraulics& hyd, double p_hold, double p_pilot,
                              double* d_hold = nullptr, double* d_pilot = nullptr);

/// The opening g of two square-root orifices in series, each given by its own opening
/// (the flow it passes at one common pressure drop, as a fraction): g = g1 g2 /
/// sqrt(g1^2 + g2^2), 0 when either is 0 (docs/MODEL.md (19a.2)). `d1`, `d2` receive its
/// partials (at g1 = g2 = 0 both 0).
double series_opening(double g1, double g2, double* d1 = nullptr, double* d2 = nullptr);

/// Chamber pressures that balance a force `holding_force` [N] at rest: the chamber
/// that does not carry the load is at the tank pressure, the other one carries it.
struct ChamberPressures {
  double pa, pb;  ///< [Pa]
};
ChamberPressures holding_pressures(const Hydraulics& hyd, const ChamberGeometry& geo,
                                   double holding_force);

}  // namespace jibsim
