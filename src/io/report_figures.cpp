// report_figures.cpp - writes one gnuplot script with the thinned data inline,
// runs gnuplot on it in a private temporary directory (no shell), and reads back
// the SVG and PNG files and the plot areas gnuplot reports.
#include "io/report_figures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "jibsim/error.hpp"
#include "io/external_program.hpp"

namespace jibsim::io {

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

std::string gp_number(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "NaN"; }

// the settings every figure shares; they come back after each `reset`
const char* const kCommonSettings = R"gp(set encoding utf8
set style line 100 lc rgb '#c4c4c4' lw 1 dt 1
set grid xtics ytics back ls 100
set border lw 1.2
set key outside bottom center horizontal noopaque samplen 2.5 spacing 1.2 width 1
set linetype 1 lc rgb '#0072b2' lw 2
set linetype 2 lc rgb '#d55e00' lw 2
set linetype 3 lc rgb '#009e73' lw 2
set linetype 4 lc rgb '#222222' lw 1.5 dt (7,5)
set linetype 5 lc rgb '#0072b2' lw 2 dt 2
set linetype 6 lc rgb '#d55e00' lw 2 dt 2
set linetype 7 lc rgb '#009e73' lw 2 dt 2
set linetype 8 lc rgb '#56b4e9' lw 3 dt 3
set linetype 9 lc rgb '#e69f00' lw 3 dt 3
set linetype 10 lc rgb '#7fd8b4' lw 3 dt 3
set linetype 11 lc rgb '#8fd6bd' lw 6
set tics out nomirror
set mxtics
set mytics
set format y '%g'
)gp";

namespace {

// ---------------------------------------------------------------------------------------
// the script

// the plot command of one figure, its data in the datablock `block`
std::string plot_command(const FigureSpec& f, const std::string& block, std::size_t points) {
  std::vector<std::string> parts;
  if (f.path) {
    // pairs of columns (x, y); a circle at the start, a square at the end
    for (std::size_t s = 0; s + 1 < f.series.size(); s += 2) {
      const std::size_t cx = s + 1, cy = s + 2;
      parts.push_back(fmt::format("{} using {}:{} with lines lt {} title {}", block, cx, cy,
                                  s / 2 + 1, gp_quote(f.series[s].label)));
    }
    for (std::size_t s = 0; s + 1 < f.series.size(); s += 2) {
      parts.push_back(fmt::format("{} every ::0::0 using {}:{} with points pt 7 ps 1.4 lt {} notitle",
                                  block, s + 1, s + 2, s / 2 + 1));
      parts.push_back(fmt::format("{} every ::{}::{} using {}:{} with points pt 5 ps 1.4 lt {} notitle",
                                  block, points - 1, points - 1, s + 1, s + 2, s / 2 + 1));
    }
    parts.push_back(fmt::format("{} every ::0::0 using (0):(0) with points pt 6 ps 2 lw 2 "
                                "lc rgb '#333333' title 'pivot O'", block));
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

// a round step (1, 2 or 5 times a power of ten) for about six degree tics over the
// figure's series; gnuplot's own choice for a linked axis follows the radian tics
double degree_tick_step(const RunOutputs& run, const FigureSpec& f) {
  double lo = INFINITY, hi = -INFINITY;
  for (const SeriesSpec& s : f.series)
    for (const double v : run.column(s.column))
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const double span = hi > lo ? (hi - lo) * 180.0 / M_PI : 1.0;
  const double raw = span / 6.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw) return m * decade;
  return 10.0 * decade;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// the figures

const std::vector<FigureSpec>& all_figure_specs() {
  constexpr double kMPa = 1e-6, kLitresPerMinute = 6e4, kKiloJoule = 1e-3;  // per SI unit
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
       false, false, ""},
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
       true, false, ""},
      {"tip_error", "Boom-tip error: distance from the commanded tip", "time t [s]", "tip error [mm]", "time",
       {{"tip_error", "tip error", 1e3}}, false, false, ""},
      {"outreach", "Outreach: horizontal distance from the column axis", "time t [s]",
       "outreach [m]", "time", {{"cargo_x", "cargo", 1.0}, {"tip_x", "boom tip", 1.0}}, false, false, ""},
      // the compressible model's chambers (docs/HYDRAULICS.md §5): a colour per cylinder,
      // A (cap side) solid, B (rod side) dashed, relief dotted
      {"chamber_pressures", "Chamber pressures, A cap side, B rod side", "time t [s]",
       "pressure [MPa]", "time",
       {{"pA1", "pA1", kMPa, false, 1}, {"pB1", "pB1", kMPa, false, 5},
        {"pA2", "pA2", kMPa, false, 2}, {"pB2", "pB2", kMPa, false, 6},
        {"pA3", "pA3", kMPa, false, 3}, {"pB3", "pB3", kMPa, false, 7}},
       false, false, "compressible"},
      {"valve_flows", "Valve flows into the chambers and relief flows", "time t [s]",
       "flow [L/min]", "time",
       {{"QA1", "QA1", kLitresPerMinute, false, 1}, {"QB1", "QB1", kLitresPerMinute, false, 5},
        {"QA2", "QA2", kLitresPerMinute, false, 2}, {"QB2", "QB2", kLitresPerMinute, false, 6},
        {"QA3", "QA3", kLitresPerMinute, false, 3}, {"QB3", "QB3", kLitresPerMinute, false, 7},
        {"relief1", "relief 1", kLitresPerMinute, false, 8},
        {"relief2", "relief 2", kLitresPerMinute, false, 9},
        {"relief3", "relief 3", kLitresPerMinute, false, 10}},
       false, false, "compressible"},
      // the energy account (docs/HYDRAULICS.md §6); the work, dashed, lies on the crane's
      // gain, a broad pale line, when the mechanical balance closes
      {"energy", "Energy since the start", "time t [s]", "energy [kJ]", "time",
       {{"energy_supplied", "hydraulic input (supply − tank)", kKiloJoule},
        {"energy_dissipated", "dissipated", kKiloJoule},
        {"energy", "crane's gain (kinetic + potential)", kKiloJoule, true, 11},
        {"work", "work of the cylinders", kKiloJoule}},
       false, false, ""},
  };
  return specs;
}

std::vector<FigureSpec> report_figure_specs(const RunOutputs& run) {
  auto drawable = [&](const SeriesSpec& s) {
    if (!run.has_column(s.column)) return false;
    const std::vector<double>& v = run.column(s.column);
    return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  std::vector<FigureSpec> out;
  for (const FigureSpec& f : all_figure_specs())
    if ((f.model.empty() || f.model == run.hydraulics_model) &&
        std::all_of(f.series.begin(), f.series.end(), drawable))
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
      for (std::size_t c = 0; c < cols.size(); ++c)
        fmt::format_to(it, "{}{}", c ? " " : "", gp_number(((*cols[c])[i] - origin[c]) * scale[c]));
      script += '\n';
    }
    script += "EOD\n";
  }

  // each figure as SVG (then its plot area is printed) and as PNG
  const std::string title_tail = " — scenario " + run.scenario_name;
  script += "set print 'areas.txt'\n";
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const FigureSpec& f = specs[k];
    script += "reset\n";
    script += kCommonSettings;
    script += fmt::format(
        "set terminal svg size {},{} fixed font 'DejaVu Sans,13' noenhanced background rgb 'white'\n",
        kSvgWidth, kSvgHeight);
    script += fmt::format("set output {}\n", gp_quote(f.id + ".svg"));
    script += fmt::format("set title {} font ',15'\n", gp_quote(f.caption + title_tail));
    script += fmt::format("set xlabel {}\nset ylabel {}\n", gp_quote(f.x_label), gp_quote(f.y_label));
    if (f.path) {
      script += "set size ratio -1\nset autoscale xfix\nset autoscale yfix\n";
      script += "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
    } else {
      script += fmt::format("set xrange [{}:{}]\n", gp_number(t0), gp_number(t1));
      script += "set offsets 0, 0, graph 0.04, graph 0.04\n";
    }
    if (f.degrees_on_y2)
      script += fmt::format(
          "set link y2 via y*180/pi inverse y*pi/180\nset y2tics {}\nset my2tics\n"
          "set y2label 'angle [deg]'\n",
          gp_number(degree_tick_step(run, f)));
    script += plot_command(f, fmt::format("$d{}", k), points[k]);
    script += fmt::format(
        "print sprintf('{} %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g', GPVAL_X_MIN, "
        "GPVAL_X_MAX, GPVAL_Y_MIN, GPVAL_Y_MAX, GPVAL_TERM_XMIN, GPVAL_TERM_XMAX, "
        "GPVAL_TERM_YMIN, GPVAL_TERM_YMAX)\n",
        f.id);
    script += "unset output\n";
    script += fmt::format(
        "set terminal pngcairo size {},{} font 'DejaVu Sans,12' noenhanced background rgb 'white'\n",
        kPngWidth, kPngHeight);
    script += fmt::format("set output {}\nreplot\nunset output\n", gp_quote(f.id + ".png"));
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
    fig.svg = read_file_bytes(temp.path() / (specs[k].id + ".svg"));
    fig.png = read_file_bytes(temp.path() / (specs[k].id + ".png"));
    if (fig.svg.empty() || fig.png.empty() || !areas.count(specs[k].id))
      throw InputError("gnuplot", "program", program,
                       "did not write " + specs[k].id + ".svg/.png:\n  " + gnuplot_messages(temp.path()));
    fig.area = areas[specs[k].id];
    fig.points = points[k];
    figures.push_back(std::move(fig));
  }
  return figures;
}

}  // namespace jibsim::io
