// study_output.hpp - the combination study as files: study.csv (SI, one row per
// strategy), study.md (a Markdown table in bar, kN and degrees, with the best
// strategy by each measure), study.json (everything), and the comparison figure
// drawn by gnuplot as SVG and PNG.
//
// The writers only turn a finished StudyResult into text and pictures; the
// caller writes the files (atomically, io::write_files_atomically).
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/studies/study.hpp"

namespace jibsim::report {

/// study.csv: a header row of names with SI units, one row per strategy; a number
/// that is not finite (an absent measure) is an empty field (jibsim/util/text.hpp).
std::string study_csv(const study::StudyResult& r);

/// study.md: the start and target pose, the settings, the table and the best
/// strategies by cycle time, residual sway, dynamic coefficient and joint reaction.
std::string study_markdown(const study::StudyResult& r);

/// study.html: the same content as study.md with the comparison figure inlined,
/// one self-contained page that opens from disk.
std::string study_html(const study::StudyResult& r, const std::string& figure_svg);

/// study.json: options, poses and every number of every row; NaN becomes null.
nlohmann::json study_json(const study::StudyResult& r);

/// The comparison figure: cycle time against residual sway amplitude (each
/// strategy a labelled point), and the peak dynamic coefficients and joint
/// reactions of each strategy as grouped bars.
struct StudyFigure {
  std::string svg;  ///< SVG text
  std::string pdf;  ///< PDF bytes
  std::string png;  ///< PNG bytes at 300 dpi
};

/// Draws the figure with `gnuplot` (empty: $JIBSIM_GNUPLOT, else "gnuplot" from
/// PATH) in a private temporary directory under `work_dir`. Throws
/// InputError("gnuplot", ...) when gnuplot is missing or fails.
StudyFigure study_figure(const study::StudyResult& r, const std::string& gnuplot, const std::string& work_dir);

}  // namespace jibsim::report
