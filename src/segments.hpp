// segments.hpp (internal) - the time axis cut at every corner of the spool
// schedules; over one segment each valve is either open or closed throughout.
#pragma once

#include <array>
#include <vector>

#include "jibsim/scenario.hpp"

namespace jibsim {

struct Segment {
  double t0, t1;              ///< [s]
  std::array<bool, 3> open;   ///< valve i open somewhere inside (t0, t1)
};

/// Segments covering [0, t_end], cut at every spool corner inside (0, t_end).
std::vector<Segment> segments(const Scenario& s);

/// The segment that holds t, right-continuous (a corner belongs to the segment it starts).
Segment segment_at(const Scenario& s, double t);

}  // namespace jibsim
