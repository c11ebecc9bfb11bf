// check.cpp - the options of an optimisation checked before any run:
// variables given once, budgets and tolerances in range, a design objective with
// something to vary that changes it, and a
// pressure limit above what holding the cargo at rest needs (see jibsim/studies/optimize.hpp).
#include "jibsim/studies/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "jibsim/model/target_move.hpp"
#include "jibsim/util/error.hpp"

namespace jibsim::optimize {

namespace {

// the static working-chamber pressures at a pose, every valve closed [Pa]
std::array<double, 3> static_pressures(const Scenario& s, double alpha, double beta, double u3) {
  const std::array<double, 3> f = holding_forces(s, alpha, beta, u3);
  std::array<double, 3> p{};
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    p[i] = sign_of(c.direction) * f[i] / c.area;
  }
  return p;
}

}  // namespace

void check(const Scenario& base, const Options& o) {
  if (o.variables.empty())
    throw InputError("optimize", "vary", "",
                     "no decision variables; give at least one, as cylinderN.PARAM=LO:HI "
                     "(or vary = [...] in the [optimize] table of a problem file)");
  for (std::size_t a = 0; a < o.variables.size(); ++a)
    for (std::size_t b = a + 1; b < o.variables.size(); ++b)
      if (o.variables[a].name() == o.variables[b].name())
        throw InputError("optimize", "vary", o.variables[b].spec, o.variables[b].name() + " is given twice");
  // the slew: a movement with an end on the slewing crane, nothing on the planar one
  check_slew_movement(base, "optimize");
  for (const Variable& v : o.variables)
    if (v.timing() && v.cylinder == kSlewValve && !base.slewing.enabled)
      throw InputError("optimize", "vary", v.spec, "the scenario has no [slewing] table: there is no slew to start");
  for (const Term& t : o.objective.terms)
    if (!measure_applies(measure_table()[t.measure], base))
      throw InputError("optimize", "objective", o.objective.text,
                       measure_table()[t.measure].load_sensing
                           ? fmt::format("{} is a measure of the load-sensing supply, and the scenario's "
                                         "hydraulics.supply is not \"load_sensing\"",
                                         t.name)
                           : fmt::format("{} is a measure of the slewing crane, and the scenario has no [slewing] table",
                                         t.name));
  // the given target pose: three finite numbers, before any run is built from them
  if (o.has_target && !(std::isfinite(o.target.alpha) && std::isfinite(o.target.beta) && std::isfinite(o.target.u3)))
    throw InputError("optimize", "target", fmt::format("{}:{}:{}", o.target.alpha, o.target.beta, o.target.u3),
                     "expected three finite numbers ALPHA:BETA:U3 [rad, rad, m]");
  // the candidates' valves move by the optimiser's schedules: a control law would replace them
  if (base.control.enabled() && needs_run(o))
    throw InputError("optimize", "control.law", to_string(base.control.law),
                     "the scenario's control law drives the valves, while the optimiser moves them by valve "
                     "schedules of its own; optimize a scenario without one (control.law = \"none\")");
  // a design measure changes with the crane only, and the chart reads no valve
  if (needs_chart(o)) {
    const auto design = std::find_if(o.variables.begin(), o.variables.end(), [](const Variable& v) { return !v.timing(); });
    if (design == o.variables.end())
      throw InputError("optimize", "objective", o.objective.text,
                       "a design measure of the load chart does not change with the valve timings; vary a number of "
                       "[crane], [linkage] or [cylinderN] too, e.g. linkage.OB=0.4:0.6");
    if (!needs_run(o))
      for (const Variable& v : o.variables)
        if (v.timing())
          throw InputError("optimize", "vary", v.spec,
                           fmt::format("{} does not change the load chart, and the objective {} reads nothing else",
                                       v.name(), o.objective.text));
    check_chart_grid(o.chart_grid, "optimize", "chart_grid");
  }
  // the runs open the valves on timings: a [control] law would drive them instead
  if (needs_run(o) && base.control.enabled())
    throw InputError("optimize", "control.law", to_string(base.control.law),
                     "the optimiser chooses the valve timings of an open-loop move, and this scenario's "
                     "[control] law drives the valves instead; set control.law = \"none\"");
  if (o.has_target && !(std::isfinite(o.target.alpha) && std::isfinite(o.target.beta) && std::isfinite(o.target.u3)))
    throw InputError("optimize", "target", fmt::format("({}, {}, {})", o.target.alpha, o.target.beta, o.target.u3),
                     "the target pose must be finite numbers (alpha, beta [rad], u3 [m])");
  if (o.starts < 1) throw InputError("optimize", "starts", fmt::format("{}", o.starts), "must be at least 1");
  if (o.max_evals < o.starts)
    throw InputError("optimize", "max_evals", fmt::format("{}", o.max_evals),
                     fmt::format("must allow at least one evaluation per start ({} starts)", o.starts));
  if (o.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    throw InputError("optimize", "seed", fmt::format("{}", o.seed), "must be below 2^63 (a TOML integer)");
  if (!(o.max_time >= 0.0) || !std::isfinite(o.max_time))
    throw InputError("optimize", "max_time", fmt::format("{}", o.max_time), "must be a time >= 0 (0: none)");
  if (!(o.max_pressure >= 0.0) || !std::isfinite(o.max_pressure))
    throw InputError("optimize", "max_pressure", fmt::format("{}", o.max_pressure),
                     "must be a pressure > 0 in Pa (0: none)");
  for (int k = 0; k < 3; ++k)
    if (!(o.pose_tolerance[k] > 0.0) || !std::isfinite(o.pose_tolerance[k]))
      throw InputError("optimize", "pose_tolerance", fmt::format("{}", o.pose_tolerance[k]),
                       "must be positive");
  if (!(o.xtol >= 0.0) || !std::isfinite(o.xtol))
    throw InputError("optimize", "xtol", fmt::format("{}", o.xtol), "must be a relative step >= 0");
  if (!(o.settle > 0.0) || !std::isfinite(o.settle))
    throw InputError("optimize", "settle", fmt::format("{}", o.settle), "must be a positive time");
  if (!(o.t_end >= 0.0) || !std::isfinite(o.t_end))
    throw InputError("optimize", "t_end", fmt::format("{}", o.t_end), "must be a time > 0 (0: automatic)");

  // a pressure limit below what the crane needs to hold its cargo at rest can never be met
  if (o.max_pressure > 0.0) {
    const TargetPose t = target_pose(base, o);
    const InitialState& x = base.initial;
    const std::array<std::array<double, 3>, 2> poses{
        static_pressures(base, x.alpha, x.beta, x.u3), static_pressures(base, t.alpha, t.beta, t.u3)};
    for (int w = 0; w < 2; ++w)
      for (int i = 0; i < 3; ++i)
        if (poses[w][i] >= o.max_pressure)
          throw InputError("optimize", "max_pressure", fmt::format("{}", o.max_pressure),
                           fmt::format("infeasible: cylinder {} needs {:.4g} MPa just to hold the cargo at "
                                       "rest at the {} pose, above the limit of {:.4g} MPa",
                                       i + 1, 1e-6 * poses[w][i], w == 0 ? "start" : "target",
                                       1e-6 * o.max_pressure));
  }
}
}  // namespace jibsim::optimize
