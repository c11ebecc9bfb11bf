// findings.hpp - what a run shows of the model's limits: the conditions it does not
// cover (vacuum, a slack rope, pressures above the relief settings, forces beyond the
// ratings) and whether the run stayed physical.
#pragma once

#include <string>
#include <vector>

#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/scenario.hpp"

namespace jibsim {

class Measures;  // measures.hpp

/// Gauge pressure of absolute vacuum [Pa]: the chamber pressures are gauge, like Pn.
inline constexpr double kVacuumGauge = -kAtmosphericPressure;

/// Relative margin above a relief setting or a rating that a pressure or force may
/// show and still count as within it: the rounding of p = d F / A from a capped force
/// (docs/MODEL.md (23c)) is a few ulps [-].
inline constexpr double kRatingRoundingTolerance = 1e-9;

/// One condition of a run that the model does not cover, or a setting that makes it
/// behave unlike a crane.
struct ModelWarning {
  std::string message;  ///< one sentence
  /// The run left what the model covers: its outputs from then on are not physical
  /// (a slack rope, a chamber below vacuum, a pressure above a relief setting, a force
  /// beyond a cylinder's rating). false: an advisory about the settings.
  bool non_physical = true;
};

/// Every condition of a run the model does not cover, in a fixed order (the chamber
/// checks for each cylinder and, on a slewing crane, the slew drive): a chamber of
/// the compressible model below absolute vacuum (no cavitation is modelled), a relief
/// setting at or below the supply (advisory), a pressure above a relief setting (the
/// compressible model: above the setting plus hydraulics.relief_override, where its
/// relief valve passes more than qmax; the paper's drive: above the setting itself, which
/// only a held rod can reach, (23c)), a force beyond the cylinder's rating (the larger of
/// relief_pressure_a times the cap-side area and relief_pressure_b times the rod side's),
/// a slack rope (the model assumes it taut), and on a vehicle a stability margin below 1
/// (the machine tips; the model holds the vehicle on its supports). The one definition
/// behind model_warnings, run_physics and the outputs.
std::vector<ModelWarning> model_findings(const Scenario& s, const Measures& m);

/// The messages of model_findings, one sentence each; empty when there are none.
std::vector<std::string> model_warnings(const Scenario& s, const Measures& m);

/// Whether a run stayed where the model is physical: `physical` false when any finding
/// of model_findings is non_physical, with those findings' messages as `reasons`.
struct RunPhysics {
  bool physical = true;
  std::vector<std::string> reasons;
};
RunPhysics run_physics(const Scenario& s, const Measures& m);

/// What a physical run stayed within, for people: "no slack rope, no chamber below
/// vacuum, ...", and on a vehicle (`vehicle`) that it stands on its supports.
std::string physical_checks(bool vehicle);

/// The largest |F_i| cylinder i (0, 1, 2) is rated for [N]: the larger of
/// relief_pressure_a A_A and relief_pressure_b A_B, with the areas of the paper's drive
/// (the working areas of the senses that drive along +U and -U) or of the compressible
/// model's chambers.
double rated_force(const Scenario& s, int i);

}  // namespace jibsim
