// segments.cpp - cutting the time axis at the corners of the spool schedules.
#include "segments.hpp"

#include <algorithm>

namespace jibsim {

std::vector<Segment> segments(const Scenario& s) {
  const double t_end = s.solver.t_end;
  // every corner strictly inside the run, sorted and unique
  std::vector<double> cuts{0.0, t_end};
  for (const Cylinder& c : s.crane.cylinders)
    for (const SpoolPoint& p : c.spool.points)
      if (p.t > 0.0 && p.t < t_end) cuts.push_back(p.t);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  // a valve is open over a segment when its opening at the midpoint is > 0: the
  // opening is linear between corners, so it is then > 0 everywhere inside
  std::vector<Segment> out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    Segment seg{cuts[k], cuts[k + 1], {}};
    const double mid = 0.5 * (seg.t0 + seg.t1);
    for (int i = 0; i < 3; ++i) seg.open[i] = s.crane.cylinders[i].spool.opening(mid) > 0.0;
    out.push_back(seg);
  }
  return out;
}

Segment segment_at(const Scenario& s, double t) {
  const std::vector<Segment> all = segments(s);
  for (const Segment& seg : all)
    if (t < seg.t1) return seg;
  return all.back();
}

}  // namespace jibsim
