// optimize_driver.cpp - the multi-start NLopt driver: the methods offered, one
// start's NLopt instance with its objective and constraint callbacks, and `run`:
// the bounds checked, the baseline probed for the closing times and t_end, the
// starting points drawn, the starts on the worker pool, the best candidate and the
// status (see jibsim/optimize.hpp).
#include "jibsim/optimize.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>

#include "counter_random.hpp"
#include "jibsim/error.hpp"
#include "jibsim/linkage.hpp"
#include "optimize_parameters.hpp"
#include "thread_pool.hpp"

namespace jibsim::optimize {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// time after which valve i stays shut in a run, NaN while open at the end
double valve_close_time(const std::vector<Sample>& v, int i) {
  if (v.empty() || v.back().opening[i] != 0.0) return kNaN;
  for (std::size_t k = v.size(); k-- > 0;)
    if (v[k].opening[i] != 0.0) return v[std::min(k + 1, v.size() - 1)].t;
  return 0.0;
}

}  // namespace

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names{"cobyla", "bobyqa", "neldermead", "sbplx",
                                              "isres",  "direct", "crs"};
  return names;
}
bool is_global(const std::string& m) { return m == "isres" || m == "direct" || m == "crs"; }
bool takes_constraints(const std::string& m) { return m == "cobyla" || m == "isres"; }

namespace {

nlopt_algorithm algorithm_of(const std::string& m) {
  if (m == "cobyla") return NLOPT_LN_COBYLA;
  if (m == "bobyqa") return NLOPT_LN_BOBYQA;
  if (m == "neldermead") return NLOPT_LN_NELDERMEAD;
  if (m == "sbplx") return NLOPT_LN_SBPLX;
  if (m == "isres") return NLOPT_GN_ISRES;
  if (m == "direct") return NLOPT_GN_DIRECT_L;
  return NLOPT_GN_CRS2_LM;
}

const char* result_name(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "MAXTIME_REACHED";
    case NLOPT_FAILURE: return "FAILURE";
    case NLOPT_INVALID_ARGS: return "INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "FORCED_STOP";
    default: return "UNKNOWN";
  }
}

}  // namespace

namespace {

// what one start's NLopt callbacks share
struct StartContext {
  const Scenario* base;
  const Options* options;
  TargetPose target;
  double t_end;
  int start;
  nlopt_opt opt = nullptr;
  std::vector<Evaluation> history;
  // shared between starts
  std::mutex* mutex;
  long* done;
  double* best_so_far;
};

// evaluates x once; the constraint callback at the same x reuses the result
const Evaluation& evaluate_at(StartContext& c, const double* x) {
  const std::size_t n = c.options->variables.size();
  if (!c.history.empty() && std::equal(x, x + n, c.history.back().x.begin())) return c.history.back();
  Evaluation e;
  std::vector<double> xv(x, x + n);
  if (c.options->stop_flag && *c.options->stop_flag) {
    nlopt_force_stop(c.opt);
    e.failed = true;
    e.note = "interrupted";
  } else {
    try {
      const Scenario s = timed_scenario(*c.base, c.target, timings_at(*c.options, xv), c.t_end);
      e = evaluate(s, c.target, *c.options);
    } catch (const InputError& err) {
      e.failed = true;
      e.note = err.what();
    }
    if (c.options->stop_flag && *c.options->stop_flag) nlopt_force_stop(c.opt);
  }
  e.start = c.start;
  e.index = static_cast<long>(c.history.size()) + 1;
  e.x = std::move(xv);
  c.history.push_back(std::move(e));
  const Evaluation& last = c.history.back();
  {
    std::lock_guard<std::mutex> lock(*c.mutex);
    ++*c.done;
    if (last.feasible && !(last.objective >= *c.best_so_far)) *c.best_so_far = last.objective;
    if (c.options->progress) c.options->progress(*c.done, c.options->max_evals, *c.best_so_far);
  }
  return last;
}

double objective_callback(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free methods only
  StartContext& c = *static_cast<StartContext*>(data);
  const Evaluation& e = evaluate_at(c, x);
  if (takes_constraints(c.options->method)) return e.objective;
  double penalty = 0.0;
  for (double g : e.constraints) penalty += std::max(g, 0.0);
  return e.objective + kPenaltyWeight * penalty;
}

void constraint_callback(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  StartContext& c = *static_cast<StartContext*>(data);
  const Evaluation& e = evaluate_at(c, x);
  for (unsigned k = 0; k < m; ++k) result[k] = e.constraints[k];
}

// runs one start to its end
StartResult run_start(StartContext& c, long max_evals, double seconds_left, const std::vector<double>& x0) {
  const Options& o = *c.options;
  const unsigned n = static_cast<unsigned>(o.variables.size());
  StartResult sr;
  sr.start = c.start;
  if (o.max_time > 0.0 && seconds_left <= 0.0) {
    sr.nlopt_result = "MAXTIME_REACHED";
    sr.budget = true;
    return sr;
  }
  // NLopt's generator is per thread: seeded here, it depends on the start only
  nlopt_srand(splitmix64(o.seed ^ (0x5bd1e995ULL * (c.start + 1))));
  c.opt = nlopt_create(algorithm_of(o.method), n);
  std::vector<double> lo(n), hi(n), step(n), xtol(n);
  for (unsigned j = 0; j < n; ++j) {
    lo[j] = o.variables[j].lo;
    hi[j] = o.variables[j].hi;
    step[j] = 0.25 * (hi[j] - lo[j]);
    xtol[j] = o.xtol * (hi[j] - lo[j]);
  }
  nlopt_set_lower_bounds(c.opt, lo.data());
  nlopt_set_upper_bounds(c.opt, hi.data());
  nlopt_set_min_objective(c.opt, objective_callback, &c);
  if (takes_constraints(o.method)) {
    const std::vector<double> tol(kConstraintNames.size(), kFeasibilityTolerance);
    nlopt_add_inequality_mconstraint(c.opt, static_cast<unsigned>(kConstraintNames.size()),
                                     constraint_callback, &c, tol.data());
  }
  nlopt_set_maxeval(c.opt, static_cast<int>(max_evals));
  if (o.max_time > 0.0) nlopt_set_maxtime(c.opt, seconds_left);
  if (!is_global(o.method)) nlopt_set_initial_step(c.opt, step.data());
  nlopt_set_xtol_abs(c.opt, xtol.data());
  std::vector<double> x = x0;
  double f = 0.0;
  const nlopt_result res = nlopt_optimize(c.opt, x.data(), &f);
  nlopt_destroy(c.opt);
  c.opt = nullptr;
  sr.nlopt_result = result_name(res);
  sr.budget = res == NLOPT_MAXEVAL_REACHED || res == NLOPT_MAXTIME_REACHED;
  sr.evaluations = static_cast<long>(c.history.size());
  return sr;
}

}  // namespace

Result run(const Scenario& base, const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  check(base, o);
  Result r;
  r.variables = o.variables;
  r.target = target_pose(base, o);
  r.start_pose = {base.initial.alpha, base.initial.beta, base.initial.u3};
  r.u2_target = cylinder2_kinematics(base.crane.linkage, r.target.beta - r.target.alpha).U2;

  // every variable at its lower and upper bounds must give a valid scenario
  for (const Variable& v : o.variables)
    for (double value : {v.lo, v.hi}) {
      Timings t = o.fixed;
      field_of(t[v.cylinder], v.parameter) = value;
      try {
        timed_scenario(base, r.target, t, 1.0);
      } catch (const InputError& e) {
        throw InputError("--vary", v.name(), v.spec,
                         fmt::format("at {} = {} the scenario is refused: {}", v.name(), value, e.what()));
      }
    }

  // the baseline, run long enough to see when each valve closes
  r.baseline_timings = Timings{};
  const double probe_end = o.has_target ? 60.0 : 2.0 * o.target_time + 2.0;
  Options probe_options = o;
  probe_options.max_pressure = 0.0;
  const Scenario probe = timed_scenario(base, r.target, r.baseline_timings, probe_end);
  SimulationOptions so;
  so.stop_flag = o.stop_flag;
  so.energy_account = false;  // the objective reads states, pressures and loads only
  const SimulationResult pr = simulate(probe, so);
  std::array<double, 3> travel_time{};
  for (int i = 0; i < 3; ++i) {
    travel_time[i] = valve_close_time(pr.samples, i);
    if (!pr.status.ok() || !std::isfinite(travel_time[i]))
      throw InputError("optimize", "target", fmt::format("alpha={}, beta={}, u3={}", r.target.alpha, r.target.beta, r.target.u3),
                       fmt::format("the simultaneous opening does not bring cylinder {} to its target within {} s{}",
                                   i + 1, probe_end, pr.status.ok() ? "" : ": " + pr.status.message));
  }

  // t_end: the latest close the bounds allow (slowest level, latest start, longest ramps), then settle
  r.t_end = o.t_end;
  if (r.t_end <= 0.0) {
    double latest = 0.0;
    for (int i = 0; i < 3; ++i) {
      ValveTiming worst = o.fixed[i];
      double level_lo = worst.level;
      for (const Variable& v : o.variables) {
        if (v.cylinder != i) continue;
        if (v.parameter == Parameter::level) level_lo = v.lo;
        else if (v.parameter != Parameter::close_shift) field_of(worst, v.parameter) = v.hi;
      }
      latest = std::max(latest, worst.start + worst.open_ramp + 1.15 * travel_time[i] / level_lo + worst.close_ramp);
    }
    r.t_end = std::ceil(10.0 * (latest + o.settle)) / 10.0;
  }
  r.baseline_scenario = timed_scenario(base, r.target, r.baseline_timings, r.t_end);
  r.baseline = evaluate(r.baseline_scenario, r.target, o);

  // the starting points: start 0 given (or the centre), the others uniform in the box
  const std::size_t n = o.variables.size();
  std::vector<std::vector<double>> x0(o.starts, std::vector<double>(n));
  for (int s = 0; s < o.starts; ++s)
    for (std::size_t j = 0; j < n; ++j) {
      const Variable& v = o.variables[j];
      x0[s][j] = s == 0 ? v.x0 : v.lo + (v.hi - v.lo) * uniform_closed_open(o.seed, s, j);
    }

  // the starts on worker threads, each start whole on one thread
  std::mutex mutex;
  long done = 0;
  double best_so_far = kNaN;
  std::vector<StartContext> contexts(o.starts);
  std::vector<StartResult> results(o.starts);
  for (int s = 0; s < o.starts; ++s)
    contexts[s] = {&base, &o, r.target, r.t_end, s, nullptr, {}, &mutex, &done, &best_so_far};
  const double deadline = o.max_time;
  auto run_one = [&](std::size_t s) {
    const long share = o.max_evals / o.starts + (static_cast<long>(s) < o.max_evals % o.starts ? 1 : 0);
    const double left = deadline - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    results[s] = run_start(contexts[s], share, left, x0[s]);
  };
  run_jobs(static_cast<std::size_t>(o.starts), worker_threads(o.threads, static_cast<std::size_t>(o.starts)), run_one);

  // the history in (start, index) order and the best candidate
  for (StartContext& c : contexts)
    for (Evaluation& e : c.history) r.history.push_back(std::move(e));
  r.starts = results;
  const Evaluation* best = nullptr;
  for (const Evaluation& e : r.history)
    if (e.feasible && (!best || e.objective < best->objective)) best = &e;
  const bool feasible = best != nullptr;
  if (!best) {  // no feasible point: the run with the least violation
    auto violation = [](const Evaluation& e) {
      double v = 0.0;
      for (double g : e.constraints) v += std::max(g, 0.0);
      return v;
    };
    for (const Evaluation& e : r.history)
      if (!e.failed && (!best || violation(e) < violation(*best))) best = &e;
  }
  const bool interrupted = o.stop_flag && *o.stop_flag;
  bool budget = false;
  for (const StartResult& s : r.starts) budget |= s.budget;
  if (best) {
    r.best = *best;
    r.best_timings = timings_at(o, best->x);
    r.best_scenario = timed_scenario(base, r.target, r.best_timings, r.t_end);
    r.best_scenario.name = base.name + "-optimized";
  }
  if (interrupted) {
    r.status = "interrupted";
    r.message = "stopped on request; the best candidate so far is reported";
  } else if (!feasible) {
    r.status = "infeasible";
    r.message = best ? "no candidate met every constraint; the least violating one is reported"
                     : "every candidate run failed";
  } else if (budget) {
    r.status = "budget";
    r.message = fmt::format("the evaluation or time budget ended the search; the best of {} evaluations is reported",
                            r.history.size());
  } else {
    r.status = "converged";
    r.message = fmt::format("every start met its tolerance after {} evaluations in all", r.history.size());
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}
}  // namespace jibsim::optimize
