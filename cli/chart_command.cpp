// chart_command.cpp - `jibsim chart load`, `range`, `levers`, `stability` and `capacity`: load the scenario,
// compute the chart (jibsim/studies/charts.hpp), write its CSV tables and SVG/PNG figure as one
// atomic set in a locked output directory, and print the main numbers.
//
// A slewing crane's charts are those of its jib plane (charts.hpp), the load chart's tables
// with the slewing bearing's loads and the limiting cause.
//
// Exit codes: 0 written, 2 usage, 3 bad input (scenario, a grid below 2 points or above
// the memory bound kChartMaxBytes, fewer than 4 sectors, a --dynamic-factor below 1, a
// --pose outside the working range, a --slew outside the end stops, no [vehicle] table for
// `stability` and `capacity`, the output directory, gnuplot missing), 130 / 143
// interrupted by SIGINT / SIGTERM (the chart polls the stop flag at every pose; nothing written).
#include "chart_command.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <filesystem>

#include <fmt/format.h>

#include "commands.hpp"
#include "jibsim/report/chart_output.hpp"
#include "jibsim/report/chart_report.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/util/error.hpp"
#include "output_directory.hpp"
#include "stop_signals.hpp"

namespace jibsim::cli {

namespace {


namespace fs = std::filesystem;

// "ALPHA:BETA:U3" as a pose inside the working range; InputError("chart", "pose") else
std::array<double, 3> parse_pose(const Scenario& s, const std::string& text) {
  std::array<double, 3> v{};
  std::size_t from = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t colon = k < 2 ? text.find(':', from) : text.size();
    if (colon == std::string::npos || !parse_number(text.substr(from, colon - from), v[k]))
      throw InputError("chart", "pose", text, "expected ALPHA:BETA:U3 in rad, rad and m, e.g. -0.3:-1.2:1");
    from = colon + 1;
  }
  const std::string why = outside_working_range(s, v[0], v[1], v[2]);
  if (!why.empty()) throw InputError("chart", "pose", text, "outside the working range: " + why);
  return v;
}

PoseCapacity given_pose(const Scenario& s, const std::string& text, double dynamic_factor) {
  const std::array<double, 3> v = parse_pose(s, text);
  return pose_capacity(s, v[0], v[1], v[2], dynamic_factor);
}

// "PHI" as a slew angle within the slew's end stops; InputError("chart", "slew") else
double parse_slew(const Scenario& s, const std::string& text) {
  double phi = 0.0;
  if (!parse_number(text, phi)) throw InputError("chart", "slew", text, "expected a slew angle PHI in rad, e.g. 1.5708");
  if (phi < s.slewing.phi_min || phi > s.slewing.phi_max)
    throw InputError("chart", "slew", text,
                     fmt::format("outside the slew's end stops [slewing.phi_min, slewing.phi_max] = [{}, {}] rad",
                                 s.slewing.phi_min, s.slewing.phi_max));
  return phi;
}

// an angle for people: rad and degrees
std::string rad_and_deg(double phi) { return fmt::format("{:.4f} rad ({:.1f} deg)", phi, phi * 180.0 / M_PI); }

// a stability capacity for people: "unlimited" when no edge limits
std::string stability_text(double capacity, int edge) {
  if (edge < 0) return "unlimited (no edge limits)";
  return fmt::format("{} kg, tipping over edge {}", short_number(capacity), edge);
}

std::string source_of(const ChartOptions& o) { return scenario_source(o.scenario_path); }

// what limits a pose's capacity, for people: its cylinder, or a slewing crane's bearing
// with the bearing's loads at the capacity
std::string limited_by(const PoseCapacity& p) {
  std::string out = p.limit == CapacityLimit::bearing ? "the slewing bearing" : fmt::format("cylinder {}", p.limiting + 1);
  if (p.slewing)
    out += fmt::format("; bearing: axial force {} kN, tilting moment {} kN m", short_number(p.bearing_axial_force * 1e-3),
                       short_number(p.bearing_tilting_moment * 1e-3));
  return out;
}

// what the capacities are divided by, and a line for people saying where it came from
struct Factor {
  double value = 1.0;
  std::string origin;
};
Factor dynamic_factor(const Scenario& s, const ChartOptions& o) {
  if (o.dynamic_factor.empty()) return {};
  if (o.dynamic_factor == "move") {
    // the standard move carrying the start pose's rated mass
    const MoveFactor f = standard_move_factor(s, source_of(o), StopSignals::flag());
    return {f.factor, fmt::format("the largest dynamic coefficient of the scenario's move carrying {} kg, the start "
                                  "pose's static capacity {} kg divided by it; {} runs",
                                  short_number(f.carried), short_number(f.static_capacity), f.iterations)};
  }
  double k = 0.0;
  if (!parse_number(o.dynamic_factor, k) || !(k >= 1.0) || !std::isfinite(k))
    throw InputError("chart", "dynamic_factor", o.dynamic_factor, "expected a number >= 1 or `move`");
  return {k, "given"};
}

// the figure's title, with the factor when there is one
std::string title(const std::string& what, const Scenario& s, const Factor& f) {
  return what + " — scenario " + s.name + (f.origin.empty() ? "" : fmt::format(", divided by {:.4g}", f.value));
}

report::ChartPageInfo page_info(const Scenario& s, const Factor& f) { return {s.name, f.origin, f.value}; }

// the page's file when --report asks for it
void add_page(std::vector<io::OutputFile>& files, const ChartOptions& o, const std::string& name,
              const std::string& html) {
  if (o.report) files.push_back({(fs::path(o.output_dir) / (name + ".html")).string(), html});
}

void print_page(const ChartOptions& o, const std::string& name) {
  if (o.report) fmt::print("wrote {}/{}.html\n", o.output_dir, name);
}

void print_factor(const Factor& f) {
  if (!f.origin.empty()) fmt::print("capacities divided by the dynamic factor {:.6g} ({})\n", f.value, f.origin);
}

// a figure's three files, DIR/NAME.svg, .pdf and .png
void add_figure(std::vector<io::OutputFile>& files, const fs::path& dir, const std::string& name,
                const report::ChartFigure& figure) {
  files.push_back({(dir / (name + ".svg")).string(), figure.svg});
  files.push_back({(dir / (name + ".pdf")).string(), figure.pdf});
  files.push_back({(dir / (name + ".png")).string(), figure.png});
}

}  // namespace

int chart_load_command(const ChartOptions& o) {
  StopSignals signals;  // SIGINT / SIGTERM: nothing written
  const Scenario s = load_scenario(o.scenario_path, o.overrides);
  check_chart_grid(o.grid, "chart");  // before the move of --dynamic-factor move
  const Factor factor = dynamic_factor(s, o);
  const auto t0 = std::chrono::steady_clock::now();
  const LoadChart chart = load_chart(s, o.grid, source_of(o), factor.value, StopSignals::flag());
  std::vector<PoseCapacity> given;
  for (const std::string& p : o.poses) given.push_back(given_pose(s, p, factor.value));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // the files, all or none
  const OutputDirectory out(o.output_dir);  // locked until the command ends
  const fs::path d(o.output_dir);
  std::vector<io::OutputFile> files{
      {(d / "load_grid.csv").string(), report::pose_capacity_csv(chart.poses)},
      {(d / "load_chart.csv").string(), report::load_chart_csv(chart)},
  };
  const report::ChartFigure figure = report::load_chart_figure(chart, title("load chart", s, factor), "", o.output_dir);
  add_figure(files, d, "load_chart", figure);
  if (!given.empty()) files.push_back({(d / "load_poses.csv").string(), report::pose_capacity_csv(given)});
  const PoseCapacity start = pose_capacity(s, s.initial.alpha, s.initial.beta, s.initial.u3, factor.value);
  add_page(files, o, "load_chart", report::load_chart_html(chart, start, figure, page_info(s, factor)));
  io::write_files_atomically(files);

  // the main numbers for people
  const WorkingRange& r = chart.range;
  print_factor(factor);
  fmt::print("working range: alpha {:.4f} to {:.4f} rad, beta - alpha {:.4f} to {:.4f} rad, u3 {:.4f} to {:.4f} m\n",
             r.alpha.lo, r.alpha.hi, r.gamma.lo, r.gamma.hi, r.u3.lo, r.u3.hi);
  fmt::print("{} poses in {:.3f} s; at the start pose: capacity {} kg at outreach {} m, limited by {}\n",
             chart.poses.size(), seconds, short_number(start.capacity), short_number(start.outreach),
             limited_by(start));
  for (const PoseCapacity& p : given)
    fmt::print("pose {:.4g}:{:.4g}:{:.4g}: capacity {} kg at outreach {} m, limited by {}\n", p.alpha, p.beta,
               p.u3, short_number(p.capacity), short_number(p.outreach), limited_by(p));
  fmt::print("wrote {0}/load_grid.csv, {0}/load_chart.csv, {0}/load_chart.svg, .pdf and .png{1}\n", o.output_dir,
             given.empty() ? "" : fmt::format(" and {}/load_poses.csv", o.output_dir));
  print_page(o, "load_chart");
  return kExitOk;
}

int chart_range_command(const ChartOptions& o) {
  StopSignals signals;
  const Scenario s = load_scenario(o.scenario_path, o.overrides);
  check_chart_grid(o.grid, "chart");
  const Factor factor = dynamic_factor(s, o);
  const RangeChart chart = range_chart(s, o.grid, o.sectors, source_of(o), factor.value, StopSignals::flag());
  const OutputDirectory out(o.output_dir);
  const fs::path d(o.output_dir);
  std::vector<io::OutputFile> files{
      {(d / "load_grid.csv").string(), report::pose_capacity_csv(chart.load.poses)},
      {(d / "range_outline.csv").string(), report::range_outline_csv(chart)},
  };
  const report::ChartFigure figure = report::range_chart_figure(chart, title("working range", s, factor), "", o.output_dir);
  add_figure(files, d, "range_chart", figure);
  add_page(files, o, "range_chart", report::range_chart_html(chart, figure, page_info(s, factor)));
  io::write_files_atomically(files);
  // the farthest reach of the tip and of the cargo
  auto farthest = [](const ReachOutline& r) {
    const auto it = std::max_element(r.outer.begin(), r.outer.end(),
                                     [](const OutlinePoint& a, const OutlinePoint& b) { return a.distance < b.distance; });
    return it == r.outer.end() ? OutlinePoint{} : *it;
  };
  const OutlinePoint tip = farthest(chart.tip), cargo = farthest(chart.cargo);
  print_factor(factor);
  fmt::print("{} poses; the tip reaches {} m from O (at {} m, {} m), the cargo {} m (at {} m, {} m)\n",
             chart.load.poses.size(), short_number(tip.distance), short_number(tip.x), short_number(tip.y),
             short_number(cargo.distance), short_number(cargo.x), short_number(cargo.y));
  fmt::print("wrote {0}/load_grid.csv, {0}/range_outline.csv, {0}/range_chart.svg, .pdf and .png\n", o.output_dir);
  print_page(o, "range_chart");
  return kExitOk;
}

int chart_levers_command(const ChartOptions& o) {
  StopSignals signals;
  const Scenario s = load_scenario(o.scenario_path, o.overrides);
  const LeverChart chart = lever_chart(s, o.lever_points, source_of(o), StopSignals::flag());
  const OutputDirectory out(o.output_dir);
  const fs::path d(o.output_dir);
  std::vector<io::OutputFile> files{{(d / "lever_chart.csv").string(), report::lever_chart_csv(chart)}};
  const report::ChartFigure figure = report::lever_chart_figure(chart, "lever arms — scenario " + s.name, "", o.output_dir);
  add_figure(files, d, "lever_chart", figure);
  add_page(files, o, "lever_chart", report::lever_chart_html(chart, figure, page_info(s, {})));
  io::write_files_atomically(files);
  fmt::print("cylinder 1 loses its lever arm at alpha = {:.4f} and {:.4f} rad; cylinder 2's toggle at beta - "
             "alpha = {:.6f} rad\n",
             chart.lever_loss_alpha[0], chart.lever_loss_alpha[1], chart.toggle_gamma);
  fmt::print("wrote {0}/lever_chart.csv, {0}/lever_chart.svg, .pdf and .png\n", o.output_dir);
  print_page(o, "lever_chart");
  return kExitOk;
}

int chart_stability_command(const ChartOptions& o) {
  StopSignals signals;
  const Scenario s = load_vehicle_scenario(o.scenario_path, o.overrides);
  // the poses and slew angles given, else the working range's grid and a grid of slew angles
  std::vector<std::array<double, 3>> poses;
  for (const std::string& p : o.poses) poses.push_back(parse_pose(s, p));
  std::vector<double> slews;
  for (const std::string& p : o.slews) slews.push_back(parse_slew(s, p));
  if (slews.empty()) slews = slew_grid(s.slewing, o.slew_points);
  if (poses.empty()) {
    check_chart_grid(o.grid, "chart");
    const double count = double(o.grid.alpha_points) * o.grid.gamma_points * o.grid.u3_points;
    check_chart_memory(count * slews.size(), stability_row_bytes(), "rows", "chart", "slew_points",
                       std::to_string(slews.size()));
    for (const PoseCapacity& p : load_chart(s, o.grid, source_of(o), 1.0, StopSignals::flag()).poses)
      poses.push_back({p.alpha, p.beta, p.u3});
  }
  const std::vector<StabilityPoint> rows = stability_chart(s, poses, slews, StopSignals::flag());

  const OutputDirectory out(o.output_dir);
  const fs::path d(o.output_dir);
  io::write_files_atomically({{(d / "stability_chart.csv").string(), report::stability_chart_csv(rows)}});

  // the smallest capacity, and the rows no edge limits
  const auto least = std::min_element(rows.begin(), rows.end(), [](const StabilityPoint& a, const StabilityPoint& b) {
    return a.capacity < b.capacity;
  });
  const std::size_t unlimited =
      std::count_if(rows.begin(), rows.end(), [](const StabilityPoint& r) { return r.tipping_edge < 0; });
  fmt::print("{} poses at {} slew angles: {} rows, {} of them unlimited\n", poses.size(), slews.size(), rows.size(),
             unlimited);
  if (least != rows.end())
    fmt::print("smallest stability capacity: {} at pose {:.4g}:{:.4g}:{:.4g}, slew {}\n",
               stability_text(least->capacity, least->tipping_edge), least->alpha, least->beta, least->u3,
               rad_and_deg(least->phi));
  fmt::print("wrote {}/stability_chart.csv\n", o.output_dir);
  return kExitOk;
}

int chart_capacity_command(const ChartOptions& o) {
  StopSignals signals;
  const Scenario s = load_vehicle_scenario(o.scenario_path, o.overrides);
  const CapacityChart chart = capacity_chart(s, o.grid, o.sectors, source_of(o), StopSignals::flag());
  const OutputDirectory out(o.output_dir);
  const fs::path d(o.output_dir);
  std::vector<io::OutputFile> files{{(d / "capacity_chart.csv").string(), report::capacity_chart_csv(chart)}};
  const report::ChartFigure figure =
      report::capacity_chart_figure(chart, s, "capacity chart by slew sector — scenario " + s.name, "", o.output_dir);
  add_figure(files, d, "capacity_chart", figure);
  add_page(files, o, "capacity_chart", report::capacity_chart_html(chart, s, figure, page_info(s, {})));
  io::write_files_atomically(files);

  // each sector's point of the longest telescope at its largest outreach: how many the
  // stability limits, and the weakest
  std::vector<const CapacityPoint*> far;
  for (const double phi : chart.slews) {
    const CapacityPoint* f = nullptr;
    for (const CapacityPoint& c : chart.points)
      if (c.phi == phi && c.u3 == chart.load.u3_values.back() && (!f || c.outreach > f->outreach)) f = &c;
    if (f) far.push_back(f);
  }
  const auto by_stability = std::count_if(far.begin(), far.end(), [](const CapacityPoint* c) {
    return c->limit == CapacityLimit::stability;
  });
  fmt::print("{} sectors, {} envelope points; at full reach the stability limits in {} of the sectors\n",
             chart.slews.size(), chart.points.size(), by_stability);
  const auto weakest = std::min_element(far.begin(), far.end(), [](const CapacityPoint* a, const CapacityPoint* b) {
    return a->capacity < b->capacity;
  });
  if (weakest != far.end())
    fmt::print("weakest sector at full reach: slew {}, {} kg at outreach {} m, limited by {}\n",
               rad_and_deg((*weakest)->phi), short_number((*weakest)->capacity), short_number((*weakest)->outreach),
               to_string((*weakest)->limit));
  fmt::print("wrote {0}/capacity_chart.csv, {0}/capacity_chart.svg, .pdf and .png\n", o.output_dir);
  print_page(o, "capacity_chart");
  return kExitOk;
}

void add_chart_commands(CLI::App& app, ChartCommands& c) {
  CLI::App* chart = app.add_subcommand(
      "chart",
      "Design charts of the crane: load chart, working range, lever arms, stability and capacity by slew sector "
      "(docs/STUDIES.md §4).");
  chart->require_subcommand(1);
  auto common = [](CLI::App& a, ChartOptions& o) {
    add_scenario_options(a, o.scenario_path, o.overrides, "Scenario file (TOML, format_version = 1)",
                         "Override a key of the scenario, e.g. --set cylinder1.pressure_limit=25e6");
    add_output_option(a, o.output_dir);
    a.add_flag("--report", o.report, "Also write DIR/NAME.html: the figure and the main numbers on one page");
  };
  CLI::App* l = c.load_app = chart->add_subcommand(
      "load",
      "The largest cargo mass each pose of a grid over the working range holds with every\n"
      "|working pressure| within its cylinder's pressure_limit, and the load chart from it:\n"
      "capacity and lifting moment against outreach, one curve per telescope extension.\n"
      "Writes DIR/load_grid.csv, load_chart.csv, load_chart.svg|pdf|png (and load_poses.csv with --pose).");
  common(*l, c.load);
  auto grid = [](CLI::App& a, ChartGrid& g) {
    a.add_option("--alpha-points", g.alpha_points, "Grid points over alpha")->option_text("N [41]");
    a.add_option("--gamma-points", g.gamma_points, "Grid points over beta - alpha")->option_text("N [41]");
    a.add_option("--u3-points", g.u3_points, "Grid points over u3, one curve each")->option_text("N [5]");
  };
  auto factor = [](CLI::App& a, ChartOptions& o) {
    a.add_option("--dynamic-factor", o.dynamic_factor,
                 "Divide every capacity by K (>= 1), or by the largest dynamic coefficient k of the scenario's "
                 "move carrying the start pose's rated mass (static capacity / k)")
        ->option_text("K|move");
  };
  grid(*l, c.load.grid);
  factor(*l, c.load);
  l->add_option("--pose", c.load.poses, "Also evaluate this pose, repeatable [rad:rad:m]")
      ->option_text("ALPHA:BETA:U3")
      ->allow_extra_args(false);
  CLI::App* g = c.range_app = chart->add_subcommand(
      "range",
      "The working-range diagram: where the boom tip and the cargo reach in the x-y plane\n"
      "over the load chart's grid, the outline of each region, and contours of the capacity.\n"
      "Writes DIR/load_grid.csv, range_outline.csv and range_chart.svg|pdf|png.");
  common(*g, c.range);
  grid(*g, c.range.grid);
  factor(*g, c.range);
  g->add_option("--sectors", c.range.sectors, "Sectors of direction from O for the outlines")->option_text("N [72]");
  CLI::App* v = c.levers_app = chart->add_subcommand(
      "levers",
      "Each cylinder's lever arm dU_i/dq over its coordinate and the force and pressure that\n"
      "hold the scenario's cargo m4, the other coordinates at the start pose, with the\n"
      "lever-arm losses and the toggle marked. Writes DIR/lever_chart.csv and lever_chart.svg|pdf|png.");
  common(*v, c.levers);
  v->add_option("--points", c.levers.lever_points, "Rows per cylinder")->option_text("N [201]");
  CLI::App* st = c.stability_app = chart->add_subcommand(
      "stability",
      "The stability capacity of a slewing crane on its vehicle ([slewing] and [vehicle]):\n"
      "the largest cargo mass keeping the machine's centre of gravity inside the support\n"
      "polygon, and the edge it would cross, for each pose and slew angle given (without\n"
      "--pose the working range's grid, without --slew a grid of slew angles).\n"
      "Writes DIR/stability_chart.csv.");
  add_scenario_options(*st, c.stability.scenario_path, c.stability.overrides,
                       "Scenario file (TOML, format_version = 1) with [slewing] and [vehicle] tables",
                       "Override a key of the scenario, e.g. --set vehicle.mass=6000");
  add_output_option(*st, c.stability.output_dir);
  grid(*st, c.stability.grid);
  st->add_option("--pose", c.stability.poses, "Evaluate this pose, repeatable [rad:rad:m]")
      ->option_text("ALPHA:BETA:U3")
      ->allow_extra_args(false);
  st->add_option("--slew", c.stability.slews, "At this slew angle, repeatable [rad]")
      ->option_text("PHI")
      ->allow_extra_args(false);
  st->add_option("--slew-points", c.stability.slew_points, "Slew angles of the grid without --slew")
      ->option_text("N [12]");
  CLI::App* cap = c.capacity_app = chart->add_subcommand(
      "capacity",
      "The capacity chart by slew sector of a slewing crane on its vehicle: for each sector\n"
      "and telescope extension, the envelope over outreach of the smaller of the load chart's\n"
      "capacity and the stability capacity, and which one limits; the working-area diagram\n"
      "over the support polygon. Writes DIR/capacity_chart.csv and capacity_chart.svg|pdf|png.");
  common(*cap, c.capacity);
  grid(*cap, c.capacity.grid);
  c.capacity.sectors = 36;
  cap->add_option("--sectors", c.capacity.sectors, "Sectors of the slew's travel")->option_text("N [36]");
}

}  // namespace jibsim::cli
