// segments.hpp (internal) - the time axis cut at every corner of the spool
// schedules; over one segment each valve is either open or closed throughout.
#pragma once

#include <array>
#include <vector>

#include "jibsim/model/scenario.hpp"

namespace jibsim {

/// Per valve: 0 closed, +1 open along the cylinder's direction, -1 open the other way;
/// cylinders 1, 2, 3, then the slew drive's valve (kSlewValve; 0 in the planar model).
using ValveStates = std::array<int, kValves>;

/// The spool schedules of the three valves that a run follows.
using Spools = std::array<SpoolSchedule, 3>;

struct Segment {
  double t0, t1;      ///< [s]
  ValveStates open;   ///< the valves' states throughout (t0, t1)
};

/// The spools' overlaps (Cylinder::deadband) [-]; all 0: no overlap.
using Deadbands = std::array<double, 3>;

/// The first cut of the time axis after t_from [s]: the earliest spool corner, sign
/// change of an opening or crossing of its overlap's edges +-deadband (docs/MODEL.md
/// (23b)) strictly inside (t_from, t_end), else t_end.
double next_corner(const Spools& spools, double t_from, double t_end, const Deadbands& deadbands = {});

/// The valves' states over (t0, t1), a segment without a cut inside: the sign of each
/// opening at the midpoint (the opening is linear there and keeps its sign), 0 when it
/// lies inside its overlap.
ValveStates valve_states(const Spools& spools, double t0, double t1, const Deadbands& deadbands = {});

/// The first cut after t_from [s] of one spool schedule with overlap `deadband`, as
/// next_corner (the slew valve's, beside the three cylinders').
double next_corner(const SpoolSchedule& spool, double deadband, double t_from, double t_end);

/// One valve's state over (t0, t1), as valve_states.
int valve_state(const SpoolSchedule& spool, double deadband, double t0, double t1);

/// The scenario's own spool schedules.
Spools scenario_spools(const Scenario& s);
/// The scenario's overlaps.
Deadbands scenario_deadbands(const Scenario& s);

/// Segments covering [t_from, t_end], cut at every spool corner, every sign change of
/// an opening and every crossing of its overlap's edges inside (t_from, t_end).
std::vector<Segment> segments(const Scenario& s, double t_from = 0.0);

/// The segment that holds t, right-continuous (a corner belongs to the segment it starts).
Segment segment_at(const Scenario& s, double t);

}  // namespace jibsim
