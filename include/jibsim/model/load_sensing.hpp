// load_sensing.hpp - the load-sensing supply of the compressible model (docs/MODEL.md
// Part V): the load signal, the sections' pressure compensators, the pump's controller
// and the main relief on the pump line.
//
// The pump line's pressure p_P is a state,
//     dp_P/dt = K(p_P) / V_P (Q_P - sum_i q_i - Q_R),                           (35.1)
// the pump a flow source controlled towards p_LS + dp_LS, p_LS the highest load pressure
// among the open sections; each section's P edge is fed through its compensator.
#pragma once

#include <span>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/hydraulics.hpp"

namespace jibsim {

/// Metered opening |m| at which a section's load port is fully connected to its
/// working chamber; below it the signal blends from tank pressure (32.1) [-].
inline constexpr double kLoadPortOpening = 0.01;
/// Width of the C1 rounding of the pump controller's clamp to [0, 1] (33.2), as a
/// fraction of full flow [-].
inline constexpr double kPumpClampWidth = 0.1;

/// One section's load signal (32.1) and its partials.
struct LoadSignal {
  double pressure;   ///< s_i [Pa]
  double d_pa, d_pb;  ///< per chamber pressure [-]
  double d_opening;  ///< per spool opening [Pa]
};
/// The load signal of section `cyl` at spool opening `opening` and chamber pressures
/// pa, pb: p_T + (p_w - p_T) min(1, |m| / kLoadPortOpening), p_w the chamber the open
/// P edge feeds, p_T with the spool inside its overlap (32.1).
LoadSignal load_signal(const Cylinder& cyl, const Hydraulics& hyd, double opening, double pa, double pb);

/// One section of the valve bank at an instant: the three cylinders' and, on the slewing
/// crane, the slew drive's as the fourth (§36a).
struct SectionState {
  const Cylinder* valve;  ///< the section's valve and drive
  double opening;         ///< spool opening [-]
  double pa, pb;          ///< chamber pressures [Pa]
};
/// The highest load pressure p_LS (32.2) and the section that sets it (-1: every spool
/// closed, p_LS = p_T), with that section's partials.
struct HighestLoad {
  double pressure;  ///< p_LS [Pa]
  int section;      ///< the index into the sections, or -1
  LoadSignal signal;  ///< the partials of p_LS along the section's own states
};
HighestLoad highest_load(const Hydraulics& hyd, std::span<const SectionState> sections);

/// One P edge of a load-sensing section fully open (32.3)-(32.6): its flow and partials.
struct SupplyEdge {
  double flow;              ///< [m^3/s]
  double d_chamber;         ///< per pressure of the chamber it feeds [m^3/(s Pa)]
  double d_pump, d_ls;      ///< per p_P and per p_LS [m^3/(s Pa)]
  double compensator_drop;  ///< the compensator's pressure drop [Pa]
};
/// The P edge to a chamber at pressure `p_chamber` fed by `supply` through the
/// section's compensator (pre: (32.3)-(32.4), post: (32.5)-(32.6)).
SupplyEdge supply_edge(const Cylinder& cyl, const Hydraulics& hyd, const SectionSupply& supply,
                       double p_chamber);

/// Default distance of the pump's pressure cut-off below the main relief's setting
/// (`hydraulics.pump_cutoff_pressure` = 0, §33) [Pa].
inline constexpr double kCutoffBelowRelief = 2e6;

/// The pump's cut-off setting p_c: `pump_cutoff_pressure`, or pump_max_pressure -
/// kCutoffBelowRelief when that is 0 [Pa].
double cutoff_pressure(const Hydraulics& hyd);

/// The pump's delivery (33.1), (33.2), (33.5), (33.6) and its partials: the LS
/// controller's displacement or the cut-off's, the smaller.
struct PumpFlow {
  double flow;    ///< Q_P [m^3/s]
  double d_pump;  ///< dQ_P/dp_P [m^3/(s Pa)]
  double d_ls;    ///< dQ_P/dp_LS [m^3/(s Pa)]
};
PumpFlow pump_flow(const Hydraulics& hyd, double p_pump, double p_ls);

/// The main relief's flow from the pump line to tank (34.1) [m^3/s]; `slope` its
/// derivative per p_P.
double main_relief_flow(const Hydraulics& hyd, double p_pump, double* slope = nullptr);

/// The LS controller's standby pressure for a load pressure p_LS (33.4): at and above
/// it the controller asks nothing [Pa].
double standby_pressure(const Hydraulics& hyd, double p_ls);

/// The lowest pump pressure at which the pump delivers nothing for a load pressure
/// p_LS: the standby (33.4) or the cut-off's standby (33.7), the lower; the start of a
/// run (35.2) [Pa].
double idle_pressure(const Hydraulics& hyd, double p_ls);

}  // namespace jibsim
