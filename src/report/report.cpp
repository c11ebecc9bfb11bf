// report.cpp - puts a run's report together: reads the outputs, draws the
// figures with gnuplot, tabulates the loads and the energy (report_tables.hpp),
// places the crane's pins for the thinned animation frames, checks them against
// the CSV's cylinder lengths, and writes DIR/figures/ and DIR/report.html as one
// set of files.
#include "jibsim/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>

#include <fmt/format.h>

#include "jibsim/util/error.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/model/crane_pose.hpp"
#include "jibsim/report/report_tables.hpp"
#include "jibsim/util/text.hpp"

namespace jibsim::report {

using namespace io;

namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += kDigits[(v >> 6) & 63];
    out += kDigits[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

// ---------------------------------------------------------------------------------------
// text helpers

// a number for a JSON array: compact, null when not finite
void append_number(std::string& out, double v, int digits) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  fmt::format_to(std::back_inserter(out), "{:.{}g}", v == 0.0 ? 0.0 : v, digits);
}

// a JSON value embedded in <script type="application/json">: "</" cannot end the block
std::string script_safe(std::string json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += json[i];
    }
  }
  return out;
}

// a value from summary.json for a table cell: 4 significant digits, "-" when absent
std::string cell(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return "-";
  const nlohmann::json& v = j[key];
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number()) return fmt::format("{:.4g}", v.get<double>());
  if (v.is_string()) return html_escape(v.get<std::string>());
  return html_escape(v.dump());
}

// ---------------------------------------------------------------------------------------
// the sections of the page

std::string status_section(const RunOutputs& run) {
  const nlohmann::json& st = run.summary["status"];
  const std::string reason = st.is_object() && st.contains("reason") && st["reason"].is_string()
                                 ? st["reason"].get<std::string>()
                                 : "unknown";
  const bool ok = reason == "completed";
  std::string s =
      ok ? fmt::format("<p class=\"status ok\" id=\"status\"><strong>Completed</strong>: {}, {} samples</p>\n",
                       cell(st, "message"), cell(st, "samples"))
         : fmt::format(
               "<p class=\"status early\" id=\"status\"><strong>Ended early ({})</strong> at t = {} s: {}</p>\n",
               html_escape(reason), cell(st, "t"), cell(st, "message"));
  // physical or not, first (summary.json "physical"; absent in a summary of an older jibsim)
  if (run.summary.contains("physical") && run.summary["physical"].is_boolean()) {
    std::string p;
    if (run.summary["physical"].get<bool>()) {
      const bool vehicle = run.summary.contains("scenario") && run.summary["scenario"].contains("vehicle");
      p = "<p class=\"status ok\" id=\"physical\"><strong>Physical</strong>: " + html_escape(physical_checks(vehicle)) +
          "</p>\n";
    } else {
      p = "<p class=\"status early\" id=\"physical\"><strong>Not physical</strong>: the run left what the model "
          "covers (the reasons are the warnings below)</p>\n";
    }
    s = p + s;
  }
  // a run on a vehicle whose margin fell below 1: the machine tips, above everything, in red
  const auto measure = [&](const char* name) {
    const nlohmann::json& all = run.summary;
    return all.contains("measures") && all["measures"].is_object() && all["measures"].contains(name) &&
                   all["measures"][name].is_number()
               ? all["measures"][name].get<double>()
               : std::numeric_limits<double>::quiet_NaN();
  };
  const double margin = measure("smallest_stability_margin");
  if (margin < 1.0 && !run.supports.empty()) {
    const int k = static_cast<int>(measure("smallest_stability_margin_edge"));
    const int n = static_cast<int>(run.supports.size());
    s = fmt::format("<p class=\"status tips\" id=\"tips\"><strong>The machine tips</strong>: its stability "
                    "margin falls to {:.4g} at t = {:.4g} s about edge {} (support {} to support {}), below 1</p>\n",
                    margin, measure("t_smallest_stability_margin"), k, k, (k + 1) % n) +
        s;
  }
  // what the model does not cover, if the run got there (summary.json "warnings")
  if (run.summary.contains("warnings") && run.summary["warnings"].is_array())
    for (const nlohmann::json& w : run.summary["warnings"])
      if (w.is_string())
        s += "<p class=\"status early warning\"><strong>Warning</strong>: " + html_escape(w.get<std::string>()) +
             "</p>\n";
  return s;
}

std::string paper_table_section(const RunOutputs& run) {
  std::string s =
      "<table class=\"data\" id=\"paper-table\">\n<thead><tr><th>quantity</th><th>unit</th>"
      "<th>reported</th><th>computed</th><th>computed / reported</th><th>at t [s]</th>"
      "<th>role</th></tr></thead>\n<tbody>\n";
  const nlohmann::json& rows = run.summary["paper_table"];
  if (rows.is_array()) {
    for (const nlohmann::json& r : rows) {
      if (!r.is_object()) continue;
      // pressures read better in MPa
      const bool pa = r.contains("unit") && r["unit"] == "Pa";
      auto value = [&](const char* key) -> std::string {
        if (!r.contains(key) || !r[key].is_number()) return "-";
        const double v = r[key].get<double>();
        return fmt::format("{:.4g}", pa ? v * 1e-6 : v);
      };
      std::string ratio = "-";
      if (r.contains("reported") && r["reported"].is_number() && r.contains("computed") &&
          r["computed"].is_number() && r["reported"].get<double>() != 0.0)
        ratio = fmt::format("{:.3f}", r["computed"].get<double>() / r["reported"].get<double>());
      const std::string role = r.contains("role") && r["role"].is_string() ? r["role"].get<std::string>() : "";
      s += fmt::format(
          "<tr class=\"{}\"><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
          "<td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
          html_escape(role), cell(r, "quantity"), pa ? "MPa" : cell(r, "unit"), value("reported"),
          value("computed"), ratio, cell(r, "at_time"), html_escape(role));
    }
  }
  s += "</tbody>\n</table>\n";
  s += "<p class=\"note\">Reported values are read off the paper's plots and text. "
       "<em>Calibrated</em> rows are inputs: the valve flows were fitted to them. "
       "<em>Predicted</em> rows are the model's own results, not tuned to the paper.</p>\n";
  return s;
}

std::string solver_section(const RunOutputs& run) {
  const nlohmann::json& sv = run.summary["solver"];
  const nlohmann::json& st = run.summary["status"];
  std::string s = "<table class=\"data kv\" id=\"solver-table\"><tbody>\n";
  auto row = [&](const std::string& name, const std::string& value) {
    s += fmt::format("<tr><th>{}</th><td class=\"num\">{}</td></tr>\n", name, value);
  };
  row("status", cell(st, "reason"));
  row("ended at t [s]", cell(st, "t"));
  if (st.is_object() && st.contains("cvode_flag") && st["cvode_flag"].is_string() &&
      !st["cvode_flag"].get<std::string>().empty())
    row("CVODE flag", cell(st, "cvode_flag"));
  row("samples", cell(st, "samples"));
  row("steps", cell(sv, "steps"));
  row("right-hand-side evaluations", cell(sv, "rhs_evals"));
  row("Jacobian evaluations", cell(sv, "jac_evals"));
  row("nonlinear iterations", cell(sv, "nonlinear_iterations"));
  row("error-test failures", cell(sv, "error_test_failures"));
  row("convergence failures", cell(sv, "convergence_failures"));
  row("restarts at schedule corners", cell(sv, "restarts"));
  row("wall time [s]", cell(sv, "wall_time_s"));
  s += "</tbody></table>\n";
  return s;
}

std::string scenario_section(const RunOutputs& run) {
  const nlohmann::json& sc = run.summary["scenario"];
  std::string s = "<table class=\"data kv\" id=\"scenario-table\"><tbody>\n";
  auto row = [&](const std::string& name, const std::string& value) {
    s += fmt::format("<tr><th>{}</th><td class=\"num\">{}</td></tr>\n", name, value);
  };
  auto sub = [&](const char* table) -> const nlohmann::json& {
    static const nlohmann::json empty = nlohmann::json::object();
    return sc.contains(table) ? sc[table] : empty;
  };
  row("name", html_escape(run.scenario_name));
  row("l1, l2, l3 [m]", fmt::format("{}, {}, {}", cell(sub("crane"), "l1"), cell(sub("crane"), "l2"),
                                    cell(sub("crane"), "l3")));
  row("m1, m2, m3, m4 [kg]", fmt::format("{}, {}, {}, {}", cell(sub("crane"), "m1"), cell(sub("crane"), "m2"),
                                         cell(sub("crane"), "m3"), cell(sub("crane"), "m4")));
  for (const char* cyl : {"cylinder1", "cylinder2", "cylinder3"})
    row(fmt::format("{}: area [m²], direction, qmax [m³/s]", cyl),
        fmt::format("{}, {}, {}", cell(sub(cyl), "area"), cell(sub(cyl), "direction"), cell(sub(cyl), "qmax")));
  row("P<sub>n</sub> [Pa]", cell(sub("hydraulics"), "pn"));
  row("t_end [s], output_dt [s]", fmt::format("{}, {}", cell(sub("solver"), "t_end"), cell(sub("solver"), "output_dt")));
  row("rtol, atol", fmt::format("{}, {}", cell(sub("solver"), "rtol"), cell(sub("solver"), "atol")));
  s += "</tbody></table>\n";
  s += "<details><summary>The resolved scenario, as in summary.json</summary>\n<pre>" +
       html_escape(sc.dump(2)) + "</pre></details>\n";
  return s;
}

std::string figures_section(const std::vector<Figure>& figures) {
  std::string s = "<div class=\"figgrid\">\n";
  for (const Figure& f : figures) {
    s += fmt::format(
        "<figure class=\"fig\" data-fig=\"{0}\"><div class=\"plot\"><img alt=\"{1}\" width=\"{2}\" "
        "height=\"{3}\" src=\"data:image/svg+xml;base64,{4}\"></div>\n<figcaption>{1} "
        "<span class=\"links\"><a href=\"figures/{0}.svg\">SVG</a> · <a href=\"figures/{0}.pdf\">PDF</a> · <a href=\"figures/{0}.png\">PNG</a>"
        "</span></figcaption></figure>\n",
        f.spec.id, html_escape(f.spec.caption), kSvgWidth, kSvgHeight, base64(f.svg));
  }
  s += "</div>\n";
  return s;
}

// the values of `cols` at each of the frames, interleaved frame by frame (one column: a
// plain list; two or three: x, y[, z] per frame), as a JSON array
void append_frames(std::string& j, std::initializer_list<const std::vector<double>*> cols,
                   const std::vector<std::size_t>& frames, int digits = 7) {
  j += '[';
  for (std::size_t k = 0; k < frames.size(); ++k) {
    bool first = k == 0;
    for (const std::vector<double>* col : cols) {
      if (!first) j += ',';
      first = false;
      append_number(j, (*col)[frames[k]], digits);
    }
  }
  j += ']';
}

// the data the script needs: frames with pin positions, figure plot areas
std::string page_data(const RunOutputs& run, const std::vector<Figure>& figures,
                      const std::vector<std::size_t>& frames) {
  std::string j = "{";
  j += "\"scenario\":" + nlohmann::json(run.scenario_name).dump();
  j += fmt::format(",\"samples\":{},\"t_first\":", run.rows);
  append_number(j, run.column("time").front(), 10);
  j += ",\"t_last\":";
  append_number(j, run.column("time").back(), 10);

  // the crane's fixed dimensions that the drawing uses
  const Crane& c = run.crane;
  j += fmt::format(",\"crane\":{{\"l1\":{},\"l2\":{},\"l3\":{}}}", c.l1, c.l2, c.l3);

  // per frame: time, readouts and the pins
  j += ",\"frames\":{";
  const char* readouts[] = {"time", "alpha", "beta", "u3", "nu", "u1", "u2", "p1", "p2", "p3"};
  bool first_key = true;
  for (const char* name : readouts) {
    j += fmt::format("{}\"{}\":", first_key ? "" : ",", name);
    first_key = false;
    append_frames(j, {&run.column(name)}, frames, std::string(name) == "time" ? 9 : 7);
  }
  std::vector<CranePose> poses;
  poses.reserve(frames.size());
  for (std::size_t i : frames)
    poses.push_back(crane_pose(c, run.column("alpha")[i], run.column("beta")[i], run.column("u3")[i],
                               run.column("nu")[i]));
  const std::pair<const char*, Point2 CranePose::*> pins[] = {
      {"B", &CranePose::B},     {"E", &CranePose::E},
      {"D", &CranePose::D},     {"C", &CranePose::C},
      {"F", &CranePose::F},     {"G", &CranePose::G},
      {"S", &CranePose::section2_end}, {"T", &CranePose::telescope_base},
      {"tip", &CranePose::tip}, {"cargo", &CranePose::cargo}};
  for (const auto& [name, member] : pins) {
    j += fmt::format(",\"{}\":[", name);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      if (k) j += ',';
      append_number(j, (poses[k].*member).x, 7);
      j += ',';
      append_number(j, (poses[k].*member).y, 7);
    }
    j += ']';
  }
  // under the tip law (docs/CONTROL.md): the commanded tip and its distance from the tip
  if (under_tip_law(run)) {
    j += ",\"tip_command\":";
    append_frames(j, {&run.column("tip_x_command"), &run.column("tip_y_command")}, frames);
    j += ",\"tip_error\":";
    append_frames(j, {&run.column("tip_error")}, frames);
  }
  j += "}";

  // the slewing crane: its slew angle, the cargo's swing out of the boom plane, the rope
  // angle and the cargo in world coordinates, and the offset r0 of O from the slewing axis
  if (slewing_run(run)) {
    // read_run_outputs checked the scenario object; a slewing run's has its [slewing] table
    const nlohmann::json& sc = run.summary["scenario"];
    if (!sc.contains("slewing") || !sc["slewing"].contains("offset") || !sc["slewing"]["offset"].is_number())
      throw InputError((fs::path(run.dir) / "summary.json").string(), "scenario.slewing.offset", "",
                       "missing, while trajectory.csv has the slewing crane's columns");
    j += ",\"slew\":{\"offset\":";
    append_number(j, sc["slewing"]["offset"].get<double>(), 10);
    for (const char* name : {"phi", "psi", "rope_angle"}) {
      j += fmt::format(",\"{}\":", name);
      append_frames(j, {&run.column(name)}, frames);
    }
    j += ",\"cargo_world\":";
    append_frames(j, {&run.column("cargo_world_x"), &run.column("cargo_world_y"), &run.column("cargo_world_z")}, frames);
    j += '}';
  }

  // the fixed pins
  const CranePose p0 = crane_pose(c, 0.0, 0.0, 0.0, 0.0);
  j += fmt::format(",\"fixed\":{{\"O\":[0,0],\"A\":[{:.7g},{:.7g}]}}", p0.A.x, p0.A.y);

  // where each figure's plot area is, to place the cursor; a path's cursor at its first
  // pair of columns in each frame (the cargo, the commanded tip, the machine's centre of
  // gravity), in the path's own frame
  j += ",\"figures\":[";
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const Figure& f = figures[k];
    const PlotArea& a = f.area;
    j += fmt::format(
        "{}{{\"id\":\"{}\",\"kind\":\"{}\",\"width\":{},\"height\":{},\"x_min\":{:.10g},"
        "\"x_max\":{:.10g},\"y_min\":{:.10g},\"y_max\":{:.10g},\"left\":{:.6g},\"right\":{:.6g},"
        "\"top\":{:.6g},\"bottom\":{:.6g}",
        k ? "," : "", f.spec.id, f.spec.path ? "path" : "time", kSvgWidth, kSvgHeight, a.x_min, a.x_max,
        a.y_min, a.y_max, a.left, a.right, a.top, a.bottom);
    if (f.spec.path) {
      j += ",\"cursor\":";
      append_frames(j, {&run.column(f.spec.series[0].column), &run.column(f.spec.series[1].column)}, frames);
    }
    j += '}';
  }
  j += "]}";
  return script_safe(j);
}

}  // namespace

// ---------------------------------------------------------------------------------------

std::vector<std::size_t> animation_frames(std::size_t rows, std::size_t max_frames) {
  std::vector<std::size_t> out;
  if (rows == 0) return out;
  // m frames at the rounded positions k (rows - 1) / (m - 1)
  const std::size_t m = std::min(rows, std::max<std::size_t>(max_frames, 2));
  if (m == 1) return {0};
  for (std::size_t k = 0; k < m; ++k)
    out.push_back(static_cast<std::size_t>(std::llround(double(k) * double(rows - 1) / double(m - 1))));
  return out;
}

std::string report_html(const RunOutputs& run, const std::vector<Figure>& figures,
                        const std::vector<std::size_t>& frames, double max_u1_error,
                        double max_u2_error) {
  const std::string name = html_escape(run.scenario_name);
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
       "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n";
  h += fmt::format("<title>jibsim report: {}</title>\n<style>\n{}</style>\n</head>\n<body>\n", name,
                   report_style());

  // header and status
  h += fmt::format("<header><h1>jibsim report <span class=\"scenario\">{}</span></h1>\n", name);
  h += status_section(run);
  h += "<nav><a href=\"#animation\">Animation</a> <a href=\"#loads\">Loads</a> "
       "<a href=\"#energy\">Energy</a> <a href=\"#figures\">Figures</a> "
       "<a href=\"#paper\">Paper's table</a> <a href=\"#solver\">Solver</a> "
       "<a href=\"#scenario\">Scenario</a></nav></header>\n<main>\n";

  // the animation
  h += "<section id=\"animation\"><h2>The crane, drawn to scale</h2>\n<div class=\"anim\">\n"
       "<div class=\"stage\"><canvas id=\"crane\" aria-label=\"crane animation\"></canvas></div>\n"
       "<aside><table class=\"data kv\" id=\"readout\"><tbody></tbody></table>\n"
       "<label class=\"check\"><input type=\"checkbox\" id=\"labels\" checked> pin letters</label>\n"
       "<label class=\"check\"><input type=\"checkbox\" id=\"trail\" checked> cargo path</label>\n";
  if (under_tip_law(run))
    h += "<label class=\"check\"><input type=\"checkbox\" id=\"tip-path\" checked> boom-tip path: "
         "<span class=\"swatch commanded\"></span> commanded, <span class=\"swatch actual\"></span> actual</label>\n";
  h += "</aside></div>\n"
       "<div class=\"controls\"><button id=\"play\" type=\"button\">Play</button>\n"
       "<label>speed <select id=\"speed\"><option value=\"0.1\">0.1×</option><option value=\"0.25\">0.25×</option>"
       "<option value=\"0.5\">0.5×</option><option value=\"1\" selected>1×</option><option value=\"2\">2×</option>"
       "<option value=\"5\">5×</option><option value=\"10\">10×</option></select></label>\n"
       "<input type=\"range\" id=\"slider\" min=\"0\" value=\"0\" step=\"1\" aria-label=\"time\">\n"
       "<output id=\"time\">t = 0 s</output></div>\n";
  if (slewing_run(run))
    h += "<h3>In three dimensions</h3>\n<div class=\"stage3d\"><svg id=\"crane3d\" role=\"img\" "
         "aria-label=\"the slewing crane in three dimensions\"></svg></div>\n"
         "<div class=\"controls\"><button id=\"view-turned\" type=\"button\">turned view</button>\n"
         "<button id=\"view-top\" type=\"button\">top view</button>\n"
         "<span class=\"note\">Drag the drawing to turn it. Orthographic projection; world frame with z up "
         "and the origin on the slewing axis at the height of O; the cargo's path in red, the boom tip's in "
         "blue, the ring the largest reach at the column's foot.</span></div>\n";
  h += fmt::format(
      "<p class=\"note\">{} of {} samples shown as frames. Pins from the linkage triangles of the model; "
      "largest difference from the simulated cylinder lengths over all samples: "
      "| |AB| − U1 | = {:.2g} m, | |CF| − U2 | = {:.2g} m. Space bar: play/pause; the slider takes arrow keys; "
      "click a time figure to jump there.</p>\n</section>\n",
      frames.size(), run.rows, max_u1_error, max_u2_error);

  // loads and energy, the figures, the paper's table, solver and scenario
  h += "<section id=\"loads\"><h2>Loads</h2>\n" + loads_tables(run.summary) + "</section>\n";
  h += "<section id=\"energy\"><h2>Energy account</h2>\n" + energy_tables(run.summary) + "</section>\n";
  h += "<section id=\"figures\"><h2>Figures</h2>\n" + figures_section(figures) + "</section>\n";
  h += "<section id=\"paper\"><h2>The paper's table: reported beside computed</h2>\n" +
       paper_table_section(run) + "</section>\n";
  h += "<section id=\"solver\"><h2>Run and solver statistics</h2>\n" + solver_section(run) + "</section>\n";
  h += "<section id=\"scenario\"><h2>Scenario</h2>\n" + scenario_section(run) + "</section>\n";
  h += fmt::format("</main>\n<footer>Made by jibsim {} from {}/trajectory.csv and summary.json; "
                   "figures by gnuplot.</footer>\n",
                   JIBSIM_VERSION, html_escape(fs::path(run.dir).filename().string()));

  // the data and the script
  h += "<script type=\"application/json\" id=\"jibsim-data\">" + page_data(run, figures, frames) +
       "</script>\n";
  h += fmt::format("<script>\n{}</script>\n</body>\n</html>\n", report_script());
  return h;
}

ReportResult write_report(const std::string& dir, const ReportOptions& options) {
  ReportResult result;
  const RunOutputs run = read_run_outputs(dir);
  result.samples = run.rows;

  // the drawing's pins against the simulated cylinder lengths, every sample
  const std::vector<double>&alpha = run.column("alpha"), &beta = run.column("beta"),
                         &u3 = run.column("u3"), &nu = run.column("nu"), &u1 = run.column("u1"),
                         &u2 = run.column("u2");
  for (std::size_t i = 0; i < run.rows; ++i) {
    const CranePose p = crane_pose(run.crane, alpha[i], beta[i], u3[i], nu[i]);
    if (std::isfinite(u1[i])) result.max_u1_error = std::max(result.max_u1_error, std::abs(distance(p.A, p.B) - u1[i]));
    if (std::isfinite(u2[i]) && p.linkage_closes)
      result.max_u2_error = std::max(result.max_u2_error, std::abs(distance(p.C, p.F) - u2[i]));
  }

  // figures, frames, page
  FigureOptions fig_options = options.figures;
  fig_options.work_dir = dir;
  const std::vector<Figure> figures = make_figures(run, fig_options);
  const std::vector<std::size_t> frames = animation_frames(run.rows, options.max_frames);
  result.frames = frames.size();

  // everything as one set of files
  const fs::path fig_dir = fs::path(dir) / "figures";
  std::error_code ec;
  fs::create_directories(fig_dir, ec);
  if (ec || !fs::is_directory(fig_dir))
    throw InputError(fig_dir.string(), "output", "", "cannot create the figures directory: " + ec.message());
  std::vector<OutputFile> files;
  for (const Figure& f : figures) {
    for (const auto& [ext, bytes] : {std::pair{".svg", &f.svg}, std::pair{".pdf", &f.pdf}, std::pair{".png", &f.png}}) {
      files.push_back({(fig_dir / (f.spec.id + ext)).string(), *bytes});
      result.figure_paths.push_back(files.back().path);
    }
  }
  result.html_path = (fs::path(dir) / "report.html").string();
  files.push_back({result.html_path, report_html(run, figures, frames, result.max_u1_error, result.max_u2_error)});
  write_files_atomically(files);
  return result;
}

}  // namespace jibsim::report
