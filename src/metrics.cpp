// metrics.cpp - the trajectory columns, their extremes and the paper's table.
#include "jibsim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include <fmt/format.h>

#include "evaluate.hpp"
#include "segments.hpp"
#include "jibsim/loads.hpp"

namespace jibsim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a sample at the very instant a spool starts to open or ends closing (an opening
// below kInstantOpening while the valve counts as open: little more than the flow
// floor passes) shows the paper's model's jump of (23): Pn A at zero rod speed, or the
// braking spike of a rod still moving as the flow vanishes. It lasts microseconds in
// the incompressible model and is left out of the peaks, which it would otherwise set.
// The bound is not 0: a grid time that rounding puts a few 1e-11 s before the end of
// a closing ramp sees an opening of 1e-11, and the spike (7.6 MPa against 5.6 MPa in
// cylinder 2 of the paper's motion closed at targets); 1e-6 is 0.1 us of a 0.1 s ramp
constexpr double kInstantOpening = 1e-6;  // [-]
bool at_valve_instant(const Sample& m) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(m.opening[i]) < kInstantOpening && m.flow[i] > 0.0) return true;
  return false;
}
}

const std::vector<Column>& trajectory_columns() {
  static const std::vector<Column> cols = {
      {"time", "s", [](const Sample& s) { return s.t; }},
      {"alpha", "rad", [](const Sample& s) { return s.alpha; }},
      {"beta", "rad", [](const Sample& s) { return s.beta; }},
      {"u3", "m", [](const Sample& s) { return s.u3; }},
      {"nu", "rad", [](const Sample& s) { return s.nu; }},
      {"alpha_dot", "rad/s", [](const Sample& s) { return s.alpha_dot; }},
      {"beta_dot", "rad/s", [](const Sample& s) { return s.beta_dot; }},
      {"u3_dot", "m/s", [](const Sample& s) { return s.u3_dot; }},
      {"nu_dot", "rad/s", [](const Sample& s) { return s.nu_dot; }},
      {"u1", "m", [](const Sample& s) { return s.u[0]; }},
      {"u2", "m", [](const Sample& s) { return s.u[1]; }},
      {"u1_dot", "m/s", [](const Sample& s) { return s.u_dot[0]; }},
      {"u2_dot", "m/s", [](const Sample& s) { return s.u_dot[1]; }},
      {"f1", "N", [](const Sample& s) { return s.f[0]; }},
      {"f2", "N", [](const Sample& s) { return s.f[1]; }},
      {"f3", "N", [](const Sample& s) { return s.f[2]; }},
      {"p1", "Pa", [](const Sample& s) { return s.p[0]; }},
      {"p2", "Pa", [](const Sample& s) { return s.p[1]; }},
      {"p3", "Pa", [](const Sample& s) { return s.p[2]; }},
      {"cargo_x", "m", [](const Sample& s) { return s.cargo_x; }},
      {"cargo_y", "m", [](const Sample& s) { return s.cargo_y; }},
      {"alpha_ddot", "rad/s^2", [](const Sample& s) { return s.alpha_ddot; }},
      {"beta_ddot", "rad/s^2", [](const Sample& s) { return s.beta_ddot; }},
      {"u3_ddot", "m/s^2", [](const Sample& s) { return s.u3_ddot; }},
      {"nu_ddot", "rad/s^2", [](const Sample& s) { return s.nu_ddot; }},
      {"opening1", "1", [](const Sample& s) { return s.opening[0]; }},
      {"opening2", "1", [](const Sample& s) { return s.opening[1]; }},
      {"opening3", "1", [](const Sample& s) { return s.opening[2]; }},
      {"flow1", "m^3/s", [](const Sample& s) { return s.flow[0]; }},
      {"flow2", "m^3/s", [](const Sample& s) { return s.flow[1]; }},
      {"flow3", "m^3/s", [](const Sample& s) { return s.flow[2]; }},
      {"tip_x", "m", [](const Sample& s) { return s.tip_x; }},
      {"tip_y", "m", [](const Sample& s) { return s.tip_y; }},
      {"reaction_O_x", "N", [](const Sample& s) { return s.reaction_O_x; }},
      {"reaction_O_y", "N", [](const Sample& s) { return s.reaction_O_y; }},
      {"reaction_E_x", "N", [](const Sample& s) { return s.reaction_E_x; }},
      {"reaction_E_y", "N", [](const Sample& s) { return s.reaction_E_y; }},
      {"rope_tension", "N", [](const Sample& s) { return s.rope_tension; }},
      {"energy", "J", [](const Sample& s) { return s.energy; }},
      {"work", "J", [](const Sample& s) { return s.work; }},
      // chambers (docs/HYDRAULICS.md); for the paper's model its equivalents, never NaN
      {"pA1", "Pa", [](const Sample& s) { return s.pa[0]; }},
      {"pB1", "Pa", [](const Sample& s) { return s.pb[0]; }},
      {"pA2", "Pa", [](const Sample& s) { return s.pa[1]; }},
      {"pB2", "Pa", [](const Sample& s) { return s.pb[1]; }},
      {"pA3", "Pa", [](const Sample& s) { return s.pa[2]; }},
      {"pB3", "Pa", [](const Sample& s) { return s.pb[2]; }},
      {"QA1", "m^3/s", [](const Sample& s) { return s.qa[0]; }},
      {"QB1", "m^3/s", [](const Sample& s) { return s.qb[0]; }},
      {"QA2", "m^3/s", [](const Sample& s) { return s.qa[1]; }},
      {"QB2", "m^3/s", [](const Sample& s) { return s.qb[1]; }},
      {"QA3", "m^3/s", [](const Sample& s) { return s.qa[2]; }},
      {"QB3", "m^3/s", [](const Sample& s) { return s.qb[2]; }},
      {"relief1", "m^3/s", [](const Sample& s) { return s.q_relief[0]; }},
      {"relief2", "m^3/s", [](const Sample& s) { return s.q_relief[1]; }},
      {"relief3", "m^3/s", [](const Sample& s) { return s.q_relief[2]; }},
      // energy since t = 0 over all cylinders (docs/HYDRAULICS.md §6)
      {"energy_supplied", "J", [](const Sample& s) { return s.energy_supplied; }},
      {"energy_dissipated", "J", [](const Sample& s) { return s.energy_dissipated; }},
  };
  return cols;
}

std::vector<Extremum> column_extremes(const std::vector<Sample>& samples) {
  const std::vector<Column>& cols = trajectory_columns();
  std::vector<Extremum> out(cols.size(), Extremum{kNaN, kNaN, kNaN, kNaN});
  for (std::size_t c = 0; c < cols.size(); ++c) {
    for (const Sample& s : samples) {
      const double v = cols[c].get(s);
      if (std::isnan(out[c].min) || v < out[c].min) out[c].min = v, out[c].t_min = s.t;
      if (std::isnan(out[c].max) || v > out[c].max) out[c].max = v, out[c].t_max = s.t;
    }
  }
  return out;
}

HydraulicSummary hydraulic_summary(const Scenario&, const SimulationResult& r) {
  HydraulicSummary out;
  for (ChamberSummary& c : out.cylinders)
    c = {-HUGE_VAL, kNaN, -HUGE_VAL, kNaN, HUGE_VAL, kNaN, HUGE_VAL, kNaN, 0.0, kNaN};
  for (const Sample& m : r.samples) {
    if (at_valve_instant(m)) continue;
    for (int i = 0; i < 3; ++i) {
      ChamberSummary& c = out.cylinders[i];
      if (m.pa[i] > c.peak_pa) c.peak_pa = m.pa[i], c.t_peak_pa = m.t;
      if (m.pb[i] > c.peak_pb) c.peak_pb = m.pb[i], c.t_peak_pb = m.t;
      if (m.pa[i] < c.min_pa) c.min_pa = m.pa[i], c.t_min_pa = m.t;
      if (m.pb[i] < c.min_pb) c.min_pb = m.pb[i], c.t_min_pb = m.t;
      c.peak_relief_flow = std::max(c.peak_relief_flow, m.q_relief[i]);
      if (m.q_relief[i] > 0.0 && std::isnan(c.t_first_relief)) c.t_first_relief = m.t;
    }
  }
  for (ChamberSummary& c : out.cylinders)
    if (!std::isfinite(c.peak_pa)) c.peak_pa = c.peak_pb = c.min_pa = c.min_pb = kNaN;
  return out;
}

std::vector<std::string> model_warnings(const Scenario& s, const LoadSummary& loads,
                                        const HydraulicSummary& chambers) {
  std::vector<std::string> out;

  // the compressible model lets a chamber fall below tank pressure, and nothing stops
  // it at vacuum: past that the oil would cavitate, which the model does not have
  if (s.crane.hydraulics.compressible())
    for (int i = 0; i < 3; ++i) {
      const ChamberSummary& c = chambers.cylinders[i];
      for (const auto& [side, p, t] : {std::tuple{'A', c.min_pa, c.t_min_pa}, std::tuple{'B', c.min_pb, c.t_min_pb}})
        if (p < kVacuumGauge)
          out.push_back(fmt::format(
              "chamber {} of cylinder {} falls to {:.3g} bar gauge at t = {:.4g} s, below absolute vacuum "
              "({:.4g} bar): the model has no cavitation, so the pressures from there on are not physical",
              side, i + 1, p * 1e-5, t, kVacuumGauge * 1e-5));
    }
  if (!std::isnan(loads.t_rope_slack))
    out.push_back(fmt::format(
        "the rope goes slack (tension < 0) at t = {:.4g} s: the model assumes a taut rope, so the cargo's "
        "motion from there on is not physical",
        loads.t_rope_slack));
  return out;
}

double interpolate(const std::vector<Sample>& samples, double (*get)(const Sample&), double t) {
  if (samples.empty() || t < samples.front().t || t > samples.back().t) return kNaN;
  // binary search for the first sample at or after t
  std::size_t lo = 0, hi = samples.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (samples[mid].t < t ? lo : hi) = mid;
  }
  const Sample& a = samples[lo];
  const Sample& b = samples[hi];
  if (t <= a.t) return get(a);
  if (b.t <= a.t) return get(b);
  const double w = (t - a.t) / (b.t - a.t);
  return (1.0 - w) * get(a) + w * get(b);
}

double window_mean(const std::vector<Sample>& samples, double (*get)(const Sample&), double t_a,
                   double t_b) {
  if (samples.empty() || t_a < samples.front().t || t_b > samples.back().t || !(t_b > t_a))
    return kNaN;
  // trapezoidal rule over the samples inside, with interpolated end values
  double sum = 0.0, t_prev = t_a, v_prev = interpolate(samples, get, t_a);
  for (const Sample& s : samples) {
    if (s.t <= t_a) continue;
    if (s.t >= t_b) break;
    const double v = get(s);
    sum += 0.5 * (v + v_prev) * (s.t - t_prev);
    t_prev = s.t, v_prev = v;
  }
  sum += 0.5 * (interpolate(samples, get, t_b) + v_prev) * (t_b - t_prev);
  return sum / (t_b - t_a);
}

std::vector<PaperRow> paper_table(const std::vector<Sample>& samples, double t_a, double t_b) {
  // a steady rate is the change of the coordinate over the window divided by its length
  auto mean_rate = [&](double (*pos)(const Sample&)) {
    return (interpolate(samples, pos, t_b) - interpolate(samples, pos, t_a)) / (t_b - t_a);
  };
  std::vector<PaperRow> rows;
  rows.push_back({"telescope rod speed u3_dot (mean over window)", "m/s", 0.058,
                  mean_rate([](const Sample& s) { return s.u3; }), kNaN, "calibrated"});
  rows.push_back({"first section angular speed alpha_dot (mean over window)", "rad/s", 0.077,
                  mean_rate([](const Sample& s) { return s.alpha; }), kNaN, "calibrated"});
  rows.push_back({"second section angular speed beta_dot (mean over window)", "rad/s", 0.2,
                  mean_rate([](const Sample& s) { return s.beta; }), kNaN, "calibrated"});

  // start pressures: the first sample, taken once the valves have begun to open
  const bool have = !samples.empty();
  for (int i = 0; i < 3; ++i) {
    rows.push_back({"pressure at the start of motion p" + std::to_string(i + 1), "Pa", 2e7,
                    have ? samples.front().p[i] : kNaN, have ? samples.front().t : kNaN,
                    "predicted"});
  }
  rows.push_back({"steady pressure p1 (mean over window)", "Pa", 5e6,
                  window_mean(samples, [](const Sample& s) { return s.p[0]; }, t_a, t_b), kNaN,
                  "predicted"});
  rows.push_back({"steady pressure p2 (mean over window)", "Pa", 5e6,
                  window_mean(samples, [](const Sample& s) { return s.p[1]; }, t_a, t_b), kNaN,
                  "predicted"});

  // the largest cargo deviation and when it happens
  double nu_max = kNaN, t_max = kNaN;
  for (const Sample& s : samples)
    if (std::isnan(nu_max) || std::abs(s.nu) > nu_max) nu_max = std::abs(s.nu), t_max = s.t;
  rows.push_back({"largest cargo deviation |nu|", "rad", 0.34, nu_max, t_max, "predicted"});
  return rows;
}

std::array<double, 3> holding_forces(const Scenario& s, double alpha, double beta, double u3) {
  // statics: every valve closed, no motion, the cargo hanging straight down
  const double y[kStateSize] = {alpha, beta, u3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  Evaluation e;
  evaluate(s, ValveStates{0, 0, 0}, 0.0, y, e);
  return e.force;
}

namespace {

// |R| at a pose at rest with every valve closed
std::array<double, 2> static_reactions(const Scenario& s) {
  const InitialState& x = s.initial;
  const Vec4 q(x.alpha, x.beta, x.u3, 0.0), z = Vec4::Zero();
  const JointLoads L = joint_loads(s.crane, q, z, z, holding_forces(s, x.alpha, x.beta, x.u3));
  return {L.reaction_O.norm(), L.reaction_E.norm()};
}

}  // namespace

LoadSummary load_summary(const Scenario& s, const SimulationResult& r) {
  LoadSummary out{};
  const std::vector<Sample>& v = r.samples;
  const InitialState& x = s.initial;
  const std::array<double, 3> before = holding_forces(s, x.alpha, x.beta, x.u3);
  const std::array<double, 3> after =
      v.empty() ? std::array<double, 3>{kNaN, kNaN, kNaN} : holding_forces(s, v.back().alpha, v.back().beta, v.back().u3);
  const std::array<double, 2> stat = static_reactions(s);
  out.static_reaction_O = stat[0];
  out.static_reaction_E = stat[1];

  // extremes over the samples
  for (int i = 0; i < 3; ++i) out.cylinders[i] = {0.0, kNaN, -HUGE_VAL, kNaN, before[i], after[i], kNaN};
  out.t_rope_slack = kNaN;
  out.min_rope_tension = HUGE_VAL;
  out.max_rope_tension = -HUGE_VAL;
  // samples at a valve instant are left out (at_valve_instant)
  for (const Sample& m : v) {
    if (at_valve_instant(m)) continue;
    for (int i = 0; i < 3; ++i) {
      CylinderLoads& c = out.cylinders[i];
      if (std::abs(m.f[i]) > c.peak_force) c.peak_force = std::abs(m.f[i]), c.t_peak_force = m.t;
      if (m.p[i] > c.peak_pressure) c.peak_pressure = m.p[i], c.t_peak_pressure = m.t;
    }
    const double ro = std::hypot(m.reaction_O_x, m.reaction_O_y), re = std::hypot(m.reaction_E_x, m.reaction_E_y);
    if (ro > out.peak_reaction_O) out.peak_reaction_O = ro, out.t_peak_reaction_O = m.t;
    if (re > out.peak_reaction_E) out.peak_reaction_E = re, out.t_peak_reaction_E = m.t;
    out.min_rope_tension = std::min(out.min_rope_tension, m.rope_tension);
    if (m.rope_tension < 0.0 && std::isnan(out.t_rope_slack)) out.t_rope_slack = m.t;
    out.max_rope_tension = std::max(out.max_rope_tension, m.rope_tension);
    if (std::abs(m.nu) > out.largest_sway) out.largest_sway = std::abs(m.nu), out.t_largest_sway = m.t;
  }
  for (CylinderLoads& c : out.cylinders) c.dynamic_coefficient = c.peak_force / std::abs(c.holding_before);

  // the instant after which every valve stays shut: the last corner past which all
  // openings are zero, if the schedules end closed before the run does
  out.t_all_closed = kNaN;
  out.residual_sway = kNaN;
  out.residual_amplitude = kNaN;
  if (!v.empty()) {
    const double t_end = v.back().t;
    double t_closed = 0.0;
    bool closed_at_end = true;
    for (const Cylinder& c : s.crane.cylinders) {
      closed_at_end &= c.spool.points.back().opening == 0.0 && !c.close_at.enabled();
      for (std::size_t k = c.spool.points.size(); k-- > 0 && k + 1 < c.spool.points.size();)
        if (c.spool.points[k].opening != 0.0) {
          t_closed = std::max(t_closed, c.spool.points[k + 1].t);
          break;
        }
    }
    // a valve closed by a target: its opening is zero once the flows in the samples are
    if (!closed_at_end) {
      bool all_zero = true;
      for (int i = 0; i < 3; ++i) all_zero &= v.back().opening[i] == 0.0;
      if (all_zero) {
        closed_at_end = true;
        for (std::size_t k = v.size(); k-- > 0;) {
          bool any = false;
          for (int i = 0; i < 3; ++i) any |= v[k].opening[i] != 0.0;
          if (any) {
            t_closed = std::max(t_closed, v[std::min(k + 1, v.size() - 1)].t);
            break;
          }
        }
      }
    }
    if (closed_at_end && t_closed < t_end) {
      out.t_all_closed = t_closed;
      out.residual_sway = 0.0;
      for (const Sample& m : v)
        if (m.t >= t_closed) out.residual_sway = std::max(out.residual_sway, std::abs(m.nu));
      const Sample& m = v.back();
      const double c = std::cos(m.nu) - s.crane.l3 * m.nu_dot * m.nu_dot / (2.0 * s.crane.g);
      out.residual_amplitude = std::acos(std::clamp(c, -1.0, 1.0));
    }
    out.final_outreach = v.back().cargo_x;
    out.final_height = v.back().cargo_y;
    out.max_outreach = -HUGE_VAL;
    out.max_height = -HUGE_VAL;
    for (const Sample& m : v) {
      out.max_outreach = std::max(out.max_outreach, m.cargo_x);
      out.max_height = std::max(out.max_height, m.cargo_y);
    }
  }
  return out;
}

}  // namespace jibsim
