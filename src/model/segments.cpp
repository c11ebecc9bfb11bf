// segments.cpp - cutting the time axis at the corners of the spool schedules.
#include "model/segments.hpp"

#include "jibsim/model/hydraulics.hpp"

#include <algorithm>

namespace jibsim {

namespace {

// calls cut(t) for every corner and zero crossing of one schedule (any order), and
// every crossing of its overlap's edges +-deadband
template <class F>
void for_each_cut(const SpoolSchedule& spool, double db, F&& cut) {
  const std::vector<SpoolPoint>& pts = spool.points;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    cut(pts[k].t);
    if (k > 0 && pts[k - 1].opening * pts[k].opening < 0.0) {
      const double w = pts[k - 1].opening / (pts[k - 1].opening - pts[k].opening);
      cut(pts[k - 1].t + w * (pts[k].t - pts[k - 1].t));
    }
    if (k == 0 || db == 0.0) continue;
    for (const double edge : {db, -db}) {
      const double a = pts[k - 1].opening - edge, b = pts[k].opening - edge;
      if (a * b < 0.0) cut(pts[k - 1].t + a / (a - b) * (pts[k].t - pts[k - 1].t));
    }
  }
}

// the same for every schedule of the three cylinders
template <class F>
void for_each_cut(const Spools& spools, const Deadbands& deadbands, F&& cut) {
  for (std::size_t i = 0; i < spools.size(); ++i) for_each_cut(spools[i], deadbands[i], cut);
}

}  // namespace

double next_corner(const Spools& spools, double t_from, double t_end, const Deadbands& deadbands) {
  double next = t_end;
  for_each_cut(spools, deadbands, [&](double t) {
    if (t > t_from && t < next) next = t;
  });
  return next;
}

double next_corner(const SpoolSchedule& spool, double deadband, double t_from, double t_end) {
  double next = t_end;
  for_each_cut(spool, deadband, [&](double t) {
    if (t > t_from && t < next) next = t;
  });
  return next;
}

int valve_state(const SpoolSchedule& spool, double deadband, double t0, double t1) {
  const double o = spool.opening(0.5 * (t0 + t1));
  return inside_overlap(o, deadband) ? 0 : (o > 0.0 ? 1 : -1);
}

ValveStates valve_states(const Spools& spools, double t0, double t1, const Deadbands& deadbands) {
  ValveStates open{};
  for (int i = 0; i < 3; ++i) open[i] = valve_state(spools[i], deadbands[i], t0, t1);
  return open;
}

Spools scenario_spools(const Scenario& s) {
  return {s.crane.cylinders[0].spool, s.crane.cylinders[1].spool, s.crane.cylinders[2].spool};
}

Deadbands scenario_deadbands(const Scenario& s) {
  return {s.crane.cylinders[0].deadband, s.crane.cylinders[1].deadband, s.crane.cylinders[2].deadband};
}

std::vector<Segment> segments(const Scenario& s, double t_from) {
  const double t_end = s.solver.t_end;
  const Spools spools = scenario_spools(s);
  const Deadbands deadbands = scenario_deadbands(s);
  // every corner, zero crossing and overlap edge strictly inside the run, sorted and unique
  std::vector<double> cuts{t_from, t_end};
  const auto inside = [&](double t) {
    if (t > t_from && t < t_end) cuts.push_back(t);
  };
  for_each_cut(spools, deadbands, inside);
  if (s.slewing.enabled) for_each_cut(s.slewing.drive.spool, s.slewing.drive.deadband, inside);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<Segment> out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    Segment seg{cuts[k], cuts[k + 1], valve_states(spools, cuts[k], cuts[k + 1], deadbands)};
    if (s.slewing.enabled)
      seg.open[kSlewValve] = valve_state(s.slewing.drive.spool, s.slewing.drive.deadband, seg.t0, seg.t1);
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
