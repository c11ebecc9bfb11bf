// chart_output.cpp - CSV tables and gnuplot figures of the charts (chart_output.hpp).
#include "jibsim/report/chart_output.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "jibsim/report/external_program.hpp"
#include "jibsim/report/report_figures.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"

namespace jibsim::report {

namespace {

// the header line of a table from (name, unit) pairs
std::string header(std::initializer_list<std::pair<const char*, const char*>> columns) {
  std::string out;
  for (const auto& [name, unit] : columns) out += (out.empty() ? "" : ",") + unit_header(name, unit);
  return out + "\n";
}

// a cylinder's number 1-3 as a CSV field, empty for none
std::string cylinder_field(int i) { return i < 0 ? std::string() : std::to_string(i + 1); }

// a figure's script in two parts: the data (datablocks, contour tables) and the plot
// commands, which run once for the SVG and once for the PNG
struct FigureScript {
  std::string data, plot;
};

// the height of one panel of a chart [in]; the charts are two columns wide
constexpr double kPanelHeight = 2.6;

// runs the script for NAME.svg, .pdf and .png (`rows` panels) in a private directory
// under work_dir and returns the three files
ChartFigure draw(const FigureScript& f, const std::string& name, int rows, const std::string& gnuplot,
                 const std::string& work_dir) {
  const std::string program = gnuplot_program(gnuplot);
  const TemporaryDirectory temp(work_dir, ".chart-figure");
  run_gnuplot(program, temp.path(), name + ".gp",
              f.data + figure_terminals(name, {kTwoColumn.width_in, rows * kPanelHeight}, f.plot));
  return read_figure_files(temp.path(), name, program);
}

}  // namespace

std::string pose_capacity_csv(const std::vector<PoseCapacity>& poses) {
  std::string out = header({{"alpha", "rad"}, {"beta", "rad"}, {"u3", "m"}, {"outreach", "m"}, {"height", "m"},
                            {"tip_x", "m"}, {"tip_y", "m"}, {"capacity", "kg"}, {"limiting_cylinder", "1"},
                            {"p1", "Pa"}, {"p2", "Pa"}, {"p3", "Pa"}, {"lifting_moment", "N m"},
                            {"dynamic_factor", "1"}});
  auto it = std::back_inserter(out);
  for (const PoseCapacity& p : poses)
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_number(p.alpha), csv_number(p.beta),
                   csv_number(p.u3), csv_number(p.outreach), csv_number(p.height), csv_number(p.tip_x),
                   csv_number(p.tip_y), csv_number(p.capacity), cylinder_field(p.limiting),
                   csv_number(p.pressure[0]), csv_number(p.pressure[1]), csv_number(p.pressure[2]),
                   csv_number(p.lifting_moment), csv_number(p.dynamic_factor));
  return out;
}

std::string load_chart_csv(const LoadChart& chart) {
  std::string out = header({{"u3", "m"}, {"outreach", "m"}, {"capacity", "kg"}, {"lifting_moment", "N m"},
                            {"limiting_cylinder", "1"}, {"alpha", "rad"}, {"beta", "rad"}, {"height", "m"}});
  auto it = std::back_inserter(out);
  for (std::size_t k = 0; k < chart.curves.size(); ++k)
    for (const EnvelopePoint& e : chart.curves[k]) {
      const PoseCapacity& p = chart.poses[e.pose];
      fmt::format_to(it, "{},{},{},{},{},{},{},{}\n", csv_number(chart.u3_values[k]), csv_number(p.outreach),
                     csv_number(p.capacity), csv_number(p.lifting_moment), cylinder_field(p.limiting),
                     csv_number(p.alpha), csv_number(p.beta), csv_number(p.height));
    }
  return out;
}

std::string range_outline_csv(const RangeChart& chart) {
  std::string out = header({{"point", "text"}, {"bound", "text"}, {"direction", "rad"}, {"distance", "m"},
                            {"x", "m"}, {"y", "m"}, {"alpha", "rad"}, {"beta", "rad"}, {"u3", "m"},
                            {"capacity", "kg"}});
  auto it = std::back_inserter(out);
  auto rows = [&](const char* point, const char* bound, const std::vector<OutlinePoint>& points) {
    for (const OutlinePoint& o : points) {
      const PoseCapacity& p = chart.load.poses[o.pose];
      fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{}\n", point, bound, csv_number(o.direction),
                     csv_number(o.distance), csv_number(o.x), csv_number(o.y), csv_number(p.alpha),
                     csv_number(p.beta), csv_number(p.u3), csv_number(p.capacity));
    }
  };
  rows("tip", "outer", chart.tip.outer);
  rows("tip", "inner", chart.tip.inner);
  rows("cargo", "outer", chart.cargo.outer);
  rows("cargo", "inner", chart.cargo.inner);
  return out;
}

std::string lever_chart_csv(const LeverChart& chart) {
  std::string out = header({{"cylinder", "1"}, {"coordinate", "rad or m"}, {"length", "m"},
                            {"lever_arm", "m/rad or 1"}, {"holding_force", "N"}, {"holding_pressure", "Pa"},
                            {"in_working_range", "1"}});
  auto it = std::back_inserter(out);
  for (int i = 0; i < 3; ++i)
    for (const LeverRow& r : chart.rows[i])
      fmt::format_to(it, "{},{},{},{},{},{},{}\n", i + 1, csv_number(r.q), csv_number(r.length),
                     csv_number(r.lever_arm), csv_number(r.force), csv_number(r.pressure), r.in_range ? 1 : 0);
  return out;
}

ChartFigure load_chart_figure(const LoadChart& chart, const std::string& title, const std::string& gnuplot,
                           const std::string& work_dir) {
  // the envelopes as datablocks: capacity [t] and moment [kN m] against outreach
  std::string script = "# jibsim load chart, generated; data inline\n";
  script += kCommonSettings;
  auto it = std::back_inserter(script);
  for (std::size_t k = 0; k < chart.curves.size(); ++k) {
    fmt::format_to(it, "$c{} << EOD\n", k);
    for (const EnvelopePoint& e : chart.curves[k])
      fmt::format_to(it, "{} {} {}\n", gp_number(e.outreach), gp_number(e.capacity * 1e-3),
                     gp_number(chart.poses[e.pose].lifting_moment * 1e-3));
    script += "EOD\n";
  }
  FigureScript f{script, ""};
  script.clear();
  script += "set multiplot layout 2,1 title " + gp_quote(title) + fmt::format(" font ',{}'\n", kTitleFontPt);
  // each curve holds its capacity out to its outreach: steps drawn first up, then across
  auto plot = [&](int column, const char* ylabel) {
    script += fmt::format("set xlabel 'outreach from the pivot O [m]'\nset ylabel {}\n", gp_quote(ylabel));
    script += "set yrange [0:*]\nplot ";
    for (std::size_t k = 0; k < chart.curves.size(); ++k)
      script += fmt::format("{}$c{} using 1:{} with fsteps lt {} title {}", k ? ", " : "", k, column, k % 10 + 1,
                            gp_quote(fmt::format("u3 = {:.3g} m", chart.u3_values[k])));
    script += "\n";
  };
  plot(2, "rated capacity [t]");
  plot(3, "lifting moment [kN m]");
  script += "unset multiplot\n";
  f.plot = script;
  return draw(f, "load_chart", 2, gnuplot, work_dir);
}

ChartFigure range_chart_figure(const RangeChart& chart, const std::string& title, const std::string& gnuplot,
                            const std::string& work_dir) {
  const LoadChart& load = chart.load;
  std::string script = "# jibsim working-range diagram, generated; data inline\n";
  script += kCommonSettings;
  auto it = std::back_inserter(script);
  // each outline closed: the outer bound by increasing direction, the inner back
  auto outline = [&](const char* name, const ReachOutline& o) {
    fmt::format_to(it, "${} << EOD\n", name);
    for (const OutlinePoint& p : o.outer) fmt::format_to(it, "{} {}\n", gp_number(p.x), gp_number(p.y));
    for (auto p = o.inner.rbegin(); p != o.inner.rend(); ++p)
      fmt::format_to(it, "{} {}\n", gp_number(p->x), gp_number(p->y));
    if (!o.outer.empty()) fmt::format_to(it, "{} {}\n", gp_number(o.outer[0].x), gp_number(o.outer[0].y));
    script += "EOD\n";
  };
  outline("tip", chart.tip);
  outline("cargo", chart.cargo);
  // the cargo positions and capacities [t] of the shortest and the longest extension
  // as meshes (one block per beta - alpha, alpha along it) for gnuplot's contours: the
  // layers between overlap them and would hide them
  const int na = load.grid.alpha_points, ng = load.grid.gamma_points;
  const std::size_t layers[2] = {0, load.u3_values.size() - 1};
  double largest = 0.0;
  for (const PoseCapacity& p : load.poses) largest = std::max(largest, p.capacity * 1e-3);
  for (int l = 0; l < 2; ++l) {
    fmt::format_to(it, "$m{} << EOD\n", l);
    for (int j = 0; j < ng; ++j) {
      for (int i = 0; i < na; ++i) {
        const PoseCapacity& p = load.poses[(layers[l] * ng + j) * na + i];
        fmt::format_to(it, "{} {} {}\n", gp_number(p.outreach), gp_number(p.height), gp_number(p.capacity * 1e-3));
      }
      script += "\n";
    }
    script += "EOD\n";
  }
  // contour levels at a round step, about eight below the largest capacity
  const double raw = std::max(largest / 8.0, 1e-3), decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / decade < 2 ? 2 * decade : raw / decade < 5 ? 5 * decade : 10 * decade;
  script += fmt::format("set view map\nunset surface\nset contour base\nset cntrparam linear\n"
                        "set cntrparam levels incremental {},{},{}\n",
                        gp_number(step), gp_number(step), gp_number(largest));
  for (int l = 0; l < 2; ++l) script += fmt::format("set table $c{0}\nsplot $m{0} using 1:2:3 with lines\nunset table\n", l);
  script += "unset contour\nset surface\n";
  FigureScript f{script, ""};
  script.clear();
  script += fmt::format("set title {} font ',{}'\nset size ratio -1\n", gp_quote(title), kTitleFontPt);
  script += "set xlabel 'x from the pivot O [m]'\nset ylabel 'y above the pivot O [m]'\n";
  script += "plot $tip using 1:2 with lines lt 1 lw 2 title 'boom tip reach', "
            "$cargo using 1:2 with lines lt 2 lw 2 title 'cargo reach'";
  const int contour_line[2] = {3, 9};
  for (int l = 0; l < 2; ++l)
    script += fmt::format(", $c{0} using 1:2 with lines lt {1} lw 1 title {2}, "
                          "$c{0} using 1:2:(sprintf('%g', $3)) every 50 with labels font ',7' tc lt {1} notitle",
                          l, contour_line[l],
                          gp_quote(fmt::format("capacity [t] at u3 = {:.3g} m", load.u3_values[layers[l]])));
  script += "\n";
  f.plot = script;
  return draw(f, "range_chart", 2, gnuplot, work_dir);
}

ChartFigure lever_chart_figure(const LeverChart& chart, const std::string& title, const std::string& gnuplot,
                            const std::string& work_dir) {
  std::string script = "# jibsim lever-arm chart, generated; data inline\n";
  script += kCommonSettings;
  auto it = std::back_inserter(script);
  // per cylinder: coordinate, |lever arm|, pressure [MPa], the pressure inside the working range
  for (int i = 0; i < 3; ++i) {
    fmt::format_to(it, "$l{} << EOD\n", i);
    for (const LeverRow& r : chart.rows[i])
      fmt::format_to(it, "{} {} {} {}\n", gp_number(r.q), gp_number(r.lever_arm), gp_number(r.pressure * 1e-6),
                     gp_number(r.in_range ? r.pressure * 1e-6 : NAN));
    script += "EOD\n";
  }
  FigureScript f{script, ""};
  script.clear();
  script += "set multiplot layout 3,1 title " + gp_quote(title) + fmt::format(" font ',{}'\n", kTitleFontPt);
  const char* xlabels[3] = {"alpha [rad]", "gamma = beta - alpha [rad]", "u3 [m]"};
  const char* arms[3] = {"dU1/dalpha [m/rad]", "dU2/dgamma [m/rad]", "dU3/du3 [-]"};
  for (int i = 0; i < 3; ++i) {
    script += "unset arrow\nunset label\n";
    // the lever-arm losses: cylinder 1 at both ends of alpha's range, cylinder 2's toggle
    if (i == 0)
      for (double a : chart.lever_loss_alpha)
        script += fmt::format("set arrow from {0}, graph 0 to {0}, graph 1 nohead lt 4\n", gp_number(a));
    if (i == 1 && std::isfinite(chart.toggle_gamma))
      script += fmt::format("set arrow from {0}, graph 0 to {0}, graph 1 nohead lt 4\n"
                            "set label 'toggle' at {0}, graph 0.92 right offset -0.5,0\n",
                            gp_number(chart.toggle_gamma));
    script += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\nset y2label 'holding pressure [MPa]'\n",
                          gp_quote(fmt::format("cylinder {} at the rated load {:.4g} kg", i + 1, chart.rated_load)),
                          gp_quote(xlabels[i]), gp_quote(arms[i]));
    // the pressure grows without bound at a lever-arm loss: the axis shows twice the limit
    const double lim = chart.pressure_limit[i] * 1e-6;
    script += fmt::format("set ytics nomirror\nset y2tics\nset y2range [{}:{}]\n", gp_number(-2.0 * lim),
                          gp_number(2.0 * lim));
    script += fmt::format("set arrow from graph 0, second {0} to graph 1, second {0} nohead lt 3\n"
                          "set arrow from graph 0, second -{0} to graph 1, second -{0} nohead lt 3\n",
                          gp_number(lim));
    script += fmt::format(
        "plot $l{0} using 1:2 with lines lt 1 title 'lever arm', "
        "$l{0} using 1:3 axes x1y2 with lines lt 6 title 'pressure', "
        "$l{0} using 1:4 axes x1y2 with lines lt 2 title 'pressure in the working range'\n",
        i);
  }
  script += "unset multiplot\n";
  f.plot = script;
  return draw(f, "lever_chart", 3, gnuplot, work_dir);
}

}  // namespace jibsim::report
