// crane.hpp - the parameters of one loader crane: geometry, masses, inertias,
// linkage dimensions and the three hydraulic cylinders.
//
// A Crane is an immutable value during a run, the model apart from the simulator's
// workspace: the simulator reads it, never writes it. Defaults are the paper's values (Loveikin et al.
// 2020, p. 183); the inertias default to the slender-rod values of
// docs/MODEL.md §10, deviation 2 and are resolved from the masses and lengths by
// `resolve_slender_rod_inertias` when the scenario does not give them.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace jibsim {

/// Dimensions of the two drive mechanisms, Fig. 1-2 of the paper.
/// Cylinder 1 spans the triangle A-O-B (11); cylinder 2 drives the second
/// section through the four-bar linkage E-D-F-G and the triangle C-D-F (12)-(22).
struct LinkageGeometry {
  double AO = 1.6;      ///< column anchor A to pivot O [m]
  double OB = 0.5;      ///< pivot O to rod eye B on the first section [m]
  double CD = 1.6;      ///< cylinder-2 anchor C to linkage pivot D (on the first section) [m]
  double DF = 0.425;    ///< rocker D-F; F carries the rod eye of cylinder 2 [m]
  double FG = 0.425;    ///< coupler F-G [m]
  double EG = 0.425;    ///< knuckle E to G on the second section [m]
  double DE = 0.255;    ///< D to knuckle E along the first section [m]
  double theta1 = 0.192;  ///< angle of the paper's Fig. 1; not used by (11)-(22) [rad]
  double theta2 = 1.378;  ///< angle in (11) [rad]
  double theta3 = 0.384;  ///< angle in (11) [rad]
  double theta4 = 0.157;  ///< angle between D-C and the first section, (21)-(22) [rad]
  double theta5 = 1.57;   ///< angle of E-G to the second section, (14) [rad]
};

/// Sense in which a cylinder's valve drives its rod when the spool opens.
enum class Direction { extend = +1, retract = -1 };

/// +1 for extend, -1 for retract.
constexpr double sign_of(Direction d) { return d == Direction::extend ? 1.0 : -1.0; }

/// One corner of a spool schedule: at time t the valve is open by `opening`.
struct SpoolPoint {
  double t = 0.0;        ///< time [s]
  /// relative spool opening [-]: 0 closed, 1 fully open in the cylinder's `direction`,
  /// -1 fully open the other way
  double opening = 0.0;
};

/// Piecewise-linear spool opening over time, held constant after the last point
/// and before the first. Points are strictly increasing in time (checked by
/// `validate`). The paper's law (docs/MODEL.md §6) is {{0, 0}, {0.1, 1}}.
struct SpoolSchedule {
  std::vector<SpoolPoint> points{{0.0, 0.0}, {0.1, 1.0}};

  /// Opening at time t [-], linear between the points.
  double opening(double t) const;
};

/// The coordinate a TargetClose watches; `none`: no target.
enum class TargetCoordinate { none, alpha, beta, u3, u1, u2 };
/// "alpha", "beta", "u3", "u1", "u2"; "" for none: its name in the scenario format.
const char* to_string(TargetCoordinate c);
/// The coordinate named `name` (as to_string gives it); false for any other text.
bool from_string(std::string_view name, TargetCoordinate& c);

/// A command that closes a valve when a coordinate reaches a target: from the
/// instant the coordinate crosses `value`, the spool runs linearly from its opening
/// then to 0 over `ramp` seconds; the rest of the spool schedule is dropped.
struct TargetClose {
  TargetCoordinate coordinate = TargetCoordinate::none;  ///< alpha, beta, u3, u1 or u2; none: no target
  double value = 0.0;      ///< target [rad or m]
  double ramp = 0.1;       ///< closing time of the spool [s]
  bool enabled() const { return coordinate != TargetCoordinate::none; }
};

/// Relief setting over supply pressure of a relief valve a scenario does not set
/// (docs/MODEL.md §16): 1.25 pn, clear of the supply so that a valve drive never
/// opens it, low enough to cap a pressure spike [-].
inline constexpr double kReliefFactor = 1.25;

/// A point of a spool's flow curve: at |opening| (a fraction of the spool's travel, as
/// the schedules give it) the valve passes `fraction` of its flow at full opening [-].
struct FlowPoint {
  double opening;
  double fraction;
};

/// The spool's characteristic (docs/MODEL.md (23d)): the metered flow fraction over the
/// opening, a monotone cubic through (deadband, 0), the points and (1, 1). Empty: the
/// linear metering of (23b).
struct FlowCurve {
  std::vector<FlowPoint> points;
  bool empty() const { return points.empty(); }
};

/// The chamber of a cylinder a counterbalance valve sits on: the one that holds the load
/// (docs/MODEL.md §19a).
enum class HoldingChamber {
  a,  ///< the cap side (the default: a luffing cylinder carries the load on its cap side)
  b,  ///< the rod side
};
/// "a" or "b": its name in the scenario format.
const char* to_string(HoldingChamber c);
bool from_string(std::string_view name, HoldingChamber& c);

/// One hydraulic cylinder with its valve.
struct Cylinder {
  double area = 0.0;        ///< A_i, piston area of the working chamber [m^2]
  Direction direction = Direction::extend;  ///< commanded sense of motion
  double qmax = 0.0;        ///< Qmax_i, valve flow at full opening [m^3/s]
  SpoolSchedule spool;      ///< spool opening over time
  /// Working area when the spool is open the other way (negative opening), e.g. the
  /// rod-side annulus [m^2]; 0 means the same as `area`.
  double reverse_area = 0.0;
  TargetClose close_at;     ///< optional target-based close

  // the compressible two-chamber model only (docs/MODEL.md Part II); the paper's model
  // ignores these. Chamber A is the cap side (its volume grows as U_i extends),
  // chamber B the rod side.
  /// Area of the chamber that is not the working one, as a fraction of `area`, when
  /// `reverse_area` is 0 [-]: for an extending cylinder A_B = ratio * area, for a
  /// retracting one A_A = area / ratio (default 0.5: a 2:1 cylinder).
  double rod_area_ratio = 0.5;
  /// U_i at x = 0, the fully retracted rod: the shortest length [m]; used only when
  /// `stroke` > 0. The stroke keys are one set for every model: the compressible
  /// model's end stops and the working range of the charts (docs/STUDIES.md §4.1);
  /// `chamber_geometry` resolves them.
  double retracted_length = 0.0;
  /// Stroke [m]: the longest length is retracted_length + stroke; 0 derives both
  /// from the start length U_i(0): retracted_length = U_i(0) / 2, stroke = 1.5 U_i(0),
  /// so the run starts a third of the way out.
  double stroke = 0.0;
  double dead_volume_a = 5e-4;  ///< V_A0, cap-side volume at x = 0, with hoses and ports [m^3]
  double dead_volume_b = 5e-4;  ///< V_B0, rod-side volume at x = stroke, with hoses [m^3]
  /// Setting of the cap-side relief valve [Pa]; a scenario file that does not give it
  /// takes kReliefFactor * pn (25 MPa for the paper's 20 MPa). Both models: the
  /// compressible one's relief flow, the cap of the paper's drive (docs/MODEL.md §6.1).
  double relief_pressure_a = 25e6;
  double relief_pressure_b = 25e6;  ///< the rod side's, as relief_pressure_a [Pa]
  /// Largest |working pressure| the cylinder may hold statically, the rating of the
  /// load charts (docs/STUDIES.md §4.1) [Pa]; the default is the paper's P_n = 20 MPa: its
  /// drive cannot hold more than its supply. Used by the charts under either model.
  double pressure_limit = 20e6;
  double leakage = 0.0;     ///< internal leakage A -> B per pressure difference [m^3/(s Pa)]
  double spool_time_constant = 0.0;  ///< first-order lag of the spool, 0 = none [s]
  /// Overlap of the spool, as a fraction of its travel, in [0, 1) [-]: an opening with
  /// |opening| <= deadband is closed (the paper's drive holds the rod, the compressible
  /// model traps the oil); beyond it the metering edge opens by
  /// (|opening| - deadband) / (1 - deadband) (docs/MODEL.md §6.1). 0: no overlap.
  double deadband = 0.0;
  /// The spool's flow curve past the overlap (docs/MODEL.md (23d)); empty: linear.
  FlowCurve flow_curve{};
  double viscous_friction = 0.0;     ///< c_v, friction per rod speed [N s/m]
  double coulomb_friction = 0.0;     ///< F_c, Coulomb friction, smoothed by tanh [N]
  /// F_s, breakaway (static) friction of the Stribeck law [N]; 0 = no Stribeck peak,
  /// else at least `coulomb_friction`.
  double static_friction = 0.0;
  /// dp_C, the pressure drop a pre-compensated load-sensing section's compensator holds
  /// across its spool; qmax passes the fully open spool at this drop (docs/MODEL.md
  /// Part V) [Pa]. Used only with hydraulics.supply = "load_sensing".
  double compensator_margin = 1e6;
  /// The pressure drop at which a fully open edge to tank (A-T, B-T) passes qmax, the
  /// compressible model's meter-out edges (docs/MODEL.md (24b)); 0: the P edges' nominal
  /// drop, pn - p_T (on the load-sensing supply pump_max_pressure - p_T) [Pa].
  double tank_edge_drop = 0.0;
  // the counterbalance valve between the 4/3 valve's working port and the holding
  // chamber H (docs/MODEL.md §19a); the compressible model only
  bool counterbalance = false;  ///< the cylinder has a counterbalance valve
  HoldingChamber cb_chamber = HoldingChamber::a;  ///< H, the load-holding chamber it sits on
  double cb_setting = 25e6;           ///< p_crack, crack pressure of the poppet without pilot [Pa]
  double cb_pilot_ratio = 4.0;        ///< psi, pilot area over poppet seat area [-]
  double cb_opening_pressure = 5e6;   ///< dp_open, rise above p_crack to the full opening [Pa]
  double cb_qmax = 1e-3;              ///< flow of the fully open poppet at cb_nominal_drop [m^3/s]
  double cb_nominal_drop = 1e6;       ///< the pressure drop of cb_qmax [Pa]

  /// Area of the working chamber for a spool open in `sense` (+1 as `direction`,
  /// -1 the other way; 0, closed, counts as +1) [m^2].
  double working_area(int sense) const { return sense < 0 && reverse_area > 0.0 ? reverse_area : area; }
  /// +1 or -1: the sense in which the rod is driven, along U_i, for a spool open in `sense`.
  double drive_sign(int sense) const { return sense < 0 ? -sign_of(direction) : sign_of(direction); }
};

/// The model of the hydraulic drives.
enum class HydraulicsModel {
  paper,         ///< one pressure per cylinder, (23) (the default)
  compressible,  ///< two chamber pressures per cylinder as states (docs/MODEL.md Part II)
};
/// "paper" or "compressible": its name in the scenario format.
const char* to_string(HydraulicsModel m);
bool from_string(std::string_view name, HydraulicsModel& m);

/// How the compressible model's valve meters the flow.
enum class ValveLaw {
  orifice,  ///< turbulent orifice edges P-A, B-T (and reverse) (the default)
  paper,    ///< flow into the working chamber Q (1 - p|p| / Pn^2) as (23), the other to tank by orifice
};
/// "orifice" or "paper": its name in the scenario format.
const char* to_string(ValveLaw l);
bool from_string(std::string_view name, ValveLaw& l);

/// What feeds the compressible model's valves (docs/MODEL.md Part V).
enum class Supply {
  constant_pressure,  ///< a source holding pn at every valve (the default)
  load_sensing,       ///< one load-sensing pump, a pump line and compensated sections
};
/// "constant_pressure" or "load_sensing": its name in the scenario format.
const char* to_string(Supply m);
bool from_string(std::string_view name, Supply& m);

/// Where a load-sensing section's pressure compensator sits (docs/MODEL.md Part V).
enum class Compensation {
  pre,   ///< upstream of the spool: each section holds its own margin across its spool
  post,  ///< downstream of the spool (flow sharing): every spool sees p_P - p_LS
};
/// "pre" or "post": its name in the scenario format.
const char* to_string(Compensation c);
bool from_string(std::string_view name, Compensation& c);

/// Supply side of the drive characteristic (23).
struct Hydraulics {
  double pn = 20e6;    ///< P_n, pressure of the working fluid in the system [Pa]
  double rho = 850.0;  ///< oil density [kg/m^3]; used by (24) only, kept for reference
  /// Half-width of the smoothing band of sqrt in (23), expressed as a working-chamber
  /// pressure [Pa]: below it the characteristic is a smooth odd cubic instead of
  /// sgn(s) sqrt(|s|) (docs/MODEL.md §6; §10, deviation 11).
  double smoothing_pressure = 5e4;
  /// Flow floor as a fraction of qmax while a valve is open [-]: keeps s = 1 - A w / Q
  /// finite at the instant a spool starts to open (Q = 0, w = 0).
  double flow_floor_fraction = 1e-7;

  /// "paper": one pressure per cylinder, (23) (the default); "compressible": two
  /// chamber pressures per cylinder as states, 4/3 valves, relief valves, end stops
  /// (docs/MODEL.md Part II).
  HydraulicsModel model = HydraulicsModel::paper;
  // the compressible model only
  /// "orifice": turbulent orifice edges P-A, B-T (and reverse); "paper": flow into the
  /// working chamber Q (1 - p|p| / Pn^2) as (23), the other chamber to tank by orifice.
  ValveLaw valve_law = ValveLaw::orifice;
  double oil_bulk_modulus = 1.4e9;     ///< K_oil [Pa]
  double hose_bulk_modulus = 1.0e9;    ///< K_hose, compliance of the hoses as a modulus [Pa]
  double steel_bulk_modulus = 2.0e10;  ///< K_steel, compliance of tubes and barrels [Pa]
  /// Volume fraction of undissolved air in the oil at atmospheric pressure [-], 0 = none;
  /// isothermal: it softens the oil at low pressure and keeps the absolute pressure
  /// above zero (mixture_bulk_modulus in hydraulics.hpp).
  double air_fraction = 0.0;
  double tank_pressure = 1e5;          ///< p_T, return line (gauge, as Pn) [Pa]
  /// Half-width of the laminar band of the orifice law [Pa]: below it the flow is a
  /// smooth odd cubic of the pressure drop instead of its signed square root.
  double laminar_pressure = 1e5;
  /// Pressure rise above a relief setting at which the relief valve passes qmax [Pa];
  /// the onset is smoothed over `laminar_pressure`.
  double relief_override = 1e6;
  double end_stop_stiffness = 1e8;  ///< k_s of the end stops [N/m]
  double end_stop_damping = 1e6;    ///< c_s of the end stops [N s/m]
  double end_stop_width = 1e-3;     ///< penetration over which the stop's force ramps in [m]
  double friction_velocity = 1e-3;  ///< v_s of tanh(U_dot / v_s) in the Coulomb law [m/s]
  /// v_st, speed over which the Stribeck peak decays, exp(-(U_dot / v_st)^2) [m/s]
  double stribeck_velocity = 1e-2;

  // the load-sensing supply (docs/MODEL.md Part V), compressible model only
  Supply supply = Supply::constant_pressure;  ///< pn at every valve, or the LS pump
  double pump_max_flow = 1e-3;      ///< Q_max of the pump at full displacement [m^3/s]
  double pump_max_pressure = 25e6;  ///< p_max, setting of the main relief on the pump line [Pa]
  double ls_margin = 2e6;           ///< dp_LS, pump pressure held above the highest load pressure [Pa]
  Compensation compensation = Compensation::pre;  ///< where the sections' compensators sit
  double pump_volume = 1e-3;        ///< V_P, oil volume of the pump line with its hoses [m^3]
  /// dp_R, the pressure error over which the pump's controller swings from zero to full
  /// flow: Q = Q_max clamp((p_LS + dp_LS - p_P) / dp_R) [Pa]
  double pump_regulation_pressure = 1e5;
  /// p_c, the pump's pressure cut-off: above it the pump destrokes whatever the load
  /// signal asks; 0 sets it kCutoffBelowRelief (2 MPa) below pump_max_pressure [Pa]
  double pump_cutoff_pressure = 0.0;

  bool compressible() const { return model == HydraulicsModel::compressible; }
  /// the load-sensing supply of the compressible model
  bool load_sensing() const { return compressible() && supply == Supply::load_sensing; }
  /// 1/K_eff = 1/K_oil + 1/K_hose + 1/K_steel [Pa]
  double effective_bulk_modulus() const {
    return 1.0 / (1.0 / oil_bulk_modulus + 1.0 / hose_bulk_modulus + 1.0 / steel_bulk_modulus);
  }
};

/// The whole crane: the rigid links, the cargo, the linkages and the drives.
struct Crane {
  double l1 = 4.0;    ///< length of the first jib section [m]
  double l2 = 2.0;    ///< length of the second jib section [m]
  double l3 = 0.8;    ///< rope length, boom tip to cargo [m]
  double m1 = 350.0;  ///< mass of the first jib section [kg]
  double m2 = 155.0;  ///< mass of the second jib section [kg]
  double m3 = 65.0;   ///< mass of the telescopic section [kg]
  double m4 = 500.0;  ///< mass of the cargo (point mass) [kg]
  double J1 = 350.0 * 16.0 / 3.0;  ///< inertia of the first section about the pivot O [kg m^2]
  double J2 = 155.0 * 4.0 / 12.0;  ///< inertia of the second section about its centre [kg m^2]
  double J3 = 65.0 * 4.0 / 12.0;   ///< inertia of the telescope about its centre [kg m^2]
  double g = 9.81;    ///< gravitational acceleration [m/s^2]
  LinkageGeometry linkage;
  Hydraulics hydraulics;
  /// Cylinders 1 (first section), 2 (second section), 3 (telescope). Areas and
  /// directions are the paper's; qmax are the calibrated values of scenarios/paper2020.toml.
  std::array<Cylinder, 3> cylinders{{
      {0.012265, Direction::extend, 4.8151978695831576e-4, {}, 0.0, {}},
      {0.00915, Direction::retract, 3.012353741443583e-4, {}, 0.0, {}},
      {0.00185, Direction::extend, 1.0559677575293606e-4, {}, 0.0, {}},
  }};
};

/// Slender-rod inertias of docs/MODEL.md §10, deviation 2: J1 = m1 l1^2 / 3 (about O),
/// J2 = m2 l2^2 / 12 and J3 = m3 l2^2 / 12 (about the centres of mass).
struct SlenderRodInertias {
  double J1, J2, J3;
};
SlenderRodInertias slender_rod_inertias(double l1, double l2, double m1, double m2, double m3);

}  // namespace jibsim
