// measures.cpp - the measures of a run, one function each, and the table that
// names them (docs/MEASURES.md). The valve-instant rule is stated in measures.hpp.
#include "jibsim/measures.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <unordered_map>

#include "evaluate.hpp"
#include "jibsim/charts.hpp"
#include "jibsim/control_laws.hpp"
#include "jibsim/loads.hpp"

namespace jibsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the outputs of the measures: every one is in summary.json and in a sweep's rows;
// the study leaves out the times of the chamber extremes and the stored energies;
// the optimiser's terms are below
constexpr unsigned kAll = kInSummary | kInSweep | kInStudy;
constexpr unsigned kNotInStudy = kInSummary | kInSweep;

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
constexpr const char* kMotionNotEnded = "the run ends before its commanded motion does (the links never settle, or "
                                        "before the path's last point)";

std::vector<MeasureInfo> build_table() {
  using N = MeasureNeeds;
  std::vector<MeasureInfo> t = {
      {"largest_sway", "rad", "largest |nu| over the run", kAll, N::states},
      {"t_largest_sway", "s", "time of largest_sway", kAll, N::states},
      {"cycle_time", "s",
       "end of the move: open loop, the instant after which every valve stays closed (end of the last closing "
       "ramp); under control, the end of the commanded motion (tip: the path's last time; joint: settling_time)",
       kAll, N::states},
      {"residual_sway_amplitude", "rad",
       "swing amplitude with the boom held, acos(cos nu - l3 nu_dot^2 / (2 g)), at the end of the run, after "
       "cycle_time",
       kAll, N::states},
      {"residual_sway_peak", "rad", "largest |nu| at or after cycle_time", kAll, N::states},
      {"tip_error_max", "m", "largest distance of the boom tip from the path's point at that time (control.law = tip)",
       kAll, N::states},
      {"tip_error_rms", "m", "root mean square of that distance over the run (trapezoidal rule in time)", kAll,
       N::states},
      {"settling_time", "s",
       "under control, the first sample time from which the tip (tip law, not before the path's last time) or "
       "every coordinate (joint law) stays within control.settle_tolerance of its final command",
       kAll, N::states},
  };
  auto per_cylinder = [&](const std::string& name, const std::string& unit, const std::string& def,
                          unsigned outputs, N needs) {
    for (int i = 1; i <= 3; ++i)
      t.push_back({name + std::to_string(i), unit, def + " of cylinder " + std::to_string(i), outputs, needs});
  };
  per_cylinder("peak_pressure", "Pa", "largest |p_i| (working-chamber pressure of (23))", kAll, N::states);
  per_cylinder("t_peak_pressure", "s", "time of peak_pressure", kAll, N::states);
  per_cylinder("peak_force", "N", "largest |F_i|", kAll, N::states);
  per_cylinder("t_peak_force", "s", "time of peak_force", kAll, N::states);
  t.push_back({"largest_peak_pressure", "Pa", "largest of peak_pressure1..3", kAll, N::states});
  per_cylinder("holding_force_before", "N", "static holding force at the start pose, cargo hanging still", kAll,
               N::states);
  per_cylinder("holding_force_after", "N", "static holding force at the final pose, cargo hanging still", kAll,
               N::states);
  per_cylinder("dynamic_coefficient", "1", "peak_force / |holding_force_before|", kAll, N::states);
  per_cylinder("dynamic_coefficient_larger_holding", "1",
               "peak_force / max(|holding_force_before|, |holding_force_after|)", kAll, N::states);
  t.push_back({"largest_dynamic_coefficient", "1", "largest of dynamic_coefficient1..3", kAll, N::states});
  per_cylinder("max_pA", "Pa", "largest chamber-A (cap side) gauge pressure", kAll, N::states);
  per_cylinder("t_max_pA", "s", "time of max_pA", kNotInStudy, N::states);
  per_cylinder("max_pB", "Pa", "largest chamber-B (rod side) gauge pressure", kAll, N::states);
  per_cylinder("t_max_pB", "s", "time of max_pB", kNotInStudy, N::states);
  per_cylinder("min_pA", "Pa", "least chamber-A gauge pressure", kAll, N::states);
  per_cylinder("t_min_pA", "s", "time of min_pA", kNotInStudy, N::states);
  per_cylinder("min_pB", "Pa", "least chamber-B gauge pressure", kAll, N::states);
  per_cylinder("t_min_pB", "s", "time of min_pB", kNotInStudy, N::states);
  per_cylinder("peak_relief_flow", "m^3/s", "largest relief-valve flow of both chambers", kAll, N::states);
  per_cylinder("t_first_relief", "s", "first sample with a relief valve open", kNotInStudy, N::states);
  for (const char* j : {"O", "E"}) {
    const std::string J = j;
    t.push_back({"peak_reaction_" + J, "N", "largest |R_" + J + "|, the joint reaction at " + J, kAll, N::loads});
    t.push_back({"t_peak_reaction_" + J, "s", "time of peak_reaction_" + J, kNotInStudy, N::loads});
    t.push_back({"static_reaction_" + J, "N", "|R_" + J + "| at the start pose at rest, every valve closed",
                 kAll, N::states});
    t.push_back({"dynamic_coefficient_" + J, "1", "peak_reaction_" + J + " / static_reaction_" + J, kAll,
                 N::loads});
  }
  t.insert(t.end(), {
      {"min_rope_tension", "N", "least rope tension", kAll, N::loads},
      {"max_rope_tension", "N", "largest rope tension", kAll, N::loads},
      {"t_rope_slack", "s", "first sample with a negative rope tension (the model assumes a taut rope)", kAll,
       N::loads},
      {"hydraulic_energy", "J", "hydraulic energy put in, supply - tank, summed over the cylinders", kAll,
       N::energy},
      {"dissipated_energy", "J", "of it turned into heat (throttling, relief, leakage, friction, end-stop damping)",
       kAll, N::energy},
      {"stored_energy", "J", "stored in the oil's compression at the end", kNotInStudy, N::energy},
      {"cylinder_work", "J", "work of the cylinders on the crane", kAll, N::energy},
      {"lock_loss", "J", "kinetic energy taken out by the impulses of valves closing while rods move",
       kNotInStudy, N::states},
      {"mechanical_energy_change", "J", "kinetic + potential energy at the end minus at t = 0", kNotInStudy,
       N::energy},
      {"hydraulic_balance_residual", "J", "input - dissipated - stored - end-stop springs - work (rounding only)",
       kNotInStudy, N::energy},
      {"mechanical_balance_residual", "J", "work - lock_loss - mechanical_energy_change (integration error)",
       kNotInStudy, N::energy},
      {"max_outreach", "m", "largest cargo x from the pivot O", kAll, N::states},
      {"final_outreach", "m", "cargo x from the pivot O at the end", kAll, N::states},
      {"max_height", "m", "largest cargo y from the pivot O", kAll, N::states},
      {"final_height", "m", "cargo y from the pivot O at the end", kAll, N::states},
      {"final_alpha", "rad", "alpha at the end", kAll, N::states},
      {"final_beta", "rad", "beta at the end", kAll, N::states},
      {"final_u3", "m", "u3 at the end", kAll, N::states},
      {"mean_alpha_dot", "rad/s", "mean rate of alpha over the paper's window 0.2-0.4 s", kAll, N::states},
      {"mean_beta_dot", "rad/s", "mean rate of beta over the paper's window", kAll, N::states},
      {"mean_u3_dot", "m/s", "mean rate of u3 over the paper's window", kAll, N::states},
  });
  per_cylinder("mean_p", "Pa", "mean p_i over the paper's window", kAll, N::states);
  per_cylinder("start_pressure", "Pa", "p_i at the first sample (t = 0, the jump to Pn of (23))", kNotInStudy,
               N::states);

  // the design measures of the load chart (docs/CHARTS.md §4), the optimiser's only
  t.insert(t.end(), {
      {"full_outreach_capacity", "kg",
       "load chart's rated capacity at its largest outreach: the largest capacity of the grid poses that reach "
       "farthest (docs/CHARTS.md §4; the chart, not a run)",
       kInOptimize, N::chart},
      {"working_range_peak_pressure", "Pa",
       "largest holding |p_i| over the load chart's grid poses and the cylinders with the scenario's cargo mass m4 "
       "(docs/CHARTS.md §3; the chart, not a run)",
       kInOptimize, N::chart},
  });

  // the optimiser's objective terms and comparison rows
  for (MeasureInfo& i : t)
    for (const char* n : {"residual_sway_amplitude", "residual_sway_peak", "largest_sway", "cycle_time",
                          "largest_peak_pressure", "peak_pressure1", "peak_pressure2", "peak_pressure3",
                          "largest_dynamic_coefficient", "dynamic_coefficient1", "dynamic_coefficient2",
                          "dynamic_coefficient3", "final_alpha", "final_beta", "final_u3", "tip_error_max",
                          "tip_error_rms", "settling_time"})
      if (i.name == n) i.outputs |= kInOptimize;
  return t;
}

const std::unordered_map<std::string_view, int>& name_index() {
  static const std::unordered_map<std::string_view, int> map = [] {
    std::unordered_map<std::string_view, int> m;
    const std::vector<MeasureInfo>& t = measure_table();
    for (std::size_t k = 0; k < t.size(); ++k) m.emplace(t[k].name, static_cast<int>(k));
    return m;
  }();
  return map;
}

std::size_t index_of(std::string_view name) {
  const int k = measure_index(name);
  assert(k >= 0 && "not a measure");
  return static_cast<std::size_t>(k);
}

// accessors of per-cylinder sample fields
double pressure_of(const Sample& m, int i) { return m.p[i]; }
double force_of(const Sample& m, int i) { return m.f[i]; }
double pa_of(const Sample& m, int i) { return m.pa[i]; }
double pb_of(const Sample& m, int i) { return m.pb[i]; }
double relief_of(const Sample& m, int i) { return m.q_relief[i]; }
double reaction_O_of(const Sample& m, int) { return std::hypot(m.reaction_O_x, m.reaction_O_y); }
double reaction_E_of(const Sample& m, int) { return std::hypot(m.reaction_E_x, m.reaction_E_y); }
double rope_of(const Sample& m, int) { return m.rope_tension; }

// the best sample outside valve instants by `better(v, best)`
template <class Better>
Peak extreme(const std::vector<Sample>& v, double (*get)(const Sample&, int), int i, Better better) {
  Peak p;
  for (const Sample& m : v) {
    if (at_valve_instant(m)) continue;
    const double x = get(m, i);
    if (std::isnan(p.value) || better(x, p.value)) p = {x, m.t};
  }
  return p;
}

}  // namespace

const std::vector<MeasureInfo>& measure_table() {
  static const std::vector<MeasureInfo> table = build_table();
  return table;
}

int measure_index(std::string_view name) {
  const auto& m = name_index();
  const auto it = m.find(name);
  return it == m.end() ? -1 : it->second;
}

std::string unit_header(std::string_view name, std::string_view unit) {
  std::string h(name);
  h += '[';
  h += unit;
  h += ']';
  return h;
}

// ---------------------------------------------------------------------------------------
// single measures

bool at_valve_instant(const Sample& m) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(m.opening[i]) < kInstantOpening && m.flow[i] > 0.0) return true;
  return false;
}

Peak largest_sway(const std::vector<Sample>& v) {
  // the sway is a state: every sample counts
  Peak p;
  for (const Sample& m : v)
    if (std::isnan(p.value) || std::abs(m.nu) > p.value) p = {std::abs(m.nu), m.t};
  return p;
}

double valve_close_time(const std::vector<Sample>& v, int i, double if_never) {
  // the last sample with the valve open
  std::size_t k = v.size();
  while (k-- > 0)
    if (v[k].opening[i] != 0.0) break;
  if (k == static_cast<std::size_t>(-1)) return if_never;
  if (k + 1 == v.size()) return kNaN;  // still open at the end
  // on the closing ramp the opening falls linearly: extend the last step to zero
  const double t_next = v[k + 1].t;
  if (k > 0) {
    const double slope = (v[k - 1].opening[i] - v[k].opening[i]) / (v[k].t - v[k - 1].t);
    if (slope * v[k].opening[i] > 0.0) return std::min(t_next, v[k].t + v[k].opening[i] / slope);
  }
  return t_next;
}

double cycle_time(const std::vector<Sample>& v) {
  if (v.empty()) return kNaN;
  double t = 0.0;
  for (int i = 0; i < 3; ++i) t = std::max(t, valve_close_time(v, i, 0.0));  // NaN stays NaN
  for (int i = 0; i < 3; ++i)
    if (std::isnan(valve_close_time(v, i, 0.0))) return kNaN;
  return t;
}

double sway_amplitude(double l3, double g, double nu, double nu_dot) {
  // energy per unit mass with the tip still: l3^2 nu_dot^2 / 2 + g l3 (1 - cos nu)
  // = g l3 (1 - cos A)
  const double c = std::cos(nu) - l3 * nu_dot * nu_dot / (2.0 * g);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double residual_sway_amplitude(const Crane& crane, const std::vector<Sample>& v, double t_closed) {
  if (v.empty() || !(v.back().t >= t_closed)) return kNaN;
  const Sample& m = v.back();
  return sway_amplitude(crane.l3, crane.g, m.nu, m.nu_dot);
}

double residual_sway_peak(const std::vector<Sample>& v, double t_closed) {
  if (std::isnan(t_closed)) return kNaN;
  double peak = kNaN;
  for (const Sample& m : v)
    if (m.t >= t_closed && (std::isnan(peak) || std::abs(m.nu) > peak)) peak = std::abs(m.nu);
  return peak;
}

double tip_error(const Sample& m) { return std::hypot(m.tip_x - m.tip_x_command, m.tip_y - m.tip_y_command); }

Peak tip_error_max(const ControlSettings& k, const std::vector<Sample>& v) {
  Peak out;
  if (k.law != ControlLaw::tip) return out;
  for (const Sample& m : v)
    if (const double e = tip_error(m); std::isnan(out.value) || e > out.value) out = {e, m.t};
  return out;
}

double tip_error_rms(const ControlSettings& k, const std::vector<Sample>& v) {
  if (k.law != ControlLaw::tip || v.size() < 2 || !(v.back().t > v.front().t)) return kNaN;
  // the mean of e^2 over the run by the trapezoidal rule
  double integral = 0.0, e2_prev = std::pow(tip_error(v.front()), 2);
  for (std::size_t j = 1; j < v.size(); ++j) {
    const double e2 = std::pow(tip_error(v[j]), 2);
    integral += 0.5 * (e2 + e2_prev) * (v[j].t - v[j - 1].t);
    e2_prev = e2;
  }
  return std::sqrt(integral / (v.back().t - v.front().t));
}

namespace {

// the distance of a sample from the final command: the tip's from the path's last
// point [m] (tip), the largest of the coordinates' from their targets [rad | m] (joint)
double final_command_error(const ControlSettings& k, const Sample& m) {
  if (k.law == ControlLaw::tip) return std::hypot(m.tip_x - k.path.back().x, m.tip_y - k.path.back().y);
  const std::array<double, 3>& q = k.target;
  return std::max({std::abs(m.alpha - q[0]), std::abs((m.beta - m.alpha) - (q[1] - q[0])), std::abs(m.u3 - q[2])});
}

}  // namespace

double settling_time(const ControlSettings& k, const std::vector<Sample>& v) {
  if (!k.enabled() || v.empty() || (k.law == ControlLaw::tip && k.path.empty())) return kNaN;
  const double from = k.law == ControlLaw::tip ? k.path.back().t : 0.0;
  if (v.back().t < from || !(final_command_error(k, v.back()) <= k.settle_tolerance)) return kNaN;
  // back from the end to the last sample outside the band: the next one settles
  double settled = v.back().t;
  for (std::size_t j = v.size(); j-- > 0 && v[j].t >= from;) {
    if (!(final_command_error(k, v[j]) <= k.settle_tolerance)) break;
    settled = v[j].t;
  }
  return std::max(settled, from);
}

double controlled_motion_end(const ControlSettings& k, const std::vector<Sample>& v) {
  if (k.law == ControlLaw::tip)
    return !k.path.empty() && !v.empty() && v.back().t >= k.path.back().t ? k.path.back().t : kNaN;
  return settling_time(k, v);
}

Peak peak_abs(const std::vector<Sample>& v, double (*get)(const Sample&, int), int i) {
  Peak p = extreme(v, get, i, [](double x, double best) { return std::abs(x) > std::abs(best); });
  p.value = std::abs(p.value);
  return p;
}
Peak max_of(const std::vector<Sample>& v, double (*get)(const Sample&, int), int i) {
  return extreme(v, get, i, [](double x, double best) { return x > best; });
}
Peak min_of(const std::vector<Sample>& v, double (*get)(const Sample&, int), int i) {
  return extreme(v, get, i, [](double x, double best) { return x < best; });
}

Peak peak_pressure(const std::vector<Sample>& v, int i) { return peak_abs(v, pressure_of, i); }
Peak peak_force(const std::vector<Sample>& v, int i) { return peak_abs(v, force_of, i); }
Peak peak_reaction_O(const std::vector<Sample>& v) { return max_of(v, reaction_O_of, 0); }
Peak peak_reaction_E(const std::vector<Sample>& v) { return max_of(v, reaction_E_of, 0); }

double rope_slack_time(const std::vector<Sample>& v) {
  for (const Sample& m : v)
    if (!at_valve_instant(m) && m.rope_tension < 0.0) return m.t;
  return kNaN;
}

double first_relief_time(const std::vector<Sample>& v, int i) {
  for (const Sample& m : v)
    if (!at_valve_instant(m) && m.q_relief[i] > 0.0) return m.t;
  return kNaN;
}

std::array<double, 3> holding_forces(const Scenario& s, double alpha, double beta, double u3) {
  // statics: every valve closed, no motion, the cargo hanging straight down
  const double y[kStateSize] = {alpha, beta, u3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  Evaluation e;
  evaluate(s, ValveStates{0, 0, 0}, 0.0, y, e);
  return e.force;
}

std::array<double, 2> static_reactions(const Scenario& s) {
  // |R| at the start pose at rest with every valve closed
  const InitialState& x = s.initial;
  const Vec4 q(x.alpha, x.beta, x.u3, 0.0), z = Vec4::Zero();
  const JointLoads L = joint_loads(s.crane, q, z, z, holding_forces(s, x.alpha, x.beta, x.u3));
  return {L.reaction_O.norm(), L.reaction_E.norm()};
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

double window_mean(const std::vector<Sample>& samples, double (*get)(const Sample&), TimeWindow w) {
  const double t_a = w.start, t_b = w.end;
  if (samples.empty() || t_a < samples.front().t || t_b > samples.back().t || !(t_b > t_a)) return kNaN;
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

double window_rate(const std::vector<Sample>& samples, double (*position)(const Sample&), TimeWindow w) {
  return (interpolate(samples, position, w.end) - interpolate(samples, position, w.start)) / (w.end - w.start);
}

// ---------------------------------------------------------------------------------------
// the set of one run

double full_outreach_capacity(const LoadChart& chart) {
  // the farthest reach, then the largest capacity among the poses at it
  double reach = -std::numeric_limits<double>::infinity(), capacity = kNaN;
  for (const PoseCapacity& p : chart.poses)
    if (p.outreach > reach || (p.outreach == reach && p.capacity > capacity)) reach = p.outreach, capacity = p.capacity;
  return capacity;
}

double working_range_peak_pressure(const LoadChart& chart, double mass) {
  double peak = kNaN;
  for (const PoseCapacity& p : chart.poses)
    for (int i = 0; i < 3; ++i) {
      const double pi = std::abs(p.holding.empty[i] + p.holding.per_kg[i] * mass);
      if (!(pi <= peak)) peak = pi;
    }
  return peak;
}

Measures::Measures() : values_(measure_table().size(), kNaN), reasons_(measure_table().size(), "not set") {}

void Measures::set(std::string_view name, double value, std::string_view reason_if_nan) {
  const std::size_t k = index_of(name);
  if (std::isfinite(value)) {
    values_[k] = value;
    reasons_[k].clear();
  } else {
    set_absent(name, reason_if_nan);
  }
}

void Measures::set_absent(std::string_view name, std::string_view reason) {
  const std::size_t k = index_of(name);
  assert(!reason.empty());
  values_[k] = kNaN;
  reasons_[k] = reason;
}

double Measures::value(std::string_view name) const { return values_[index_of(name)]; }

const std::string& Measures::absent_reason(std::string_view name) const { return reasons_[index_of(name)]; }

Measures measure_run(const Scenario& s, const SimulationResult& r, const MeasureRequest& req) {
  Measures out;
  const std::vector<Sample>& v = r.samples;
  const std::string I[3] = {"1", "2", "3"};
  const char* no_samples = v.empty() ? kNoSamples : kNoClean;

  // the cargo: sway, cycle time and what is left of the sway after it
  const Peak sway = largest_sway(v);
  out.set("largest_sway", sway.value, kNoSamples);
  out.set("t_largest_sway", sway.t, kNoSamples);
  const ControlSettings& k = s.control;
  const double t_closed = k.enabled() ? controlled_motion_end(k, v) : cycle_time(v);
  const char* open = v.empty() ? kNoSamples : (k.enabled() ? kMotionNotEnded : kOpenAtEnd);
  out.set("cycle_time", t_closed, open);
  out.set("residual_sway_amplitude", residual_sway_amplitude(s.crane, v, t_closed), open);
  out.set("residual_sway_peak", residual_sway_peak(v, t_closed), open);

  // closed-loop control: how well the commanded motion was followed
  const char* no_path = v.empty() ? kNoSamples : kNoPath;
  const Peak tip_error = tip_error_max(k, v);
  out.set("tip_error_max", tip_error.value, no_path);
  out.set("tip_error_rms", tip_error_rms(k, v), no_path);
  out.set("settling_time", settling_time(k, v), k.enabled() ? kNotSettled : kNotControlled);

  // the cylinders: peaks, holding forces and their ratios
  const InitialState& x0 = s.initial;
  const std::array<double, 3> before = holding_forces(s, x0.alpha, x0.beta, x0.u3);
  const std::array<double, 3> after = v.empty() ? std::array<double, 3>{kNaN, kNaN, kNaN}
                                                : holding_forces(s, v.back().alpha, v.back().beta, v.back().u3);
  double largest_p = kNaN, largest_k = kNaN;
  for (int i = 0; i < 3; ++i) {
    const Peak p = peak_pressure(v, i), f = peak_force(v, i);
    out.set("peak_pressure" + I[i], p.value, no_samples);
    out.set("t_peak_pressure" + I[i], p.t, no_samples);
    out.set("peak_force" + I[i], f.value, no_samples);
    out.set("t_peak_force" + I[i], f.t, no_samples);
    out.set("holding_force_before" + I[i], before[i], "the holding force is not finite");
    out.set("holding_force_after" + I[i], after[i], kNoSamples);
    const double k = f.value / std::abs(before[i]);
    out.set("dynamic_coefficient" + I[i], before[i] == 0.0 ? kNaN : k, before[i] == 0.0 ? kZeroHolding : no_samples);
    out.set("dynamic_coefficient_larger_holding" + I[i],
            f.value / std::max(std::abs(before[i]), std::abs(after[i])), no_samples);
    if (std::isfinite(p.value)) largest_p = std::isnan(largest_p) ? p.value : std::max(largest_p, p.value);
    if (std::isfinite(k)) largest_k = std::isnan(largest_k) ? k : std::max(largest_k, k);
  }
  out.set("largest_peak_pressure", largest_p, no_samples);
  out.set("largest_dynamic_coefficient", largest_k, no_samples);

  // the chambers (docs/HYDRAULICS.md §5)
  for (int i = 0; i < 3; ++i) {
    using Get = double (*)(const Sample&, int);
    for (const auto& [side, get] : {std::pair<const char*, Get>{"A", pa_of}, std::pair<const char*, Get>{"B", pb_of}}) {
      const Peak hi = max_of(v, get, i), lo = min_of(v, get, i);
      out.set(std::string("max_p") + side + I[i], hi.value, no_samples);
      out.set(std::string("t_max_p") + side + I[i], hi.t, no_samples);
      out.set(std::string("min_p") + side + I[i], lo.value, no_samples);
      out.set(std::string("t_min_p") + side + I[i], lo.t, no_samples);
    }
    const Peak q = max_of(v, relief_of, i);
    out.set("peak_relief_flow" + I[i], q.value, no_samples);
    out.set("t_first_relief" + I[i], first_relief_time(v, i), v.empty() ? kNoSamples : kNoRelief);
  }

  // the joints and the rope, when the samples carry them
  const std::array<double, 2> stat = static_reactions(s);
  out.set("static_reaction_O", stat[0], "not finite");
  out.set("static_reaction_E", stat[1], "not finite");
  const char* loads_names[] = {"peak_reaction_O", "t_peak_reaction_O", "dynamic_coefficient_O", "peak_reaction_E",
                               "t_peak_reaction_E", "dynamic_coefficient_E", "min_rope_tension", "max_rope_tension",
                               "t_rope_slack"};
  if (req.loads) {
    const Peak ro = peak_reaction_O(v), re = peak_reaction_E(v);
    out.set("peak_reaction_O", ro.value, no_samples);
    out.set("t_peak_reaction_O", ro.t, no_samples);
    out.set("dynamic_coefficient_O", ro.value / stat[0], no_samples);
    out.set("peak_reaction_E", re.value, no_samples);
    out.set("t_peak_reaction_E", re.t, no_samples);
    out.set("dynamic_coefficient_E", re.value / stat[1], no_samples);
    out.set("min_rope_tension", min_of(v, rope_of, 0).value, no_samples);
    out.set("max_rope_tension", max_of(v, rope_of, 0).value, no_samples);
    out.set("t_rope_slack", rope_slack_time(v), v.empty() ? kNoSamples : kNeverSlack);
  } else {
    for (const char* n : loads_names) out.set_absent(n, req.not_computed);
  }

  // the energy account (docs/HYDRAULICS.md §6)
  out.set("lock_loss", r.stats.lock_loss_J, "not finite");
  const char* energy_names[] = {"hydraulic_energy",         "dissipated_energy",          "stored_energy",
                                "cylinder_work",            "mechanical_energy_change",   "hydraulic_balance_residual",
                                "mechanical_balance_residual"};
  if (req.energy) {
    const EnergyFlows sum = total(r.energy);
    double hydraulic_residual = 0.0;
    for (const EnergyFlows& f : r.energy)
      hydraulic_residual += f.input() - f.dissipated() - f.compression - f.stop_spring - f.work;
    constexpr const char* kNotFinite = "the energy account is not finite";
    out.set("hydraulic_energy", sum.input(), kNotFinite);
    out.set("dissipated_energy", sum.dissipated(), kNotFinite);
    out.set("stored_energy", sum.compression, kNotFinite);
    out.set("cylinder_work", sum.work, kNotFinite);
    out.set("mechanical_energy_change", r.mechanical_energy_change, kNotFinite);
    out.set("hydraulic_balance_residual", hydraulic_residual, kNotFinite);
    out.set("mechanical_balance_residual", sum.work - r.stats.lock_loss_J - r.mechanical_energy_change, kNotFinite);
  } else {
    for (const char* n : energy_names) out.set_absent(n, req.not_computed);
  }

  // the design measures belong to the load chart, not to a run
  for (const MeasureInfo& i : measure_table())
    if (i.needs == MeasureNeeds::chart) out.set_absent(i.name, "a design measure of the load chart, not of a run");

  // where the cargo went (states: every sample)
  if (!v.empty()) {
    double max_x = v.front().cargo_x, max_y = v.front().cargo_y;
    for (const Sample& m : v) max_x = std::max(max_x, m.cargo_x), max_y = std::max(max_y, m.cargo_y);
    const Sample& e = v.back();
    out.set("max_outreach", max_x, kNoSamples);
    out.set("final_outreach", e.cargo_x, kNoSamples);
    out.set("max_height", max_y, kNoSamples);
    out.set("final_height", e.cargo_y, kNoSamples);
    out.set("final_alpha", e.alpha, kNoSamples);
    out.set("final_beta", e.beta, kNoSamples);
    out.set("final_u3", e.u3, kNoSamples);
  } else {
    for (const char* n : {"max_outreach", "final_outreach", "max_height", "final_height", "final_alpha",
                          "final_beta", "final_u3"})
      out.set_absent(n, kNoSamples);
  }

  // the paper's window and the start of motion
  const char* window = v.empty() ? kNoSamples : kNoWindow;
  out.set("mean_alpha_dot", window_rate(v, [](const Sample& m) { return m.alpha; }, kPaperWindow), window);
  out.set("mean_beta_dot", window_rate(v, [](const Sample& m) { return m.beta; }, kPaperWindow), window);
  out.set("mean_u3_dot", window_rate(v, [](const Sample& m) { return m.u3; }, kPaperWindow), window);
  double (*const p_of[3])(const Sample&) = {[](const Sample& m) { return m.p[0]; },
                                            [](const Sample& m) { return m.p[1]; },
                                            [](const Sample& m) { return m.p[2]; }};
  for (int i = 0; i < 3; ++i) {
    out.set("mean_p" + I[i], window_mean(v, p_of[i], kPaperWindow), window);
    out.set("start_pressure" + I[i], v.empty() ? kNaN : v.front().p[i], kNoSamples);
  }
  return out;
}

}  // namespace jibsim
