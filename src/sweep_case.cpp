// sweep_case.cpp - one case of a sweep: its scenario, its run (samples of states and
// pressures only) and the measures of its row; a refused input or a failed run is
// the row's status, never an exception (see jibsim/sweep.hpp).
#include "jibsim/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "jibsim/error.hpp"
#include "jibsim/metrics.hpp"
#include "jibsim/simulate.hpp"

namespace jibsim::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// the paper table's averaging window for steady rates and pressures [s]
constexpr double kWindowStart = 0.2;
constexpr double kWindowEnd = 0.4;
// residual sway is taken over this last stretch of the run [s]
constexpr double kResidualWindow = 1.0;

}  // namespace

CaseResult run_case(const Definition& d, long k, const volatile bool* stop_flag) {
  const auto wall0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.index = k;
  r.inputs = case_values(d, k);
  // metrics that a case does not reach stay empty
  r.t_final = r.nu_abs_max = r.t_nu_abs_max = r.residual_sway = kNaN;
  r.p_abs_max[0] = r.p_abs_max[1] = r.p_abs_max[2] = kNaN;
  r.p_steady[0] = r.p_steady[1] = kNaN;
  r.alpha_dot_steady = r.beta_dot_steady = r.u3_dot_steady = kNaN;
  auto stamp = [&] {
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };

  // the scenario: a refused input is this case's row
  Scenario scenario;
  try {
    scenario = case_scenario(d, k);
  } catch (const InputError& e) {
    r.status = "input_error";
    r.message = e.what();
    stamp();
    return r;
  }

  // the run, with the samples the metrics need
  SimulationOptions options;
  options.record_samples = true;
  options.sample_loads = false;  // the metrics below use states and pressures only
  options.energy_account = false;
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

  // extremes over the run and over its last second
  const std::vector<Sample>& ss = run.samples;
  if (!ss.empty()) {
    r.nu_abs_max = r.residual_sway = 0.0;
    r.t_nu_abs_max = ss.front().t;
    r.p_abs_max[0] = r.p_abs_max[1] = r.p_abs_max[2] = 0.0;
    const double t_residual = ss.back().t - kResidualWindow;
    for (const Sample& s : ss) {
      const double a = std::abs(s.nu);
      if (a > r.nu_abs_max) r.nu_abs_max = a, r.t_nu_abs_max = s.t;
      if (s.t >= t_residual) r.residual_sway = std::max(r.residual_sway, a);
      for (int i = 0; i < 3; ++i) r.p_abs_max[i] = std::max(r.p_abs_max[i], std::abs(s.p[i]));
    }
  }

  // the paper table's steady values (NaN when the run ends before the window)
  auto rate = [&](double (*pos)(const Sample&)) {
    return (interpolate(ss, pos, kWindowEnd) - interpolate(ss, pos, kWindowStart)) /
           (kWindowEnd - kWindowStart);
  };
  r.alpha_dot_steady = rate([](const Sample& s) { return s.alpha; });
  r.beta_dot_steady = rate([](const Sample& s) { return s.beta; });
  r.u3_dot_steady = rate([](const Sample& s) { return s.u3; });
  r.p_steady[0] = window_mean(ss, [](const Sample& s) { return s.p[0]; }, kWindowStart, kWindowEnd);
  r.p_steady[1] = window_mean(ss, [](const Sample& s) { return s.p[1]; }, kWindowStart, kWindowEnd);
  stamp();
  return r;
}

}  // namespace jibsim::sweep
