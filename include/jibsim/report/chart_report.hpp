// chart_report.hpp - the page `jibsim chart ... --report` writes beside a chart's files:
// DIR/load_chart.html, range_chart.html, lever_chart.html or capacity_chart.html, one self-contained page
// (no network) with the chart's figure inlined and its main numbers as tables, in the
// report's style sheet and table markup (report.hpp, report_tables.hpp).
//
// SI in the files, engineering units (t, kN m, MPa, degrees) on the page, as the
// report of a run.
#pragma once

#include <string>

#include "jibsim/report/chart_output.hpp"
#include "jibsim/studies/charts.hpp"

namespace jibsim::report {

/// What every chart page names: the scenario and where the capacities come from.
struct ChartPageInfo {
  std::string scenario;  ///< the scenario's name
  std::string factor;    ///< where the dynamic factor came from; empty: none
  double dynamic_factor = 1.0;
};

/// The load chart's page: the working range, the start pose, the classic table of
/// capacity at round outreaches (one column per telescope extension), the figure.
std::string load_chart_html(const LoadChart& chart, const PoseCapacity& start, const ChartFigure& figure,
                            const ChartPageInfo& info);
/// The working-range diagram's page: the reach of the tip and the cargo, the figure.
std::string range_chart_html(const RangeChart& chart, const ChartFigure& figure, const ChartPageInfo& info);
/// The lever-arm chart's page: where the lever arms are lost, the figure.
std::string lever_chart_html(const LeverChart& chart, const ChartFigure& figure, const ChartPageInfo& info);

/// The capacity chart's page: the vehicle, per sector the capacity at the largest
/// outreach of the longest telescope and which limits, the working-area figure.
std::string capacity_chart_html(const CapacityChart& chart, const Scenario& s, const ChartFigure& figure,
                                const ChartPageInfo& info);

}  // namespace jibsim::report
