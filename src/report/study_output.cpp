// study_output.cpp - study.csv, study.md and study.json from a StudyResult, and the
// comparison figure: a gnuplot script with the numbers inline as data blocks,
// run without a shell in a private temporary directory (external_program.hpp).
#include "jibsim/report/study_output.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/report/external_program.hpp"
#include "jibsim/report/report.hpp"
#include "jibsim/report/report_figures.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"

namespace jibsim::report {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / M_PI;


// a number for people: d decimals, "-" when not finite
std::string fixed(double x, int d) { return std::isfinite(x) ? fmt::format("{:.{}f}", x, d) : "-"; }

nlohmann::json triple(const std::array<double, 3>& v) {
  return {json_number(v[0]), json_number(v[1]), json_number(v[2])};
}

// the times of the study's valves: the cylinders', and the slew's on the slewing crane
nlohmann::json valve_times(const study::StudyResult& r, const std::array<double, kValves>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < r.movements; ++i) j.push_back(json_number(v[i]));
  return j;
}

// a measure of the study's columns: in the study, and one of its scenario's
bool in_study(const MeasureInfo& m, const study::StudyResult& r) {
  return (m.outputs & kInStudy) && measure_applies(m, r.base);
}

// a measure of a row by name (measures.hpp), NaN when absent
double measure(const study::StrategyResult& w, const std::string& name) { return w.measures.value(name); }

// the largest of a per-cylinder measure over the three cylinders
double largest(const study::StrategyResult& w, const std::string& name) {
  return std::max({measure(w, name + "1"), measure(w, name + "2"), measure(w, name + "3")});
}

// the row that is best by a measure, among those that reached the target
const study::StrategyResult* best_by(const study::StudyResult& r, double (*get)(const study::StrategyResult&)) {
  const study::StrategyResult* best = nullptr;
  for (const study::StrategyResult& row : r.rows)
    if (row.target_reached && std::isfinite(get(row)) && (!best || get(row) < get(*best))) best = &row;
  return best;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// study.csv

std::string study_csv(const study::StudyResult& r) {
  // the header: every column name[unit] (docs/MEASURES.md); the measures in the order
  // of measure_table(), between the strategy's own columns
  const std::vector<MeasureInfo>& table = measure_table();
  std::vector<std::string> head = {"strategy[text]", "kind[text]", "status[text]", "target_reached[text]"};
  for (const char* what : {"open_time", "close_time"})
    for (int i = 1; i <= r.movements; ++i) head.push_back(unit_header(what + std::to_string(i), "s"));
  for (const MeasureInfo& m : table)
    if (in_study(m, r)) head.push_back(unit_header(m.name, m.unit));
  for (const char* what : {"alpha_error[rad]", "beta_error[rad]", "u3_error[m]", "alpha_tolerance[rad]",
                           "beta_tolerance[rad]", "u3_tolerance[m]", "t_end[s]", "runs[1]", "note[text]"})
    head.push_back(what);
  std::string out;
  for (std::size_t k = 0; k < head.size(); ++k) out += (k ? "," : "") + head[k];
  out += "\n";

  // one row per strategy; an absent measure is an empty field
  for (const study::StrategyResult& w : r.rows) {
    std::vector<std::string> f{w.strategy.name, study::to_string(w.strategy.kind), to_string(w.status.reason),
                               w.target_reached ? "yes" : "no"};
    for (int i = 0; i < r.movements; ++i) f.push_back(csv_number(w.open_time[i]));
    for (int i = 0; i < r.movements; ++i) f.push_back(csv_number(w.close_time[i]));
    for (std::size_t k = 0; k < table.size(); ++k)
      if (in_study(table[k], r)) f.push_back(csv_number(w.measures.value(k)));
    for (double x : w.final_error) f.push_back(csv_number(x));
    for (double x : w.tolerance) f.push_back(csv_number(x));
    f.push_back(csv_number(w.t_end));
    f.push_back(std::to_string(w.runs));
    f.push_back(w.note.empty() ? std::string() : csv_quoted(w.note));
    for (std::size_t k = 0; k < f.size(); ++k) out += (k ? "," : "") + f[k];
    out += "\n";
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// study.md

std::string study_markdown(const study::StudyResult& r) {
  const study::Options& o = r.options;
  const bool slewing = r.movements > 3;
  const bool load_sensing = r.base.crane.hydraulics.load_sensing();
  std::string md = "# Combination study\n\n";
  md += fmt::format(
      "Start pose: alpha = {:.4f} rad, beta = {:.4f} rad, u3 = {:.4f} m. Target pose ({}): alpha* = {:.4f} rad, "
      "beta* = {:.4f} rad, u3* = {:.4f} m; cylinder 2 closes on U2 = {:.4f} m.\n\n",
      r.start.alpha, r.start.beta, r.start.u3, r.target_source, r.target.alpha, r.target.beta, r.target.u3,
      r.u2_target);
  md += fmt::format(
      "Valves open over {} s and close over {} s when their link reaches its target; each run goes on {} s "
      "after the last valve has closed. Cycle time: when the last valve has closed. Residual amplitude: the "
      "cargo's swing amplitude with the boom held, at the end. k_i: peak |F_i| over the holding force at the "
      "start; k_i': over the larger of the holding forces at the start and at the target pose. Peaks leave out the valve instants, the samples at which a spool starts to open or ends closing, where the drive model jumps for well under a microsecond (docs/MEASURES.md).\n\n",
      o.open_ramp, o.close_ramp, o.settle);
  if (slewing)
    md += "The slew is movement 4: the scenario's slew valve schedule, started when its stage starts and over when "
          "its last point has shut the valve. Rope angle: acos(cos nu cos psi), the swing in and out of the boom "
          "plane; residual rope angle: its largest value after the cycle.\n\n";

  // the slewing crane's columns before the status: the rope angle, the slew's torque and
  // the bearing's tilting moment
  md += "| strategy | cycle [s] | target reached | largest sway [deg] | residual sway [deg] | residual amplitude "
        "[deg] | p1, p2, p3 peak [MPa] | k1, k2, k3 | k1', k2', k3' | R_O peak [kN] | R_E peak [kN] | rope max [kN] | "
        "hydraulic energy [kJ] | dissipated [kJ] | ";
  if (slewing)
    md += "largest rope angle [deg] | residual rope angle [deg] | slewing torque peak [kN m] | tilting moment "
          "peak [kN m] | ";
  // the load-sensing supply's columns: how the strategy loads the one pump
  if (load_sensing) md += "pump pressure peak [MPa] | pump saturated [s] | pump energy [kJ] | efficiency | ";
  md += "status |\n|---|---:|:---:";
  for (int k = 0; k < 11 + (slewing ? 4 : 0) + (load_sensing ? 4 : 0); ++k) md += "|---:";
  md += "|---|\n";
  for (const study::StrategyResult& w : r.rows) {
    // a measure for people: scaled, d decimals
    const auto m = [&](const char* name, double scale, int d) { return fixed(measure(w, name) * scale, d); };
    const std::string slew_cells =
        slewing ? fmt::format("{} | {} | {} | {} | ", m("largest_rope_angle", kDeg, 2),
                              m("residual_rope_angle_peak", kDeg, 2), m("peak_slewing_torque", 1e-3, 2),
                              m("peak_tilting_moment", 1e-3, 2))
                : std::string();
    const std::string pump_cells =
        load_sensing ? fmt::format("{} | {} | {} | {} | ", m("largest_pump_pressure", 1e-6, 2),
                                   m("pump_saturated_time", 1.0, 2), m("pump_energy", 1e-3, 1),
                                   m("hydraulic_efficiency", 1.0, 3))
                     : std::string();
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {}, {}, {} | {}, {}, {} | {}, {}, {} | {} | {} | {} | {} | {} | {}{}{} |\n",
        w.strategy.name, m("cycle_time", 1.0, 2),
        w.strategy.kind == study::StrategyKind::single ? (slewing ? "alone" : "one link")
                                                       : (w.target_reached ? "yes" : "**no**"),
        m("largest_sway", kDeg, 2), m("residual_sway_peak", kDeg, 2), m("residual_sway_amplitude", kDeg, 2),
        m("peak_pressure1", 1e-6, 2), m("peak_pressure2", 1e-6, 2), m("peak_pressure3", 1e-6, 2),
        m("dynamic_coefficient1", 1.0, 2), m("dynamic_coefficient2", 1.0, 2), m("dynamic_coefficient3", 1.0, 2),
        m("dynamic_coefficient_larger_holding1", 1.0, 2), m("dynamic_coefficient_larger_holding2", 1.0, 2),
        m("dynamic_coefficient_larger_holding3", 1.0, 2), m("peak_reaction_O", 1e-3, 2),
        m("peak_reaction_E", 1e-3, 2), m("max_rope_tension", 1e-3, 2), m("hydraulic_energy", 1e-3, 1),
        m("dissipated_energy", 1e-3, 1), slew_cells, pump_cells,
        w.note.empty() ? std::string(to_string(w.status.reason)) : std::string(to_string(w.status.reason)) + ": " + w.note);
  }
  if (!r.rows.empty())
    md += fmt::format("\nAt rest in the start pose: R_O = {:.2f} kN, R_E = {:.2f} kN.\n",
                      measure(r.rows.front(), "static_reaction_O") * 1e-3,
                      measure(r.rows.front(), "static_reaction_E") * 1e-3);

  // the best by each measure, among the strategies that reach the whole target
  md += "\nBest among the strategies that reach the target pose:\n\n";
  struct Measure {
    const char* what;
    double (*get)(const study::StrategyResult&);
    const char* unit;
    double scale;
  };
  const Measure measures[] = {
      {"shortest cycle time", [](const study::StrategyResult& w) { return measure(w, "cycle_time"); }, "s", 1.0},
      {"least residual sway amplitude",
       [](const study::StrategyResult& w) { return measure(w, "residual_sway_amplitude"); }, "deg", kDeg},
      {"least largest sway", [](const study::StrategyResult& w) { return measure(w, "largest_sway"); }, "deg", kDeg},
      {"lowest largest dynamic coefficient k_i",
       [](const study::StrategyResult& w) { return measure(w, "largest_dynamic_coefficient"); }, "", 1.0},
      {"lowest largest k_i'",
       [](const study::StrategyResult& w) { return largest(w, "dynamic_coefficient_larger_holding"); }, "", 1.0},
      {"lowest peak reaction at O", [](const study::StrategyResult& w) { return measure(w, "peak_reaction_O"); }, "kN",
       1e-3},
      {"lowest peak reaction at E", [](const study::StrategyResult& w) { return measure(w, "peak_reaction_E"); }, "kN",
       1e-3},
      {"lowest peak rope tension", [](const study::StrategyResult& w) { return measure(w, "max_rope_tension"); }, "kN",
       1e-3},
  };
  const Measure slew_measures[] = {
      {"least residual rope angle",
       [](const study::StrategyResult& w) { return measure(w, "residual_rope_angle_peak"); }, "deg", kDeg},
      {"lowest peak slewing torque", [](const study::StrategyResult& w) { return measure(w, "peak_slewing_torque"); },
       "kN m", 1e-3},
      {"lowest peak tilting moment", [](const study::StrategyResult& w) { return measure(w, "peak_tilting_moment"); },
       "kN m", 1e-3},
  };
  const Measure pump_measures[] = {
      {"least time with the pump saturated",
       [](const study::StrategyResult& w) { return measure(w, "pump_saturated_time"); }, "s", 1.0},
      {"lowest peak pump pressure", [](const study::StrategyResult& w) { return measure(w, "largest_pump_pressure"); },
       "MPa", 1e-6},
      {"least pump energy", [](const study::StrategyResult& w) { return measure(w, "pump_energy"); }, "kJ", 1e-3},
      // the highest efficiency: the least of its negative, printed back as itself
      {"highest hydraulic efficiency",
       [](const study::StrategyResult& w) { return -measure(w, "hydraulic_efficiency"); }, "", -1.0},
  };
  std::vector<Measure> ranked(std::begin(measures), std::end(measures));
  if (slewing) ranked.insert(ranked.end(), std::begin(slew_measures), std::end(slew_measures));
  if (load_sensing) ranked.insert(ranked.end(), std::begin(pump_measures), std::end(pump_measures));
  bool any = false;
  for (const Measure& m : ranked)
    if (const study::StrategyResult* b = best_by(r, m.get)) {
      md += fmt::format("- {}: {} ({:.3g}{}{})\n", m.what, b->strategy.name, m.get(*b) * m.scale,
                        *m.unit ? " " : "", m.unit);
      any = true;
    }
  if (!any) md += "- none of the strategies run reached the target pose\n";

  md += "\nStrategies:\n\n";
  for (const study::StrategyResult& w : r.rows) md += fmt::format("- {}: {}\n", w.strategy.name, w.strategy.description);
  return md;
}

// ---------------------------------------------------------------------------------------
// study.html: study.md turned into HTML (it knows only what study_markdown writes:
// a heading, paragraphs, one table, bullet lists and **bold**), with the figure

namespace {

// inline markup of one escaped line: **bold**
std::string inline_html(const std::string& line) {
  std::string out, text = html_escape(line);
  bool open = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text.compare(k, 2, "**") == 0) {
      out += open ? "</b>" : "<b>";
      open = !open;
      ++k;
    } else {
      out += text[k];
    }
  }
  return open ? out + "</b>" : out;
}

std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 1;
  for (std::size_t k = 1; k < line.size(); ++k)
    if (line[k] == '|') {
      cells.push_back(line.substr(start, k - start));
      start = k + 1;
    }
  for (std::string& c : cells) {
    const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
    c = a == std::string::npos ? "" : c.substr(a, b - a + 1);
  }
  return cells;
}

}  // namespace

std::string study_html(const study::StudyResult& r, const std::string& figure_svg) {
  std::string body;
  bool in_list = false, in_table = false, header_row = true;
  auto close_blocks = [&]() {
    if (in_list) body += "</ul>\n";
    if (in_table) body += "</tbody></table>\n";
    in_list = in_table = false;
  };
  std::size_t pos = 0;
  const std::string md = study_markdown(r);
  while (pos < md.size()) {
    const std::size_t end = md.find('\n', pos);
    const std::string line = md.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? md.size() : end + 1;
    if (line.rfind("# ", 0) == 0) {
      close_blocks();
      body += "<h1>" + inline_html(line.substr(2)) + "</h1>\n";
    } else if (line.rfind("|", 0) == 0) {
      if (line.rfind("|---", 0) == 0) continue;  // the alignment row
      if (!in_table)
        close_blocks(), body += "<table class=\"data numeric\" id=\"study-table\">\n", in_table = true,
                        header_row = true;
      body += header_row ? "<thead><tr>" : "<tr>";
      // the strategy and its status are words, the columns between numbers
      const std::vector<std::string> cells = table_cells(line);
      for (std::size_t c = 0; c < cells.size(); ++c)
        body += header_row ? "<th>" + inline_html(cells[c]) + "</th>"
                : (c == 0 || c + 1 == cells.size()) ? "<td>" + inline_html(cells[c]) + "</td>"
                                                    : "<td class=\"num\">" + inline_html(cells[c]) + "</td>";
      body += header_row ? "</tr></thead>\n<tbody>\n" : "</tr>\n";
      header_row = false;
    } else if (line.rfind("- ", 0) == 0) {
      if (!in_list) close_blocks(), body += "<ul>\n", in_list = true;
      body += "<li>" + inline_html(line.substr(2)) + "</li>\n";
    } else if (!line.empty()) {
      close_blocks();
      body += "<p>" + inline_html(line) + "</p>\n";
    } else {
      close_blocks();
    }
  }
  close_blocks();
  // the figure after the table: gnuplot's SVG, inlined as it is
  const std::size_t svg_at = figure_svg.find("<svg");
  const std::string svg = svg_at == std::string::npos ? std::string() : figure_svg.substr(svg_at);
  // the page: the report's head and style sheet (report.css), the figure in a frame
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; img-src data:\">\n"
         "<title>jibsim combination study</title>\n<style>\n" +
         std::string(report_style()) + "</style>\n</head>\n<body>\n<main class=\"study\">\n" + body +
         "<figure class=\"fig study-figure\">" + svg +
         "<figcaption>The figure as figures/study_comparison.* beside this page</figcaption></figure>\n</main>\n"
         "<footer>Made by jibsim " JIBSIM_VERSION " from the study's runs (docs/STUDIES.md §2); figure by gnuplot.</footer>\n"
         "</body>\n</html>\n";
}

// ---------------------------------------------------------------------------------------
// study.json

nlohmann::json study_json(const study::StudyResult& r) {
  const study::Options& o = r.options;
  nlohmann::json j;
  j["options"] = {{"target_time_s", o.target_time},   {"close_ramp_s", o.close_ramp},
                  {"open_ramp_s", o.open_ramp},       {"settle_s", o.settle},
                  {"stagger_delays_s", o.stagger_delays}, {"strategies", o.strategies}};
  j["start"] = {{"alpha_rad", r.start.alpha}, {"beta_rad", r.start.beta}, {"u3_m", r.start.u3}};
  j["target"] = {{"alpha_rad", r.target.alpha}, {"beta_rad", r.target.beta}, {"u3_m", r.target.u3},
                 {"u2_m", r.u2_target},         {"source", r.target_source}};
  nlohmann::json rows = nlohmann::json::array();
  for (const study::StrategyResult& w : r.rows) {
    nlohmann::json stages = nlohmann::json::array();
    for (const auto& stage : w.strategy.stages) {
      nlohmann::json s = nlohmann::json::array();
      for (const study::StageValve& v : stage) s.push_back({{"cylinder", v.cylinder + 1}, {"delay_s", v.delay}});
      stages.push_back(s);
    }
    // the measures of the final run, by their names (docs/MEASURES.md)
    nlohmann::json measures = nlohmann::json::object(), absent = nlohmann::json::object();
    const std::vector<MeasureInfo>& table = measure_table();
    for (std::size_t k = 0; k < table.size(); ++k) {
      if (!in_study(table[k], r)) continue;
      if (w.measures.present(k))
        measures[table[k].name] = w.measures.value(k);
      else
        absent[table[k].name] = w.measures.absent_reason(k);
    }
    rows.push_back({
        {"strategy", w.strategy.name},
        {"kind", study::to_string(w.strategy.kind)},
        {"description", w.strategy.description},
        {"stages", stages},
        {"status", {{"reason", to_string(w.status.reason)}, {"t", w.status.t}, {"message", w.status.message},
                    {"cvode_flag", w.status.cvode_flag}}},
        {"note", w.note},
        {"all_closed", w.all_closed},
        {"target_reached", w.target_reached},
        {"open_time_s", valve_times(r, w.open_time)},
        {"close_time_s", valve_times(r, w.close_time)},
        {"final_error", triple(w.final_error)},
        {"tolerance", triple(w.tolerance)},
        {"measures", measures},
        {"measures_absent", absent},
        {"t_end_s", w.t_end},
        {"runs", w.runs},
    });
  }
  j["strategies"] = rows;
  return j;
}

// ---------------------------------------------------------------------------------------
// the figure

namespace {

// ---------------------------------------------------------------------------------------
// the strategies' names beside their points, none over another or over a point

// the top panel's plot area on the canvas [fractions of its width and height]
constexpr double kPanelLeft = 0.09, kPanelRight = 0.78, kPanelBottom = 0.58, kPanelTop = 0.94;
constexpr double kLabelFontPt = 7.0;    // the names' font [pt]
constexpr double kCharWidthEm = 0.62;   // a generous mean width of DejaVu Sans' characters [em]
constexpr double kPointRadiusPt = 4.0;  // the radius of gnuplot's filled circle (pt 7) at point size 1 [pt]
constexpr double kPointSize = 1.2, kSimultaneousPointSize = 1.6;  // the points' sizes (ps)
constexpr double kKeyGap = 0.02;        // between a panel's frame and its legend [canvas widths]
constexpr FigureSize kStudySize{kTwoColumn.width_in, 6.0};  // two panels, two columns wide
constexpr double kWidthPt = kStudySize.width_in * 72, kHeightPt = kStudySize.height_in * 72;  // [pt]

struct Box {
  double left, right, bottom, top;  // [pt], y up
  bool overlaps(const Box& o) const {
    return std::min(right, o.right) > std::max(left, o.left) && std::min(top, o.top) > std::max(bottom, o.bottom);
  }
  double overlap(const Box& o) const {
    return std::max(0.0, std::min(right, o.right) - std::max(left, o.left)) *
           std::max(0.0, std::min(top, o.top) - std::max(bottom, o.bottom));
  }
};

// gnuplot commands that put each name beside its point (x, y) [data units] in the
// panel of the data ranges [x0, x1] x [y0, y1] on a canvas of width x height [pt]:
// of the places around the point, nearest first, the first where the name covers
// no other name and no point and stays in the panel; a name away from its point
// gets a thin line to it
std::string placed_labels(const std::vector<std::string>& names, const std::vector<double>& xs,
                          const std::vector<double>& ys, const std::vector<double>& radii, double x0, double x1,
                          double y0, double y1, double width, double height) {
  const double L = kPanelLeft * width, R = kPanelRight * width, B = kPanelBottom * height, T = kPanelTop * height;
  auto to_pt = [&](double x, double y) {
    return std::pair{L + (x - x0) / (x1 - x0) * (R - L), B + (y - y0) / (y1 - y0) * (T - B)};
  };
  std::vector<Box> marks, placed;
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (std::isfinite(xs[k]) && std::isfinite(ys[k])) {
      const auto [px, py] = to_pt(xs[k], ys[k]);
      marks.push_back({px - radii[k], px + radii[k], py - radii[k], py + radii[k]});
    }
  const Box panel{L, R, B, T};
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (!std::isfinite(xs[k]) || !std::isfinite(ys[k])) continue;
    const auto [px, py] = to_pt(xs[k], ys[k]);
    const double w = kCharWidthEm * kLabelFontPt * double(names[k].size()), h = 1.25 * kLabelFontPt;
    // the candidates: above, below, right, left, then the diagonals, at growing distance
    const std::array<std::pair<double, double>, 8> dirs = {
        std::pair{0.0, 1.0}, {0.0, -1.0}, {1.0, 0.0}, {-1.0, 0.0}, {1.0, 1.0}, {-1.0, 1.0}, {1.0, -1.0}, {-1.0, -1.0}};
    Box best{};
    double best_cost = INFINITY;
    int best_ring = 0;
    for (int ring = 1; ring <= 6 && best_cost > 0.0; ++ring)
      for (const auto& [dx, dy] : dirs) {
        const double gap = radii[k] + 1.0 + (ring - 1) * 0.9 * h;
        const double cx = px + dx * (gap + w / 2), cy = py + dy * (gap + h / 2);
        const Box b{cx - w / 2, cx + w / 2, cy - h / 2, cy + h / 2};
        double cost = 0.0;
        for (const Box& o : placed) cost += b.overlap(o);
        for (const Box& o : marks) cost += b.overlap(o);
        cost += w * h - b.overlap(panel);
        if (cost < best_cost) best_cost = cost, best = b, best_ring = ring;
        if (cost == 0.0) break;
      }
    placed.push_back(best);
    // back to data units: the box's centre
    const double cx = (best.left + best.right) / 2, cy = (best.bottom + best.top) / 2;
    const double lx = x0 + (cx - L) / (R - L) * (x1 - x0), ly = y0 + (cy - B) / (T - B) * (y1 - y0);
    out += fmt::format("set label {} at {},{} center font ',{}' front\n", gp_quote(names[k]), gp_number(lx),
                       gp_number(ly), kLabelFontPt);
    if (best_ring > 1) {
      // a leader from the marker's edge to the nearest point of the name's box
      const double ex = std::clamp(px, best.left, best.right), ey = std::clamp(py, best.bottom, best.top);
      const double d = std::hypot(ex - px, ey - py);
      const double sx = px + (ex - px) / d * radii[k], sy = py + (ey - py) / d * radii[k];
      out += fmt::format("set arrow from {},{} to {},{} nohead lw 0.5 lc rgb '#808080' back\n",
                         gp_number(x0 + (sx - L) / (R - L) * (x1 - x0)), gp_number(y0 + (sy - B) / (T - B) * (y1 - y0)),
                         gp_number(x0 + (ex - L) / (R - L) * (x1 - x0)), gp_number(y0 + (ey - B) / (T - B) * (y1 - y0)));
    }
  }
  return out;
}

// the script: the numbers as data blocks, one terminal after the other
std::string figure_script(const study::StudyResult& r) {
  // the kind as gnuplot's 1-based index into `kinds` below (the order of StrategyKind)
  auto kind_index = [](study::StrategyKind k) { return static_cast<int>(k) + 1; };
  // row index, name, cycle [s], residual amplitude [deg], kind, k1..k3, R_O and R_E over static
  std::string data = "$rows << EOD\n";
  std::vector<std::string> names;
  std::vector<double> xs, ys, radii;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const study::StrategyResult& w = r.rows[k];
    names.push_back(w.strategy.name);
    radii.push_back(kPointRadiusPt *
                    (w.strategy.kind == study::StrategyKind::simultaneous ? kSimultaneousPointSize : kPointSize));
    xs.push_back(measure(w, "cycle_time"));
    ys.push_back(measure(w, "residual_sway_amplitude") * kDeg);
    data += fmt::format("{} {} {} {} {} {} {} {} {} {}\n", k, w.strategy.name, gp_number(xs.back()),
                        gp_number(ys.back()), kind_index(w.strategy.kind),
                        gp_number(measure(w, "dynamic_coefficient1")), gp_number(measure(w, "dynamic_coefficient2")),
                        gp_number(measure(w, "dynamic_coefficient3")),
                        gp_number(measure(w, "peak_reaction_O") / measure(w, "static_reaction_O")),
                        gp_number(measure(w, "peak_reaction_E") / measure(w, "static_reaction_E")));
  }
  data += "EOD\n";

  // the top panel's ranges: the points with a margin for their names
  double x0 = INFINITY, x1 = -INFINITY, y1 = 0.0;
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (std::isfinite(xs[k]) && std::isfinite(ys[k])) x0 = std::min(x0, xs[k]), x1 = std::max(x1, xs[k]), y1 = std::max(y1, ys[k]);
  if (!(x1 > x0)) x0 = std::isfinite(x0) ? x0 - 1.0 : 0.0, x1 = x0 + 2.0;
  if (!(y1 > 0.0)) y1 = 1.0;
  const double xspan = x1 - x0;
  x0 -= 0.08 * xspan, x1 += 0.14 * xspan, y1 *= 1.15;
  const double y0 = -0.05 * y1;

  std::string plot = data;
  plot += "set multiplot\n";
  // the trade-off: how long against how much the cargo swings afterwards
  plot += fmt::format("set lmargin at screen {}\nset rmargin at screen {}\nset bmargin at screen {}\nset tmargin at screen {}\n",
                      kPanelLeft, kPanelRight, kPanelBottom, kPanelTop);
  plot += fmt::format("set title 'Cycle time and residual sway of each strategy' font ',{}'\n", kTitleFontPt);
  plot += "set xlabel 'cycle time: last valve closed [s]'\nset ylabel 'residual sway amplitude [deg]'\n";
  // each legend beside its panel, its samples first, a gap from the frame
  const auto key_at = [](double top) {
    return fmt::format("set key at screen {}, screen {} left top Left reverse vertical maxrows auto\n",
                       gp_number(kPanelRight + kKeyGap), gp_number(top));
  };
  plot += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\nset grid\n", gp_number(x0), gp_number(x1),
                      gp_number(y0), gp_number(y1));
  plot += key_at(kPanelTop);
  plot += fmt::format("set style line 1 lc rgb '#999999' pt 7 ps {0}\nset style line 2 lc rgb '#1f77b4' pt 7 ps {0}\n"
                      "set style line 3 lc rgb '#2ca02c' pt 7 ps {0}\nset style line 4 lc rgb '#d62728' pt 7 ps {1}\n"
                      "set style line 5 lc rgb '#9467bd' pt 7 ps {0}\n",
                      gp_number(kPointSize), gp_number(kSimultaneousPointSize));
  // the slewing crane's fourth movement adds the kind `triple`
  const bool slewing = r.movements > 3;
  if (slewing) plot += fmt::format("set style line 6 lc rgb '#8c564b' pt 7 ps {}\n", gp_number(kPointSize));
  plot += slewing ? "kinds = 'single sequential pair simultaneous staggered triple'\n"
                  : "kinds = 'single sequential pair simultaneous staggered'\n";
  plot += placed_labels(names, xs, ys, radii, x0, x1, y0, y1, kWidthPt, kHeightPt);
  plot += with_tick_rule(fmt::format("plot for [k=1:{}] $rows using ($5==k ? $3 : NaN):4 with points ls k title "
                                     "word(kinds, k)",
                                     slewing ? 6 : 5),
                         kTickY);
  plot += "unset label\nunset arrow\n";
  plot += fmt::format("set lmargin at screen {}\nset rmargin at screen {}\nset bmargin at screen 0.21\nset tmargin at screen {}\n",
                      kPanelLeft, kPanelRight, kPanelBottom - 0.18);
  // the loads: peak over static, per cylinder and at the joints
  plot += fmt::format("set title 'Peak loads over their static values (start pose at rest)' font ',{}'\n", kTitleFontPt);
  plot += "set xlabel ''\nset ylabel 'peak / static [-]'\nset offsets 0, 0, graph 0.05, 0\nset autoscale x\nset yrange [0:*]\n";
  plot += key_at(kPanelBottom - 0.18);
  // the bars of the slewing crane's 41 strategies too narrow for a border
  plot += fmt::format("set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.85 {}\n"
                      "set boxwidth 0.9\nset xtics rotate by 90 right font ',7' nomirror\nset grid ytics\n",
                      slewing ? "noborder" : "border -1");
  plot += with_tick_rule("plot $rows using 6:xtic(2) title 'cylinder 1 (k1)' lc rgb '#1f77b4' dt 1, '' using 7 title "
                         "'cylinder 2 (k2)' lc rgb '#ff7f0e' dt 1, '' using 8 title 'cylinder 3 (k3)' lc rgb '#2ca02c' dt 1, "
                         "'' using 9 title 'joint O' lc rgb '#7f7f7f' dt 1, '' using 10 title 'knuckle E' lc rgb '#8c564b' dt 1",
                         kTickY);
  plot += "unset multiplot\n";

  return figure_terminals("study", kStudySize, plot);
}

}  // namespace

StudyFigure study_figure(const study::StudyResult& r, const std::string& gnuplot, const std::string& work_dir) {
  const std::string program = gnuplot_program(gnuplot);
  // a private directory for the script and gnuplot's files, removed afterwards
  const TemporaryDirectory temp(work_dir, ".study-figure");
  const fs::path& dir = temp.path();
  run_gnuplot(program, dir, "study.gp", figure_script(r));
  FigureFiles f = read_figure_files(dir, "study", program);
  return {std::move(f.svg), std::move(f.pdf), std::move(f.png)};
}

}  // namespace jibsim::report
