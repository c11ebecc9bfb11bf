// sweep_journal.hpp - the files of a sweep directory as the runner and the merge read
// and write them: sweep.json (the definition, its hash and the shard), journal.csv
// (one row per finished case, appended with one write(2) per row on an O_APPEND
// descriptor, so that a killed process leaves at most a partial last line, which the
// next open cuts off) and results.csv (every row in case order, written atomically).
// See jibsim/sweep.hpp for the layout.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/sweep.hpp"

namespace jibsim::sweep {

/// One parsed journal or results file: its header and rows by case index.
struct RowFile {
  std::string header;
  std::map<long, std::string> rows;  ///< case index -> line without '\n'
  std::size_t valid_bytes = 0;       ///< length of the prefix made of valid lines
};

/// Whether a row of case k with these fields belongs: its case, and its values those
/// of the case.
using RowCheck = std::function<bool(long k, const std::vector<std::string>& fields)>;

/// The complete, well-formed lines of `text`, stopping at the first line that is
/// partial (no '\n'), malformed (a control byte such as NUL, the wrong number of
/// fields), a duplicate or refused by `accept`.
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

/// DIR/journal.csv opened for appending: its valid rows of this shard are kept, a
/// partial or broken tail is cut off, and a new journal starts with the header.
/// Not thread safe: callers serialise append().
class Journal {
 public:
  /// Throws InputError when the journal holds another header or cannot be opened.
  Journal(const std::string& dir, const std::string& header, std::size_t n_fields, const RowCheck& in_shard);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// Rows by case index: those found on opening and those appended since.
  const std::map<long, std::string>& rows() const { return rows_; }
  /// Appends the row of case k (`line` ends in '\n') with one write; throws InputError.
  void append(long k, const std::string& line);
  /// Flushes the journal to the disk.
  void sync();

 private:
  std::string path_;
  int fd_ = -1;
  std::map<long, std::string> rows_;
};

/// DIR/results.csv: the header and the rows in case order, written atomically.
void write_results(const std::string& dir, const std::string& header, const std::map<long, std::string>& rows);

}  // namespace jibsim::sweep
