// trackers.hpp (internal) - the running parts of the measures, each fed the
// points of a trajectory one after another in time order: the best value of a
// quantity, the instant a valve is shut for good, the start of the trailing stretch
// on which a condition holds, the first instant a condition holds, a window's end
// values and integral. The sample functions of measures.hpp feed them samples; the
// MeasureAccumulator feeds them the points it evaluates on the solver's interpolant
// and refines between them (accumulator.cpp). One tracker per definition:
// the rule of valve instants (measures.hpp) is applied here and nowhere else.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "jibsim/measures/measures.hpp"
#include "measures/accumulator.hpp"

namespace jibsim::measure_parts {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the quantities the measures take from a sample (per cylinder i where it applies)
inline double nu_of(const Sample& m, int) { return m.nu; }
inline double pressure_of(const Sample& m, int i) { return m.p[i]; }
inline double force_of(const Sample& m, int i) { return m.f[i]; }
inline double pa_of(const Sample& m, int i) { return m.pa[i]; }
inline double pb_of(const Sample& m, int i) { return m.pb[i]; }
inline double relief_of(const Sample& m, int i) { return m.q_relief[i]; }
inline double reaction_O_of(const Sample& m, int) { return std::hypot(m.reaction_O_x, m.reaction_O_y); }
inline double reaction_E_of(const Sample& m, int) { return std::hypot(m.reaction_E_x, m.reaction_E_y); }
inline double rope_of(const Sample& m, int) { return m.rope_tension; }
inline double cargo_x_of(const Sample& m, int) { return m.cargo_x; }
inline double cargo_y_of(const Sample& m, int) { return m.cargo_y; }
inline double tip_error_of(const Sample& m, int) { return tip_error(m); }
inline double rope_angle_of(const Sample& m, int) { return m.rope_angle; }
inline double psi_of(const Sample& m, int) { return m.psi; }
inline double slew_torque_of(const Sample& m, int) { return m.torque_slew; }
inline double pa_slew_of(const Sample& m, int) { return m.pa_slew; }
inline double pb_slew_of(const Sample& m, int) { return m.pb_slew; }
inline double tilting_moment_of(const Sample& m, int) { return m.bearing_tilting_moment; }
inline double stability_margin_of(const Sample& m, int) { return m.stability_margin; }
/// The support of the largest reaction (counted from 0), NaN without supports.
inline double largest_support(const Sample& m) {
  double k_best = kNaN;
  double best = kNaN;
  for (std::size_t k = 0; k < m.support_reaction.size(); ++k)
    if (const double r = m.support_reaction[k]; !std::isnan(r) && (std::isnan(best) || r > best))
      best = r, k_best = static_cast<double>(k);
  return k_best;
}
inline double largest_support_reaction_of(const Sample& m, int) {
  const double k = largest_support(m);
  return std::isnan(k) ? kNaN : m.support_reaction[static_cast<std::size_t>(k)];
}
/// The first support (counted from 0) whose reaction is zero, lifted off; NaN when none is.
inline double lifted_support(const Sample& m) {
  for (std::size_t k = 0; k < m.support_reaction.size(); ++k)
    if (m.support_reaction[k] == 0.0) return static_cast<double>(k);
  return kNaN;
}
inline double pump_pressure_of(const Sample& m, int) { return m.pump_pressure; }

// the conditions of the first instants, outside valve instants: the rope slack, a
// relief valve of cylinder i open
inline bool slack_at(const Sample& m) { return !at_valve_instant(m) && m.rope_tension < 0.0; }
inline bool relief_at(const Sample& m, int i) { return !at_valve_instant(m) && m.q_relief[i] > 0.0; }
// and a support of the vehicle lifted off (its reaction 0)
inline bool lift_off_at(const Sample& m) { return !at_valve_instant(m) && !std::isnan(lifted_support(m)); }

/// Which extreme of a quantity: the largest magnitude, the largest or the least value.
enum class ExtremeKind { abs_max, max, min };

/// The running extreme of one quantity of the samples.
struct Channel {
  double (*get)(const Sample&, int) = nullptr;
  int i = 0;                            ///< the cylinder, for per-cylinder quantities
  ExtremeKind kind = ExtremeKind::max;
  bool jumps = false;                   ///< jumps at valve instants: such points are left out
  Peak best;                            ///< |v| for abs_max, else the value; and its time

  Channel() = default;
  Channel(double (*g)(const Sample&, int), int cylinder, ExtremeKind k, bool jumping)
      : get(g), i(cylinder), kind(k), jumps(jumping) {}

  /// The value to maximise: |v|, v or -v.
  double score(double v) const { return kind == ExtremeKind::abs_max ? std::abs(v) : kind == ExtremeKind::max ? v : -v; }
  /// The point takes part (the rule of valve instants, measures.hpp); `instant` is
  /// at_valve_instant(m), for callers that offer one point to many channels.
  bool counts(bool instant) const { return !(jumps && instant); }
  bool counts(const Sample& m) const { return !(jumps && at_valve_instant(m)); }
  /// The score of a point, NaN when it is left out.
  double score_of(const Sample& m, bool instant) const { return counts(instant) ? score(get(m, i)) : kNaN; }
  double score_of(const Sample& m) const { return score_of(m, jumps && at_valve_instant(m)); }
  /// true when a point of this score would be the new extreme.
  bool beats(double s) const { return std::isnan(best.value) || s > score(best.value); }
  void offer(const Sample& m, bool instant) {
    if (!counts(instant)) return;
    const double x = get(m, i);
    if (beats(score(x))) best = {kind == ExtremeKind::abs_max ? std::abs(x) : x, m.t};
  }
  void offer(const Sample& m) { offer(m, jumps && at_valve_instant(m)); }
};

/// The instant valve i is shut for good (valve_close_time, measures.hpp): the last
/// point with the valve open, the point before it and the first point after it.
struct ValveClose {
  int i = 0;
  bool any = false, opened = false, open_at_end = false, has_before = false;
  double t_prev = kNaN, o_prev = kNaN;      // the point before the current one
  double t_before = kNaN, o_before = kNaN;  // the point before the last open one
  double t_last = kNaN, o_last = kNaN;      // the last open point
  double t_next = kNaN;                     // the first point after it

  void offer(const Sample& m) {
    const double o = valve_opening(m, i);
    if (std::isnan(o)) return;  // no such valve (the slew valve of a planar crane)
    if (o != 0.0) {
      has_before = any;
      t_before = t_prev, o_before = o_prev;
      t_last = m.t, o_last = o;
      t_next = kNaN;
      opened = open_at_end = true;
    } else {
      if (std::isnan(t_next)) t_next = m.t;
      open_at_end = false;
    }
    t_prev = m.t, o_prev = o;
    any = true;
  }
  double close_time(double if_never) const {
    if (!opened) return if_never;
    if (open_at_end) return kNaN;
    // on the closing ramp the opening falls linearly: extend the last piece to zero
    if (has_before && t_last > t_before) {
      const double slope = (o_before - o_last) / (t_last - t_before);
      if (slope * o_last > 0.0) return std::min(t_next, t_last + o_last / slope);
    }
    return t_next;
  }
};

/// The start of the trailing stretch of points on which a condition holds; NaN while
/// it does not hold at the last point.
struct Trailing {
  double start = kNaN;
  bool on = false;
  void offer(double t, bool holds) {
    if (holds && !on) start = t;
    if (!holds) start = kNaN;
    on = holds;
  }
};

/// The first point at which a condition holds, NaN until then.
struct First {
  double t = kNaN;
  bool found() const { return !std::isnan(t); }
  void offer(double at, bool holds) {
    if (!found() && holds) t = at;
  }
};

/// The time a condition on a column holds, v(t) >= threshold, the column linear between
/// points; a caller that knows the crossing instants better adds them itself.
struct Duration {
  double (*get)(const Sample&) = nullptr;
  double threshold = 0.0;
  double prev_t = kNaN, prev_v = kNaN, total = 0.0;

  bool holds(const Sample& m) const { return get(m) >= threshold; }
  /// A point, the column linear in time from the previous one.
  void offer(const Sample& m) {
    const double v = get(m);
    if (!std::isnan(prev_t) && m.t > prev_t) {
      const bool a = prev_v >= threshold, b = v >= threshold;
      if (a && b) {
        total += m.t - prev_t;
      } else if (a != b) {
        const double tc = prev_t + (m.t - prev_t) * (threshold - prev_v) / (v - prev_v);
        total += a ? tc - prev_t : m.t - tc;
      }
    }
    prev_t = m.t, prev_v = v;
  }
};

/// A column over a time window: its values at the window's ends and its integral
/// over the window, linear between points (the trapezoidal rule) unless the pieces
/// are given by a quadrature.
struct Window {
  double (*get)(const Sample&) = nullptr;
  TimeWindow w{0.0, 0.0};
  double first_t = kNaN, prev_t = kNaN, prev_v = kNaN, last_t = kNaN;
  double at_start = kNaN, at_end = kNaN, integral = 0.0;

  /// A point, the column linear in time from the previous one.
  void offer(const Sample& m) {
    const double v = get(m);
    if (std::isnan(first_t)) {
      first_t = m.t;
      if (m.t == w.start) at_start = v;
      if (m.t == w.end) at_end = v;
    } else if (m.t > prev_t) {
      auto lerp = [&](double t) { return prev_v + (v - prev_v) * ((t - prev_t) / (m.t - prev_t)); };
      if (prev_t < w.start && w.start <= m.t) at_start = w.start == m.t ? v : lerp(w.start);
      if (prev_t < w.end && w.end <= m.t) at_end = w.end == m.t ? v : lerp(w.end);
      const double c = std::max(prev_t, w.start), d = std::min(m.t, w.end);
      if (d > c) integral += 0.5 * (lerp(c) + lerp(d)) * (d - c);
    }
    last(m.t, v);
  }
  /// The value at a time between the previous point and the next, known exactly.
  void value_at(double t, double v) {
    if (t == w.start) at_start = v;
    if (t == w.end) at_end = v;
  }
  /// The integral over [c, d] inside the window, from a quadrature.
  void add(double piece) { integral += piece; }
  /// The point that ends a stretch given by value_at and add.
  void last(double t, double v) {
    if (std::isnan(first_t)) first_t = t;
    prev_t = last_t = t, prev_v = v;
  }
  bool covered() const { return first_t <= w.start && last_t >= w.end && w.end > w.start; }
  double mean() const { return covered() ? integral / (w.end - w.start) : kNaN; }
  double rate() const { return covered() ? (at_end - at_start) / (w.end - w.start) : kNaN; }
};

}  // namespace jibsim::measure_parts
