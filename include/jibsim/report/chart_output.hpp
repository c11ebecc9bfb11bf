// chart_output.hpp - the files of `jibsim chart`: the CSV tables of a load chart and
// a lever-arm chart (SI, `name[unit]` headers, docs/MEASURES.md) and their figures,
// drawn by gnuplot as SVG and PNG with the report's settings (report_figures.hpp).
#pragma once

#include <string>
#include <vector>

#include "jibsim/report/report_figures.hpp"
#include "jibsim/studies/charts.hpp"

namespace jibsim::report {

/// One row per pose: the pose, where the cargo and the tip are, the capacity, the
/// limiting cylinder (1-3, empty for none), the pressures at the capacity, the moment.
std::string pose_capacity_csv(const std::vector<PoseCapacity>& poses);
/// The envelope of every telescope extension: one row per envelope point.
std::string load_chart_csv(const LoadChart& chart);
/// The outlines of the working-range diagram: one row per point, tip's outer and
/// inner bound first, then the cargo's, each by increasing direction, with its pose.
std::string range_outline_csv(const RangeChart& chart);
/// One row per cylinder and position of its coordinate.
std::string lever_chart_csv(const LeverChart& chart);

/// The stability chart: one row per pose and slew angle, the stability capacity (`inf`
/// when no edge limits) and the tipping edge (-1 then).
std::string stability_chart_csv(const std::vector<StabilityPoint>& rows);
/// The capacity chart by slew sector: one row per sector, curve and envelope point.
std::string capacity_chart_csv(const CapacityChart& chart);

/// A figure as SVG text and PNG bytes, drawn from one gnuplot script.
using ChartFigure = FigureFiles;

/// The load chart's figure: capacity and lifting moment against outreach, one curve
/// per telescope extension. gnuplot runs in a private directory under `work_dir`.
ChartFigure load_chart_figure(const LoadChart& chart, const std::string& title, const std::string& gnuplot,
                           const std::string& work_dir);
/// The working-range diagram: the outlines of the tips and the cargo in the x-y plane,
/// and contours of the capacity over the cargo's positions at the shortest and the
/// longest telescope extension.
ChartFigure range_chart_figure(const RangeChart& chart, const std::string& title, const std::string& gnuplot,
                            const std::string& work_dir);
/// The lever-arm figure: lever arm and holding pressure over each cylinder's
/// coordinate, the working range's ends and the lever-arm losses marked.
ChartFigure lever_chart_figure(const LeverChart& chart, const std::string& title, const std::string& gnuplot,
                            const std::string& work_dir);

/// The working-area diagram of the capacity chart: a top view in the world frame of the
/// slewing crane over the vehicle's support polygon and the slewing axis; each sector's
/// capacity at every whole metre of outreach (the largest of its points reaching at least
/// as far) at its slew angle and its radius from the axis (slewing.offset plus the
/// outreach), coloured by the capacity, its mark saying which capacity limits.
ChartFigure capacity_chart_figure(const CapacityChart& chart, const Scenario& s, const std::string& title,
                                  const std::string& gnuplot, const std::string& work_dir);

}  // namespace jibsim::report
