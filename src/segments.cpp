// segments.cpp - cutting the time axis at the corners of the spool schedules.
#include "segments.hpp"

#include <algorithm>

namespace jibsim {

std::vector<Segment> segments(const Scenario& s, double t_from) {
  const double t_end = s.solver.t_end;
  // every corner and zero crossing strictly inside the run, sorted and unique
  std::vector<double> cuts{t_from, t_end};
  auto cut = [&](double t) {
    if (t > t_from && t < t_end) cuts.push_back(t);
  };
  for (const Cylinder& c : s.crane.cylinders) {
    const std::vector<SpoolPoint>& pts = c.spool.points;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      cut(pts[k].t);
      if (k > 0 && pts[k - 1].opening * pts[k].opening < 0.0) {
        const double w = pts[k - 1].opening / (pts[k - 1].opening - pts[k].opening);
        cut(pts[k - 1].t + w * (pts[k].t - pts[k - 1].t));
      }
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  // a valve's state over a segment is the sign of its opening at the midpoint: the
  // opening is linear between cuts and keeps its sign inside
  std::vector<Segment> out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    Segment seg{cuts[k], cuts[k + 1], {}};
    const double mid = 0.5 * (seg.t0 + seg.t1);
    for (int i = 0; i < 3; ++i) {
      const double o = s.crane.cylinders[i].spool.opening(mid);
      seg.open[i] = o > 0.0 ? 1 : (o < 0.0 ? -1 : 0);
    }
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
