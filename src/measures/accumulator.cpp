// accumulator.cpp - every measure of a run taken while it runs: the trackers of
// trackers.hpp fed the points of the trajectory, and inside each stretch (a
// CVODE step) the points the measures need from the solver's interpolant: the
// midpoint, a Brent search where a new running extreme lies inside, a bisection
// where a condition starts to hold, quadrature nodes where the window cuts the step.
// The way extremes are located is stated once, in measures.hpp.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "jibsim/model/control_settings.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/measures/measures.hpp"
#include "measures/accumulator.hpp"
#include "measures/trackers.hpp"

namespace jibsim {

using namespace measure_parts;

namespace {

// reasons a measure is absent
constexpr const char* kOpenAtEnd = "a valve is still open at the end of the run";
constexpr const char* kNoSamples = "the run has no samples";
constexpr const char* kNoWindow = "the run ends before the end of the paper's window (0.4 s)";
constexpr const char* kNoClean = "no sample outside the valve instants";
constexpr const char* kNeverSlack = "the rope never goes slack";
constexpr const char* kNoRelief = "no relief valve of this cylinder opens";
constexpr const char* kZeroHolding = "the holding force at the start is zero";
constexpr const char* kNoPath = "no tip path (control.law is not \"tip\")";
constexpr const char* kNotControlled = "an open-loop run (no [control] law)";
constexpr const char* kNotSettled = "not within control.settle_tolerance of the end of the commanded motion at the end";
constexpr const char* kNoVehicle = "no [vehicle] table";
// the vehicle's measures, which need the loads
constexpr const char* kVehicleMeasures[] = {
    "smallest_stability_margin", "t_smallest_stability_margin", "smallest_stability_margin_edge",
    "first_lift_off",            "first_lift_off_support",      "largest_support_reaction",
    "t_largest_support_reaction", "largest_support_reaction_support"};
constexpr const char* kNeverOverturned = "no edge of the support polygon is overturned: the margin is infinite";
constexpr const char* kNoLiftOff = "no support lifts off";
constexpr const char* kMotionNotEnded = "the run ends before its commanded motion does (the links never settle, or "
                                        "before the path's last point)";

// how finely a refinement locates its instant, relative to the stretch: the value at
// an extreme is then off by (1e-6)^2 of the stretch's curvature, a first instant by
// 1e-6 of the stretch [-]
constexpr double kLocateRel = 1e-6;
// a bisection stops at this width [s] (or kLocateRel of the stretch, if larger)
constexpr double kLocateAbs = 1e-12;
// the parabola through a stretch's ends and midpoint misjudges an interior bump by a
// fraction of its height; a bump within this factor of beating the running extreme is
// searched
constexpr double kBumpMargin = 0.5;

// the channels, in one array
enum : int {
  kSway = 0,
  kPressure = 1,    // 3
  kForce = 4,       // 3
  kMaxPA = 7,       // 3
  kMinPA = 10,      // 3
  kMaxPB = 13,      // 3
  kMinPB = 16,      // 3
  kRelief = 19,     // 3
  kReactionO = 22,
  kReactionE = 23,
  kRopeMin = 24,
  kRopeMax = 25,
  kOutreach = 26,
  kHeight = 27,
  kTipError = 28,
  kRopeAngle = 29,     // the slewing crane's (NaN in the planar model)
  kLateralSway = 30,
  kSlewTorque = 31,
  kTilting = 32,
  kPumpPressure = 33,    // the load-sensing supply's (NaN on the constant-pressure supply)
  kMargin = 34,          // the vehicle's (NaN without a [vehicle] table)
  kSupportReaction = 35,
  kSlewMaxPA = 36,       // the slew drive's chambers (NaN but on the compressible model)
  kSlewMinPA = 37,
  kSlewMaxPB = 38,
  kSlewMinPB = 39,
  kChannels = 40,
};

std::array<Channel, kChannels> make_channels() {
  using K = ExtremeKind;
  std::array<Channel, kChannels> c{};
  c[kSway] = {nu_of, 0, K::abs_max, false};  // a state: every point
  for (int i = 0; i < 3; ++i) {
    c[kPressure + i] = {pressure_of, i, K::abs_max, true};
    c[kForce + i] = {force_of, i, K::abs_max, true};
    c[kMaxPA + i] = {pa_of, i, K::max, true};
    c[kMinPA + i] = {pa_of, i, K::min, true};
    c[kMaxPB + i] = {pb_of, i, K::max, true};
    c[kMinPB + i] = {pb_of, i, K::min, true};
    c[kRelief + i] = {relief_of, i, K::max, true};
  }
  c[kReactionO] = {reaction_O_of, 0, K::max, true};
  c[kReactionE] = {reaction_E_of, 0, K::max, true};
  c[kRopeMin] = {rope_of, 0, K::min, true};
  c[kRopeMax] = {rope_of, 0, K::max, true};
  c[kOutreach] = {cargo_x_of, 0, K::max, false};
  c[kHeight] = {cargo_y_of, 0, K::max, false};
  c[kTipError] = {tip_error_of, 0, K::max, false};
  c[kRopeAngle] = {rope_angle_of, 0, K::max, false};
  c[kLateralSway] = {psi_of, 0, K::abs_max, false};
  c[kSlewTorque] = {slew_torque_of, 0, K::abs_max, true};
  c[kTilting] = {tilting_moment_of, 0, K::abs_max, true};
  c[kPumpPressure] = {pump_pressure_of, 0, K::max, false};  // a state: every point
  c[kMargin] = {stability_margin_of, 0, K::min, true};
  c[kSupportReaction] = {largest_support_reaction_of, 0, K::max, true};
  c[kSlewMaxPA] = {pa_slew_of, 0, K::max, true};
  c[kSlewMinPA] = {pa_slew_of, 0, K::min, true};
  c[kSlewMaxPB] = {pb_slew_of, 0, K::max, true};
  c[kSlewMinPB] = {pb_slew_of, 0, K::min, true};
  return c;
}

// the window's columns: the rates of alpha, beta, u3 and the means of p1..3
double alpha_of(const Sample& m) { return m.alpha; }
double beta_of(const Sample& m) { return m.beta; }
double u3_of(const Sample& m) { return m.u3; }
double p1_of(const Sample& m) { return m.p[0]; }
double p2_of(const Sample& m) { return m.p[1]; }
double p3_of(const Sample& m) { return m.p[2]; }
double pump_flow_of(const Sample& m) { return m.pump_flow; }

// the least of g on [lo, hi] by golden sections and parabolic steps (Brent's method),
// from x0 inside with g(x0) = g0; located to `tol` [s]
template <class G>
void brent_min(G&& g, double lo, double hi, double x0, double g0, double tol) {
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  double x = x0, w = x0, v = x0, fx = g0, fw = g0, fv = g0, d = 0.0, e = 0.0;
  for (int it = 0; it < 100; ++it) {
    const double m = 0.5 * (lo + hi);
    if (std::abs(x - m) <= 2.0 * tol - 0.5 * (hi - lo)) return;
    bool golden = true;
    if (std::abs(e) > tol) {
      // the parabola through x, w, v, if its vertex falls well inside
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double e_old = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * e_old) && p > q * (lo - x) && p < q * (hi - x)) {
        d = p / q;
        const double u = x + d;
        if (u - lo < 2.0 * tol || hi - u < 2.0 * tol) d = x < m ? tol : -tol;
        golden = false;
      }
    }
    if (golden) {
      // into the larger part
      e = (x < m ? hi : lo) - x;
      d = kGolden * e;
    }
    const double u = std::abs(d) >= tol ? x + d : x + (d > 0.0 ? tol : -tol);
    const double fu = g(u);
    if (fu <= fx) {
      (u < x ? hi : lo) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? lo : hi) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw, w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
}

// the distance of a point from the final command of a controlled run: the tip's from
// the path's last point [m] (tip), the largest of the coordinates' from their targets
// [rad | m] (joint)
double final_command_error(const ControlSettings& k, const Sample& m) {
  if (k.law == ControlLaw::tip) return std::hypot(m.tip_x - k.path.back().x, m.tip_y - k.path.back().y);
  const JointTarget& q = k.target;
  const double links = std::max({std::abs(m.alpha - q.alpha), std::abs((m.beta - m.alpha) - (q.beta - q.alpha)),
                                 std::abs(m.u3 - q.u3)});
  return q.has_phi() ? std::max(links, std::abs(m.phi - q.phi)) : links;
}

}  // namespace

struct MeasureAccumulator::Impl {
  const Scenario* s = nullptr;
  std::array<Channel, kChannels> channels = make_channels();
  Channel residual{nu_of, 0, ExtremeKind::abs_max, false};  // |nu| over the residual gate
  Channel residual_rope{rope_angle_of, 0, ExtremeKind::max, false};  // the rope angle over it
  std::array<ValveClose, kValves> valves{};
  Trailing residual_gate, settle_gate;
  First slack;
  std::array<First, 3> relief{};
  First lift_off;                   // the first instant a support lifts off
  double lift_off_support = kNaN;   // and which
  double margin_edge = kNaN;        // stability_edge at the running least margin
  double reaction_support = kNaN;   // the support of the running largest reaction
  std::array<Window, 6> windows{};
  double e2_integral = 0.0;  // integral of tip_error^2 [m^2 s]
  Duration saturated;       // the pump at its flow limit (pump_saturated_time)
  bool any = false;
  Sample first{}, last{};
  long evaluations = 0;
  std::vector<Sample> extra, ordered;  // points the searches offered in the current stretch
  // every point evaluated in the current stretch, and its instant: the source gives the
  // same point for the same instant, so a search that comes back to one another took
  // (those of related channels, peak_pressure and max_pA, often do) reuses it
  std::vector<Sample> evaluated;
  std::vector<double> evaluated_t;

  void reset(const Scenario& sc) {
    s = &sc;
    channels = make_channels();
    reset_residual();
    for (int i = 0; i < kValves; ++i) valves[i] = ValveClose{}, valves[i].i = i;
    residual_gate = settle_gate = Trailing{};
    slack = First{};
    relief = {};
    lift_off = First{};
    lift_off_support = margin_edge = reaction_support = kNaN;
    double (*const get[6])(const Sample&) = {alpha_of, beta_of, u3_of, p1_of, p2_of, p3_of};
    for (int k = 0; k < 6; ++k) windows[k] = Window{}, windows[k].get = get[k], windows[k].w = kPaperWindow;
    e2_integral = 0.0;
    // Q_P >= (1 - w/2) Q_max, the upper end of (33.2)'s straight part; never on the
    // constant-pressure supply (Q_P NaN)
    saturated = Duration{pump_flow_of, (1.0 - 0.5 * kPumpClampWidth) * sc.crane.hydraulics.pump_max_flow};
    any = false;
    evaluations = 0;
  }

  const ControlSettings& control() const { return s->control; }
  bool tip_law() const { return control().law == ControlLaw::tip; }

  // the conditions of the trailing stretches
  // after the move: every valve shut (open loop), past the path's end (tip), settled (joint)
  bool residual_at(const Sample& m) const {
    const ControlSettings& k = control();
    if (!k.enabled()) return all_valves_closed(m);
    if (k.law == ControlLaw::tip) return !k.path.empty() && m.t >= k.path.back().t;
    return settled_at(m);
  }
  // within the settling band of the final command (and past the path's end, tip law)
  bool settled_at(const Sample& m) const {
    const ControlSettings& k = control();
    if (!k.enabled() || (k.law == ControlLaw::tip && (k.path.empty() || m.t < k.path.back().t))) return false;
    return final_command_error(k, m) <= k.settle_tolerance;
  }
  // the open loop's residual stretch starts at a corner, which is a point: no search
  bool residual_refined() const { return control().enabled(); }

  Sample eval(const SampleSource& src, double t) {
    for (std::size_t k = 0; k < evaluated_t.size(); ++k)
      if (evaluated_t[k] == t) return evaluated[k];
    ++evaluations;
    evaluated.push_back(src.at(t));
    evaluated_t.push_back(t);
    return evaluated.back();
  }
  // a point to every channel, its valve instant decided once
  void offer_extremes(const Sample& m, bool instant) {
    const Peak margin = channels[kMargin].best, reaction = channels[kSupportReaction].best;
    for (Channel& c : channels) c.offer(m, instant);
    // the edge and the support of the vehicle's extremes, taken with them
    auto moved = [](const Peak& a, const Peak& b) { return !(a.t == b.t && a.value == b.value); };
    if (moved(margin, channels[kMargin].best)) margin_edge = m.stability_edge;
    if (moved(reaction, channels[kSupportReaction].best)) reaction_support = largest_support(m);
  }
  void offer_extremes(const Sample& m) { offer_extremes(m, at_valve_instant(m)); }

  void reset_residual() {
    residual = {nu_of, 0, ExtremeKind::abs_max, false};
    residual_rope = {rope_angle_of, 0, ExtremeKind::max, false};
  }
  // the residual gate; leaving it starts the residual measures afresh, so that they count
  // only the stretch after its last entry (cycle_time), not one the motion left again
  void gate_residual(double t, bool holds) {
    if (residual_gate.on && !holds) reset_residual();
    residual_gate.offer(t, holds);
  }

  // the points in time order: the trackers that care about order
  void offer_ordered(const Sample& m) {
    for (ValveClose& v : valves) v.offer(m);
    slack.offer(m.t, slack_at(m));
    for (int i = 0; i < 3; ++i) relief[i].offer(m.t, relief_at(m, i));
    if (!lift_off.found() && lift_off_at(m)) lift_off.t = m.t, lift_off_support = lifted_support(m);
    gate_residual(m.t, residual_at(m));
    if (residual_gate.on) residual.offer(m), residual_rope.offer(m);
    settle_gate.offer(m.t, settled_at(m));
  }

  void add_point(const Sample& m) {
    offer_extremes(m);
    offer_ordered(m);
    saturated.offer(m);
    for (Window& w : windows) w.offer(m);
    if (tip_law() && any && m.t > last.t)
      e2_integral += 0.5 * (std::pow(tip_error(last), 2) + std::pow(tip_error(m), 2)) * (m.t - last.t);
    if (!any) first = m;
    last = m;
    any = true;
  }

  // the extreme of channel c inside the stretch a..b, when the parabola through a, mid,
  // b puts a new one there: a Brent search, every point it evaluates offered to all
  // (the valve instants of the three points given, `instants`)
  void refine(Channel& c, const Sample& a, const Sample& mid, const Sample& b, const std::array<bool, 3>& instants,
              const SampleSource& src, bool offer_all) {
    const double sa = c.score_of(a, instants[0]), sm = c.score_of(mid, instants[1]), sb = c.score_of(b, instants[2]);
    if (!std::isfinite(sa) || !std::isfinite(sm) || !std::isfinite(sb)) return;
    const double curvature = sa + sb - 2.0 * sm;  // < 0: a crest
    if (!(curvature < 0.0)) return;
    const double x = (sa - sb) / (2.0 * curvature);  // the vertex, in half-widths from mid
    if (!(std::abs(x) < 1.0)) return;
    const double crest = sm - (sb - sa) * (sb - sa) / (8.0 * curvature);
    if (!c.beats(crest + kBumpMargin * (crest - std::max(sa, sb)))) return;
    auto g = [&](double t) {
      Sample p = eval(src, t);
      const bool instant = at_valve_instant(p);
      const double sc = c.score_of(p, instant);
      if (offer_all) {
        offer_extremes(p, instant);
        extra.push_back(p);
      } else {
        c.offer(p, instant);
      }
      return std::isfinite(sc) ? -sc : std::numeric_limits<double>::infinity();
    };
    brent_min(g, a.t, b.t, mid.t, -sm, kLocateRel * (b.t - a.t) + kLocateAbs);
  }

  // the first instant in (p0.t, p1.t] at which `holds` does, given it does not at p0 and
  // does at p1 [s]
  template <class Holds>
  double first_instant(const Sample& p0, const Sample& p1, const SampleSource& src, Holds&& holds) {
    double lo = p0.t, hi = p1.t;
    const double tol = std::max(kLocateAbs, kLocateRel * (hi - lo));
    while (hi - lo > tol) {
      const double t = 0.5 * (lo + hi);
      (holds(eval(src, t)) ? hi : lo) = t;
    }
    return hi;
  }

  void add_stretch(const Sample& b, const SampleSource& src) {
    if (!any || !(b.t > last.t)) {
      add_point(b);
      return;
    }
    const Sample a = last;
    evaluated.clear();
    evaluated_t.clear();
    const Sample mid = eval(src, 0.5 * (a.t + b.t));
    extra.clear();

    // the extremes: the three points, then a search where one lies inside
    const std::array<bool, 3> instants = {at_valve_instant(a), at_valve_instant(mid), at_valve_instant(b)};
    offer_extremes(mid, instants[1]);
    offer_extremes(b, instants[2]);
    for (Channel& c : channels) refine(c, a, mid, b, instants, src, true);

    // the trackers of order, over the points in time order, with the first instants
    // found between two of them
    ordered.assign(extra.begin(), extra.end());
    ordered.push_back(mid);
    ordered.push_back(b);
    // (an insertion sort: a few points, and std::stable_sort would allocate every step)
    for (std::size_t j = 1; j < ordered.size(); ++j)
      for (std::size_t k = j; k > 0 && ordered[k].t < ordered[k - 1].t; --k) std::swap(ordered[k], ordered[k - 1]);
    const bool residual_before = residual_gate.on;
    bool residual_through = residual_before;
    const Sample* prev = &a;
    for (const Sample& p : ordered) {
      // the pump's saturation, its ends located by bisection on the interpolant
      const bool sat_before = saturated.holds(*prev), sat = saturated.holds(p);
      if (sat && sat_before) {
        saturated.total += p.t - prev->t;
      } else if (sat != sat_before) {
        const double tc = first_instant(*prev, p, src, [this, sat](const Sample& m) { return saturated.holds(m) == sat; });
        saturated.total += sat ? p.t - tc : tc - prev->t;
      }
      for (ValveClose& v : valves) v.offer(p);
      if (!slack.found() && slack_at(p)) slack.t = first_instant(*prev, p, src, slack_at);
      for (int i = 0; i < 3; ++i)
        if (!relief[i].found() && relief_at(p, i))
          relief[i].t = first_instant(*prev, p, src, [i](const Sample& m) { return relief_at(m, i); });
      if (!lift_off.found() && lift_off_at(p)) {
        lift_off.t = first_instant(*prev, p, src, lift_off_at);
        lift_off_support = lifted_support(lift_off.t == p.t ? p : eval(src, lift_off.t));
      }
      const bool res = residual_at(p);
      if (res && !residual_gate.on && residual_refined()) {
        const double t0 = first_instant(*prev, p, src, [this](const Sample& m) { return residual_at(m); });
        gate_residual(t0, true);
        const Sample m0 = eval(src, t0);
        residual.offer(m0), residual_rope.offer(m0);
      }
      gate_residual(p.t, res);
      residual_through = residual_through && res;
      if (residual_gate.on) residual.offer(p), residual_rope.offer(p);
      const bool settled = settled_at(p);
      if (settled && !settle_gate.on)
        settle_gate.offer(first_instant(*prev, p, src, [this](const Sample& m) { return settled_at(m); }), true);
      settle_gate.offer(p.t, settled);
      prev = &p;
    }
    if (residual_through)
      for (Channel* c : {&residual, &residual_rope}) refine(*c, a, mid, b, instants, src, false);

    // the window: Simpson's rule on a stretch inside it, Gauss-Legendre where its ends
    // cut the stretch, the end values from the interpolant
    const TimeWindow w = kPaperWindow;
    const double c = std::max(a.t, w.start), d = std::min(b.t, w.end);
    if (d > c) {
      if (c == a.t && d == b.t) {
        for (Window& wi : windows) wi.add((d - c) / 6.0 * (wi.get(a) + 4.0 * wi.get(mid) + wi.get(b)));
      } else {
        // three-point Gauss-Legendre on [c, d]
        const double h = 0.5 * (d - c), m = 0.5 * (c + d), x = std::sqrt(0.6);
        const Sample n0 = eval(src, m - h * x), n1 = eval(src, m), n2 = eval(src, m + h * x);
        for (Window& wi : windows) wi.add(h / 9.0 * (5.0 * wi.get(n0) + 8.0 * wi.get(n1) + 5.0 * wi.get(n2)));
      }
    }
    for (const double te : {w.start, w.end})
      if (a.t < te && te <= b.t) {
        const Sample e = te == b.t ? b : eval(src, te);
        for (Window& wi : windows) wi.value_at(te, wi.get(e));
      }
    for (Window& wi : windows) wi.last(b.t, wi.get(b));
    saturated.prev_t = b.t, saturated.prev_v = saturated.get(b);

    // the tip error's square, Simpson's rule
    if (tip_law())
      e2_integral += (b.t - a.t) / 6.0 *
                     (std::pow(tip_error(a), 2) + 4.0 * std::pow(tip_error(mid), 2) + std::pow(tip_error(b), 2));
    last = b;
  }

  Measures finish(const RunTotals& totals, const MeasureRequest& req) const;
};

Measures MeasureAccumulator::Impl::finish(const RunTotals& totals, const MeasureRequest& req) const {
  const Scenario& sc = *s;
  Measures out;
  const std::string I[3] = {"1", "2", "3"};
  const char* no_samples = any ? kNoClean : kNoSamples;
  auto set_peak = [&](const std::string& name, const std::string& t_name, const Peak& p, const char* reason) {
    out.set(name, p.value, reason);
    if (!t_name.empty()) out.set(t_name, p.t, reason);
  };

  // the cargo: sway, cycle time and what is left of the sway after it
  set_peak("largest_sway", "t_largest_sway", channels[kSway].best, kNoSamples);
  const ControlSettings& k = sc.control;
  double t_closed = kNaN;
  if (!any) {
    t_closed = kNaN;
  } else if (!k.enabled()) {
    t_closed = 0.0;
    for (const ValveClose& v : valves) t_closed = std::max(t_closed, v.close_time(0.0));  // NaN stays NaN
    for (const ValveClose& v : valves)
      if (std::isnan(v.close_time(0.0))) t_closed = kNaN;
  } else if (k.law == ControlLaw::tip) {
    t_closed = !k.path.empty() && last.t >= k.path.back().t ? k.path.back().t : kNaN;
  } else {
    t_closed = settle_gate.start;
  }
  const char* open = !any ? kNoSamples : (k.enabled() ? kMotionNotEnded : kOpenAtEnd);
  out.set("cycle_time", t_closed, open);
  const bool after = any && last.t >= t_closed;
  out.set("residual_sway_amplitude", after ? sway_amplitude(sc.crane.l3, sc.crane.g, last.nu, last.nu_dot) : kNaN,
          open);
  out.set("residual_sway_peak", std::isnan(t_closed) ? kNaN : residual.best.value, open);
  // the slewing crane's swing: the rope angle counts both directions, in and out of the plane
  set_peak("largest_rope_angle", "t_largest_rope_angle", channels[kRopeAngle].best, kNoSamples);
  out.set("largest_lateral_sway", channels[kLateralSway].best.value, kNoSamples);
  out.set("residual_rope_angle_peak", std::isnan(t_closed) ? kNaN : residual_rope.best.value, open);
  set_peak("peak_slewing_torque", "t_peak_slewing_torque", channels[kSlewTorque].best, no_samples);
  // the slew drive's chambers, as the cylinders' (the compressible model's only)
  const bool chambers = sc.crane.hydraulics.compressible();
  const char* no_chambers = chambers ? no_samples : "the paper's slew drive has no chambers";
  for (const auto& [name, channel] : {std::pair{"max_pA_slew", kSlewMaxPA}, std::pair{"min_pA_slew", kSlewMinPA},
                                      std::pair{"max_pB_slew", kSlewMaxPB}, std::pair{"min_pB_slew", kSlewMinPB}})
    set_peak(name, std::string("t_") + name, chambers ? channels[channel].best : Peak{}, no_chambers);
  // the load-sensing pump (docs/MODEL.md Part V)
  constexpr const char* kNoPump = "not on the load-sensing supply";
  const bool ls = sc.crane.hydraulics.load_sensing();
  set_peak("largest_pump_pressure", "t_largest_pump_pressure",
           ls ? channels[kPumpPressure].best : Peak{}, ls ? kNoSamples : kNoPump);
  out.set("pump_saturated_time", ls && any ? saturated.total : kNaN, ls ? kNoSamples : kNoPump);

  // closed-loop control: how well the commanded motion was followed
  const char* no_path = any ? kNoPath : kNoSamples;
  const bool tip = tip_law();
  out.set("tip_error_max", tip ? channels[kTipError].best.value : kNaN, no_path);
  const double span = last.t - first.t;
  out.set("tip_error_rms", tip && span > 0.0 ? std::sqrt(e2_integral / span) : kNaN, no_path);
  out.set("settling_time", k.enabled() ? settle_gate.start : kNaN, k.enabled() ? kNotSettled : kNotControlled);

  // the cylinders: peaks, holding forces and their ratios
  const InitialState& x0 = sc.initial;
  const std::array<double, 3> before = holding_forces(sc, x0.alpha, x0.beta, x0.u3);
  const std::array<double, 3> after_f =
      any ? holding_forces(sc, last.alpha, last.beta, last.u3) : std::array<double, 3>{kNaN, kNaN, kNaN};
  double largest_p = kNaN, largest_k = kNaN;
  for (int i = 0; i < 3; ++i) {
    const Peak p = channels[kPressure + i].best, f = channels[kForce + i].best;
    set_peak("peak_pressure" + I[i], "t_peak_pressure" + I[i], p, no_samples);
    set_peak("peak_force" + I[i], "t_peak_force" + I[i], f, no_samples);
    out.set("holding_force_before" + I[i], before[i], "the holding force is not finite");
    out.set("holding_force_after" + I[i], after_f[i], kNoSamples);
    const double ki = f.value / std::abs(before[i]);
    out.set("dynamic_coefficient" + I[i], before[i] == 0.0 ? kNaN : ki, before[i] == 0.0 ? kZeroHolding : no_samples);
    out.set("dynamic_coefficient_larger_holding" + I[i],
            f.value / std::max(std::abs(before[i]), std::abs(after_f[i])), no_samples);
    if (std::isfinite(p.value)) largest_p = std::isnan(largest_p) ? p.value : std::max(largest_p, p.value);
    if (std::isfinite(ki)) largest_k = std::isnan(largest_k) ? ki : std::max(largest_k, ki);
  }
  out.set("largest_peak_pressure", largest_p, no_samples);
  out.set("largest_dynamic_coefficient", largest_k, no_samples);

  // the chambers (docs/MODEL.md §18)
  for (int i = 0; i < 3; ++i) {
    set_peak("max_pA" + I[i], "t_max_pA" + I[i], channels[kMaxPA + i].best, no_samples);
    set_peak("min_pA" + I[i], "t_min_pA" + I[i], channels[kMinPA + i].best, no_samples);
    set_peak("max_pB" + I[i], "t_max_pB" + I[i], channels[kMaxPB + i].best, no_samples);
    set_peak("min_pB" + I[i], "t_min_pB" + I[i], channels[kMinPB + i].best, no_samples);
    out.set("peak_relief_flow" + I[i], channels[kRelief + i].best.value, no_samples);
    out.set("t_first_relief" + I[i], relief[i].t, any ? kNoRelief : kNoSamples);
  }

  // the joints and the rope
  const std::array<double, 2> stat = static_reactions(sc);
  out.set("static_reaction_O", stat[0], "not finite");
  out.set("static_reaction_E", stat[1], "not finite");
  if (req.loads) {
    const Peak ro = channels[kReactionO].best, re = channels[kReactionE].best;
    set_peak("peak_reaction_O", "t_peak_reaction_O", ro, no_samples);
    out.set("dynamic_coefficient_O", ro.value / stat[0], no_samples);
    set_peak("peak_reaction_E", "t_peak_reaction_E", re, no_samples);
    out.set("dynamic_coefficient_E", re.value / stat[1], no_samples);
    out.set("min_rope_tension", channels[kRopeMin].best.value, no_samples);
    out.set("max_rope_tension", channels[kRopeMax].best.value, no_samples);
    out.set("t_rope_slack", slack.t, any ? kNeverSlack : kNoSamples);
    set_peak("peak_tilting_moment", "t_peak_tilting_moment", channels[kTilting].best, no_samples);
    // the vehicle: the least margin and its edge, the first support to lift, the largest reaction
    const Peak eta = channels[kMargin].best, r = channels[kSupportReaction].best;
    if (!sc.vehicle.enabled) {
      for (const char* n : kVehicleMeasures) out.set_absent(n, kNoVehicle);
    } else if (eta.value == std::numeric_limits<double>::infinity()) {
      for (const char* n :
           {"smallest_stability_margin", "t_smallest_stability_margin", "smallest_stability_margin_edge"})
        out.set_absent(n, kNeverOverturned);
    } else {
      set_peak("smallest_stability_margin", "t_smallest_stability_margin", eta, no_samples);
      out.set("smallest_stability_margin_edge", std::isfinite(eta.value) ? margin_edge : kNaN, no_samples);
    }
    if (sc.vehicle.enabled) {
      const char* no_lift = any ? kNoLiftOff : kNoSamples;
      out.set("first_lift_off", lift_off.t, no_lift);
      out.set("first_lift_off_support", lift_off.found() ? lift_off_support : kNaN, no_lift);
      set_peak("largest_support_reaction", "t_largest_support_reaction", r, no_samples);
      out.set("largest_support_reaction_support", std::isfinite(r.value) ? reaction_support : kNaN, no_samples);
    }
  } else {
    for (const char* n : {"peak_reaction_O", "t_peak_reaction_O", "dynamic_coefficient_O", "peak_reaction_E",
                          "t_peak_reaction_E", "dynamic_coefficient_E", "min_rope_tension", "max_rope_tension",
                          "t_rope_slack", "peak_tilting_moment", "t_peak_tilting_moment"})
      out.set_absent(n, req.not_computed);
    for (const char* n : kVehicleMeasures) out.set_absent(n, req.not_computed);
  }

  // the energy account (docs/MODEL.md §19)
  out.set("lock_loss", totals.lock_loss_J, "not finite");
  if (req.energy) {
    EnergyFlows sum = total(totals.energy);
    double hydraulic_residual = 0.0;
    for (const EnergyFlows& f : totals.energy)
      hydraulic_residual += f.input() - f.dissipated() - f.compression - f.stop_spring - f.work;
    if (totals.slewing) {
      // the slew drive, the fourth drive
      const EnergyFlows& f = totals.slew_energy;
      sum += f;
      hydraulic_residual += f.input() - f.dissipated() - f.compression - f.stop_spring - f.work;
    }
    if (totals.load_sensing) {
      // the load-sensing pump line (docs/MODEL.md §36)
      const EnergyFlows& f = totals.pump_energy;
      sum += f;
      hydraulic_residual += f.input() - f.dissipated() - f.compression - f.stop_spring - f.work;
    }
    constexpr const char* kNotFinite = "the energy account is not finite";
    out.set("hydraulic_energy", sum.input(), kNotFinite);
    out.set("dissipated_energy", sum.dissipated(), kNotFinite);
    out.set("stored_energy", sum.compression, kNotFinite);
    out.set("cylinder_work", sum.work, kNotFinite);
    out.set("mechanical_energy_change", totals.mechanical_energy_change, kNotFinite);
    out.set("hydraulic_balance_residual", hydraulic_residual, kNotFinite);
    // the pump's energy: the supply of the four blocks, the integral of p_P Q_P (36.3)
    if (totals.load_sensing) {
      out.set("pump_energy", sum.supply, kNotFinite);
      out.set("hydraulic_efficiency", sum.supply > 0.0 ? sum.work / sum.supply : kNaN,
              "the pump delivered no energy");
    } else {
      out.set_absent("pump_energy", "not on the load-sensing supply");
      out.set_absent("hydraulic_efficiency", "not on the load-sensing supply");
    }
    out.set("mechanical_balance_residual", sum.work - totals.lock_loss_J - totals.mechanical_energy_change,
            kNotFinite);
  } else {
    for (const char* n : {"hydraulic_energy", "dissipated_energy", "stored_energy", "cylinder_work",
                          "mechanical_energy_change", "hydraulic_balance_residual", "mechanical_balance_residual",
                          "pump_energy", "hydraulic_efficiency"})
      out.set_absent(n, req.not_computed);
  }

  // the design measures belong to the load chart, not to a run
  for (const MeasureInfo& i : measure_table())
    if (i.needs == MeasureNeeds::chart) out.set_absent(i.name, "a design measure of the load chart, not of a run");

  // where the cargo went (states: every point)
  out.set("max_outreach", channels[kOutreach].best.value, kNoSamples);
  out.set("max_height", channels[kHeight].best.value, kNoSamples);
  out.set("final_outreach", any ? last.cargo_x : kNaN, kNoSamples);
  out.set("final_height", any ? last.cargo_y : kNaN, kNoSamples);
  out.set("final_alpha", any ? last.alpha : kNaN, kNoSamples);
  out.set("final_beta", any ? last.beta : kNaN, kNoSamples);
  out.set("final_u3", any ? last.u3 : kNaN, kNoSamples);

  // the paper's window and the start of motion
  const char* window = any ? kNoWindow : kNoSamples;
  out.set("mean_alpha_dot", windows[0].rate(), window);
  out.set("mean_beta_dot", windows[1].rate(), window);
  out.set("mean_u3_dot", windows[2].rate(), window);
  for (int i = 0; i < 3; ++i) {
    out.set("mean_p" + I[i], windows[3 + i].mean(), window);
    out.set("start_pressure" + I[i], any ? first.p[i] : kNaN, kNoSamples);
  }
  return out;
}

MeasureAccumulator::MeasureAccumulator(const Scenario& s) : impl_(std::make_unique<Impl>()) { impl_->reset(s); }
MeasureAccumulator::~MeasureAccumulator() = default;
MeasureAccumulator::MeasureAccumulator(const MeasureAccumulator& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
MeasureAccumulator::MeasureAccumulator(MeasureAccumulator&&) noexcept = default;
MeasureAccumulator& MeasureAccumulator::operator=(MeasureAccumulator&&) noexcept = default;

void MeasureAccumulator::reset(const Scenario& s) { impl_->reset(s); }
void MeasureAccumulator::add_point(const Sample& m) { impl_->add_point(m); }
void MeasureAccumulator::add_stretch(const Sample& end, const SampleSource& source) {
  impl_->add_stretch(end, source);
}
Measures MeasureAccumulator::finish(const RunTotals& totals, const MeasureRequest& request) const {
  return impl_->finish(totals, request);
}
long MeasureAccumulator::evaluations() const { return impl_->evaluations; }

}  // namespace jibsim
