// report_figures.hpp - the paper's figures (Fig. 3-7), the cargo's path and
// outreach, the chambers of the compressible model and the energy account,
// drawn by gnuplot as SVG, PDF and PNG from a run's outputs; and the figure format
// that every figure of jibsim shares (size, fonts, resolution, kCommonSettings).
//
// Which figures a run gets depends on the run: the chamber pressures and valve
// flows only for the compressible model, the energy figure only when the CSV has
// the energy columns (older trajectories lack them).
//
// gnuplot runs as a child process without a shell: the data go inline into a
// script written to a private temporary directory, the script names its output
// files relative to that directory, and run_gnuplot (external_program.hpp) starts
// the program there.
// Long runs are thinned for plotting by keeping, in each of a bounded number of
// time buckets, the samples where a plotted series has its minimum or maximum,
// so that peaks and ripple survive the thinning.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "jibsim/measures/columns.hpp"
#include "jibsim/report/report_data.hpp"

namespace jibsim::report {

// ---------------------------------------------------------------------------------------
// the format of every figure of jibsim (report, charts, study): one definition

/// A figure's printed size [in]: a journal's one column (3.5 in, 89 mm) or two
/// columns (7.0 in, 178 mm) wide.
struct FigureSize {
  double width_in;   ///< [in]
  double height_in;  ///< [in]
};
inline constexpr FigureSize kOneColumn{3.5, 3.0};
inline constexpr FigureSize kTwoColumn{7.0, 4.2};
inline constexpr double kFontPt = 8.0;       ///< tics, axis labels, legends [pt]
inline constexpr double kTitleFontPt = 9.0;  ///< titles [pt]
inline constexpr int kPngDpi = 300;          ///< resolution of the PNGs [1/in]
/// SVG user units per inch: points, so that the SVG's font sizes are points.
inline constexpr double kSvgUnitsPerInch = 72.0;

/// Size of a figure's SVG [SVG user units] and PNG [px].
constexpr int svg_units(double inches) { return int(inches * kSvgUnitsPerInch + 0.5); }
constexpr int png_pixels(double inches) { return int(inches * kPngDpi + 0.5); }
/// The report's figures: one column wide.
inline constexpr int kSvgWidth = svg_units(kOneColumn.width_in), kSvgHeight = svg_units(kOneColumn.height_in);
inline constexpr int kPngWidth = png_pixels(kOneColumn.width_in), kPngHeight = png_pixels(kOneColumn.height_in);

/// The three files of one figure: vector SVG and PDF, and a PNG at kPngDpi that
/// says so (pHYs).
struct FigureFiles {
  std::string svg;  ///< SVG text
  std::string pdf;  ///< PDF bytes
  std::string png;  ///< PNG bytes
};

/// gnuplot commands that run `plot` (settings and plot commands) once for each
/// terminal, each time after `reset` and kCommonSettings (datablocks stay), writing NAME.svg, NAME.pdf and NAME.png
/// of `size` in the working directory; `after_svg` runs right after the SVG's plot
/// (while its GPVAL_ values hold). A first pass to NAME.probe.svg measures the
/// panels for the tick rule (with_tick_rule).
std::string figure_terminals(const std::string& name, FigureSize size, const std::string& plot,
                             const std::string& after_svg = "");
/// Reads NAME.svg, .pdf and .png that figure_terminals wrote in `dir`, the PNG with
/// its resolution set; throws InputError("gnuplot", "program", program, ...) with
/// gnuplot's messages when one is missing or empty.
FigureFiles read_figure_files(const std::filesystem::path& dir, const std::string& name, const std::string& program);
/// The PNG `png` with a pHYs chunk of `dpi` [1/in] after its IHDR (replacing one there).
std::string png_with_resolution(const std::string& png, int dpi);

/// Text for a single-quoted gnuplot string: quotes doubled, control characters dropped.
std::string gp_quote(const std::string& text);
/// Lines for a double-quoted gnuplot string (a title on several lines; for a
/// terminal set `noenhanced`): quotes and backslashes escaped, control characters dropped.
std::string gp_quote_lines(const std::vector<std::string>& lines);
/// A gnuplot number, "NaN" (a gap in a curve) when not finite.
std::string gp_number(double v);
/// The settings every figure of jibsim shares (grid, key, line types, the tick rule's
/// functions); a script repeats them after each `reset`.
extern const char* const kCommonSettings;

/// The axes of a panel whose tick steps follow the shared rule (with_tick_rule).
enum TickAxes : unsigned { kTickX = 1, kTickY = 2, kTickY2 = 4 };
/// One panel's plot command between the lines that give `axes` (TickAxes) the tick
/// steps of the rule every figure shares: the least round step whose labels stand
/// apart over the panel's plot area, from the panel's length and the label's height
/// (width) that figure_terminals' probe measured; the steps are multiples, so 0 is a
/// tick of every axis that spans it. For a script that figure_terminals runs.
std::string with_tick_rule(const std::string& plot_command, unsigned axes);

/// One curve of a figure: a CSV column, its legend text, and the factor from SI to
/// the unit on the axis (1e-6 for MPa).
struct SeriesSpec {
  std::string column;
  std::string label;
  double scale = 1.0;
  bool from_start = false;  ///< plot the change since the first finite value
  int line = 0;             ///< gnuplot linetype of the figures' settings; 0: the series' place
};

/// What one figure shows.
struct FigureSpec {
  std::string id;       ///< file stem, e.g. "fig3_angles"
  std::string caption;  ///< what it shows, used in the title and the report
  std::string x_label, y_label;
  std::string x_column = "time";  ///< "time" or a position column for a path
  std::vector<SeriesSpec> series;  ///< for a path: pairs (x, y) of columns
  bool path = false;               ///< an x-y path drawn with equal scales
  bool degrees_on_y2 = false;      ///< a second y axis in degrees for angles in rad
  std::string model;               ///< only for runs of this hydraulics model; empty: every run
  /// Only a run under the tip law (control.law = "tip", docs/CONTROL.md) has it.
  bool tip_law_only = false;
  /// The y axis from the samples outside the valve instants (at_valve_instant,
  /// measures.hpp): the jump there is drawn to the axis's edge and marked.
  bool scale_to_motion = false;
  /// The feature of a run it belongs to (columns.hpp): only a run with that group's
  /// columns has it (run_has_group); planar: every run.
  ColumnGroup group = ColumnGroup::planar;
  std::string origin = "pivot O";  ///< for a path: what the marker at (0, 0) is
  /// For a path in the world frame: the run's support polygon (RunOutputs::supports)
  /// drawn under it, each support numbered k from 0 in the scenario's order.
  bool support_polygon = false;
};

/// Every figure a report can have, in order.
const std::vector<FigureSpec>& all_figure_specs();

/// Whether `run` ran under the tip law: its CSV has the commanded tip
/// (tip_x_command, tip_y_command, tip_error) with some finite value.
bool under_tip_law(const RunOutputs& run);

/// Whether `run` is of the slewing crane: its CSV has the slewing columns the report's
/// 3-D view draws (phi, psi, rope_angle, cargo_world_x, _y, _z).
bool slewing_run(const RunOutputs& run);

/// Whether `run` has the feature `group`: the slewing crane (slewing_run), a vehicle
/// (its stability_margin column), the load-sensing supply (its pump_pressure column).
bool run_has_group(const RunOutputs& run, ColumnGroup group);

/// The figures of `run`'s report, in order: those of all_figure_specs() of its
/// hydraulics model (the tip law's only under it, a feature's only for a run that has it)
/// whose columns are all in the CSV with some finite value.
std::vector<FigureSpec> report_figure_specs(const RunOutputs& run);

/// Where gnuplot put the plot area in the SVG: axis ranges and the matching
/// SVG coordinates (y down), so that a page can place a cursor on the figure.
struct PlotArea {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;       ///< axis ranges, plot units
  double left = 0, right = 1, top = 0, bottom = 1;          ///< SVG user units
};

/// One drawn figure.
struct Figure {
  FigureSpec spec;
  std::string svg;  ///< SVG text
  std::string pdf;  ///< PDF bytes
  std::string png;  ///< PNG bytes
  PlotArea area;    ///< of the SVG
  std::size_t points = 0;  ///< samples plotted per series after thinning
};

struct FigureOptions {
  /// Most samples per figure after thinning [-].
  std::size_t max_points = 3000;
  /// The gnuplot program; empty: $JIBSIM_GNUPLOT, else "gnuplot" from PATH.
  std::string gnuplot;
  /// Where the temporary directory goes (the output directory).
  std::string work_dir = ".";
};

/// Indices of the samples to plot: all of them when there are at most
/// `max_points`, else the first and last and, in each of max_points / (2 k)
/// buckets, where each of the k series has its minimum and its maximum.
std::vector<std::size_t> thin_for_plot(const std::vector<const std::vector<double>*>& series,
                                       std::size_t max_points);

/// Draws every figure of report_figure_specs(run). Throws InputError("gnuplot", ...)
/// when gnuplot cannot be started or fails, with its own message.
std::vector<Figure> make_figures(const RunOutputs& run, const FigureOptions& options);

}  // namespace jibsim::report
