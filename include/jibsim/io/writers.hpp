// writers.hpp - trajectory.csv and summary.json, written atomically.
//
// Every file goes to a temporary name in the target directory and is renamed
// over the final name only when complete, so that after an error or an
// interruption no half-written output remains.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/measures/columns.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim::io {

/// Produces a file's content piece by piece, passing each piece to `emit` in order:
/// a large file is then never held in memory whole.
using ContentWriter = std::function<void(const std::function<void(std::string_view)>& emit)>;

/// Writes `content` to `path` via a temporary file in the same directory and
/// rename(2). Throws InputError(path, "output", ...) when it cannot, and as
/// check_replaceable.
void write_file_atomically(const std::string& path, const std::string& content);

/// Only a regular file is replaced: throws InputError(path, "output", "", "is a
/// symbolic link; ...") when anything else stands at `path` (a link, dangling or a loop
/// or to a regular file, a directory, a device, a FIFO, a socket). Nothing there: fine.
void check_replaceable(const std::string& path);

/// The CSV text: a header row of trajectory_columns() as name[unit] (docs/MEASURES.md),
/// one row per sample with every number to 10 significant digits (printf's %.10g,
/// write_general10), a non-finite value as an empty field. `threads` format the rows
/// (0: every hardware thread); the text is the same for any number of them.
std::string trajectory_csv(const std::vector<Sample>& samples, int threads = 0);
/// The same text in pieces (the header, then 256 rows, about 150 kB, each), for
/// write_files_atomically: a long run's CSV (about 600 bytes a row) is never held in
/// memory whole, only one piece per thread. `emit` is called from the formatting
/// threads, one piece at a time and in order; an exception from it stops every thread
/// and is rethrown. `samples` must outlive the writer.
ContentWriter trajectory_csv_writer(const std::vector<Sample>& samples, int threads = 0);
/// The same two over the columns `cols` (trajectory_columns(s) of the run's scenario:
/// a slewing crane's run adds its columns); `cols` must outlive the writer.
std::string trajectory_csv(const std::vector<Sample>& samples, const std::vector<Column>& cols, int threads = 0);
ContentWriter trajectory_csv_writer(const std::vector<Sample>& samples, const std::vector<Column>& cols,
                                    int threads = 0);

/// summary.json: whether the run stayed physical ("physical": true or false, with
/// "physical_reasons", the non-physical findings of model_findings, measures/findings.hpp),
/// resolved scenario, column units, status, solver statistics, extremes of every
/// column, the paper's table, the energy account, the warnings (every finding), and
/// the measures of the run (measures.hpp): "measures" {name: SI value},
/// "measure_units" {name: unit} and "measures_absent" {name: reason}.
nlohmann::json summary_json(const Scenario& s, const SimulationResult& r);

/// The text of summary.json: "physical" and "physical_reasons" first, then the other
/// keys in order, indented by 2, with a final newline.
std::string summary_text(const nlohmann::json& summary);

// ---------------------------------------------------------------------------------------
// several output files written as one set: all of them or none (each to a temporary
// name in its own directory first, renamed over the final names only when every
// temporary is complete; on any failure the temporaries are removed)
/// One file of a set: where it goes and what it holds.
struct OutputFile {
  OutputFile(std::string path, std::string content) : path(std::move(path)), content(std::move(content)) {}
  OutputFile(std::string path, ContentWriter writer) : path(std::move(path)), writer(std::move(writer)) {}
  std::string path;
  std::string content;   ///< the whole content, unless `writer` is set
  ContentWriter writer;  ///< if set, streams the content instead of `content`
};

/// Writes every file via a temporary and rename(2). Throws InputError(path,
/// "output", ...) naming the file that could not be written; files already
/// renamed into place by a set whose later rename fails are removed again.
void write_files_atomically(const std::vector<OutputFile>& files);


}  // namespace jibsim::io
