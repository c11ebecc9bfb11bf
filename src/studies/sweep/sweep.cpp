// sweep.cpp - the cases of a sweep run in memory: one case's scenario, its run (without
// samples: the measures taken during the integration, as `jibsim run` takes them) and
// the measures of its row, a refused input or a failed run the row's status, never an
// exception; a shard's cases on the thread pool (studies/sweep.hpp).
#include "jibsim/studies/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>

#include "jibsim/util/error.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/sim/simulator.hpp"
#include "util/thread_pool.hpp"

namespace jibsim::sweep {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

CaseResult run_case(const CaseScenarios& cases, long k, const volatile bool* stop_flag,
                    const InputErrorText& describe) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Definition& d = cases.definition();
  CaseResult r;
  r.index = k;
  r.inputs = case_values(d, k);
  // measures that a case does not reach stay absent (Measures starts so)
  r.t_final = kNaN;
  auto stamp = [&] {
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };

  // the scenario, from the base parsed once: a refused input is this case's row
  Scenario scenario;
  try {
    scenario = cases.scenario(k);
  } catch (const InputError& e) {
    r.status = "input_error";
    r.message = describe ? describe(e) : e.what();
    stamp();
    return r;
  }
  r.rtol = scenario.solver.rtol;
  r.atol = scenario.solver.atol;

  // the run, with what every measure needs: the measures taken during the integration
  // (SimulationOptions::measure) and the energy account's totals; no samples
  SimulationOptions options;
  options.record_samples = false;
  options.stop_flag = stop_flag;
  SimulationResult run;
  try {
    run = simulate(scenario, options);
  } catch (const std::exception& e) {
    r.status = "error";
    r.message = e.what();
    stamp();
    return r;
  }
  r.status = to_string(run.status.reason);
  r.message = run.status.message;
  if (!run.status.cvode_flag.empty()) r.message = run.status.cvode_flag + ": " + r.message;
  r.interrupted = run.status.reason == StopReason::interrupted;
  r.t_final = run.status.t;
  r.steps = run.stats.steps;
  r.rhs_evals = run.stats.rhs_evals;

  // every measure of measures.hpp, as `jibsim run` computes them
  r.measures = measure_run(scenario, run);
  stamp();
  return r;
}

std::vector<CaseResult> run_cases(const CaseScenarios& cases, const CaseRunOptions& opt) {
  const long n_cases = case_count(cases.definition());
  const long n = n_cases > opt.shard_index ? (n_cases - opt.shard_index + opt.shard_count - 1) / opt.shard_count : 0;
  // the rows as they finish (memory grows with the cases run, not with the shard's size)
  std::vector<CaseResult> rows;
  std::mutex rows_mutex;
  long failed = 0;
  auto run_one = [&](std::size_t i) {
    CaseResult r = run_case(cases, opt.shard_index + static_cast<long>(i) * opt.shard_count, opt.stop_flag, opt.describe);
    if (r.interrupted) return;  // cut short: not a result
    std::lock_guard lock(rows_mutex);
    if (r.status != "completed") ++failed;
    rows.push_back(std::move(r));
    if (opt.progress) opt.progress(static_cast<long>(rows.size()), n, failed);
  };
  auto keep_going = [&] { return !(opt.stop_flag && *opt.stop_flag); };
  const auto jobs = static_cast<std::size_t>(n);
  run_jobs(jobs, worker_threads(opt.threads, jobs), run_one, keep_going);
  std::sort(rows.begin(), rows.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
  return rows;
}

}  // namespace jibsim::sweep
