// findings.cpp - the model's findings on a run and its physical status.
#include "jibsim/measures/findings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include <fmt/format.h>

#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"

namespace jibsim {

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

namespace {

// a drive with two chambers and their reliefs: each cylinder and a slewing crane's slew
// drive; how the findings name it, the suffix of its chamber measures (max_pA1,
// min_pB_slew) and the table of its keys
struct ChamberDrive {
  std::string name;    // "cylinder 1", "the slew drive"
  std::string suffix;  // "1", "_slew"
  std::string table;   // "cylinder1", "slewing"
  const Cylinder* drive;
};
std::vector<ChamberDrive> chamber_drives(const Scenario& s) {
  std::vector<ChamberDrive> out;
  for (int i = 0; i < 3; ++i)
    out.push_back({fmt::format("cylinder {}", i + 1), std::to_string(i + 1), fmt::format("cylinder{}", i + 1),
                   &s.crane.cylinders[i]});
  if (s.slewing.enabled) out.push_back({"the slew drive", "_slew", "slewing", &s.slewing.drive});
  return out;
}

}  // namespace

std::vector<ModelWarning> model_findings(const Scenario& s, const Measures& m) {
  std::vector<ModelWarning> out;
  const bool compressible = s.crane.hydraulics.compressible();
  const std::vector<ChamberDrive> drives = chamber_drives(s);

  // the compressible model lets a chamber fall below tank pressure, and nothing stops
  // it at vacuum: past that the oil would cavitate, which the model does not have
  if (compressible)
    for (const ChamberDrive& d : drives)
      for (const char side : {'A', 'B'}) {
        const std::string n = fmt::format("min_p{}{}", side, d.suffix);
        const double p = m.value(n), t = m.value("t_" + n);
        if (p < kVacuumGauge)
          out.push_back({fmt::format(
              "chamber {} of {} falls to {:.3g} bar gauge at t = {:.4g} s, below absolute vacuum "
              "({:.4g} bar): the model has no cavitation, so the pressures from there on are not physical",
              side, d.name, p * 1e-5, t, kVacuumGauge * 1e-5)});
      }
  // a relief valve set at or below the supply opens whenever its valve drives the
  // chamber: the drive is capped below pn
  for (const ChamberDrive& d : drives) {
    const Cylinder& c = *d.drive;
    for (const auto& [side, setting] : {std::pair{'a', c.relief_pressure_a}, std::pair{'b', c.relief_pressure_b}})
      if (setting <= s.crane.hydraulics.pn)
        out.push_back({fmt::format(
            "{}.relief_pressure_{} = {:.4g} MPa is at or below the supply hydraulics.pn = {:.4g} MPa: "
            "that relief valve opens whenever the valve drives its chamber (left out, a relief setting is "
            "{} pn)",
            d.table, side, setting * 1e-6, s.crane.hydraulics.pn * 1e-6, kReliefFactor), false});
  }
  // a pressure above the relief setting: the relief valve would open (the paper's drive
  // is capped at the setting while its valve is open, so only a held rod gets there;
  // the compressible model's relief rises by relief_override to pass qmax)
  // (in the paper's drive a negative working pressure, its pA or pB, is the braking
  // pressure of the other chamber, which that chamber's relief caps)
  const double override_ = compressible ? s.crane.hydraulics.relief_override : 0.0;
  for (const ChamberDrive& d : drives) {
    const Cylinder& c = *d.drive;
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
      const std::string n = k.max + d.suffix;
      const double p = k.sign * m.value(n), t = m.value("t_" + n);
      const double limit = (setting + override_) * (1.0 + kRatingRoundingTolerance);
      if (p > limit)
        out.push_back({fmt::format(
            "chamber {} of {} reaches {:.4g} MPa at t = {:.4g} s, above its relief setting "
            "{}.relief_pressure_{} = {:.4g} MPa{}: a relief valve would open there, so the pressures and "
            "the motion from there on are not physical",
            side, d.name, p * 1e-6, t, d.table, side == 'A' ? 'a' : 'b', setting * 1e-6,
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
  // the machine tips: the resultant of its loads leaves the support polygon (T10)
  if (s.vehicle.enabled) {
    const double margin = m.value("smallest_stability_margin");
    if (margin < 1.0) {
      const int n = static_cast<int>(s.vehicle.supports.size());
      const int k = static_cast<int>(m.value("smallest_stability_margin_edge"));
      out.push_back({fmt::format(
          "the machine tips: its stability margin falls to {:.4g} at t = {:.4g} s about edge {} (support {} to "
          "support {}), below 1: the model holds the vehicle on its supports, so the motion from there on is not "
          "physical",
          margin, m.value("t_smallest_stability_margin"), k, k, (k + 1) % std::max(n, 1))});
    }
  }
  return out;
}

std::vector<std::string> model_warnings(const Scenario& s, const Measures& m) {
  std::vector<std::string> out;
  for (ModelWarning& w : model_findings(s, m)) out.push_back(std::move(w.message));
  return out;
}

std::string physical_checks(bool vehicle) {
  std::string s = "no slack rope, no chamber below vacuum, pressures within the relief settings, forces within the "
                  "ratings";
  if (vehicle) s += ", the vehicle on its supports (stability margin at least 1)";
  return s;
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

}  // namespace jibsim
