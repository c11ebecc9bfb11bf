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

// a slewing crane's poses: their tables end in the limiting cause and the bearing's loads
bool slewing_poses(const std::vector<PoseCapacity>& poses) {
  return std::any_of(poses.begin(), poses.end(), [](const PoseCapacity& p) { return p.slewing; });
}
constexpr const char* kBearingHeader = ",limit[text],bearing_axial_force[N],bearing_tilting_moment[N m]";
std::string bearing_fields(const PoseCapacity& p) {
  return fmt::format(",{},{},{}", to_string(p.limit), csv_number(p.bearing_axial_force),
                     csv_number(p.bearing_tilting_moment));
}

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

// the region behind the column (x < 0 of an axis from the pivot O) shaded, when the
// figure reaches there, and the x axis's label that says so
std::string behind_the_column(double x_min, const std::string& x_label) {
  if (!(x_min < 0.0)) return fmt::format("set xlabel {}\n", gp_quote(x_label));
  return fmt::format("set object 1 rect from graph 0, graph 0 to first 0, graph 1 behind "
                     "fillcolor rgb '#ececec' fillstyle solid 1.0 noborder\nset xlabel {}\n",
                     gp_quote(x_label + "; shaded: behind the column"));
}

// the capacity contours' labels: each on its contour, where the contour crosses a grid
// line of the mesh, no two within kLabelSpacing label heights (of kContourLabelPt)
constexpr double kContourLabelPt = 7.0;   // the labels' font [pt]
constexpr double kLabelSpacing = 3.0;     // least distance between two labels [label heights]
constexpr double kRangePlotPt = 250.0;    // what the larger of the plot's two spans takes at most [pt]
constexpr int kLabelsPerContour = 4;      // at most, per level of one mesh

struct ContourLabel {
  double x, y, level;
  int mesh;
};

// the points where each mesh's capacity [t] crosses each level, taken in rounds (every
// level of every mesh one label a round, so that each level gets one before any gets a
// second), each kept when no label kept before lies within `spacing` [m]
std::vector<ContourLabel> contour_labels(const std::vector<std::vector<std::vector<const PoseCapacity*>>>& meshes,
                                         const std::vector<double>& levels, double spacing) {
  std::vector<std::vector<ContourLabel>> candidates;
  for (std::size_t m = 0; m < meshes.size(); ++m)
    for (const double level : levels) {
      std::vector<ContourLabel>& c = candidates.emplace_back();
      auto crossing = [&](const PoseCapacity& a, const PoseCapacity& b) {
        const double ca = a.capacity * 1e-3, cb = b.capacity * 1e-3;
        if (!std::isfinite(ca) || !std::isfinite(cb) || (ca - level) * (cb - level) > 0.0 || ca == cb) return;
        const double u = (level - ca) / (cb - ca);
        c.push_back({a.outreach + u * (b.outreach - a.outreach), a.height + u * (b.height - a.height), level, int(m)});
      };
      const auto& mesh = meshes[m];
      for (std::size_t j = 0; j < mesh.size(); ++j)
        for (std::size_t i = 0; i < mesh[j].size(); ++i) {
          if (i + 1 < mesh[j].size()) crossing(*mesh[j][i], *mesh[j][i + 1]);
          if (j + 1 < mesh.size()) crossing(*mesh[j][i], *mesh[j + 1][i]);
        }
    }
  std::vector<ContourLabel> kept;
  std::vector<std::size_t> next(candidates.size(), 0);
  auto free = [&](const ContourLabel& c) {
    return std::all_of(kept.begin(), kept.end(),
                       [&](const ContourLabel& k) { return std::hypot(k.x - c.x, k.y - c.y) >= spacing; });
  };
  for (int round = 0; round < kLabelsPerContour; ++round)
    for (std::size_t k = 0; k < candidates.size(); ++k)
      for (; next[k] < candidates[k].size(); ++next[k])
        if (free(candidates[k][next[k]])) {
          kept.push_back(candidates[k][next[k]++]);
          break;
        }
  return kept;
}

}  // namespace

std::string pose_capacity_csv(const std::vector<PoseCapacity>& poses) {
  std::string out = header({{"alpha", "rad"}, {"beta", "rad"}, {"u3", "m"}, {"outreach", "m"}, {"height", "m"},
                            {"tip_x", "m"}, {"tip_y", "m"}, {"capacity", "kg"}, {"limiting_cylinder", "1"},
                            {"p1", "Pa"}, {"p2", "Pa"}, {"p3", "Pa"}, {"lifting_moment", "N m"},
                            {"dynamic_factor", "1"}});
  const bool slewing = slewing_poses(poses);
  if (slewing) out.insert(out.size() - 1, kBearingHeader);
  auto it = std::back_inserter(out);
  for (const PoseCapacity& p : poses)
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{},{},{},{}{}\n", csv_number(p.alpha), csv_number(p.beta),
                   csv_number(p.u3), csv_number(p.outreach), csv_number(p.height), csv_number(p.tip_x),
                   csv_number(p.tip_y), csv_number(p.capacity), cylinder_field(p.limiting),
                   csv_number(p.pressure[0]), csv_number(p.pressure[1]), csv_number(p.pressure[2]),
                   csv_number(p.lifting_moment), csv_number(p.dynamic_factor), slewing ? bearing_fields(p) : "");
  return out;
}

std::string load_chart_csv(const LoadChart& chart) {
  std::string out = header({{"u3", "m"}, {"outreach", "m"}, {"capacity", "kg"}, {"lifting_moment", "N m"},
                            {"limiting_cylinder", "1"}, {"alpha", "rad"}, {"beta", "rad"}, {"height", "m"}});
  const bool slewing = slewing_poses(chart.poses);
  if (slewing) out.insert(out.size() - 1, kBearingHeader);
  auto it = std::back_inserter(out);
  for (std::size_t k = 0; k < chart.curves.size(); ++k)
    for (const EnvelopePoint& e : chart.curves[k]) {
      const PoseCapacity& p = chart.poses[e.pose];
      fmt::format_to(it, "{},{},{},{},{},{},{},{}{}\n", csv_number(chart.u3_values[k]), csv_number(p.outreach),
                     csv_number(p.capacity), csv_number(p.lifting_moment), cylinder_field(p.limiting),
                     csv_number(p.alpha), csv_number(p.beta), csv_number(p.height), slewing ? bearing_fields(p) : "");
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

std::string stability_chart_csv(const std::vector<StabilityPoint>& rows) {
  std::string out = header({{"alpha", "rad"}, {"beta", "rad"}, {"u3", "m"}, {"phi", "rad"},
                            {"stability_capacity", "kg"}, {"tipping_edge", "1"}});
  auto it = std::back_inserter(out);
  // an unlimited capacity is written as inf, with the edge -1
  for (const StabilityPoint& r : rows)
    fmt::format_to(it, "{},{},{},{},{},{}\n", csv_number(r.alpha), csv_number(r.beta), csv_number(r.u3),
                   csv_number(r.phi), number_text(r.capacity), r.tipping_edge);
  return out;
}

std::string capacity_chart_csv(const CapacityChart& chart) {
  std::string out = header({{"phi", "rad"}, {"u3", "m"}, {"outreach", "m"}, {"load_capacity", "kg"},
                            {"stability_capacity", "kg"}, {"capacity", "kg"}, {"limit", "text"},
                            {"limiting_cylinder", "1"}, {"tipping_edge", "1"}, {"alpha", "rad"}, {"beta", "rad"}});
  auto it = std::back_inserter(out);
  for (const CapacityPoint& c : chart.points) {
    const PoseCapacity& p = chart.load.poses[c.pose];
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{}\n", csv_number(c.phi), csv_number(c.u3),
                   csv_number(c.outreach), csv_number(c.load_capacity), number_text(c.stability_capacity),
                   csv_number(c.capacity), to_string(c.limit), cylinder_field(c.limiting_cylinder), c.tipping_edge,
                   csv_number(p.alpha), csv_number(p.beta));
  }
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
  double nearest = INFINITY;
  for (const auto& curve : chart.curves)
    for (const EnvelopePoint& e : curve) nearest = std::min(nearest, e.outreach);
  script += behind_the_column(nearest, "outreach from the pivot O [m]");
  // each curve holds its capacity out to its outreach: steps drawn first up, then across
  auto plot = [&](int column, const char* ylabel) {
    script += fmt::format("set ylabel {}\nset yrange [0:*]\n", gp_quote(ylabel));
    std::string cmd = "plot ";
    for (std::size_t k = 0; k < chart.curves.size(); ++k)
      cmd += fmt::format("{}$c{} using 1:{} with fsteps lt {} title {}", k ? ", " : "", k, column, k % 10 + 1,
                         gp_quote(fmt::format("u3 = {:.3g} m", chart.u3_values[k])));
    script += with_tick_rule(cmd, kTickX | kTickY);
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
  std::vector<double> levels;
  for (int n = 1; n * step <= largest * (1 + 1e-12); ++n) levels.push_back(n * step);
  // the labels apart: the plot's larger span over kRangePlotPt gives metres per point
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const ReachOutline* o : {&chart.tip, &chart.cargo})
    for (const auto* side : {&o->outer, &o->inner})
      for (const OutlinePoint& q : *side) x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  const double metres_per_pt = std::isfinite(x1 - x0) ? std::max(x1 - x0, y1 - y0) / kRangePlotPt : 0.0;
  const double spacing = kLabelSpacing * 1.25 * kContourLabelPt * metres_per_pt;
  std::vector<std::vector<std::vector<const PoseCapacity*>>> meshes(
      2, std::vector<std::vector<const PoseCapacity*>>(ng, std::vector<const PoseCapacity*>(na)));
  for (int l = 0; l < 2; ++l)
    for (int j = 0; j < ng; ++j)
      for (int i = 0; i < na; ++i) meshes[l][j][i] = &load.poses[(layers[l] * ng + j) * na + i];
  const std::vector<ContourLabel> labels = contour_labels(meshes, levels, spacing);
  script += fmt::format("set view map\nunset surface\nset contour base\nset cntrparam linear\n"
                        "set cntrparam levels incremental {},{},{}\n",
                        gp_number(step), gp_number(step), gp_number(largest));
  for (int l = 0; l < 2; ++l) script += fmt::format("set table $c{0}\nsplot $m{0} using 1:2:3 with lines\nunset table\n", l);
  script += "unset contour\nset surface\n";
  FigureScript f{script, ""};
  script.clear();
  script += fmt::format("set title {} font ',{}'\nset size ratio -1\n", gp_quote(title), kTitleFontPt);
  script += behind_the_column(x0, "x from the pivot O [m]") + "set ylabel 'y above the pivot O [m]'\n";
  // each label on a white box over its contour
  const int contour_line[2] = {3, 9};
  script += "set style textbox opaque noborder margins 0.5, 0.5\n";
  for (const ContourLabel& c : labels)
    script += fmt::format("set label {} at {}, {} center boxed font ',{}' tc lt {} front\n",
                          gp_quote(fmt::format("{:g}", c.level)), gp_number(c.x), gp_number(c.y), kContourLabelPt,
                          contour_line[c.mesh]);
  std::string cmd = "plot $tip using 1:2 with lines lt 1 lw 2 title 'boom tip reach', "
                    "$cargo using 1:2 with lines lt 2 lw 2 title 'cargo reach'";
  for (int l = 0; l < 2; ++l)
    cmd += fmt::format(", $c{0} using 1:2 with lines lt {1} lw 1 title {2}", l, contour_line[l],
                       gp_quote(fmt::format("capacity [t] at u3 = {:.3g} m", load.u3_values[layers[l]])));
  script += with_tick_rule(cmd, kTickX | kTickY);
  f.plot = script;
  return draw(f, "range_chart", 2, gnuplot, work_dir);
}

ChartFigure capacity_chart_figure(const CapacityChart& chart, const Scenario& s, const std::string& title,
                                  const std::string& gnuplot, const std::string& work_dir) {
  std::string script = "# jibsim capacity chart by slew sector, generated; data inline\n";
  script += kCommonSettings;
  auto it = std::back_inserter(script);
  // the support polygon closed, and the slewing axis
  script += "$polygon << EOD\n";
  const std::vector<Vec2>& supports = s.vehicle.supports;
  for (std::size_t k = 0; k <= supports.size(); ++k) {
    const Vec2& v = supports[k % supports.size()];
    fmt::format_to(it, "{} {}\n", gp_number(v.x()), gp_number(v.y()));
  }
  script += "EOD\n$axis << EOD\n0 0\nEOD\n";
  // each sector's capacity at every whole metre of outreach: the largest of its points
  // (every telescope's) reaching at least as far, as the load chart is read (§4.4); as
  // x, y [m] and the capacity [t], by the capacity that limits it. A block without points
  // holds one undefined one, so that gnuplot plots nothing of it
  std::string blocks[3];  // by CapacityLimit
  double top = 0.0;  // the colour scale's top: the largest capacity from 2 m out [t]
  for (const double phi : chart.slews) {
    double reach = 0.0;
    for (const CapacityPoint& c : chart.points)
      if (c.phi == phi) reach = std::max(reach, c.outreach);
    for (int r = 1; r <= reach; ++r) {
      const CapacityPoint* best = nullptr;
      for (const CapacityPoint& c : chart.points)
        if (c.phi == phi && c.outreach >= r && (!best || c.capacity > best->capacity)) best = &c;
      const double radius = s.slewing.offset + r;
      if (r >= 2) top = std::max(top, best->capacity * 1e-3);
      blocks[int(best->limit)] +=
          fmt::format("{} {} {}\n", gp_number(radius * std::cos(phi)), gp_number(radius * std::sin(phi)),
                      gp_number(best->capacity * 1e-3));
    }
  }
  for (const CapacityLimit limit : {CapacityLimit::hydraulics, CapacityLimit::stability, CapacityLimit::bearing}) {
    const std::string& block = blocks[int(limit)];
    fmt::format_to(it, "${} << EOD\n{}EOD\n", to_string(limit), block.empty() ? "NaN NaN NaN\n" : block);
  }
  FigureScript f{script, ""};
  script.clear();
  script += fmt::format("set title {} font ',{}'\nset size ratio -1\n", gp_quote(title), kTitleFontPt);
  script += "set xlabel 'x from the slewing axis [m] (phi = 0 along +x)'\nset ylabel 'y from the slewing axis [m]'\n"
            "set palette rgbformulae 33,13,10\nset key outside bottom center horizontal\n";
  // the capacities near the axis are many times those of the working area: they take
  // the top colour
  if (top > 0.0)
    script += fmt::format("set cbrange [0:{}]\nset cblabel 'capacity [t] (from 2 m out; more: the top colour)'\n",
                          gp_number(top));
  else
    script += "set cblabel 'capacity [t]'\n";
  const std::string cmd =
      "plot $hydraulics using 1:2:3 with points pt 7 ps 0.8 palette title 'limited by hydraulics', "
      "$stability using 1:2:3 with points pt 9 ps 1.0 palette title 'limited by stability', " +
      std::string(blocks[int(CapacityLimit::bearing)].empty()
                      ? ""
                      : "$bearing using 1:2:3 with points pt 5 ps 0.8 palette title 'limited by the bearing', ") +
      "$polygon using 1:2 with lines lt -1 lw 2 title 'support polygon', "
      "$axis using 1:2 with points pt 2 ps 2 lc rgb 'black' title 'slewing axis'";
  script += with_tick_rule(cmd, kTickX | kTickY);
  f.plot = script;
  return draw(f, "capacity_chart", 2, gnuplot, work_dir);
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
    script += with_tick_rule(fmt::format("plot $l{0} using 1:2 with lines lt 1 title 'lever arm', "
                                         "$l{0} using 1:3 axes x1y2 with lines lt 6 title 'pressure', "
                                         "$l{0} using 1:4 axes x1y2 with lines lt 2 title 'pressure in the working range'",
                                         i),
                             kTickX | kTickY | kTickY2);
  }
  script += "unset multiplot\n";
  f.plot = script;
  return draw(f, "lever_chart", 3, gnuplot, work_dir);
}

}  // namespace jibsim::report
