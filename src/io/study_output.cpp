// study_output.cpp - study.csv, study.md and study.json from a StudyResult, and the
// comparison figure: a gnuplot script with the numbers inline as data blocks,
// run without a shell in a private temporary directory (external_program.hpp).
#include "jibsim/io/study_output.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/error.hpp"
#include "io/external_program.hpp"
#include "jibsim/io/text.hpp"
#include "jibsim/measures.hpp"

namespace jibsim::io {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / M_PI;


// a number for people: d decimals, "-" when not finite
std::string fixed(double x, int d) { return std::isfinite(x) ? fmt::format("{:.{}f}", x, d) : "-"; }

nlohmann::json triple(const std::array<double, 3>& v) {
  return {json_number(v[0]), json_number(v[1]), json_number(v[2])};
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
    for (int i = 1; i <= 3; ++i) head.push_back(unit_header(what + std::to_string(i), "s"));
  for (const MeasureInfo& m : table)
    if (m.outputs & kInStudy) head.push_back(unit_header(m.name, m.unit));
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
    for (double t : w.open_time) f.push_back(csv_number(t));
    for (double t : w.close_time) f.push_back(csv_number(t));
    for (std::size_t k = 0; k < table.size(); ++k)
      if (table[k].outputs & kInStudy) f.push_back(csv_number(w.measures.value(k)));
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

  md += "| strategy | cycle [s] | target reached | largest sway [deg] | residual sway [deg] | residual amplitude "
        "[deg] | p1, p2, p3 peak [MPa] | k1, k2, k3 | k1', k2', k3' | R_O peak [kN] | R_E peak [kN] | rope max [kN] | "
        "hydraulic energy [kJ] | dissipated [kJ] | status |\n";
  md += "|---|---:|:---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const study::StrategyResult& w : r.rows) {
    // a measure for people: scaled, d decimals
    const auto m = [&](const char* name, double scale, int d) { return fixed(measure(w, name) * scale, d); };
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {}, {}, {} | {}, {}, {} | {}, {}, {} | {} | {} | {} | {} | {} | {} |\n",
        w.strategy.name, m("cycle_time", 1.0, 2),
        w.strategy.kind == study::StrategyKind::single ? "one link" : (w.target_reached ? "yes" : "**no**"),
        m("largest_sway", kDeg, 2), m("residual_sway_peak", kDeg, 2), m("residual_sway_amplitude", kDeg, 2),
        m("peak_pressure1", 1e-6, 2), m("peak_pressure2", 1e-6, 2), m("peak_pressure3", 1e-6, 2),
        m("dynamic_coefficient1", 1.0, 2), m("dynamic_coefficient2", 1.0, 2), m("dynamic_coefficient3", 1.0, 2),
        m("dynamic_coefficient_larger_holding1", 1.0, 2), m("dynamic_coefficient_larger_holding2", 1.0, 2),
        m("dynamic_coefficient_larger_holding3", 1.0, 2), m("peak_reaction_O", 1e-3, 2),
        m("peak_reaction_E", 1e-3, 2), m("max_rope_tension", 1e-3, 2), m("hydraulic_energy", 1e-3, 1),
        m("dissipated_energy", 1e-3, 1),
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
  bool any = false;
  for (const Measure& m : measures)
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
    if (in_table) body += "</table>\n";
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
      if (!in_table) close_blocks(), body += "<table>\n", in_table = true, header_row = true;
      body += "<tr>";
      for (const std::string& c : table_cells(line))
        body += (header_row ? "<th>" : "<td>") + inline_html(c) + (header_row ? "</th>" : "</td>");
      body += "</tr>\n";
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
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; img-src data:\">\n"
         "<title>jibsim combination study</title>\n<style>\n"
         "body{font-family:sans-serif;margin:2em;max-width:110em;color:#222}"
         "table{border-collapse:collapse;font-size:0.9em}th,td{border:1px solid #ccc;padding:0.25em 0.5em;text-align:right}"
         "th{background:#f3f4f6}td:first-child,th:first-child{text-align:left}.figure svg{max-width:100%;height:auto}\n"
         "</style></head><body>\n" +
         body + "<div class=\"figure\">" + svg + "</div>\n</body></html>\n";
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
      if (!(table[k].outputs & kInStudy)) continue;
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
        {"open_time_s", triple(w.open_time)},
        {"close_time_s", triple(w.close_time)},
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

// text for a single-quoted gnuplot string
std::string gp_string(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "''";
    else if (static_cast<unsigned char>(c) >= 0x20) q += c;
  }
  return q + "'";
}

// a gnuplot number: "NaN" (a gap) when not finite
std::string gp_number(double x) { return std::isfinite(x) ? fmt::format("{:.6g}", x) : "NaN"; }

// the script: the numbers as data blocks, one terminal after the other
std::string figure_script(const study::StudyResult& r, const fs::path& dir) {
  // the kind as gnuplot's 1-based index into `kinds` below (the order of StrategyKind)
  auto kind_index = [](study::StrategyKind k) { return static_cast<int>(k) + 1; };
  // row index, name, cycle [s], residual amplitude [deg], kind, k1..k3, R_O and R_E over static
  std::string data = "$rows << EOD\n";
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const study::StrategyResult& w = r.rows[k];
    data += fmt::format("{} {} {} {} {} {} {} {} {} {}\n", k, w.strategy.name, gp_number(measure(w, "cycle_time")),
                        gp_number(measure(w, "residual_sway_amplitude") * kDeg), kind_index(w.strategy.kind),
                        gp_number(measure(w, "dynamic_coefficient1")), gp_number(measure(w, "dynamic_coefficient2")),
                        gp_number(measure(w, "dynamic_coefficient3")),
                        gp_number(measure(w, "peak_reaction_O") / measure(w, "static_reaction_O")),
                        gp_number(measure(w, "peak_reaction_E") / measure(w, "static_reaction_E")));
  }
  data += "EOD\n";

  std::string plot = data;
  plot += "set multiplot layout 2,1\n";
  // the trade-off: how long against how much the cargo swings afterwards
  plot += "set title 'Cycle time and residual sway of each strategy' font ',14'\n";
  plot += "set xlabel 'cycle time: last valve closed [s]'\nset ylabel 'residual sway amplitude [deg]'\n";
  plot += "set yrange [0:*]\nset grid\nset key outside right top\nset offsets graph 0.06, graph 0.12, graph 0.12, graph 0.06\n";
  plot += "set style line 1 lc rgb '#999999' pt 7 ps 1.4\nset style line 2 lc rgb '#1f77b4' pt 7 ps 1.4\n"
          "set style line 3 lc rgb '#2ca02c' pt 7 ps 1.4\nset style line 4 lc rgb '#d62728' pt 7 ps 1.8\n"
          "set style line 5 lc rgb '#9467bd' pt 7 ps 1.4\n";
  plot += "kinds = 'single sequential pair simultaneous staggered'\n";
  plot += "plot for [k=1:5] $rows using ($5==k ? $3 : NaN):4 with points ls k title word(kinds, k), \\\n"
          "     $rows using 3:4:2 with labels offset char 0,0.9 font ',9' notitle\n";
  // the loads: peak over static, per cylinder and at the joints
  plot += "set title 'Peak loads over their static values (start pose at rest)' font ',14'\n";
  plot += "set xlabel ''\nset ylabel 'peak / static [-]'\nset offsets 0, 0, graph 0.05, 0\nset yrange [0:*]\n";
  plot += "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.85 border -1\n"
          "set boxwidth 0.9\nset xtics rotate by -35 font ',9' nomirror\nset grid ytics\n";
  plot += "plot $rows using 6:xtic(2) title 'cylinder 1 (k1)' lc rgb '#1f77b4', '' using 7 title 'cylinder 2 (k2)' "
          "lc rgb '#ff7f0e', '' using 8 title 'cylinder 3 (k3)' lc rgb '#2ca02c', '' using 9 title 'joint O' lc rgb "
          "'#7f7f7f', '' using 10 title 'knuckle E' lc rgb '#8c564b'\n";
  plot += "unset multiplot\n";

  std::string script;
  script += "set terminal svg size 1200,1000 fixed font 'DejaVu Sans,12' noenhanced background rgb 'white'\n";
  script += fmt::format("set output {}\n", gp_string((dir / "study.svg").string()));
  script += plot + "unset output\n";
  script += "reset\n";
  script += "set terminal pngcairo size 1400,1150 font 'DejaVu Sans,11' noenhanced background rgb 'white'\n";
  script += fmt::format("set output {}\n", gp_string((dir / "study.png").string()));
  script += plot + "unset output\n";
  return script;
}

}  // namespace

StudyFigure study_figure(const study::StudyResult& r, const std::string& gnuplot, const std::string& work_dir) {
  const std::string program = gnuplot_program(gnuplot);
  // a private directory for the script and gnuplot's files, removed afterwards
  const TemporaryDirectory temp(work_dir, ".study-figure");
  const fs::path& dir = temp.path();
  run_gnuplot(program, dir, "study.gp", figure_script(r, dir));
  StudyFigure f{read_file_bytes(dir / "study.svg"), read_file_bytes(dir / "study.png")};
  if (f.svg.empty() || f.png.empty())
    throw InputError("gnuplot", "program", program, "wrote no figure: " + gnuplot_messages(dir));
  return f;
}

}  // namespace jibsim::io
