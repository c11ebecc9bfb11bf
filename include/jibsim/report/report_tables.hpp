// report_tables.hpp - the report's tables of loads and energy: summary.json's
// "loads" and "energy" sections (writers.cpp) as HTML in engineering units.
//
// summary.json holds SI values; the tables show kN, MPa, kJ, and degrees beside
// radians, with the unit in the header. A null (a non-finite value) or a missing
// key is shown as "–"; a summary without the section (an older run) gets a note
// instead of the tables.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jibsim::report {

/// v * scale to `digits` significant digits, "–" when not finite (never "-0").
std::string shown(double v, double scale = 1.0, int digits = 4);
/// An angle [rad] as "rad / deg", each to 4 digits.
std::string rad_deg(double v);

/// A table whose rows start with their name: with an empty `head` a name-value table
/// (class kv), else one with a header row, its last row a total when `total_last`.
/// The cells are HTML already (escape text with html_escape).
std::string html_table(const std::string& id, const std::vector<std::string>& head,
                       const std::vector<std::vector<std::string>>& rows, bool total_last = false);

/// The Loads section's body: cylinder forces and pressures, the joint reactions
/// at O and E, the rope's tension (flagged when it went slack) and the cargo.
std::string loads_tables(const nlohmann::json& summary);

/// The Energy section's body: the account per cylinder with its totals, the
/// share of the hydraulic input dissipated, and both balances as residual / scale.
std::string energy_tables(const nlohmann::json& summary);

}  // namespace jibsim::report
