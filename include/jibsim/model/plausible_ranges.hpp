// plausible_ranges.hpp - the magnitudes a scenario value may take: one table of
// (key, lower bound, upper bound, unit, reason) for every number of the scenario
// format, used by validate() (scenario.hpp) and written into docs/SCENARIO.md
// ("Plausible ranges").
//
// The bounds are wide enough for any real loader crane and narrow enough that no
// accepted scenario makes a 10 s run take more than about a minute (docs/SCENARIO.md,
// "Plausible ranges", gives the reasons; docs/VERIFICATION.md, "The corners of the
// plausible ranges", the bound on the steps there). Relations between
// keys (output_dt <= t_end, tank_pressure < pn, ...) are checked by validate() itself.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace jibsim {

/// The plausible range of one scenario value, bounds inclusive.
struct PlausibleRange {
  /// The dotted key; "cylinderN." stands for each of cylinder1-3, "[i]" for each element
  /// of a three-number array, "[k].t" for one field of every point of a list.
  std::string_view key;
  double lo;              ///< lower bound [unit]
  double hi;              ///< upper bound [unit]
  std::string_view unit;  ///< SI unit of the bounds, "-" for a ratio
  std::string_view why;   ///< the physical argument for the bounds, one sentence
};

/// Every range, in the order of the scenario format.
std::span<const PlausibleRange> plausible_ranges();

/// The range of a value: `key` as a message names it ("cylinder2.area", "control.kp[1]",
/// "control.target[2]", "cylinder1.spool[3].t"); nullptr for a key without one.
const PlausibleRange* plausible_range(std::string_view key);

/// The unit of a scenario key's values as a column header writes it: its range's unit,
/// "1" for a ratio; `otherwise` for a key without a range.
std::string key_unit(std::string_view key, std::string_view otherwise);

/// Throws InputError(source, key, value, "must be in [lo, hi] UNIT (why)") when `v` is
/// not finite or lies outside the range of `range_key`; `key` and `value` are what the
/// message shows (by default the range's key and `v`).
void check_plausible(const std::string& source, std::string_view range_key, double v,
                     const std::string& key = "", const std::string& value = "");

/// A bound as messages, docs/SCENARIO.md and the scenario template show it: 7 significant
/// digits, powers of ten as 1e5 and 2e-3.
std::string bound_text(double x);

/// The table as Markdown (| key | lower | upper | unit | why |), as docs/SCENARIO.md
/// ("Plausible ranges") holds it.
std::string plausible_ranges_markdown();

}  // namespace jibsim
