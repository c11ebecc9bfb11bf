// report.hpp - the report of one run: DIR/figures/*.svg|png and DIR/report.html,
// made from DIR/trajectory.csv and DIR/summary.json.
//
// report.html is one self-contained page (no network): the run's status and
// solver statistics, the loads and the energy account, the paper's table, the
// gnuplot figures inlined as images
// with a time cursor, and the crane animated to scale from thinned frames whose
// pin positions come from jibsim/model/crane_pose.hpp. All files of a report are written as
// one set (io::write_files_atomically): after an error none of them is new.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "jibsim/report/report_data.hpp"
#include "jibsim/report/report_figures.hpp"

namespace jibsim::report {

struct ReportOptions {
  std::size_t max_frames = 2000;  ///< most animation frames embedded in the page [-]
  FigureOptions figures;          ///< work_dir is set to the output directory
};

/// What a report wrote and what it checked.
struct ReportResult {
  std::string html_path;
  std::vector<std::string> figure_paths;  ///< SVG and PNG files
  std::size_t frames = 0;                 ///< animation frames in the page
  std::size_t samples = 0;                ///< rows of the trajectory
  double max_u1_error = 0.0;  ///< max over all samples of | |AB| - u1 | [m]
  double max_u2_error = 0.0;  ///< max over all samples of | |CF| - u2 | [m]
};

/// Indices of min(rows, max_frames) samples evenly spaced in the row order (the
/// samples are evenly spaced in time), always with the first and the last.
std::vector<std::size_t> animation_frames(std::size_t rows, std::size_t max_frames);

/// The page for `run` with its figures (the text of report.html).
std::string report_html(const RunOutputs& run, const std::vector<Figure>& figures,
                        const std::vector<std::size_t>& frames, double max_u1_error,
                        double max_u2_error);

/// Reads DIR's outputs, draws the figures and writes DIR/figures/ and
/// DIR/report.html. Throws InputError for a missing or corrupt directory, or
/// when gnuplot fails.
ReportResult write_report(const std::string& dir, const ReportOptions& options = {});

/// `bytes` in base64 (RFC 4648, padded), for data: URLs.
std::string base64(const std::string& bytes);

/// The page's script and style sheet, embedded at build time from
/// src/io/report_assets/ (generated/report_assets.cpp).
std::string_view report_script();
std::string_view report_style();

}  // namespace jibsim::report
