// report_tables.hpp - the report's tables of loads and energy: summary.json's
// "loads" and "energy" sections (writers.cpp) as HTML in engineering units.
//
// summary.json holds SI values; the tables show kN, MPa, kJ, and degrees beside
// radians, with the unit in the header. A null (a non-finite value) or a missing
// key is shown as "–"; a summary without the section (an older run) gets a note
// instead of the tables.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace jibsim::io {

/// The Loads section's body: cylinder forces and pressures, the joint reactions
/// at O and E, the rope's tension (flagged when it went slack) and the cargo.
std::string loads_tables(const nlohmann::json& summary);

/// The Energy section's body: the account per cylinder with its totals, the
/// share of the hydraulic input dissipated, and both balances as residual / scale.
std::string energy_tables(const nlohmann::json& summary);

}  // namespace jibsim::io
