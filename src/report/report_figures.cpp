// report_figures.cpp - writes one gnuplot script with the thinned data inline,
// runs gnuplot on it in a private temporary directory (no shell), and reads back
// the SVG and PNG files and the plot areas gnuplot reports.
#include "jibsim/report/report_figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "jibsim/util/error.hpp"
#include "jibsim/report/external_program.hpp"
#include "jibsim/measures/measures.hpp"

namespace jibsim::report {

// text for a single-quoted gnuplot string: quotes doubled, control characters dropped
std::string gp_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'')
      out += "''";
    else if (static_cast<unsigned char>(c) < 0x20)
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::string gp_quote_lines(const std::vector<std::string>& lines) {
  std::string out = "\"";
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (k) out += "\\n";
    for (const char c : lines[k]) {
      if (c == '"' || c == '\\')
        out += std::string("\\") + c;
      else if (static_cast<unsigned char>(c) < 0x20)
        out += ' ';
      else
        out += c;
    }
  }
  return out + "\"";
}

std::string gp_number(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "NaN"; }

// the settings every figure shares; they come back after each `reset`
const char* const kCommonSettings = R"gp(set encoding utf8
set style line 100 lc rgb '#c8c8c8' lw 0.5 dt 1
set grid xtics ytics back ls 100
set border lw 0.75
set key outside bottom center vertical maxrows 2 noopaque samplen 1.5 spacing 1.1 width -1 height 0.6
set linetype 1 lc rgb '#0072b2' lw 1.25
set linetype 2 lc rgb '#d55e00' lw 1.25
set linetype 3 lc rgb '#009e73' lw 1.25
set linetype 4 lc rgb '#222222' lw 1 dt (6,4)
set linetype 5 lc rgb '#0072b2' lw 1.25 dt 2
set linetype 6 lc rgb '#d55e00' lw 1.25 dt 2
set linetype 7 lc rgb '#009e73' lw 1.25 dt 2
set linetype 8 lc rgb '#56b4e9' lw 1.75 dt 3
set linetype 9 lc rgb '#e69f00' lw 1.75 dt 3
set linetype 10 lc rgb '#7fd8b4' lw 1.75 dt 3
set linetype 11 lc rgb '#8fd6bd' lw 4
set tics out nomirror scale 0.6
set mxtics
set mytics
set format y '%g'
set pointsize 0.6
# the tick steps of every axis (docs/OUTPUTS.md, "Ticks"): the least round step (1, 2
# or 5 times a power of ten) whose labels, at its multiples (0 among them) over the axis
# from lo to hi, stand far enough apart over the plot area's `length` [terminal units]:
# 1.1 lines of text (the font's line spacing) on a vertical axis, the widest label's
# characters and 1.5 more on a horizontal one
tick_up(s) = (tick_d = 10.0**floor(log10(s) + 1e-9), s/tick_d < 1.5 ? 2*tick_d : s/tick_d < 3.5 ? 5*tick_d : 10*tick_d)
tick_start(span) = 10.0**floor(log10(span / 50.0))
tick_len(x) = strlen(sprintf('%g', x))
tick_chars(lo, hi, s) = (tick_a = tick_len(ceil(lo/s - 1e-6)*s), tick_b = tick_len(floor(hi/s + 1e-6)*s), \
                         tick_c = tick_len(-s), tick_a > tick_b ? (tick_a > tick_c ? tick_a : tick_c) : (tick_b > tick_c ? tick_b : tick_c))
tick_v(lo, hi, s, length) = (hi - lo) / s * 1.1 * GPVAL_TERM_VCHAR / GPVAL_TERM_SCALE <= length ? s : tick_v(lo, hi, tick_up(s), length)
tick_h(lo, hi, s, length) = (hi - lo) / s * (tick_chars(lo, hi, s) + 1.5) * GPVAL_TERM_HCHAR / GPVAL_TERM_SCALE <= length ? s : tick_h(lo, hi, tick_up(s), length)
tick_vertical(lo, hi, length) = hi > lo ? tick_v(lo, hi, tick_start(hi - lo), length) : 1
tick_horizontal(lo, hi, length) = hi > lo ? tick_h(lo, hi, tick_start(hi - lo), length) : 1
)gp";

std::string with_tick_rule(const std::string& plot_command, unsigned axes) {
  // a pass of figure_terminals probes (tick_probing = 1): the plot with gnuplot's own
  // tics and ranges, after which the rule's steps and the ranges are kept per panel;
  // the passes that write the files set them before the same plot (the range fixed, so
  // that no extension to the new tics brings the labels closer)
  struct Axis {
    unsigned flag;
    const char *name, *rule, *lo, *hi, *from, *to;
    bool range;  // a range of its own (a linked y2 follows y)
  };
  static constexpr Axis kAxes[] = {
      {kTickX, "x", "tick_horizontal", "GPVAL_X_MIN", "GPVAL_X_MAX", "GPVAL_TERM_XMIN", "GPVAL_TERM_XMAX", true},
      {kTickY, "y", "tick_vertical", "GPVAL_Y_MIN", "GPVAL_Y_MAX", "GPVAL_TERM_YMIN", "GPVAL_TERM_YMAX", true},
      {kTickY2, "y2", "tick_vertical", "GPVAL_Y2_MIN", "GPVAL_Y2_MAX", "GPVAL_TERM_YMIN", "GPVAL_TERM_YMAX", false},
  };
  std::string set, keep;
  for (const Axis& a : kAxes)
    if (axes & a.flag) {
      set += fmt::format("  set {0}tics tick_{0}[tick_panel]\n", a.name);
      if (a.range) set += fmt::format("  set {0}range [tick_{0}_lo[tick_panel]:tick_{0}_hi[tick_panel]]\n", a.name);
      keep += fmt::format("  tick_{0}[tick_panel] = {1}({2} < {3} ? {2} : {3}, {2} < {3} ? {3} : {2}, {4} - {5})\n",
                          a.name, a.rule, a.lo, a.hi, a.to, a.from);
      if (a.range) keep += fmt::format("  tick_{0}_lo[tick_panel] = {1}\n  tick_{0}_hi[tick_panel] = {2}\n", a.name, a.lo, a.hi);
    }
  std::string cmd = plot_command;
  if (!cmd.empty() && cmd.back() != '\n') cmd += '\n';
  return "tick_panel = tick_panel + 1\nif (!tick_probing) {\n" + set + "}\n" + cmd + "if (tick_probing) {\n" + keep +
         "}\n";
}

// ---------------------------------------------------------------------------------------
// the three terminals of every figure

std::string figure_terminals(const std::string& name, FigureSize size, const std::string& plot,
                             const std::string& after_svg) {
  // the fonts in points at the printed size in every file; a line width of 1 is 1 pt
  // (pdfcairo's unit is half a point; the PNG scales lines and points from 72 to
  // kPngDpi). The cairo terminals set text by pango, which takes a font's points at
  // kPangoFontDpi to the inch, a third larger than the SVG's: their fontscale brings
  // the text back to the SVG's size, so that the three files are one layout
  constexpr double kPangoFontDpi = 96.0;
  const std::string font = fmt::format("font 'DejaVu Sans,{}' noenhanced", kFontPt);
  const double png_scale = kPngDpi / 72.0, png_font_scale = kPngDpi / kPangoFontDpi;
  // every file from the same state: the shared settings, then the figure's own
  const std::string fresh = std::string("reset\n") + kCommonSettings + "tick_panel = 0\n";
  const std::string svg = fmt::format("set terminal svg size {},{} fixed {} background rgb 'white'\n",
                                      svg_units(size.width_in), svg_units(size.height_in), font);
  // the probe for the tick steps (with_tick_rule), in the SVG's units, then the files
  std::string s = fresh + "tick_probing = 1\n";
  for (const char* a : {"x", "x_lo", "x_hi", "y", "y_lo", "y_hi", "y2"}) s += fmt::format("array tick_{}[64]\n", a);
  s += svg + fmt::format("set output {}\n", gp_quote(name + ".probe.svg"));
  s += plot + "unset output\ntick_probing = 0\n" + fresh;
  s += svg + fmt::format("set output {}\n", gp_quote(name + ".svg"));
  s += plot + after_svg + "unset output\n" + fresh;
  s += fmt::format("set terminal pdfcairo size {}in,{}in {} fontscale {} linewidth 2 background rgb 'white'\n"
                   "set output {}\n",
                   gp_number(size.width_in), gp_number(size.height_in), font, gp_number(72.0 / kPangoFontDpi),
                   gp_quote(name + ".pdf"));
  s += plot + "unset output\n" + fresh;
  s += fmt::format(
      "set terminal pngcairo size {},{} {} fontscale {} linewidth {} pointscale {} background rgb 'white'\n"
      "set output {}\n",
      png_pixels(size.width_in), png_pixels(size.height_in), font, gp_number(png_font_scale), gp_number(png_scale),
      gp_number(png_scale), gp_quote(name + ".png"));
  s += plot + "unset output\n";
  return s;
}

namespace {

// the CRC of PNG chunks (ISO 3309, the PNG spec's annex D)
std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (const char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = c & 1u ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}

std::string be32(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 0xff), char((v >> 8) & 0xff), char(v & 0xff)};
}

}  // namespace

std::string png_with_resolution(const std::string& png, int dpi) {
  // signature (8), IHDR (4 + 4 + 13 + 4): the pHYs chunk goes right after
  constexpr std::size_t kAfterIhdr = 8 + 25;
  if (png.size() < kAfterIhdr || png.compare(12, 4, "IHDR") != 0) return png;
  const auto per_metre = static_cast<std::uint32_t>(std::lround(dpi / 0.0254));
  const std::string body = "pHYs" + be32(per_metre) + be32(per_metre) + std::string(1, '\x01');
  std::string rest = png.substr(kAfterIhdr);
  if (rest.size() >= 8 && rest.compare(4, 4, "pHYs") == 0) rest = rest.substr(12 + 9);  // gnuplot's own
  return png.substr(0, kAfterIhdr) + be32(9) + body + be32(crc32(body)) + rest;
}

FigureFiles read_figure_files(const std::filesystem::path& dir, const std::string& name, const std::string& program) {
  FigureFiles f{read_file_bytes(dir / (name + ".svg")), read_file_bytes(dir / (name + ".pdf")),
                read_file_bytes(dir / (name + ".png"))};
  if (f.svg.empty() || f.pdf.empty() || f.png.empty())
    throw InputError("gnuplot", "program", program,
                     "did not write " + name + ".svg/.pdf/.png:\n  " + gnuplot_messages(dir));
  f.png = png_with_resolution(f.png, kPngDpi);
  return f;
}

namespace {

// ---------------------------------------------------------------------------------------
// the script

// the plot command of one figure, its data in the datablock `block`; a path's support
// polygon (FigureSpec::support_polygon) in the datablock `polygon`, after its curves
std::string plot_command(const FigureSpec& f, const std::string& block, std::size_t points,
                         const std::string& polygon = "") {
  std::vector<std::string> parts;
  if (f.path) {
    // pairs of columns (x, y); a circle at the start, a square at the end
    for (std::size_t s = 0; s + 1 < f.series.size(); s += 2) {
      const std::size_t cx = s + 1, cy = s + 2;
      parts.push_back(fmt::format("{} using {}:{} with lines lt {} title {}", block, cx, cy,
                                  s / 2 + 1, gp_quote(f.series[s].label)));
    }
    if (!polygon.empty()) parts.push_back(polygon + " using 1:2 with lines lt -1 lw 2 title 'supports'");
    for (std::size_t s = 0; s + 1 < f.series.size(); s += 2) {
      parts.push_back(fmt::format("{} every ::0::0 using {}:{} with points pt 7 ps 1.4 lt {} notitle",
                                  block, s + 1, s + 2, s / 2 + 1));
      parts.push_back(fmt::format("{} every ::{}::{} using {}:{} with points pt 5 ps 1.4 lt {} notitle",
                                  block, points - 1, points - 1, s + 1, s + 2, s / 2 + 1));
    }
    parts.push_back(fmt::format("{} every ::0::0 using (0):(0) with points pt 6 ps 2 lw 2 "
                                "lc rgb '#333333' title {}", block, gp_quote(f.origin)));
    parts.push_back("NaN with points pt 7 ps 1.4 lc rgb '#333333' title 'start'");
    parts.push_back("NaN with points pt 5 ps 1.4 lc rgb '#333333' title 'end'");
  } else {
    for (std::size_t s = 0; s < f.series.size(); ++s)
      parts.push_back(fmt::format("{} using 1:{} with lines lt {} title {}", block, s + 2,
                                  f.series[s].line ? f.series[s].line : int(s) + 1,
                                  gp_quote(f.series[s].label)));
  }
  std::string cmd = "plot ";
  for (std::size_t i = 0; i < parts.size(); ++i) cmd += (i ? ", \\\n     " : "") + parts[i];
  return cmd + "\n";
}

// what fits across a one-column figure: characters of a title line, of a legend
// entry in a two-column legend (DejaVu Sans at kTitleFontPt, kFontPt; gnuplot centres
// the legend on the plot area, which the y axis's labels push right: two columns of
// entries, each with its sample, fit in the 252 pt when an entry has at most 15)
constexpr std::size_t kTitleChars = 44, kTwoColumnKeyChars = 15;

// characters of UTF-8 text
std::size_t utf8_length(const std::string& s) {
  return std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xc0) != 0x80; });
}

// `text` broken at spaces into lines of at most `width` characters (a longer word alone)
std::vector<std::string> wrapped(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (!lines.empty() && utf8_length(lines.back()) + 1 + utf8_length(w) <= width)
      lines.back() += " " + w;
    else
      lines.push_back(w);
  }
  return lines;
}

// the CSV columns of the valve-instant rule: the openings, then the flows
constexpr std::array<const char*, 6> kValveColumns = {"opening1", "opening2", "opening3", "flow1", "flow2", "flow3"};

// a figure's y range from the samples outside the valve instants, in the axis unit,
// and the instants' values beyond it (time, value)
struct MotionRange {
  double lo = INFINITY, hi = -INFINITY;
  std::vector<std::pair<double, double>> clipped;
};

// the unit of an axis label "pressure [MPa]": "MPa"
std::string axis_unit(const std::string& label) {
  const std::size_t a = label.rfind('['), b = label.rfind(']');
  return a != std::string::npos && b != std::string::npos && b > a ? label.substr(a + 1, b - a - 1) : "";
}

MotionRange motion_range(const RunOutputs& run, const FigureSpec& f, const std::vector<bool>& instant) {
  MotionRange r;
  for (const SeriesSpec& s : f.series)
    for (std::size_t i = 0; i < run.rows; ++i) {
      const double v = run.column(s.column)[i] * s.scale;
      if (!instant[i] && std::isfinite(v)) r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
    }
  const double pad = 0.06 * (r.hi - r.lo);
  const std::vector<double>& time = run.column("time");
  for (std::size_t i = 0; i < run.rows; ++i) {
    if (!instant[i]) continue;
    double beyond = NAN;
    for (const SeriesSpec& s : f.series) {
      const double v = run.column(s.column)[i] * s.scale;
      if ((v > r.hi + pad || v < r.lo - pad) && !(std::abs(v) <= std::abs(beyond))) beyond = v;
    }
    if (std::isfinite(beyond)) r.clipped.push_back({time[i], beyond});
  }
  return r;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// the figures

const std::vector<FigureSpec>& all_figure_specs() {
  constexpr double kMPa = 1e-6, kLitresPerMinute = 6e4, kKiloJoule = 1e-3, kKilo = 1e-3;  // per SI unit
  static const std::vector<FigureSpec> specs = {
      {"fig3_angles", "Fig. 3: angles of the jib sections", "time t [s]", "angle [rad]", "time",
       {{"alpha", "α, first section", 1.0}, {"beta", "β, second section", 1.0}}, false, true, ""},
      {"fig4_rod_speeds", "Fig. 4: rod speeds of the cylinders", "time t [s]", "rod speed [m/s]",
       "time",
       {{"u1_dot", "dU1/dt, cylinder 1", 1.0},
        {"u2_dot", "dU2/dt, cylinder 2", 1.0},
        {"u3_dot", "dU3/dt, telescope", 1.0}},
       false, false, ""},
      {"fig5_angular_speeds", "Fig. 5: angular speeds of the jib sections", "time t [s]",
       "angular speed [rad/s]", "time",
       {{"alpha_dot", "dα/dt, first section", 1.0}, {"beta_dot", "dβ/dt, second section", 1.0}},
       false, false, ""},
      {"fig6_pressures", "Fig. 6: working-chamber pressures", "time t [s]", "pressure [MPa]", "time",
       {{"p1", "p1, cylinder 1", 1e-6}, {"p2", "p2, cylinder 2", 1e-6}, {"p3", "p3, telescope", 1e-6}},
       false, false, "", false, true},
      {"fig7_cargo_angle", "Fig. 7: cargo rope angle from the vertical", "time t [s]", "ν [rad]",
       "time", {{"nu", "ν, cargo", 1.0}}, false, true, ""},
      {"cargo_path", "Path of the cargo and the boom tip", "horizontal x from the pivot O [m]",
       "height y above the pivot O [m]", "cargo_x",
       {{"cargo_x", "cargo", 1.0}, {"cargo_y", "", 1.0}, {"tip_x", "boom tip", 1.0}, {"tip_y", "", 1.0}},
       true, false, ""},
      // the tip law (docs/CONTROL.md): only a run with the commanded tip has them
      {"tip_path", "Boom-tip path: commanded and actual", "horizontal x from the pivot O [m]",
       "height y above the pivot O [m]", "tip_x",
       {{"tip_x_command", "commanded", 1.0}, {"tip_y_command", "", 1.0},
        {"tip_x", "boom tip", 1.0}, {"tip_y", "", 1.0}},
       true, false, "", true},
      {"tip_error", "Boom-tip error: distance from the commanded tip", "time t [s]", "tip error [mm]", "time",
       {{"tip_error", "tip error", 1e3}}, false, false, "", true},
      {"outreach", "Outreach: horizontal distance from the column axis", "time t [s]",
       "outreach [m]", "time", {{"cargo_x", "cargo", 1.0}, {"tip_x", "boom tip", 1.0}}, false, false, ""},
      // the compressible model's chambers (docs/MODEL.md §18): a colour per cylinder,
      // A (cap side) solid, B (rod side) dashed, relief dotted
      {"chamber_pressures", "Chamber pressures, A cap side, B rod side", "time t [s]",
       "pressure [MPa]", "time",
       {{"pA1", "pA1", kMPa, false, 1}, {"pB1", "pB1", kMPa, false, 5},
        {"pA2", "pA2", kMPa, false, 2}, {"pB2", "pB2", kMPa, false, 6},
        {"pA3", "pA3", kMPa, false, 3}, {"pB3", "pB3", kMPa, false, 7}},
       false, false, "compressible", false, true},
      {"valve_flows", "Valve flows into the chambers and relief flows", "time t [s]",
       "flow [L/min]", "time",
       {{"QA1", "QA1", kLitresPerMinute, false, 1}, {"QB1", "QB1", kLitresPerMinute, false, 5},
        {"QA2", "QA2", kLitresPerMinute, false, 2}, {"QB2", "QB2", kLitresPerMinute, false, 6},
        {"QA3", "QA3", kLitresPerMinute, false, 3}, {"QB3", "QB3", kLitresPerMinute, false, 7},
        {"relief1", "relief 1", kLitresPerMinute, false, 8},
        {"relief2", "relief 2", kLitresPerMinute, false, 9},
        {"relief3", "relief 3", kLitresPerMinute, false, 10}},
       false, false, "compressible"},
      // the energy account (docs/MODEL.md §19); the work, dashed, lies on the crane's
      // gain, a broad pale line, when the mechanical balance closes
      {"energy", "Energy since the start", "time t [s]", "energy [kJ]", "time",
       {{"energy_supplied", "hydraulic input (supply − tank)", kKiloJoule},
        {"energy_dissipated", "dissipated", kKiloJoule},
        {"energy", "crane's gain (kinetic + potential)", kKiloJoule, true, 11},
        {"work", "work of the cylinders", kKiloJoule}},
       false, false, ""},
      // the slewing crane (docs/MODEL.md Part III): only a run of it has them; the drive's
      // torque, a broad pale line, differs from the bearing's by the column's inertia J0
      // times the slew's acceleration
      {"slew_angle", "Slew angle of the column", "time t [s]", "slew angle φ [rad]", "time",
       {{"phi", "φ, slew", 1.0}}, false, true, "", false, false, ColumnGroup::slewing},
      {"rope_angles", "Cargo swing in and out of the boom plane", "time t [s]", "angle [rad]", "time",
       {{"rope_angle", "rope angle from the vertical", 1.0},
        {"nu", "ν, in the boom plane", 1.0},
        {"psi", "ψ, out of the boom plane", 1.0}},
       false, true, "", false, false, ColumnGroup::slewing},
      {"slewing_torque", "Slewing torque: slew drive and bearing", "time t [s]", "torque [kN m]", "time",
       {{"torque_slew", "slew drive", kKilo, false, 11}, {"bearing_slewing_torque", "bearing, from jib and cargo", kKilo}},
       false, false, "", false, true, ColumnGroup::slewing},
      {"bearing_moments", "Moments on the slewing bearing", "time t [s]", "moment [kN m]", "time",
       {{"bearing_tilting_moment", "tilting, in the boom plane", kKilo},
        {"bearing_lateral_moment", "across the boom plane", kKilo}},
       false, false, "", false, true, ColumnGroup::slewing},
      {"top_path", "Top view: path of the cargo and the boom tip", "x, world [m]", "y, world [m]",
       "cargo_world_x",
       {{"cargo_world_x", "cargo", 1.0}, {"cargo_world_y", "", 1.0},
        {"tip_world_x", "boom tip", 1.0}, {"tip_world_y", "", 1.0}},
       true, false, "", false, false, ColumnGroup::slewing, "slewing axis"},
      // the vehicle (docs/MODEL.md Part IV): seen from above, the support polygon and the
      // path of the machine's centre of gravity at rest (T13), inside the polygon while
      // the machine stands statically; the margin against tipping, below 1 it tips
      {"vehicle_top", "Top view: supports and centre of gravity", "x, world [m]", "y, world [m]", "machine_cg_x",
       {{"machine_cg_x", "machine's cg", 1.0}, {"machine_cg_y", "", 1.0}},
       true, false, "", false, false, ColumnGroup::vehicle, "slewing axis", true},
      {"stability_margin", "Stability margin against tipping", "time t [s]", "stability margin [1]", "time",
       {{"stability_margin", "stabilising over overturning moment, least over the edges", 1.0}},
       false, false, "", false, true, ColumnGroup::vehicle},
      // the load-sensing supply (docs/MODEL.md Part V): the pump line and the sections
      {"pump", "Load-sensing pump: pressure of the pump line", "time t [s]", "pressure [MPa]", "time",
       {{"pump_pressure", "pump line p_P", kMPa}},
       false, false, "compressible", false, false, ColumnGroup::load_sensing},
      {"section_flows", "Valve sections: demanded and granted flow", "time t [s]", "flow [L/min]", "time",
       {{"flow_demand1", "demand 1", kLitresPerMinute, false, 5}, {"flow_granted1", "granted 1", kLitresPerMinute, false, 1},
        {"flow_demand2", "demand 2", kLitresPerMinute, false, 6}, {"flow_granted2", "granted 2", kLitresPerMinute, false, 2},
        {"flow_demand3", "demand 3", kLitresPerMinute, false, 7}, {"flow_granted3", "granted 3", kLitresPerMinute, false, 3}},
       false, false, "compressible", false, false, ColumnGroup::load_sensing},
  };
  return specs;
}

bool run_has_group(const RunOutputs& run, ColumnGroup group) {
  switch (group) {
    case ColumnGroup::planar: return true;
    case ColumnGroup::slewing: return slewing_run(run);
    case ColumnGroup::vehicle: return run.has_column("stability_margin");
    case ColumnGroup::load_sensing: return run.has_column("pump_pressure");
    case ColumnGroup::counterbalance:
      return run.has_column("cb_opening1") || run.has_column("cb_opening2") || run.has_column("cb_opening3");
  }
  return false;
}

bool slewing_run(const RunOutputs& run) {
  return std::all_of(kSlewingReportColumns.begin(), kSlewingReportColumns.end(),
                     [&](const char* c) { return run.has_column(c); });
}

bool under_tip_law(const RunOutputs& run) {
  for (const char* c : {"tip_x_command", "tip_y_command", "tip_error"}) {
    if (!run.has_column(c)) return false;
    const std::vector<double>& v = run.column(c);
    if (std::none_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) return false;
  }
  return true;
}

std::vector<FigureSpec> report_figure_specs(const RunOutputs& run) {
  auto drawable = [&](const SeriesSpec& s) {
    if (!run.has_column(s.column)) return false;
    const std::vector<double>& v = run.column(s.column);
    return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  const bool tip_law = under_tip_law(run);
  std::vector<FigureSpec> out;
  for (const FigureSpec& f : all_figure_specs())
    if ((f.model.empty() || f.model == run.hydraulics_model) && (!f.tip_law_only || tip_law) &&
        run_has_group(run, f.group) && std::all_of(f.series.begin(), f.series.end(), drawable))
      out.push_back(f);
  return out;
}

std::vector<std::size_t> thin_for_plot(const std::vector<const std::vector<double>*>& series,
                                       std::size_t max_points) {
  const std::size_t n = series.empty() ? 0 : series.front()->size();
  std::vector<std::size_t> keep;
  if (n <= max_points || series.empty()) {
    keep.resize(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = i;
    return keep;
  }

  // per bucket, where each series is lowest and highest
  const std::size_t buckets = std::max<std::size_t>(1, max_points / (2 * series.size()));
  keep.push_back(0);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
    std::vector<std::size_t> picks;
    for (const std::vector<double>* s : series) {
      std::size_t i_min = lo, i_max = lo;
      for (std::size_t i = lo; i < hi; ++i) {
        const double v = (*s)[i];
        if (std::isnan(v)) continue;
        if (std::isnan((*s)[i_min]) || v < (*s)[i_min]) i_min = i;
        if (std::isnan((*s)[i_max]) || v > (*s)[i_max]) i_max = i;
      }
      picks.push_back(i_min);
      picks.push_back(i_max);
    }
    std::sort(picks.begin(), picks.end());
    for (std::size_t i : picks)
      if (i != keep.back()) keep.push_back(i);
  }
  if (keep.back() != n - 1) keep.push_back(n - 1);
  return keep;
}

std::vector<Figure> make_figures(const RunOutputs& run, const FigureOptions& options) {
  const std::vector<FigureSpec> specs = report_figure_specs(run);
  const std::string program = gnuplot_program(options.gnuplot);
  const TemporaryDirectory temp(options.work_dir, ".figures.tmp");

  // the time range of every time plot
  const std::vector<double>& time = run.column("time");
  double t0 = time.front(), t1 = time.back();
  if (!(t1 > t0)) t0 -= 0.5, t1 += 0.5;

  std::string script = "# jibsim report figures, generated; data inline\n";
  script += kCommonSettings;
  std::vector<std::size_t> points(specs.size());

  // the thinned data of each figure as a datablock
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const FigureSpec& f = specs[k];
    std::vector<const std::vector<double>*> cols;
    if (!f.path) cols.push_back(&run.column(f.x_column));
    for (const SeriesSpec& s : f.series) cols.push_back(&run.column(s.column));
    std::vector<const std::vector<double>*> thinned_by(cols.begin() + (f.path ? 0 : 1), cols.end());
    const std::vector<std::size_t> keep = thin_for_plot(thinned_by, options.max_points);
    points[k] = keep.size();

    // per column the factor to the axis unit and what is subtracted first
    std::vector<double> scale(cols.size(), 1.0), origin(cols.size(), 0.0);
    for (std::size_t c = f.path ? 0 : 1; c < cols.size(); ++c) {
      const SeriesSpec& s = f.series[f.path ? c : c - 1];
      scale[c] = s.scale;
      if (!s.from_start) continue;
      const auto first = std::find_if(cols[c]->begin(), cols[c]->end(), [](double x) { return std::isfinite(x); });
      if (first != cols[c]->end()) origin[c] = *first;
    }
    script += fmt::format("$d{} << EOD\n", k);
    auto it = std::back_inserter(script);
    for (std::size_t i : keep) {
      for (std::size_t c = 0; c < cols.size(); ++c) {
        const double v = ((*cols[c])[i] - origin[c]) * scale[c];
        fmt::format_to(it, "{}{}", c ? " " : "", gp_number(v));
      }
      script += '\n';
    }
    script += "EOD\n";
  }

  // the samples at a valve instant (measures.hpp's rule, from the CSV's openings and
  // flows; none when an older CSV lacks them)
  std::vector<bool> instant(run.rows, false);
  if (std::all_of(kValveColumns.begin(), kValveColumns.end(), [&](const char* c) { return run.has_column(c); }))
    for (std::size_t i = 0; i < run.rows; ++i) {
      Sample m{};
      for (int v = 0; v < 3; ++v) {
        m.opening[v] = run.column(kValveColumns[v])[i];
        m.flow[v] = run.column(kValveColumns[v + 3])[i];
      }
      instant[i] = at_valve_instant(m);
    }

  // each figure as SVG (then its plot area is printed), PDF and PNG
  const std::string title_tail = "scenario " + run.scenario_name;
  script += "set print 'areas.txt'\n";
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const FigureSpec& f = specs[k];
    std::string plot;
    std::vector<std::string> title = wrapped(f.caption, kTitleChars);
    title.push_back(title_tail);
    plot += fmt::format("set title {} font ',{}'\n", gp_quote_lines(title), kTitleFontPt);
    // a legend of long entries in one column, else in two
    std::size_t longest = 0;
    for (const SeriesSpec& sr : f.series) longest = std::max(longest, utf8_length(sr.label));
    if (longest > kTwoColumnKeyChars) plot += "set key maxrows 8\n";
    plot += fmt::format("set xlabel {}\nset ylabel {}\n", gp_quote(f.x_label), gp_quote(f.y_label));
    if (f.path) {
      plot += "set size ratio -1\nset autoscale xfix\nset autoscale yfix\n";
      plot += "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
    } else {
      plot += fmt::format("set xrange [{}:{}]\n", gp_number(t0), gp_number(t1));
      plot += "set offsets 0, 0, graph 0.04, graph 0.04\n";
    }
    std::string extra;
    if (f.scale_to_motion) {
      const MotionRange r = motion_range(run, f, instant);
      if (r.hi > r.lo) {
        const double pad = 0.06 * (r.hi - r.lo);
        plot += fmt::format("set offsets 0, 0, 0, 0\nset yrange [{}:{}]\n", gp_number(r.lo - pad), gp_number(r.hi + pad));
        // the jumps beyond the axis: a triangle at its edge, in the legend with the largest
        if (!r.clipped.empty()) {
          script += fmt::format("$clip{} << EOD\n", k);
          double largest = 0.0;
          for (const auto& [t, v] : r.clipped) {
            script += fmt::format("{} {}\n", gp_number(t), gp_number(v > r.hi ? r.hi + pad : r.lo - pad));
            if (std::abs(v) > std::abs(largest)) largest = v;
          }
          script += "EOD\n";
          // the largest jump's value beside its mark, inside the plot's top (bottom) edge
          const auto at = std::find_if(r.clipped.begin(), r.clipped.end(),
                                       [&](const auto& c) { return c.second == largest; });
          plot += fmt::format("set label {} at first {}, graph {} offset 1.2,{} left font ',{}' front\n",
                              gp_quote(fmt::format("{:.3g} {}", largest, axis_unit(f.y_label))), gp_number(at->first),
                              largest > r.hi ? 1 : 0, largest > r.hi ? -0.6 : 0.6, kFontPt - 1);
          extra = fmt::format(", \\\n     $clip{} using 1:2 with points pt {} ps 1.4 lc rgb '#222222' "
                              "title 'clipped jump'",
                              k, largest > r.hi ? 9 : 11);
        }
      }
    }
    // the support polygon with the path, closed, each support's number inside its corner
    std::string polygon;
    if (f.support_polygon && !run.supports.empty()) {
      polygon = fmt::format("$polygon{}", k);
      const std::vector<std::array<double, 2>>& s = run.supports;
      double cx = 0.0, cy = 0.0;
      for (const std::array<double, 2>& p : s) cx += p[0] / double(s.size()), cy += p[1] / double(s.size());
      script += polygon + " << EOD\n";
      for (std::size_t i = 0; i <= s.size(); ++i)
        script += fmt::format("{} {}\n", gp_number(s[i % s.size()][0]), gp_number(s[i % s.size()][1]));
      script += "EOD\n";
      for (std::size_t i = 0; i < s.size(); ++i) {
        const double dx = cx - s[i][0], dy = cy - s[i][1], d = std::hypot(dx, dy);
        plot += fmt::format("set label {} at first {}, first {} center offset {}, {} font ',{}' front\n",
                            gp_quote(std::to_string(i)), gp_number(s[i][0]), gp_number(s[i][1]),
                            gp_number(1.3 * dx / d), gp_number(1.3 * dy / d), kFontPt);
      }
    }
    if (f.degrees_on_y2)
      plot += "set link y2 via y*180/pi inverse y*pi/180\nset y2tics\nset my2tics\nset y2label 'angle [deg]'\n";
    std::string cmd = plot_command(f, fmt::format("$d{}", k), points[k], polygon);
    cmd.insert(cmd.size() - 1, extra);
    plot += with_tick_rule(cmd, kTickX | kTickY | (f.degrees_on_y2 ? kTickY2 : 0u));
    const std::string areas = fmt::format(
        "print sprintf('{} %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g', GPVAL_X_MIN, "
        "GPVAL_X_MAX, GPVAL_Y_MIN, GPVAL_Y_MAX, GPVAL_TERM_XMIN, GPVAL_TERM_XMAX, "
        "GPVAL_TERM_YMIN, GPVAL_TERM_YMAX)\n",
        f.id);
    script += figure_terminals(f.id, kOneColumn, plot, areas);
  }
  script += "set print\n";

  run_gnuplot(program, temp.path(), "figures.gp", script);

  // the plot areas: svg y counts from the top, gnuplot's terminal y from the bottom
  std::map<std::string, PlotArea> areas;
  std::istringstream in(read_file_bytes(temp.path() / "areas.txt"));
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string id;
    double x0, x1, y0, y1, tx0, tx1, ty0, ty1;
    if (ls >> id >> x0 >> x1 >> y0 >> y1 >> tx0 >> tx1 >> ty0 >> ty1)
      areas[id] = {x0, x1, y0, y1, tx0, tx1, kSvgHeight - ty1, kSvgHeight - ty0};
  }

  // the files gnuplot wrote
  std::vector<Figure> figures;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    Figure fig;
    fig.spec = specs[k];
    FigureFiles files = read_figure_files(temp.path(), specs[k].id, program);
    if (!areas.count(specs[k].id))
      throw InputError("gnuplot", "program", program,
                       "did not report the plot area of " + specs[k].id + ":\n  " + gnuplot_messages(temp.path()));
    fig.svg = std::move(files.svg);
    fig.pdf = std::move(files.pdf);
    fig.png = std::move(files.png);
    fig.area = areas[specs[k].id];
    fig.points = points[k];
    figures.push_back(std::move(fig));
  }
  return figures;
}

}  // namespace jibsim::report
