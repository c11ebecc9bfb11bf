// candidate.cpp - one candidate of the optimiser: the target pose, the
// scenario of a set of timings (each valve opened toward the target and closed on its
// own coordinate), and its evaluation: one simulation and (for a design objective) the
// load chart, their measures, the objective and the constraints (see jibsim/studies/optimize.hpp).
#include "jibsim/studies/optimize.hpp"

#include "jibsim/measures/measures.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "jibsim/studies/charts.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/model/target_move.hpp"

namespace jibsim::optimize {

namespace {

// a drive this close to its target length does not move [m]
constexpr double kStill = 1e-9;

}  // namespace

TargetPose target_pose(const Scenario& base, const Options& o) {
  if (o.has_target) return o.target;
  if (!(o.target_time > 0.0) || !std::isfinite(o.target_time))
    throw InputError("optimize", "target_time", fmt::format("{}", o.target_time), "must be a positive time");
  // the simultaneous opening (every valve opened over 0.1 s at t = 0, no target
  // closes) run to target_time
  const Scenario s = simultaneous_opening(base, 0.1, o.target_time);
  SimulationOptions so;
  so.stop_flag = o.stop_flag;
  so.energy_account = false;  // the objective reads states, pressures and loads only
  const SimulationResult r = simulate(s, so);
  if (!r.status.ok() || r.samples.empty())
    throw InputError("optimize", "target_time", fmt::format("{}", o.target_time),
                     fmt::format("the base scenario's own motion ends early at t = {:.4g} s ({})",
                                 r.status.t, r.status.message));
  const Sample& m = r.samples.back();
  return {m.alpha, m.beta, m.u3};
}

Scenario timed_scenario(const Scenario& base, const TargetPose& target, const Timings& timings,
                        double t_end) {
  std::array<TargetMove, 3> moves;
  for (int i = 0; i < 3; ++i) {
    const ValveTiming& v = timings[i];
    moves[i] = {v.start, v.start > 0.0 ? v.start + v.open_ramp : v.open_ramp, v.level, v.close_ramp, v.close_shift};
  }
  Scenario s = target_move_scenario(base, {target.alpha, target.beta, target.u3}, moves, kStill, t_end);
  if (base.slewing.enabled)
    s.slewing.drive.spool = slew_schedule_from(base.slewing.drive.spool, timings[kSlewValve].start);
  validate(s, "optimize");
  return s;
}

namespace {

// the run of one candidate: its measures and constraints into `e`; false, with the
// reason in e.note, when the run ends early or a valve stays open
bool evaluate_run(const Scenario& scenario, const TargetPose& target, const Options& o, Evaluation& e) {
  SimulationOptions so;
  so.stop_flag = o.stop_flag;
  so.energy_account = false;  // the objective reads states, pressures and loads only
  const SimulationResult r = simulate(scenario, so);
  if (!r.status.ok()) {
    e.note = fmt::format("run ended early at t = {:.4g} s: {}", r.status.t, r.status.message);
    return false;
  }
  // the measures of the run (measures.hpp); the objective reads no loads or energy
  Measures m = measure_run(scenario, r, {.loads = false, .energy = false});
  if (!std::isfinite(m.value("cycle_time"))) {
    e.note = "a valve had not closed by t_end";
    return false;
  }
  // constraints, g <= 0 when met
  const double p_peak = m.value("largest_peak_pressure");
  e.constraints[0] = o.max_pressure > 0.0 ? p_peak / o.max_pressure - 1.0 : -1.0;
  const std::array<double, 3> final_pose{m.value("final_alpha"), m.value("final_beta"), m.value("final_u3")};
  const std::array<double, 3> goal{target.alpha, target.beta, target.u3};
  for (int k = 0; k < 3; ++k)
    e.constraints[k + 1] = std::abs(final_pose[k] - goal[k]) / o.pose_tolerance[k] - 1.0;
  e.measures = std::move(m);
  return true;
}

// the design measures of the scenario's load chart into `e`; false, with the reason in
// e.note, when the start pose lies outside the chart's working range (past the toggle,
// a lever arm lost, a linkage that does not close)
bool take_chart(const Scenario& scenario, const Options& o, Evaluation& e) {
  try {
    const LoadChart chart = load_chart(scenario, o.chart_grid, "optimize");
    e.measures.set("full_outreach_capacity", full_outreach_capacity(chart), "the chart has no pose");
    e.measures.set("working_range_peak_pressure", working_range_peak_pressure(chart, scenario.crane.m4),
                   "the chart has no pose");
    return true;
  } catch (const InputError& err) {
    e.note = std::string("no load chart: ") + err.what();
    return false;
  }
}

}  // namespace

Evaluation evaluate(const Scenario& scenario, const TargetPose& target, const Options& o) {
  Evaluation e;
  if (!needs_run(o)) {
    // a design objective alone: the chart and no run, whose constraints then hold
    for (const MeasureInfo& i : measure_table())
      if (i.needs != MeasureNeeds::chart) e.measures.set_absent(i.name, "not simulated: a design objective alone");
    if (!take_chart(scenario, o, e)) {
      e.failed = true;
      return e;
    }
    e.constraints.fill(-1.0);
  } else if (!evaluate_run(scenario, target, o, e) || (needs_chart(o) && !take_chart(scenario, o, e))) {
    e.failed = true;
    e.constraints.fill(1.0);
    return e;
  }
  e.objective = 0.0;
  for (const Term& t : o.objective.terms) e.objective += t.weight * e.measures.value(t.measure);
  e.feasible = std::isfinite(e.objective);
  for (double g : e.constraints) e.feasible &= g <= kFeasibilityTolerance;
  return e;
}
}  // namespace jibsim::optimize
