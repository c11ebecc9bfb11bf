// chart_report.cpp - the HTML page of a chart (chart_report.hpp).
#include "jibsim/report/chart_report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "jibsim/report/report.hpp"
#include "jibsim/report/report_figures.hpp"
#include "jibsim/report/report_tables.hpp"
#include "jibsim/util/text.hpp"

namespace jibsim::report {

namespace {

using Row = std::vector<std::string>;

std::string cylinder(int i) { return i < 0 ? "–" : std::to_string(i + 1); }

// the page around `body`: the report's head, style sheet and header
std::string page(const std::string& what, const std::string& stem, const ChartPageInfo& info,
                 const std::string& body) {
  const std::string name = html_escape(info.scenario);
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
       "style-src 'unsafe-inline'\">\n";
  h += fmt::format("<title>jibsim {}: {}</title>\n<style>\n{}</style>\n</head>\n<body>\n", html_escape(what), name,
                   report_style());
  h += fmt::format("<header><h1>jibsim {} <span class=\"scenario\">{}</span></h1>\n", html_escape(what), name);
  if (!info.factor.empty())
    h += fmt::format("<p class=\"status\">Every capacity is the static one divided by the dynamic factor {} ({}).</p>\n",
                     shown(info.dynamic_factor, 1.0, 6), html_escape(info.factor));
  h += "</header>\n<main>\n" + body;
  h += fmt::format("</main>\n<footer>Made by jibsim {}; every number in SI in the CSV files beside {}.html "
                   "(docs/STUDIES.md §4); figure by gnuplot.</footer>\n</body>\n</html>\n",
                   JIBSIM_VERSION, html_escape(stem));
  return h;
}

// the figure inlined, with links to its files
std::string figure_section(const std::string& stem, const std::string& caption, const ChartFigure& figure) {
  return fmt::format(
      "<section id=\"figure\"><h2>Figure</h2>\n<figure class=\"fig\"><div class=\"plot\"><img alt=\"{1}\" "
      "src=\"data:image/svg+xml;base64,{2}\" style=\"max-width:100%\"></div>\n<figcaption>{1} "
      "<span class=\"links\"><a href=\"{0}.svg\">SVG</a> · <a href=\"{0}.png\">PNG</a></span></figcaption>"
      "</figure>\n</section>\n",
      stem, html_escape(caption), base64(figure.svg));
}

void range_rows(const WorkingRange& r, std::vector<Row>& rows) {
  rows.push_back({"alpha [rad / deg]", rad_deg(r.alpha.lo) + " to " + rad_deg(r.alpha.hi)});
  rows.push_back({"beta − alpha [rad / deg]", rad_deg(r.gamma.lo) + " to " + rad_deg(r.gamma.hi)});
  rows.push_back({"u3 [m]", shown(r.u3.lo) + " to " + shown(r.u3.hi)});
  for (int i = 0; i < 2; ++i)
    rows.push_back({fmt::format("stroke of cylinder {} [m]", i + 1),
                    shown(r.stroke[i].lo) + " to " + shown(r.stroke[i].hi)});
}

}  // namespace

std::string load_chart_html(const LoadChart& chart, const PoseCapacity& start, const ChartFigure& figure,
                            const ChartPageInfo& info) {
  // the working range and the start pose
  std::vector<Row> kv;
  range_rows(chart.range, kv);
  kv.push_back({"grid poses", std::to_string(chart.poses.size())});
  kv.push_back({"start pose: capacity [kg]", shown(start.capacity)});
  kv.push_back({"start pose: outreach [m]", shown(start.outreach)});
  kv.push_back({"start pose: limiting cylinder", cylinder(start.limiting)});
  kv.push_back({"start pose: lifting moment [kN m]", shown(start.lifting_moment, 1e-3)});
  if (start.slewing) {
    kv.push_back({"start pose: limited by", to_string(start.limit)});
    kv.push_back({"start pose: bearing axial force [kN]", shown(start.bearing_axial_force, 1e-3)});
    kv.push_back({"start pose: bearing tilting moment [kN m]", shown(start.bearing_tilting_moment, 1e-3)});
  }
  std::string body = "<section id=\"range\"><h2>Working range and start pose</h2>\n" + html_table("chart-range", {}, kv) +
                     "</section>\n";

  // the classic table: capacity at round outreaches, one column per extension
  double reach = 0.0;
  for (const auto& curve : chart.curves)
    for (const EnvelopePoint& e : curve) reach = std::max(reach, e.outreach);
  const double step = reach > 10.0 ? 1.0 : 0.5;
  Row head{"outreach [m]"};
  for (double u3 : chart.u3_values) head.push_back(fmt::format("u3 = {} m [t]", shown(u3, 1.0, 3)));
  std::vector<Row> rows;
  for (double r = step; r <= reach + 1e-9; r += step) {
    Row row{shown(r)};
    for (const auto& curve : chart.curves) row.push_back(shown(capacity_at(curve, r), 1e-3, 3));
    rows.push_back(row);
  }
  body += "<section id=\"table\"><h2>Rated capacity by outreach</h2>\n" + html_table("chart-capacity", head, rows) +
          "<p class=\"note\">The largest mass held at that outreach or beyond (docs/STUDIES.md §4.4); – where the "
          "extension does not reach.</p>\n</section>\n";
  body += figure_section("load_chart", "capacity and lifting moment against outreach", figure);
  return page("load chart", "load_chart", info, body);
}

std::string range_chart_html(const RangeChart& chart, const ChartFigure& figure, const ChartPageInfo& info) {
  std::vector<Row> kv;
  range_rows(chart.load.range, kv);
  // the farthest, highest and lowest points of each region
  auto extremes = [&](const char* what, const ReachOutline& o) {
    if (o.outer.empty()) return;
    const auto by = [&](auto key) {
      return *std::max_element(o.outer.begin(), o.outer.end(),
                               [&](const OutlinePoint& a, const OutlinePoint& b) { return key(a) < key(b); });
    };
    const OutlinePoint far = by([](const OutlinePoint& p) { return p.distance; });
    const OutlinePoint high = by([](const OutlinePoint& p) { return p.y; });
    const OutlinePoint low = by([](const OutlinePoint& p) { return -p.y; });
    kv.push_back({fmt::format("{}: farthest from O [m]", what),
                  fmt::format("{} at ({}, {})", shown(far.distance), shown(far.x), shown(far.y))});
    kv.push_back({fmt::format("{}: highest [m]", what), fmt::format("{} at x = {}", shown(high.y), shown(high.x))});
    kv.push_back({fmt::format("{}: lowest [m]", what), fmt::format("{} at x = {}", shown(low.y), shown(low.x))});
  };
  extremes("boom tip", chart.tip);
  extremes("cargo", chart.cargo);
  kv.push_back({"sectors of the outline", std::to_string(chart.sectors)});
  std::string body = "<section id=\"range\"><h2>Reach</h2>\n" + html_table("chart-reach", {}, kv) + "</section>\n";
  body += figure_section("range_chart", "where the boom tip and the cargo reach, capacity contours", figure);
  return page("working range", "range_chart", info, body);
}

std::string lever_chart_html(const LeverChart& chart, const ChartFigure& figure, const ChartPageInfo& info) {
  std::vector<Row> kv{
      {"cylinder 1 loses its lever arm at alpha [rad / deg]",
       rad_deg(chart.lever_loss_alpha[0]) + " and " + rad_deg(chart.lever_loss_alpha[1])},
      {"cylinder 2's toggle at beta − alpha [rad / deg]", rad_deg(chart.toggle_gamma)},
      {"rated load [kg]", shown(chart.rated_load)},
  };
  for (int i = 0; i < 3; ++i)
    kv.push_back({fmt::format("pressure limit of cylinder {} [MPa]", i + 1), shown(chart.pressure_limit[i], 1e-6)});
  std::string body = "<section id=\"levers\"><h2>Lever-arm losses</h2>\n" + html_table("chart-levers", {}, kv) +
                     "</section>\n";
  body += figure_section("lever_chart", "lever arm and holding pressure over each cylinder's coordinate", figure);
  return page("lever arms", "lever_chart", info, body);
}

std::string capacity_chart_html(const CapacityChart& chart, const Scenario& s, const ChartFigure& figure,
                                const ChartPageInfo& info) {
  const Vehicle& v = s.vehicle;
  std::size_t by_stability = 0;
  for (const CapacityPoint& c : chart.points) by_stability += c.limit == CapacityLimit::stability;
  std::vector<Row> kv{
      {"vehicle mass [kg]", shown(v.mass)},
      {"supports", std::to_string(v.supports.size())},
      {"stability factor", shown(v.stability_factor, 1.0, 4)},
      {"sectors", std::to_string(chart.slews.size())},
      {"envelope points limited by stability", fmt::format("{} of {}", by_stability, chart.points.size())},
  };
  std::string body = "<section id=\"vehicle\"><h2>Vehicle</h2>\n" + html_table("chart-vehicle", {}, kv) + "</section>\n";
  // per sector: the longest telescope's point of largest outreach
  const double u3 = chart.load.u3_values.empty() ? 0.0 : chart.load.u3_values.back();
  std::vector<Row> rows;
  for (const double phi : chart.slews) {
    const CapacityPoint* far = nullptr;
    for (const CapacityPoint& c : chart.points)
      if (c.phi == phi && c.u3 == u3 && (!far || c.outreach > far->outreach)) far = &c;
    if (!far) continue;
    rows.push_back({rad_deg(phi), shown(far->outreach), shown(far->capacity, 1e-3, 3), shown(far->load_capacity, 1e-3, 3),
                    shown(far->stability_capacity, 1e-3, 3), to_string(far->limit)});
  }
  body += fmt::format("<section id=\"table\"><h2>Capacity at the largest outreach, u3 = {} m</h2>\n", shown(u3, 1.0, 3)) +
          html_table("chart-sectors",
                     {"slew angle [rad / deg]", "outreach [m]", "capacity [t]", "load chart [t]", "stability [t]",
                      "limited by"},
                     rows) +
          "</section>\n";
  body += figure_section("capacity_chart", "the working area by slew sector over the vehicle's support polygon", figure);
  return page("capacity chart", "capacity_chart", info, body);
}

}  // namespace jibsim::report
