// sweep_shard.hpp - a sweep's shard run into a directory, resumable, and shards merged.
//
// Output directory of one shard: sweep.json (the definition, its hash and the shard),
// journal.csv (one row per finished case, appended and flushed as each case ends; the
// resume source), results.csv (every case of the shard in case order, written
// atomically once the shard is complete). The cases are those of studies/sweep.hpp.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "jibsim/studies/sweep.hpp"

namespace jibsim::io {

/// results.csv and journal.csv: the header (sweep::result_columns) and one row, its
/// fields as sweep::csv_field writes them, ending in '\n'.
std::string csv_header(const sweep::Definition& d);
std::string csv_row(const sweep::Definition& d, const sweep::CaseResult& r);

/// Sets d.base to the scenario of d.base_toml (named d.base_source) with
/// d.base_overrides, as parse_scenario reads it. Throws its InputError.
void parse_sweep_base(sweep::Definition& d);

/// How to run a shard.
struct SweepOptions {
  int threads = 1;
  long shard_index = 0, shard_count = 1;
  /// Polled between cases and inside runs; when it becomes true the sweep stops,
  /// running cases are dropped (rerun later) and run_sweep returns. May be null.
  const volatile bool* stop_flag = nullptr;
  /// Test hook: stop dispatching after this many cases finished in this call (< 0: no limit).
  long stop_after = -1;
  /// Called after every finished case with (done, total, failed), from one thread at a time.
  std::function<void(long, long, long)> progress;
  /// The message of a case's InputError in results.csv (the tool words it with its flags);
  /// empty: e.what(). Called from the worker threads.
  sweep::InputErrorText describe;
};

struct SweepSummary {
  long shard_cases = 0;   ///< cases in this shard
  long resumed = 0;       ///< already in the journal before this call
  long ran = 0;           ///< finished in this call
  long failed = 0;        ///< rows whose status is not "completed" (whole shard)
  long refused = 0;       ///< of them, rows whose status is "input_error" (a case's values refused)
  bool complete = false;  ///< every case has a row; results.csv was written
  double wall_time_s = 0.0;
};

/// Runs the cases of one shard into `dir` (created if missing). A directory that
/// holds another sweep or another shard is refused (InputError). A journal left
/// by an interrupted call is resumed: its complete rows are kept, a partial last
/// line is cut off, and only the missing cases run.
SweepSummary run_sweep(const sweep::Definition& d, const std::string& dir, const SweepOptions& options);

/// Joins shard directories into `out_dir` (sweep.json and results.csv): every
/// directory must hold a complete shard of the same sweep (same hash), and
/// together they must cover every case exactly once. Throws InputError. Returns
/// the number of rows.
long merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace jibsim::io
