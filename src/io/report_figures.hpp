// report_figures.hpp - the paper's figures (Fig. 3-7), the cargo's path and
// outreach, the chambers of the compressible model and the energy account,
// drawn by gnuplot as SVG and PNG from a run's outputs.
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
#include <string>
#include <vector>

#include "io/report_data.hpp"

namespace jibsim::io {

constexpr int kPngWidth = 1000;  ///< size of the PNG figures [px]
constexpr int kPngHeight = 625;
constexpr int kSvgWidth = 800;  ///< size of the SVG figures [SVG user units]
constexpr int kSvgHeight = 500;

/// Text for a single-quoted gnuplot string: quotes doubled, control characters dropped.
std::string gp_quote(const std::string& text);
/// A gnuplot number, "NaN" (a gap in a curve) when not finite.
std::string gp_number(double v);
/// The settings every figure of jibsim shares (grid, key, line types); a script
/// repeats them after each `reset`.
extern const char* const kCommonSettings;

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
};

/// Every figure a report can have, in order.
const std::vector<FigureSpec>& all_figure_specs();

/// The figures of `run`'s report, in order: those of all_figure_specs() of its
/// hydraulics model whose columns are all in the CSV with some finite value.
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

}  // namespace jibsim::io
