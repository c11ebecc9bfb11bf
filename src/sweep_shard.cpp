// sweep_shard.cpp - running one shard of a sweep: its directory claimed, the journal
// resumed, the pending cases on the worker pool, results.csv once every case has a
// row (see jibsim/sweep.hpp).
//
// Each worker takes the next pending case, builds its Scenario through
// io::parse_scenario (one Scenario per case, read-only during its run) and calls
// simulate, which owns its CVODE memory: nothing is shared between runs but the
// Definition, which is only read. Finished rows go to the journal under a mutex.
#include "jibsim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <vector>

#include "io/sweep_journal.hpp"
#include "jibsim/io/text.hpp"
#include "thread_pool.hpp"

namespace jibsim::sweep {

RunSummary run_sweep(const Definition& d, const std::string& dir, const RunOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  check(d);
  const long n_cases = case_count(d);
  const std::string hash = definition_hash(d);
  const std::string header = csv_header(d);
  const std::size_t n_inputs = varied_keys(d).size();
  const std::size_t n_fields = n_inputs + 1 + metric_columns().size();
  // a journal row is kept when it is of this shard, its inputs are those of its case
  // (as csv_row writes them) and its status a name: an edited or damaged row is rerun
  auto in_shard = [&](long k, const std::vector<std::string>& fields) {
    if (!(k >= 0 && k < n_cases && k % opt.shard_count == opt.shard_index)) return false;
    const std::vector<double> values = case_values(d, k);
    for (std::size_t i = 0; i < n_inputs; ++i)
      if (fields[1 + i] != io::csv_number(values[i])) return false;
    const std::string& status = fields[1 + n_inputs];
    return !status.empty() && std::all_of(status.begin(), status.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; });
  };

  // the directory and its journal: the rows of an earlier call are kept
  claim_directory(d, dir, hash, opt.shard_index, opt.shard_count);
  Journal journal(dir, header, n_fields, in_shard);

  // the pending cases of this shard, in case order
  RunSummary sum;
  std::vector<long> pending;
  for (long k = opt.shard_index; k < n_cases; k += opt.shard_count) {
    ++sum.shard_cases;
    if (!journal.rows().count(k)) pending.push_back(k);
  }
  sum.resumed = sum.shard_cases - static_cast<long>(pending.size());
  for (const auto& [k, line] : journal.rows())
    if (row_status(line, n_inputs) != "completed") ++sum.failed;

  // the pool: each worker takes the next pending case until none is left or a stop
  std::atomic<long> finished{0};
  std::mutex journal_mutex;
  auto keep_going = [&] {
    return !(opt.stop_flag && *opt.stop_flag) && !(opt.stop_after >= 0 && finished.load() >= opt.stop_after);
  };
  auto run_one = [&](std::size_t slot) {
    const long k = pending[slot];
    const CaseResult r = run_case(d, k, opt.stop_flag);
    if (r.interrupted) return;  // dropped: the rerun does it again
    const std::string line = csv_row(r);
    std::lock_guard lock(journal_mutex);
    journal.append(k, line);
    ++sum.ran;
    if (r.status != "completed") ++sum.failed;
    ++finished;
    if (opt.progress) opt.progress(static_cast<long>(journal.rows().size()), sum.shard_cases, sum.failed);
  };
  run_jobs(pending.size(), worker_threads(opt.threads, pending.size()), run_one, keep_going);
  journal.sync();

  // complete: results.csv in case order, atomically
  sum.complete = static_cast<long>(journal.rows().size()) == sum.shard_cases;
  if (sum.complete) write_results(dir, header, journal.rows());
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

}  // namespace jibsim::sweep
