// segments.hpp (internal) - the time axis cut at every corner of the spool
// schedules; over one segment each valve is either open or closed throughout.
#pragma once

#include <array>
#include <vector>

#include "jibsim/scenario.hpp"

namespace jibsim {

/// Per valve: 0 closed, +1 open along the cylinder's direction, -1 open the other way.
using ValveStates = std::array<int, 3>;

struct Segment {
  double t0, t1;      ///< [s]
  ValveStates open;   ///< the valves' states throughout (t0, t1)
};

/// Segments covering [t_from, t_end], cut at every spool corner and every sign change
/// of an opening inside (t_from, t_end).
std::vector<Segment> segments(const Scenario& s, double t_from = 0.0);

/// The segment that holds t, right-continuous (a corner belongs to the segment it starts).
Segment segment_at(const Scenario& s, double t);

}  // namespace jibsim
