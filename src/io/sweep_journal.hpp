// sweep_journal.hpp - the files of a sweep directory as the runner and the merge read
// and write them: sweep.json (the definition, its hash and the shard), journal.csv
// (one row per finished case, appended with one write(2) per row on an O_APPEND
// descriptor, so that a killed process leaves at most a partial last line, which the
// next open cuts off) and results.csv (every row in case order, written atomically).
// See jibsim/studies/sweep.hpp for the layout.
//
// Memory does not grow with the number of cases: files are read a line at a time,
// the journal keeps which cases it holds as intervals of shard positions (a run
// finishes its cases nearly in order, so the intervals stay few), and results.csv
// is sorted from the journal through a heap that holds only the rows that finished
// ahead of an earlier case.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/io/writers.hpp"
#include "jibsim/studies/sweep.hpp"

namespace jibsim::io {

using sweep::Definition;

/// Whether a row of case k with these fields belongs: its case, and its values those
/// of the case.
using RowCheck = std::function<bool(long k, const std::vector<std::string>& fields)>;

/// A set of whole numbers kept as disjoint half-open intervals [a, b).
class IntervalSet {
 public:
  bool contains(long p) const;
  /// Adds p; false when it was there already.
  bool insert(long p);
  long size() const { return size_; }
  /// The intervals, start -> end (exclusive).
  const std::map<long, long>& intervals() const { return iv_; }

 private:
  std::map<long, long> iv_;
  long size_ = 0;
};

/// Reads the rows of a journal or results file one line at a time: the header, then
/// each complete, well-formed row, stopping at the first line that is partial (no
/// '\n'), malformed (a control byte such as NUL, the wrong number of fields) or
/// refused by `accept`.
class RowReader {
 public:
  RowReader(std::istream& in, std::size_t n_fields, RowCheck accept);
  /// The first line; empty for an empty file.
  const std::string& header() const { return header_; }
  /// The next valid row: its case and line (without '\n'); false at the end or at
  /// the first invalid line.
  bool next(long& k, std::string& line);
  /// Length of the prefix made of the header and the valid rows read so far [bytes].
  std::size_t valid_bytes() const { return valid_bytes_; }
  /// Whether the stream ended right after the last valid row.
  bool at_end() const { return at_end_; }
  /// The fields of the last row next() gave.
  const std::vector<std::string>& fields() const { return fields_; }

 private:
  std::istream& in_;
  std::size_t n_fields_;
  RowCheck accept_;
  std::string header_, pending_;
  std::vector<std::string> fields_;
  std::size_t valid_bytes_ = 0;
  bool at_end_ = false, stopped_ = false;
};

/// One parsed journal or results file held in memory: its header and rows by case
/// index, for small files (the fuzz target); duplicates end the valid prefix.
struct RowFile {
  std::string header;
  std::map<long, std::string> rows;  ///< case index -> line without '\n'
  std::size_t valid_bytes = 0;       ///< length of the prefix made of valid lines
};
RowFile read_rows(const std::string& text, std::size_t n_fields, const RowCheck& accept);

/// The status field of a row with n_inputs varied keys.
std::string row_status(const std::string& line, std::size_t n_inputs);

/// The bytes of a file (empty when it cannot be read).
std::string read_text(const std::filesystem::path& p);

/// DIR/sweep.json parsed; InputError(dir, "sweep.json", ...) when it is not JSON.
nlohmann::json read_sweep_json(const std::filesystem::path& p, const std::string& dir);

/// Makes `dir` the directory of this shard: created with its sweep.json if new; on a
/// rerun its sweep.json must name the same sweep (hash) and shard. Throws InputError.
void claim_directory(const Definition& d, const std::string& dir, const std::string& hash,
                     long shard_index, long shard_count);

/// DIR/journal.csv opened for appending: its valid rows of this shard are kept (a
/// duplicate ends them), a partial or broken tail is cut off, and a new journal
/// starts with the header. Which cases it holds is kept as shard positions k / N of
/// shard i/N. Not thread safe: callers serialise append().
class Journal {
 public:
  /// Throws InputError when the journal holds another header or cannot be opened.
  Journal(const std::string& dir, const std::string& header, std::size_t n_fields, long shard_count,
          const RowCheck& in_shard);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// The shard positions of the cases with a row.
  const IntervalSet& done() const { return done_; }
  /// Appends the row of case k (`line` ends in '\n') with one write; throws InputError.
  void append(long k, const std::string& line);
  /// Flushes the journal to the disk.
  void sync();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  long shard_count_ = 1;
  IntervalSet done_;
};

/// Streams the rows of shard i/N's journal in case order to `emit` (the header first,
/// each line with its '\n'): a min-heap holds the rows that arrived ahead of a case
/// still missing. Throws InputError when the rows are not exactly the shard's
/// `expected` cases.
ContentWriter sorted_journal_writer(const std::string& journal_path, const std::string& header,
                                        std::size_t n_fields, long shard_index, long shard_count, long expected);

/// DIR/results.csv from DIR/journal.csv: the header and the rows in case order,
/// written atomically.
void write_results(const std::string& dir, const std::string& header, std::size_t n_fields, long shard_index,
                   long shard_count, long expected);

}  // namespace jibsim::io
