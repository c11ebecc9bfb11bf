// sweep_case.cpp - one case of a sweep: its scenario, its run (without samples: the
// measures taken during the integration, as `jibsim run` takes them) and the measures
// of its row; a refused input or a failed run is the row's status, never an exception
// (see jibsim/sweep.hpp).
#include "jibsim/studies/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "jibsim/util/error.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/sim/simulator.hpp"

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

}  // namespace jibsim::sweep
