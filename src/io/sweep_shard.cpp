// sweep_shard.cpp - running one shard of a sweep: its directory claimed, the journal
// resumed, the pending cases on the worker pool, results.csv once every case has a
// row (io/sweep_shard.hpp).
//
// The pending cases are never listed: the i-th is found from the gaps between the
// journal's done intervals, so a shard of 10^12 cases starts at once and runs in
// constant memory. Each worker takes the next pending case, builds its Scenario from the
// base Scenario (CaseScenarios: one Scenario per case, read-only during its run) and
// calls simulate, which reuses the thread's Simulator: nothing is shared between runs but
// the Definition, which is only read. Finished rows go to the journal under a mutex.
#include "jibsim/io/sweep_shard.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iterator>
#include <mutex>
#include <vector>

#include "io/sweep_journal.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/util/text.hpp"
#include "util/thread_pool.hpp"

namespace jibsim::io {

using namespace sweep;

namespace {

// the shard positions not yet done, as gaps between the done intervals, with the
// number of pending positions before each: the i-th pending case without a list of them
class PendingCases {
 public:
  PendingCases(const IntervalSet& done, long n_positions) {
    long from = 0;
    auto add = [&](long a, long b) {
      if (b > a) gaps_.push_back({a, b, count_}), count_ += b - a;
    };
    for (const auto& [a, b] : done.intervals()) add(from, std::min(a, n_positions)), from = b;
    add(from, n_positions);
  }
  long count() const { return count_; }
  /// the position of the i-th pending case, 0 <= i < count()
  long position(long i) const {
    const auto it = std::upper_bound(gaps_.begin(), gaps_.end(), i,
                                     [](long x, const Gap& g) { return x < g.before; });
    const Gap& g = *std::prev(it);
    return g.start + (i - g.before);
  }

 private:
  struct Gap {
    long start, end, before;
  };
  std::vector<Gap> gaps_;
  long count_ = 0;
};

}  // namespace

SweepSummary run_sweep(const Definition& d, const std::string& dir, const SweepOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  check(d);
  const CaseScenarios cases(d);
  const long n_cases = case_count(d);
  const std::string hash = definition_hash(d);
  const std::string header = csv_header(d);
  const std::size_t n_inputs = varied_keys(d).size();
  const std::size_t n_fields = result_columns(d).size();
  SweepSummary sum;
  // a journal row is kept when it is of this shard, its inputs are those of its case
  // (as csv_row writes them) and its status a name: an edited or damaged row is rerun
  auto in_shard = [&](long k, const std::vector<std::string>& fields) {
    if (!(k >= 0 && k < n_cases && k % opt.shard_count == opt.shard_index)) return false;
    const std::vector<double> values = case_values(d, k);
    for (std::size_t i = 0; i < n_inputs; ++i)
      if (fields[1 + i] != csv_number(values[i])) return false;
    const std::string& status = fields[1 + n_inputs];
    const bool named = !status.empty() && std::all_of(status.begin(), status.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || c == '_';
    });
    if (named && status != "completed") ++sum.failed;
    if (named && status == "input_error") ++sum.refused;
    return named;
  };

  // the directory and its journal: the rows of an earlier call are kept
  claim_directory(d, dir, hash, opt.shard_index, opt.shard_count);
  Journal journal(dir, header, n_fields, opt.shard_count, in_shard);

  // the pending cases of this shard, in case order, generated as they are taken:
  // memory does not grow with the number of cases
  sum.shard_cases = n_cases > opt.shard_index ? (n_cases - opt.shard_index + opt.shard_count - 1) / opt.shard_count : 0;
  const PendingCases pending(journal.done(), sum.shard_cases);
  sum.resumed = sum.shard_cases - pending.count();

  // the pool: each worker takes the next pending case until none is left or a stop
  std::atomic<long> finished{0};
  std::mutex journal_mutex;
  auto keep_going = [&] {
    return !(opt.stop_flag && *opt.stop_flag) && !(opt.stop_after >= 0 && finished.load() >= opt.stop_after);
  };
  auto run_one = [&](std::size_t i) {
    const long k = opt.shard_index + pending.position(static_cast<long>(i)) * opt.shard_count;
    const CaseResult r = run_case(cases, k, opt.stop_flag, opt.describe);
    if (r.interrupted) return;  // dropped: the rerun does it again
    const std::string line = csv_row(d, r);
    std::lock_guard lock(journal_mutex);
    journal.append(k, line);
    ++sum.ran;
    if (r.status != "completed") ++sum.failed;
    if (r.status == "input_error") ++sum.refused;
    ++finished;
    if (opt.progress) opt.progress(journal.done().size(), sum.shard_cases, sum.failed);
  };
  const auto n_pending = static_cast<std::size_t>(pending.count());
  run_jobs(n_pending, worker_threads(opt.threads, n_pending), run_one, keep_going);
  journal.sync();

  // complete: results.csv in case order from the journal, atomically
  sum.complete = journal.done().size() == sum.shard_cases;
  if (sum.complete) write_results(dir, header, n_fields, opt.shard_index, opt.shard_count, sum.shard_cases);
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

std::string csv_header(const Definition& d) {
  std::string h;
  for (const std::string& c : result_columns(d)) h += (h.empty() ? "" : ",") + c;
  return h;
}

std::string csv_row(const Definition& d, const CaseResult& r) {
  std::string line;
  for (const RowField& f : result_row(d, r)) {
    if (!line.empty()) line.push_back(',');
    line += csv_field(f);
  }
  line.push_back('\n');
  return line;
}

void parse_sweep_base(Definition& d) { d.base = parse_scenario(d.base_toml, d.base_source, d.base_overrides); }

}  // namespace jibsim::io
