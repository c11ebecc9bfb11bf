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
// Each case is the base Scenario with the varied keys set (with_numbers,
// model/scenario_keys.hpp: the keys that follow others follow again unless the base gave
// them), then validated, so that its checks and messages are those of any scenario. A case
// whose input is refused, or whose run ends early, is a row with its status and
// reason, never the end of the batch.
//
// Shards are 0-based: shard i/N holds the cases k with k mod N == i, 0 <= i < N.
// run_cases runs them in memory; io/sweep_shard.hpp runs a shard into a directory
// (journal, resume, results.csv) and merges shards.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/measures/measures.hpp"
#include "jibsim/util/error.hpp"
#include <optional>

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
  /// The base scenario resolved (its file with base_overrides): every case starts from
  /// it. Set it with io::parse_sweep_base (io/sweep_files.hpp), or to a Scenario of one's own.
  std::optional<Scenario> base;
  /// The scenario text as read and its overrides ("key=value"): what sweep.json records
  /// and definition_hash names; the cases are built from `base`, never from the text.
  std::string base_toml;
  std::vector<std::string> base_overrides;
  std::vector<GridAxis> grid;
  std::vector<RandomAxis> random;
  long samples = 0;          ///< random draws; 0 without random axes
  std::uint64_t seed = 0;
  /// The measure columns of the rows, names of measure_table() in the order wanted;
  /// empty: every measure (docs/MEASURES.md).
  std::vector<std::string> measures;
};

/// Checks the definition against its base scenario: the base is set, every varied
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

/// The scenarios of a sweep's cases: scenario(k) is case_scenario(d, k). `d` must
/// outlive it; read-only, shared by the worker threads.
class CaseScenarios {
 public:
  /// Throws std::invalid_argument when d.base is not set.
  explicit CaseScenarios(const Definition& d);
  explicit CaseScenarios(Definition&&) = delete;  // kept by reference
  const Definition& definition() const { return d_; }
  Scenario scenario(long k) const;

 private:
  const Definition& d_;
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

/// The columns of a sweep's rows, name[unit] (docs/MEASURES.md): case[1], each varied key
/// as KEY[SI], status[text], message[text], t_final[s], the chosen measures (all by
/// default), rtol[1], atol[SI], steps[1], rhs_evals[1], wall_time[s].
std::vector<std::string> result_columns(const Definition& d);

/// One field of a row: an integer or a number (NaN: absent, an empty CSV field), a name
/// (the status) or a text (the message).
struct RowField {
  enum class Kind { integer, number, name, text };
  Kind kind = Kind::number;
  double number = std::numeric_limits<double>::quiet_NaN();
  std::string text;
};
/// The row of case result r, in the order of result_columns(d).
std::vector<RowField> result_row(const Definition& d, const CaseResult& r);
/// A field as a CSV field holds it: an integer's digits, csv_number of a number
/// (empty when absent), a name as it is, a text csv_quoted.
std::string csv_field(const RowField& f);

/// How to run a sweep's cases in memory.
struct CaseRunOptions {
  int threads = 1;  ///< worker threads; 0: one per hardware thread
  long shard_index = 0, shard_count = 1;  ///< the cases k with k mod shard_count == shard_index
  /// Polled between cases and inside runs; when it becomes true no case starts any
  /// more and the cases it cut short are left out of the result. May be null.
  const volatile bool* stop_flag = nullptr;
  /// Called after every finished case with (done, total, failed), from one thread at a time.
  std::function<void(long, long, long)> progress;
  /// The message of a case's InputError in its row; empty: e.what(). Called from the workers.
  InputErrorText describe;
};
/// Runs the cases of one shard on a thread pool and returns their rows in case order
/// (a case the stop flag cut short is not among them).
std::vector<CaseResult> run_cases(const CaseScenarios& cases, const CaseRunOptions& options = {});

}  // namespace jibsim::sweep
