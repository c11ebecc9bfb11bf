// metrics.cpp - the trajectory columns, their extremes, the paper's table on the
// measures and the model's warnings.
#include "jibsim/measures/metrics.hpp"

#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include <fmt/format.h>


namespace jibsim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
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
      {"f1", "N", [](const Sample& s) { return s.f[0]; }, true},
      {"f2", "N", [](const Sample& s) { return s.f[1]; }, true},
      {"f3", "N", [](const Sample& s) { return s.f[2]; }, true},
      {"p1", "Pa", [](const Sample& s) { return s.p[0]; }, true},
      {"p2", "Pa", [](const Sample& s) { return s.p[1]; }, true},
      {"p3", "Pa", [](const Sample& s) { return s.p[2]; }, true},
      {"cargo_x", "m", [](const Sample& s) { return s.cargo_x; }},
      {"cargo_y", "m", [](const Sample& s) { return s.cargo_y; }},
      {"alpha_ddot", "rad/s^2", [](const Sample& s) { return s.alpha_ddot; }, true},
      {"beta_ddot", "rad/s^2", [](const Sample& s) { return s.beta_ddot; }, true},
      {"u3_ddot", "m/s^2", [](const Sample& s) { return s.u3_ddot; }, true},
      {"nu_ddot", "rad/s^2", [](const Sample& s) { return s.nu_ddot; }, true},
      {"opening1", "1", [](const Sample& s) { return s.opening[0]; }},
      {"opening2", "1", [](const Sample& s) { return s.opening[1]; }},
      {"opening3", "1", [](const Sample& s) { return s.opening[2]; }},
      {"flow1", "m^3/s", [](const Sample& s) { return s.flow[0]; }},
      {"flow2", "m^3/s", [](const Sample& s) { return s.flow[1]; }},
      {"flow3", "m^3/s", [](const Sample& s) { return s.flow[2]; }},
      {"tip_x", "m", [](const Sample& s) { return s.tip_x; }},
      {"tip_y", "m", [](const Sample& s) { return s.tip_y; }},
      // control.law = tip (docs/CONTROL.md), else empty
      {"tip_x_command", "m", [](const Sample& s) { return s.tip_x_command; }, false, true},
      {"tip_y_command", "m", [](const Sample& s) { return s.tip_y_command; }, false, true},
      {"tip_error", "m", [](const Sample& s) { return tip_error(s); }, false, true},
      {"reaction_O_x", "N", [](const Sample& s) { return s.reaction_O_x; }, true},
      {"reaction_O_y", "N", [](const Sample& s) { return s.reaction_O_y; }, true},
      {"reaction_E_x", "N", [](const Sample& s) { return s.reaction_E_x; }, true},
      {"reaction_E_y", "N", [](const Sample& s) { return s.reaction_E_y; }, true},
      {"rope_tension", "N", [](const Sample& s) { return s.rope_tension; }, true},
      {"energy", "J", [](const Sample& s) { return s.energy; }},
      {"work", "J", [](const Sample& s) { return s.work; }},
      // chambers (docs/MODEL.md §18); for the paper's model its equivalents, never NaN
      {"pA1", "Pa", [](const Sample& s) { return s.pa[0]; }, true},
      {"pB1", "Pa", [](const Sample& s) { return s.pb[0]; }, true},
      {"pA2", "Pa", [](const Sample& s) { return s.pa[1]; }, true},
      {"pB2", "Pa", [](const Sample& s) { return s.pb[1]; }, true},
      {"pA3", "Pa", [](const Sample& s) { return s.pa[2]; }, true},
      {"pB3", "Pa", [](const Sample& s) { return s.pb[2]; }, true},
      {"QA1", "m^3/s", [](const Sample& s) { return s.qa[0]; }, true},
      {"QB1", "m^3/s", [](const Sample& s) { return s.qb[0]; }, true},
      {"QA2", "m^3/s", [](const Sample& s) { return s.qa[1]; }, true},
      {"QB2", "m^3/s", [](const Sample& s) { return s.qb[1]; }, true},
      {"QA3", "m^3/s", [](const Sample& s) { return s.qa[2]; }, true},
      {"QB3", "m^3/s", [](const Sample& s) { return s.qb[2]; }, true},
      {"relief1", "m^3/s", [](const Sample& s) { return s.q_relief[0]; }, true},
      {"relief2", "m^3/s", [](const Sample& s) { return s.q_relief[1]; }, true},
      {"relief3", "m^3/s", [](const Sample& s) { return s.q_relief[2]; }, true},
      // energy since t = 0 over all cylinders (docs/MODEL.md §19)
      {"energy_supplied", "J", [](const Sample& s) { return s.energy_supplied; }},
      {"energy_dissipated", "J", [](const Sample& s) { return s.energy_dissipated; }},
  };
  return cols;
}

std::vector<Extremum> column_extremes(const std::vector<Sample>& samples) {
  const std::vector<Column>& cols = trajectory_columns();
  std::vector<Extremum> out(cols.size(), Extremum{kNaN, kNaN, kNaN, kNaN});
  // one pass over the samples, every column of each: whether a sample lies at a valve
  // instant is asked once per sample, not once per column
  for (const Sample& s : samples) {
    const bool instant = at_valve_instant(s);
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c].jumps && instant) continue;
      const double v = cols[c].get(s);
      Extremum& e = out[c];
      if (std::isnan(e.min) || v < e.min) e.min = v, e.t_min = s.t;
      if (std::isnan(e.max) || v > e.max) e.max = v, e.t_max = s.t;
    }
  }
  return out;
}

double rated_force(const Scenario& s, int i) {
  const Cylinder& c = s.crane.cylinders[i];
  double push = 0.0, pull = 0.0;
  if (s.crane.hydraulics.compressible()) {
    // (the areas do not depend on the start length)
    const ChamberGeometry g = chamber_geometry(c, 1.0);
    push = c.relief_pressure_a * g.area_a;
    pull = c.relief_pressure_b * g.area_b;
  } else {
    for (const int sense : {1, -1}) {
      const double f = paper_relief(c, sense).drive * c.working_area(sense);
      (c.drive_sign(sense) > 0.0 ? push : pull) = f;
    }
  }
  return std::max(push, pull);
}

std::vector<ModelWarning> model_findings(const Scenario& s, const Measures& m) {
  std::vector<ModelWarning> out;
  const bool compressible = s.crane.hydraulics.compressible();

  // the compressible model lets a chamber fall below tank pressure, and nothing stops
  // it at vacuum: past that the oil would cavitate, which the model does not have
  if (compressible)
    for (int i = 0; i < 3; ++i)
      for (const char side : {'A', 'B'}) {
        const std::string n = fmt::format("min_p{}{}", side, i + 1);
        const double p = m.value(n), t = m.value("t_" + n);
        if (p < kVacuumGauge)
          out.push_back({fmt::format(
              "chamber {} of cylinder {} falls to {:.3g} bar gauge at t = {:.4g} s, below absolute vacuum "
              "({:.4g} bar): the model has no cavitation, so the pressures from there on are not physical",
              side, i + 1, p * 1e-5, t, kVacuumGauge * 1e-5)});
      }
  // a relief valve set at or below the supply opens whenever its valve drives the
  // chamber: the drive is capped below pn
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    for (const auto& [side, setting] : {std::pair{'a', c.relief_pressure_a}, std::pair{'b', c.relief_pressure_b}})
      if (setting <= s.crane.hydraulics.pn)
        out.push_back({fmt::format(
            "cylinder{}.relief_pressure_{} = {:.4g} MPa is at or below the supply hydraulics.pn = {:.4g} MPa: "
            "that relief valve opens whenever the valve drives its chamber (left out, a relief setting is "
            "{} pn)",
            i + 1, side, setting * 1e-6, s.crane.hydraulics.pn * 1e-6, kReliefFactor), false});
  }
  // a pressure above the relief setting: the relief valve would open (the paper's drive
  // is capped at the setting while its valve is open, so only a held rod gets there;
  // the compressible model's relief rises by relief_override to pass qmax)
  // (in the paper's drive a negative working pressure, its pA or pB, is the braking
  // pressure of the other chamber, which that chamber's relief caps)
  const double override_ = compressible ? s.crane.hydraulics.relief_override : 0.0;
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    struct Check {
      char side;        // the chamber whose relief it is
      const char* max;  // the measure
      double sign;      // +1: its largest value, -1: the least, as a braking pressure
    };
    std::vector<Check> checks{{'A', "max_pA", 1.0}, {'B', "max_pB", 1.0}};
    if (!compressible) checks.insert(checks.end(), {{'B', "min_pA", -1.0}, {'A', "min_pB", -1.0}});
    for (const Check& k : checks) {
      const double setting = k.side == 'A' ? c.relief_pressure_a : c.relief_pressure_b;
      const char side = k.side;
      const std::string n = fmt::format("{}{}", k.max, i + 1);
      const double p = k.sign * m.value(n), t = m.value("t_" + n);
      const double limit = (setting + override_) * (1.0 + kRatingRoundingTolerance);
      if (p > limit)
        out.push_back({fmt::format(
            "chamber {} of cylinder {} reaches {:.4g} MPa at t = {:.4g} s, above its relief setting "
            "cylinder{}.relief_pressure_{} = {:.4g} MPa{}: a relief valve would open there, so the pressures and "
            "the motion from there on are not physical",
            side, i + 1, p * 1e-6, t, i + 1, side == 'A' ? 'a' : 'b', setting * 1e-6,
            compressible ? fmt::format(" plus hydraulics.relief_override = {:.4g} MPa", override_ * 1e-6) : "")});
    }
  }
  // a force beyond what the cylinder is rated for at its relief settings
  for (int i = 0; i < 3; ++i) {
    const std::string n = fmt::format("peak_force{}", i + 1);
    const double f = m.value(n), t = m.value("t_" + n), rating = rated_force(s, i);
    if (f > rating * (1.0 + kRatingRoundingTolerance))
      out.push_back({fmt::format(
          "cylinder {} pushes or pulls with {:.4g} kN at t = {:.4g} s, beyond its rating of {:.4g} kN (its relief "
          "settings times its chamber areas): no cylinder of these settings carries that, so the loads from there "
          "on are not physical",
          i + 1, f * 1e-3, t, rating * 1e-3)});
  }
  const double t_slack = m.value("t_rope_slack");
  if (!std::isnan(t_slack))
    out.push_back({fmt::format(
        "the rope goes slack (tension < 0) at t = {:.4g} s: the model assumes a taut rope, so the cargo's "
        "motion from there on is not physical",
        t_slack)});
  return out;
}

std::vector<std::string> model_warnings(const Scenario& s, const Measures& m) {
  std::vector<std::string> out;
  for (ModelWarning& w : model_findings(s, m)) out.push_back(std::move(w.message));
  return out;
}

RunPhysics run_physics(const Scenario& s, const Measures& m) {
  RunPhysics r;
  for (ModelWarning& w : model_findings(s, m))
    if (w.non_physical) {
      r.physical = false;
      r.reasons.push_back(std::move(w.message));
    }
  return r;
}

std::vector<PaperRow> paper_table(const Measures& m) {
  // the reported values are read off the paper's figures (docs/MODEL.md §11)
  std::vector<PaperRow> rows;
  auto row = [&](const char* quantity, const char* measure, double reported, const char* at, const char* role) {
    const MeasureInfo& info = measure_table()[measure_index(measure)];
    rows.push_back({quantity, measure, info.unit, reported, m.value(measure), at ? m.value(at) : kNaN, role});
  };
  row("telescope rod speed u3_dot (mean over window)", "mean_u3_dot", 0.058, nullptr, "calibrated");
  row("first section angular speed alpha_dot (mean over window)", "mean_alpha_dot", 0.077, nullptr, "calibrated");
  row("second section angular speed beta_dot (mean over window)", "mean_beta_dot", 0.2, nullptr, "calibrated");
  // start pressures: the first sample, taken once the valves have begun to open
  row("pressure at the start of motion p1", "start_pressure1", 2e7, nullptr, "predicted");
  row("pressure at the start of motion p2", "start_pressure2", 2e7, nullptr, "predicted");
  row("pressure at the start of motion p3", "start_pressure3", 2e7, nullptr, "predicted");
  for (PaperRow& r : std::span(rows).last(3)) r.at_time = std::isnan(r.computed) ? kNaN : 0.0;
  row("steady pressure p1 (mean over window)", "mean_p1", 5e6, nullptr, "predicted");
  row("steady pressure p2 (mean over window)", "mean_p2", 5e6, nullptr, "predicted");
  row("largest cargo deviation |nu|", "largest_sway", 0.34, "t_largest_sway", "predicted");
  return rows;
}

}  // namespace jibsim
