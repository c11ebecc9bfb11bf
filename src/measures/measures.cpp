// measures.cpp - the measures of a run, one function each, and the table that
// names them (docs/MEASURES.md). The valve-instant rule is stated in measures.hpp.
#include "jibsim/measures/measures.hpp"
#include "measures/accumulator.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <unordered_map>

#include "ode/evaluate.hpp"
#include "jibsim/model/control_settings.hpp"
#include "jibsim/model/loads.hpp"
#include "measures/trackers.hpp"

namespace jibsim {

using namespace measure_parts;

namespace {


// the outputs of the measures: every one is in summary.json and in a sweep's rows;
// the study leaves out the times of the chamber extremes and the stored energies;
// the optimiser's terms are below
constexpr unsigned kAll = kInSummary | kInSweep | kInStudy;
constexpr unsigned kNotInStudy = kInSummary | kInSweep;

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
      {"tip_error_rms", "m", "root mean square of that distance over the run", kAll,
       N::states},
      {"settling_time", "s",
       "under control, the first instant from which the tip (tip law, not before the path's last time) or "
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
  per_cylinder("t_first_relief", "s", "first instant with a relief valve open", kNotInStudy, N::states);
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
      {"t_rope_slack", "s", "first instant with a negative rope tension (the model assumes a taut rope)", kAll,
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
  per_cylinder("start_pressure", "Pa", "p_i at t = 0 (the jump to Pn of (23))", kNotInStudy,
               N::states);

  // the slewing crane's (docs/MODEL.md Part III): only its runs have them
  const std::size_t first_slewing = t.size();
  t.insert(t.end(), {
      {"largest_rope_angle", "rad", "largest rope angle from the vertical, acos(cos nu cos psi), over the run", kAll,
       N::states},
      {"t_largest_rope_angle", "s", "time of largest_rope_angle", kNotInStudy, N::states},
      {"largest_lateral_sway", "rad", "largest |psi|, the cargo's swing out of the boom plane, over the run",
       kNotInStudy, N::states},
      {"residual_rope_angle_peak", "rad", "largest rope angle at or after cycle_time (the swing in and out of the plane)",
       kAll, N::states},
      {"peak_slewing_torque", "N m", "largest |torque_slew|, the slew drive's (or holding) torque", kAll,
       N::states},
      {"t_peak_slewing_torque", "s", "time of peak_slewing_torque", kNotInStudy, N::states},
      {"peak_tilting_moment", "N m", "largest |bearing_tilting_moment|, the slewing bearing's moment in the boom plane",
       kAll, N::loads},
      {"t_peak_tilting_moment", "s", "time of peak_tilting_moment", kNotInStudy, N::loads},
      {"max_pA_slew", "Pa", "largest gauge pressure of the slew drive's chamber A (turns phi positive), the "
       "compressible model's", kNotInStudy, N::states},
      {"t_max_pA_slew", "s", "time of max_pA_slew", kNotInStudy, N::states},
      {"max_pB_slew", "Pa", "largest gauge pressure of the slew drive's chamber B, the compressible model's", kNotInStudy,
       N::states},
      {"t_max_pB_slew", "s", "time of max_pB_slew", kNotInStudy, N::states},
      {"min_pA_slew", "Pa", "least gauge pressure of the slew drive's chamber A, the compressible model's", kNotInStudy,
       N::states},
      {"t_min_pA_slew", "s", "time of min_pA_slew", kNotInStudy, N::states},
      {"min_pB_slew", "Pa", "least gauge pressure of the slew drive's chamber B, the compressible model's", kNotInStudy,
       N::states},
      {"t_min_pB_slew", "s", "time of min_pB_slew", kNotInStudy, N::states},
  });
  for (std::size_t k = first_slewing; k < t.size(); ++k) t[k].slewing = true;

  // the load-sensing supply's (docs/MODEL.md Part V): only its runs have them
  const std::size_t first_load_sensing = t.size();
  t.insert(t.end(), {
      {"largest_pump_pressure", "Pa", "largest p_P, the pump line's pressure", kAll, N::states},
      {"t_largest_pump_pressure", "s", "time of largest_pump_pressure", kNotInStudy, N::states},
      {"pump_saturated_time", "s",
       "time with the pump at its flow limit, Q_P >= (1 - w/2) Q_max (w = kPumpClampWidth: past the straight part "
       "of its controller)",
       kAll, N::states},
      {"pump_energy", "J", "energy the pump delivers, the integral of p_P Q_P", kAll, N::energy},
      {"hydraulic_efficiency", "1", "cylinder_work / pump_energy: the share of the pump's energy the cylinders deliver "
       "to the crane", kAll, N::energy},
  });
  for (std::size_t k = first_load_sensing; k < t.size(); ++k) t[k].load_sensing = true;
  // the vehicle's (docs/MODEL.md Part IV): only a run of a scenario with a [vehicle] table
  const std::size_t first_vehicle = t.size();
  t.insert(t.end(), {
      {"smallest_stability_margin", "1",
       "least stability_margin, the ratio of stabilising to overturning moment of (T10), over the run (< 1: the "
       "machine tips)",
       kNotInStudy, N::loads},
      {"t_smallest_stability_margin", "s", "time of smallest_stability_margin", kNotInStudy, N::loads},
      {"smallest_stability_margin_edge", "1",
       "stability_edge at that time: edge k runs from support k to support k + 1", kNotInStudy, N::loads},
      {"first_lift_off", "s", "first instant a support's reaction falls to zero (the support lifts off)",
       kNotInStudy, N::loads},
      {"first_lift_off_support", "1", "the support (counted from 0) that lifts off at first_lift_off", kNotInStudy,
       N::loads},
      {"largest_support_reaction", "N", "largest support_reaction_k over the supports and the run", kNotInStudy,
       N::loads},
      {"t_largest_support_reaction", "s", "time of largest_support_reaction", kNotInStudy, N::loads},
      {"largest_support_reaction_support", "1", "the support (counted from 0) of largest_support_reaction",
       kNotInStudy, N::loads},
  });
  for (std::size_t k = first_vehicle; k < t.size(); ++k) t[k].slewing = t[k].vehicle = true;

  // the design measures of the load chart (docs/STUDIES.md §4.4), the optimiser's only
  t.insert(t.end(), {
      {"full_outreach_capacity", "kg",
       "load chart's rated capacity at its largest outreach: the largest capacity of the grid poses that reach "
       "farthest (docs/STUDIES.md §4.4; the chart, not a run)",
       kInOptimize, N::chart},
      {"working_range_peak_pressure", "Pa",
       "largest holding |p_i| over the load chart's grid poses and the cylinders with the scenario's cargo mass m4 "
       "(docs/STUDIES.md §4.3; the chart, not a run)",
       kInOptimize, N::chart},
  });

  // the optimiser's objective terms and comparison rows
  for (MeasureInfo& i : t)
    for (const char* n : {"residual_sway_amplitude", "residual_sway_peak", "largest_sway", "cycle_time",
                          "largest_peak_pressure", "peak_pressure1", "peak_pressure2", "peak_pressure3",
                          "largest_dynamic_coefficient", "dynamic_coefficient1", "dynamic_coefficient2",
                          "dynamic_coefficient3", "final_alpha", "final_beta", "final_u3", "tip_error_max",
                          "tip_error_rms", "settling_time", "largest_rope_angle", "largest_lateral_sway",
                          "residual_rope_angle_peak", "peak_slewing_torque", "largest_pump_pressure",
                          "pump_saturated_time"})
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
// single measures: the trackers of trackers.hpp fed the samples as points

double valve_opening(const Sample& m, int i) { return i == kSlewValve ? m.opening_slew : m.opening[i]; }

bool all_valves_closed(const Sample& m) {
  for (int i = 0; i < kValves; ++i) {
    const double o = valve_opening(m, i);
    if (!std::isnan(o) && o != 0.0) return false;
  }
  return true;
}

bool at_valve_instant(const Sample& m) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(m.opening[i]) < kInstantOpening && m.flow[i] > 0.0) return true;
  // the slew valve's (NaN in the planar model: never)
  return std::abs(m.opening_slew) < kInstantOpening && m.flow_slew > 0.0;
}

namespace {

Peak over(const std::vector<Sample>& v, measure_parts::Channel c) {
  for (const Sample& m : v) c.offer(m);
  return c.best;
}

}  // namespace

Peak largest_sway(const std::vector<Sample>& v) {
  // the sway is a state: every sample counts
  return over(v, {nu_of, 0, ExtremeKind::abs_max, false});
}

double valve_close_time(const std::vector<Sample>& v, int i, double if_never) {
  ValveClose c;
  c.i = i;
  for (const Sample& m : v) c.offer(m);
  return c.close_time(if_never);
}

double cycle_time(const std::vector<Sample>& v) {
  if (v.empty()) return kNaN;
  double t = 0.0;
  for (int i = 0; i < kValves; ++i) t = std::max(t, valve_close_time(v, i, 0.0));  // NaN stays NaN
  for (int i = 0; i < kValves; ++i)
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
  measure_parts::Channel c{nu_of, 0, ExtremeKind::abs_max, false};
  for (const Sample& m : v)
    if (m.t >= t_closed) c.offer(m);
  return c.best.value;
}

double tip_error(const Sample& m) { return std::hypot(m.tip_x - m.tip_x_command, m.tip_y - m.tip_y_command); }

Peak tip_error_max(const ControlSettings& k, const std::vector<Sample>& v) {
  if (k.law != ControlLaw::tip) return {};
  return over(v, {tip_error_of, 0, ExtremeKind::max, false});
}

double tip_error_rms(const ControlSettings& k, const std::vector<Sample>& v) {
  if (k.law != ControlLaw::tip || v.size() < 2 || !(v.back().t > v.front().t)) return kNaN;
  Scenario s;
  s.control = k;
  MeasureAccumulator a(s);
  for (const Sample& m : v) a.add_point(m);
  return a.finish({}, {.loads = false, .energy = false}).value("tip_error_rms");
}

double settling_time(const ControlSettings& k, const std::vector<Sample>& v) {
  if (!k.enabled() || v.empty() || (k.law == ControlLaw::tip && k.path.empty())) return kNaN;
  Scenario s;
  s.control = k;
  MeasureAccumulator a(s);
  for (const Sample& m : v) a.add_point(m);
  return a.finish({}, {.loads = false, .energy = false}).value("settling_time");
}

double controlled_motion_end(const ControlSettings& k, const std::vector<Sample>& v) {
  if (k.law == ControlLaw::tip)
    return !k.path.empty() && !v.empty() && v.back().t >= k.path.back().t ? k.path.back().t : kNaN;
  return settling_time(k, v);
}

Peak peak_abs(const std::vector<Sample>& v, double (*get)(const Sample&, int), int i) {
  return over(v, {get, i, ExtremeKind::abs_max, true});
}
Peak max_of(const std::vector<Sample>& v, double (*get)(const Sample&, int), int i) {
  return over(v, {get, i, ExtremeKind::max, true});
}
Peak min_of(const std::vector<Sample>& v, double (*get)(const Sample&, int), int i) {
  return over(v, {get, i, ExtremeKind::min, true});
}

Peak peak_pressure(const std::vector<Sample>& v, int i) { return peak_abs(v, pressure_of, i); }
Peak peak_force(const std::vector<Sample>& v, int i) { return peak_abs(v, force_of, i); }
Peak peak_reaction_O(const std::vector<Sample>& v) { return max_of(v, reaction_O_of, 0); }
Peak peak_reaction_E(const std::vector<Sample>& v) { return max_of(v, reaction_E_of, 0); }

double rope_slack_time(const std::vector<Sample>& v) {
  First f;
  for (const Sample& m : v) f.offer(m.t, slack_at(m));
  return f.t;
}

double first_relief_time(const std::vector<Sample>& v, int i) {
  First f;
  for (const Sample& m : v) f.offer(m.t, relief_at(m, i));
  return f.t;
}

std::array<double, 3> holding_forces(const Scenario& s, double alpha, double beta, double u3) {
  // statics: every valve closed, no motion, the cargo hanging straight down; the
  // slewing crane's state (phi, psi and their rates 0, the slew locked) has the same
  // statics in the boom plane
  double y[kSlewingStateSize] = {};
  y[0] = alpha, y[1] = beta, y[2] = u3;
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
  Window c;
  c.get = get, c.w = w;
  for (const Sample& m : samples) c.offer(m);
  return c.mean();
}

double window_rate(const std::vector<Sample>& samples, double (*position)(const Sample&), TimeWindow w) {
  Window c;
  c.get = position, c.w = w;
  for (const Sample& m : samples) c.offer(m);
  return c.rate();
}

// ---------------------------------------------------------------------------------------
// the set of one run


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


}  // namespace jibsim
