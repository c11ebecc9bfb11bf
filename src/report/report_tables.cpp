// report_tables.cpp - the Loads and Energy tables of the report, made from the
// "measures" and "energy" sections of summary.json: SI values shown in kN, MPa, kJ
// and degrees, a null or missing value as "–".
#include "jibsim/report/report_tables.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"

namespace jibsim::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kKilo = 1e-3;              // N -> kN, J -> kJ
constexpr double kMega = 1e-6;              // Pa -> MPa
constexpr double kDegrees = 180.0 / M_PI;  // rad -> deg
constexpr double kLitresPerMinute = 6e4;    // m^3/s -> L/min
const char* const kNone = "–";              // a null or missing value

const char* const kCylinderNames[] = {"1, first section", "2, second section", "3, telescope"};

// ---------------------------------------------------------------------------------------
// values from summary.json

const nlohmann::json& empty_object() {
  static const nlohmann::json empty = nlohmann::json::object();
  return empty;
}

// the member `key` of an object, else an empty object
const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) ? j[key] : empty_object();
}

// the i-th element of an array, else an empty object
const nlohmann::json& element(const nlohmann::json& j, std::size_t i) {
  return j.is_array() && i < j.size() ? j[i] : empty_object();
}

// the number at `key`; NaN when it is missing or null
double number(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = member(j, key);
  return v.is_number() ? v.get<double>() : kNaN;
}

// ---------------------------------------------------------------------------------------
// numbers as text

// a time [s]: to the millisecond of a 10 s run
std::string shown_time(double t) { return shown(t, 1.0, 5); }

// a dynamic coefficient, to two decimals
std::string shown_coefficient(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : kNone; }

// a small ratio in scientific notation
std::string shown_ratio(double v) { return std::isfinite(v) ? fmt::format("{:.1e}", v) : kNone; }


// ---------------------------------------------------------------------------------------
// tables

using Row = std::vector<std::string>;

// the note for a summary written before it had `section`
std::string no_section_note(const char* id, const char* what, const char* section) {
  return fmt::format(
      "<p class=\"note\" id=\"{}\">This run has no {}: its summary.json has no \"{}\" section "
      "(written by an older jibsim).</p>\n",
      id, what, section);
}

bool has_section(const nlohmann::json& summary, const char* key) {
  return summary.is_object() && summary.contains(key) && summary[key].is_object();
}

}  // namespace

std::string shown(double v, double scale, int digits) {
  const double x = v * scale;
  if (!std::isfinite(x)) return kNone;
  return fmt::format("{:.{}g}", x == 0.0 ? 0.0 : x, digits);  // no "-0"
}

std::string rad_deg(double v) { return std::isfinite(v) ? shown(v) + " / " + shown(v, kDegrees) : kNone; }

std::string html_table(const std::string& id, const std::vector<std::string>& head,
                       const std::vector<std::vector<std::string>>& rows, bool total_last) {
  const bool kv = head.empty();
  std::string s = fmt::format("<table class=\"data {}\" id=\"{}\">\n", kv ? "kv" : "numeric", id);
  if (!kv) {
    s += "<thead><tr>";
    for (const std::string& h : head) s += "<th>" + h + "</th>";
    s += "</tr></thead>\n";
  }
  s += "<tbody>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    s += total_last && r + 1 == rows.size() ? "<tr class=\"total\">" : "<tr>";
    for (std::size_t c = 0; c < rows[r].size(); ++c)
      s += c == 0 ? fmt::format("<{0}>{1}</{0}>", kv ? "th" : "td", rows[r][c])
                  : "<td class=\"num\">" + rows[r][c] + "</td>";
    s += "</tr>\n";
  }
  return s + "</tbody>\n</table>\n";
}


// ---------------------------------------------------------------------------------------
// loads

namespace {

// the run's control law as summary.json's scenario names it: "none", "joint" or "tip"
std::string control_law(const nlohmann::json& summary) {
  const nlohmann::json* law = nullptr;
  if (summary.contains("scenario") && summary["scenario"].contains("control"))
    law = &summary["scenario"]["control"]["law"];
  return law != nullptr && law->is_string() ? law->get<std::string>() : "none";
}

}  // namespace

std::string loads_tables(const nlohmann::json& summary) {
  if (!has_section(summary, "measures")) return no_section_note("loads-none", "load summary", "measures");
  // every number is a measure of summary.json "measures" (docs/MEASURES.md)
  const nlohmann::json& M = summary["measures"];
  auto m = [&](const std::string& name) { return number(M, name.c_str()); };
  std::string s;

  // the cylinders: forces in kN, pressures in MPa
  std::vector<Row> rows;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    rows.push_back({kCylinderNames[i], shown(m("peak_force" + n), kKilo), shown_time(m("t_peak_force" + n)),
                    shown(m("peak_pressure" + n), kMega), shown_time(m("t_peak_pressure" + n)),
                    shown(m("holding_force_before" + n), kKilo), shown(m("holding_force_after" + n), kKilo),
                    shown_coefficient(m("dynamic_coefficient" + n))});
  }
  s += "<h3>Cylinders</h3>\n";
  s += html_table("loads-cylinders",
             {"cylinder", "peak force |F| [kN]", "at t [s]", "peak pressure |p| [MPa]", "at t [s]",
              "holding force before [kN]", "holding force after [kN]", "dynamic coefficient [–]"},
             rows);
  s += "<p class=\"note\">F pushes the cylinder's ends apart (negative: it pulls). Holding force: "
       "every valve closed and the cargo hanging still, in the start pose (before) and the end "
       "pose (after). Dynamic coefficient: peak |F| / |holding force before|. Pressure: the working "
       "chamber of the commanded direction. Peaks leave out the valve instants (docs/MEASURES.md).</p>\n";

  // the chambers: pressures in MPa, relief flows in L/min; a least pressure below
  // absolute vacuum is marked, and named under the table
  {
    rows.clear();
    std::vector<std::string> below_vacuum;
    auto least = [&](char side, std::size_t i) {
      const std::string n = fmt::format("min_p{}{}", side, i + 1);
      const double p = m(n);
      if (!(p < kVacuumGauge)) return shown(p, kMega);
      below_vacuum.push_back(fmt::format("chamber {} of cylinder {} ({} MPa at t = {} s)", side, kCylinderNames[i],
                                         shown(p, kMega), shown_time(m("t_" + n))));
      return "<span class=\"below-vacuum\" title=\"below absolute vacuum\">⚠ " + shown(p, kMega) + "</span>";
    };
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      rows.push_back({kCylinderNames[i], shown(m("max_pA" + n), kMega), shown_time(m("t_max_pA" + n)),
                      shown(m("max_pB" + n), kMega), shown_time(m("t_max_pB" + n)), least('A', i), least('B', i),
                      shown(m("peak_relief_flow" + n), kLitresPerMinute), shown_time(m("t_first_relief" + n))});
    }
    s += "<h3>Chambers</h3>\n";
    s += html_table("loads-chambers",
               {"cylinder", "peak pA [MPa]", "at t [s]", "peak pB [MPa]", "at t [s]", "least pA [MPa]",
                "least pB [MPa]", "peak relief flow [L/min]", "relief first open at t [s]"},
               rows);
    if (!below_vacuum.empty()) {
      s += "<p class=\"status early\" id=\"below-vacuum\"><strong>Below absolute vacuum</strong>: ";
      for (std::size_t k = 0; k < below_vacuum.size(); ++k) s += (k ? "; " : "") + below_vacuum[k];
      s += ". Oil would cavitate there, which the model does not have: the pressures and forces of "
           "that cylinder are not physical while it is below.</p>\n";
    }
    s += "<p class=\"note\">A: the cap side, B: the rod side; gauge pressures. For the paper's model the "
         "working chamber shows its pressure p and the other 0. Absolute vacuum is −0.101 MPa: neither "
         "model has cavitation, so a chamber below it is marked ⚠ here and named above this note (for the "
         "compressible model also at the top of the page; hydraulics.air_fraction keeps its pressure "
         "above vacuum).</p>\n";
  }

  // the joints: peak and static reaction
  rows.clear();
  for (const auto& [J, name] : {std::pair{"O", "pivot O, column – first section"},
                                std::pair{"E", "knuckle E, first – second section"}}) {
    const std::string j = J;
    rows.push_back({name, shown(m("peak_reaction_" + j), kKilo), shown_time(m("t_peak_reaction_" + j)),
                    shown(m("static_reaction_" + j), kKilo), shown_coefficient(m("dynamic_coefficient_" + j))});
  }
  s += "<h3>Joint reactions</h3>\n";
  s += html_table("loads-joints",
             {"joint", "peak reaction |R| [kN]", "at t [s]", "static reaction [kN]",
              "dynamic coefficient [–]"},
             rows);

  // the rope, flagged when it went slack: the model assumes it taut
  const double t_slack = m("t_rope_slack"), t_min = m("min_rope_tension");
  s += "<h3>Rope</h3>\n";
  s += html_table("loads-rope", {},
             {{"least tension [kN]", shown(t_min, kKilo)},
              {"largest tension [kN]", shown(m("max_rope_tension"), kKilo)},
              {"first slack at t [s]", shown_time(t_slack)}});
  if (std::isfinite(t_slack) || t_min < 0.0)
    s += fmt::format(
        "<p class=\"status early\" id=\"rope-slack\"><strong>The rope went slack</strong> at t = {} s "
        "(least tension {} kN). The model assumes a taut rope: the results after that time are not "
        "physical.</p>\n",
        shown_time(t_slack), shown(t_min, kKilo));
  else if (std::isfinite(t_min))
    s += "<p class=\"note\" id=\"rope-taut\">The rope stayed taut throughout, as the model assumes.</p>\n";

  // the cargo: sway and where it went
  auto largest_and_final = [&](const char* largest, const char* final) {
    return shown(m(largest)) + " / " + shown(m(final));
  };
  // the cycle time is the valves' closing, or under a controller the end of its move
  const std::string law = control_law(summary);
  const bool open_loop = law != "tip" && law != "joint";
  const std::string cycle_label = law == "tip"     ? "cycle time: the path's last point at t [s]"
                                  : law == "joint" ? "cycle time: settled on the target from t [s]"
                                                   : "cycle time: all valves closed from t [s]";
  s += "<h3>Cargo</h3>\n";
  s += html_table("loads-cargo", {},
             {{"largest sway |ν| [rad] / [deg]", rad_deg(m("largest_sway"))},
              {"at t [s]", shown_time(m("t_largest_sway"))},
              {cycle_label, shown_time(m("cycle_time"))},
              {"residual sway peak after that, largest |ν| [rad] / [deg]", rad_deg(m("residual_sway_peak"))},
              {"residual sway amplitude at the end [rad] / [deg]", rad_deg(m("residual_sway_amplitude"))},
              {"outreach from the pivot O, largest / at the end [m]", largest_and_final("max_outreach", "final_outreach")},
              {"height above the pivot O, largest / at the end [m]", largest_and_final("max_height", "final_height")}});
  s += open_loop ? "<p class=\"note\">The residual sway needs every valve closed before the run ends; while "
                   "one is still open it is “–”.</p>\n"
                 : "<p class=\"note\">Under a controller the valves need not close: the cycle ends where the "
                   "commanded move does, and the residual sway counts from there (docs/MEASURES.md, "
                   "cycle_time); before that it is “–”.</p>\n";
  return s;
}

// ---------------------------------------------------------------------------------------
// energy

std::string energy_tables(const nlohmann::json& summary) {
  if (!has_section(summary, "energy")) return no_section_note("energy-none", "energy account", "energy");
  const nlohmann::json& E = summary["energy"];
  std::string s;

  // per cylinder the integrals of its power flows, and their totals, in kJ
  static const std::pair<const char*, const char*> kTerms[] = {
      {"supply_J", "supply"},         {"tank_J", "tank return"},
      {"throttling_J", "throttling"}, {"relief_J", "relief"},
      {"leakage_J", "leakage"},       {"friction_J", "friction"},
      {"end_stop_damping_J", "end-stop damping"}, {"end_stop_spring_J", "end-stop spring"},
      {"compression_J", "stored in oil"},         {"work_J", "work"}};
  Row head = {"cylinder"};
  for (const auto& [key, name] : kTerms) head.push_back(std::string(name) + "<br>[kJ]");
  std::vector<Row> rows;
  std::vector<double> total(std::size(kTerms), 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json& c = element(member(E, "cylinders"), i);
    Row row = {kCylinderNames[i]};
    for (std::size_t k = 0; k < std::size(kTerms); ++k) {
      const double v = number(c, kTerms[k].first);
      total[k] += v;  // a null makes the total null too
      row.push_back(shown(v, kKilo));
    }
    rows.push_back(row);
  }
  Row total_row = {"total"};
  for (const double v : total) total_row.push_back(shown(v, kKilo));
  rows.push_back(total_row);
  s += "<h3>Per cylinder and valve</h3>\n";
  s += html_table("energy-table", head, rows, true);

  // where the hydraulic input went
  s += "<h3>Where the hydraulic input went</h3>\n";
  const double input = number(E, "hydraulic_input_J"), dissipated = number(E, "dissipated_J");
  const double work = number(E, "work_J");
  s += html_table("energy-totals", {},
             {{"hydraulic input, supply − tank [kJ]", shown(input, kKilo)},
              {"dissipated as heat: throttling, relief, leakage, friction, end-stop damping [kJ]",
               shown(dissipated, kKilo)},
              {"share of the hydraulic input dissipated [%]", shown(dissipated / input, 100.0, 3)},
              {"stored in the oil at the end [kJ]", shown(number(E, "stored_in_oil_J"), kKilo)},
              {"work of the cylinders on the crane [kJ]", shown(work, kKilo)},
              {"lost in the lock impulses of closing valves [kJ]", shown(number(E, "lock_loss_J"), kKilo)},
              {"change of the crane's kinetic + potential energy [kJ]",
               shown(number(E, "mechanical_change_J"), kKilo)}});

  // the two balances: what is left of each, beside its scale
  const double hydraulic = number(E, "hydraulic_balance_residual_J");
  const double mechanical = number(E, "mechanical_balance_residual_J");
  s += "<h3>Does the account close?</h3>\n";
  s += html_table("energy-balance",
             {"balance", "what is left", "residual [J]", "scale [kJ]", "residual / scale [–]"},
             {{"hydraulic, scale: the hydraulic input",
               "input − dissipated − stored − end-stop springs − work", shown(hydraulic, 1.0, 2),
               shown(std::abs(input), kKilo), shown_ratio(hydraulic / std::abs(input))},
              {"mechanical, scale: the work", "work − lock losses − change of kinetic + potential",
               shown(mechanical, 1.0, 2), shown(std::abs(work), kKilo),
               shown_ratio(mechanical / std::abs(work))}});
  s += fmt::format(
      "<p class=\"note\">The hydraulic residual is rounding only; the mechanical one is the "
      "integration error of the run (relative tolerance rtol = {}). See docs/MODEL.md §19.</p>\n",
      shown(number(member(member(summary, "scenario"), "solver"), "rtol"), 1.0, 2));
  return s;
}

}  // namespace jibsim::report
