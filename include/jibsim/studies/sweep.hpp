// sweep.hpp - parameter sweeps: many cases of one base scenario, run on a thread
// pool, split into shards across machines, resumable, and merged again.
//
// A sweep is a base scenario (its TOML text and overrides) and the varied
// keys: grid axes `key=start:stop:count` whose product is taken in the order given
// (the first axis varies slowest), and random axes `key=uniform(a,b)` or
// `key=normal(mu,sigma)` drawn `samples` times from `seed`. With both, every grid
// point is combined with the same `samples` random draws: case k is grid point
// k / samples with draw k % samples. The draws come from a counter-based generator
// (splitmix64 of seed, draw and axis), so a case's values do not depend on the
// thread, the shard or the platform.
//
// Each case is the base scenario with the varied keys applied as overrides, as
// io::parse_scenario applies them (to a copy of the base document parsed once), so that
// its checks and messages are those of any override. A case
// whose input is refused, or whose run ends early, is a row with its status and
// reason, never the end of the batch.
//
// Output directory of one shard: sweep.json (the definition, its hash and the
// shard), journal.csv (one row per finished case, appended and flushed as each
// case ends; the resume source), results.csv (every case of the shard in case
// order, written atomically once the shard is complete). Shards are 0-based:
// shard i/N holds the cases k with k mod N == i, 0 <= i < N.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/measures/measures.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/scenario.hpp"

namespace jibsim::sweep {

/// `key=start:stop:count`: count values evenly spaced from start to stop inclusive.
struct GridAxis {
  std::string key;
  double start = 0.0, stop = 0.0;
  long count = 1;
  double value(long i) const;  ///< the i-th value, 0 <= i < count
};

enum class Distribution { uniform, normal };

/// `key=uniform(a,b)` (a <= b) or `key=normal(mu,sigma)` (sigma >= 0).
struct RandomAxis {
  std::string key;
  Distribution distribution = Distribution::uniform;
  double a = 0.0, b = 0.0;  ///< (a, b) or (mu, sigma)
};

/// Parses a grid axis spec; throws InputError("sweep", "grid", spec, reason) on bad
/// syntax or values.
GridAxis parse_grid_axis(const std::string& spec);
/// Parses a random axis spec; throws InputError("sweep", "random", spec, reason).
RandomAxis parse_random_axis(const std::string& spec);
/// Parses "i/N" with 0 <= i < N; throws InputError("sweep", "shard", spec, reason).
void parse_shard(const std::string& spec, long& index, long& count);

/// What a sweep is: everything that decides its cases and their rows.
struct Definition {
  std::string base_source;   ///< file path, or "<embedded paper2020>"
  std::string base_toml;     ///< the scenario text as read
  std::vector<std::string> base_overrides;  ///< "key=value", applied before the varied keys
  std::vector<GridAxis> grid;
  std::vector<RandomAxis> random;
  long samples = 0;          ///< random draws; 0 without random axes
  std::uint64_t seed = 0;
  /// The measure columns of the rows, names of measure_table() in the order wanted;
  /// empty: every measure (docs/MEASURES.md).
  std::vector<std::string> measures;
};

/// Checks the definition against its base scenario: the base parses, every varied
/// key is a numeric key of the scenario format and appears once, random axes come
/// with samples >= 1, every chosen measure is a measure, once. Throws
/// InputError("sweep", "grid" | "random" | "samples" | "measures", ...).
void check(const Definition& d);

/// Names of the varied keys: grid axes first, then random axes.
std::vector<std::string> varied_keys(const Definition& d);
/// Number of cases: product of the grid counts times max(samples, 1).
long case_count(const Definition& d);
/// Values of the varied keys for case k, in the order of varied_keys().
std::vector<double> case_values(const Definition& d, long k);
/// The overrides of case k ("key=value", shortest round-trip numbers).
std::vector<std::string> case_overrides(const Definition& d, long k);
/// Base scenario of case k with its overrides; throws InputError. A value of a varied
/// key that the scenario refuses is the axis's error: InputError("sweep", "grid" or
/// "random", "KEY=VALUE", reason), e.g. ("sweep", "grid", "crane.m4=-100", "must be in ...").
Scenario case_scenario(const Definition& d, long k);

/// The scenarios of a sweep's cases from its base parsed once (the base text with the
/// base overrides, io::ScenarioDocument): scenario(k) is case_scenario(d, k), the same
/// Scenario and the same errors, without parsing the base text for each case. `d` must
/// outlive it; read-only, shared by the worker threads.
class CaseScenarios {
 public:
  /// Throws the base's InputError, as check(d) does.
  explicit CaseScenarios(const Definition& d);
  explicit CaseScenarios(Definition&&) = delete;  // kept by reference
  const Definition& definition() const { return d_; }
  Scenario scenario(long k) const;

 private:
  const Definition& d_;
  io::ScenarioDocument base_;
};

/// The definition as JSON (what sweep.json holds besides the shard), and a hash of
/// it (16 hex digits, FNV-1a 64 of the compact JSON) that names the sweep.
nlohmann::json definition_json(const Definition& d);
std::string definition_hash(const Definition& d);

/// What one case gives. Times [s], pressures [Pa], rates [rad/s | m/s].
struct CaseResult {
  long index = 0;
  std::vector<double> inputs;  ///< values of the varied keys
  std::string status;          ///< StopReason name, or "input_error"
  std::string message;         ///< one sentence: why the run ended
  double t_final = 0.0;        ///< time the run reached (0 for input errors)
  /// The measures of the run (measures.hpp), as `jibsim run` reports them.
  Measures measures;
  /// The solver's tolerances the case ran with: solver.rtol [1] and solver.atol [SI, the
  /// states' own units]; NaN when its scenario was refused.
  double rtol = std::numeric_limits<double>::quiet_NaN(), atol = std::numeric_limits<double>::quiet_NaN();
  long steps = 0, rhs_evals = 0;
  double wall_time_s = 0.0;
  bool interrupted = false;    ///< stopped by the caller: not a result, not journaled
};

/// The text of a case's InputError in its row; empty: e.what().
using InputErrorText = std::function<std::string(const InputError&)>;

/// Runs case k of cases.definition() (never throws for bad input or solver trouble: that is the row, its
/// message `describe(e)` for an InputError e).
CaseResult run_case(const CaseScenarios& cases, long k, const volatile bool* stop_flag = nullptr,
                    const InputErrorText& describe = {});

/// The indices into measure_table() of the definition's measure columns, in order.
std::vector<std::size_t> measure_columns(const Definition& d);
/// results.csv / journal.csv: the header, and one row (ending in '\n'). The chosen
/// measures (all by default) under their names, name[unit]; a measure a case does
/// not reach is an empty field.
std::string csv_header(const Definition& d);
std::string csv_row(const Definition& d, const CaseResult& r);
/// The columns of a row after the case index and the varied inputs.
std::vector<std::string> metric_columns(const Definition& d);

/// How to run a shard.
struct RunOptions {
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
  InputErrorText describe;
};

struct RunSummary {
  long shard_cases = 0;   ///< cases in this shard
  long resumed = 0;       ///< already in the journal before this call
  long ran = 0;           ///< finished in this call
  long failed = 0;        ///< rows whose status is not "completed" (whole shard)
  bool complete = false;  ///< every case has a row; results.csv was written
  double wall_time_s = 0.0;
};

/// Runs the cases of one shard into `dir` (created if missing). A directory that
/// holds another sweep or another shard is refused (InputError). A journal left
/// by an interrupted call is resumed: its complete rows are kept, a partial last
/// line is cut off, and only the missing cases run.
RunSummary run_sweep(const Definition& d, const std::string& dir, const RunOptions& options);

/// Joins shard directories into `out_dir` (sweep.json and results.csv): every
/// directory must hold a complete shard of the same sweep (same hash), and
/// together they must cover every case exactly once. Throws InputError. Returns
/// the number of rows.
long merge(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace jibsim::sweep
