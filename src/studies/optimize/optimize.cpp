// optimize.cpp - the multi-start NLopt driver: the methods offered, one
// start's NLopt instance with its objective and constraint callbacks, and `run`:
// the bounds checked, the baseline probed for the closing times and t_end, the
// starting points drawn, the starts on the worker pool, the best candidate and the
// status (see jibsim/studies/optimize.hpp).
#include "jibsim/studies/optimize.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>

#include "util/counter_random.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "studies/optimize/parameters.hpp"
#include "util/thread_pool.hpp"

namespace jibsim::optimize {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names{"cobyla", "bobyqa", "neldermead", "sbplx",
                                              "isres",  "direct", "crs"};
  return names;
}
const char* to_string(Method m) { return method_names()[static_cast<std::size_t>(m)].c_str(); }
Method parse_method(const std::string& text) {
  const std::vector<std::string>& names = method_names();
  const auto it = std::find(names.begin(), names.end(), text);
  if (it == names.end())
    throw InputError("optimize", "method", text,
                     "unknown method; expected cobyla, bobyqa, neldermead, sbplx, isres, direct or crs");
  return static_cast<Method>(it - names.begin());
}
bool is_global(Method m) { return m == Method::isres || m == Method::direct || m == Method::crs; }
bool takes_constraints(Method m) { return m == Method::cobyla || m == Method::isres; }

const char* to_string(Status s) {
  switch (s) {
    case Status::converged: return "converged";
    case Status::budget: return "budget";
    case Status::infeasible: return "infeasible";
    case Status::interrupted: return "interrupted";
  }
  return "?";
}

namespace {

nlopt_algorithm algorithm_of(Method m) {
  switch (m) {
    case Method::cobyla: return NLOPT_LN_COBYLA;
    case Method::bobyqa: return NLOPT_LN_BOBYQA;
    case Method::neldermead: return NLOPT_LN_NELDERMEAD;
    case Method::sbplx: return NLOPT_LN_SBPLX;
    case Method::isres: return NLOPT_GN_ISRES;
    case Method::direct: return NLOPT_GN_DIRECT_L;
    case Method::crs: return NLOPT_GN_CRS2_LM;
  }
  return NLOPT_LN_COBYLA;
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
  /// the largest |objective| of a candidate that did not fail, from the baseline's on:
  /// a failed candidate counts above it (objective_callback)
  double worst;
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
      // the candidate's crane (a geometry the checks refuse fails here), then its move
      const Scenario design = design_scenario(*c.base, *c.options, xv);
      const Scenario s = timed_scenario(design, c.target, timings_at(*c.options, xv), c.t_end);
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
  // a failed candidate (no run, a refused geometry) counts kFailedObjective, or twice
  // the largest |objective| seen when that is larger: worse than every candidate seen,
  // whatever the objective's scale
  if (!e.failed && std::isfinite(e.objective)) c.worst = std::max(c.worst, std::abs(e.objective));
  const double objective = e.failed ? std::max(kFailedObjective, 2.0 * c.worst) : e.objective;
  if (takes_constraints(c.options->method)) return objective;
  double penalty = 0.0;
  for (double g : e.constraints) penalty += std::max(g, 0.0);
  return objective + kPenaltyWeight * penalty;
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

namespace {

// every valve variable at its lower and upper bounds must give a valid scenario (a
// design variable's candidates are checked one by one: a refused one fails)
void check_bounds_give_scenarios(const Scenario& base, const Options& o, const TargetPose& target) {
  for (const Variable& v : o.variables)
    for (double value : {v.lo, v.hi}) {
      if (!v.timing()) continue;
      Timings t = o.fixed;
      field_of(t[v.cylinder], v.parameter) = value;
      try {
        timed_scenario(base, target, t, 1.0);
      } catch (const InputError& e) {
        throw InputError("optimize", "vary", v.spec,
                         fmt::format("at {} = {} the scenario is refused: {}", v.name(), value, e.what()));
      }
    }
}

// the baseline (the simultaneous opening), run long enough to see when each valve
// closes: the time each valve's travel takes [s]; throws InputError when a valve
// never reaches its target
std::array<double, 3> baseline_travel_times(const Scenario& base, const Options& o, const TargetPose& target) {
  const double probe_end = o.has_target ? 60.0 : 2.0 * o.target_time + 2.0;
  const Scenario probe = timed_scenario(base, target, Timings{}, probe_end);
  SimulationOptions so;
  so.stop_flag = o.stop_flag;
  so.energy_account = false;  // the objective reads states, pressures and loads only
  const SimulationResult pr = simulate(probe, so);
  std::array<double, 3> travel_time{};
  for (int i = 0; i < 3; ++i) {
    travel_time[i] = pr.samples.empty() ? kNaN : valve_close_time(pr.samples, i);
    // the target is the given pose, or the one the base reaches at target_time
    if (!pr.status.ok() || !std::isfinite(travel_time[i]))
      throw InputError("optimize", o.has_target ? "target" : "target_time",
                       o.has_target ? fmt::format("alpha={}, beta={}, u3={}", target.alpha, target.beta, target.u3)
                                    : fmt::format("{}", o.target_time),
                       fmt::format("the simultaneous opening does not bring cylinder {} to its target (alpha={}, "
                                   "beta={}, u3={}) within {} s{}",
                                   i + 1, target.alpha, target.beta, target.u3, probe_end,
                                   pr.status.ok() ? "" : ": " + pr.status.message));
  }
  return travel_time;
}

// t_end: the latest close the bounds allow (slowest level, latest start, longest
// ramps; the slew's schedule, slew_duration long, from its latest start), then settle,
// rounded up to 0.1 s [s]
double automatic_t_end(const Options& o, const std::array<double, 3>& travel_time, double slew_duration) {
  double latest = 0.0;
  for (int i = 0; i < 3; ++i) {
    ValveTiming worst = o.fixed[i];
    double level_lo = worst.level;
    for (const Variable& v : o.variables) {
      if (!v.timing() || v.cylinder != i) continue;
      if (v.parameter == Parameter::level) level_lo = v.lo;
      else if (v.parameter != Parameter::close_shift) field_of(worst, v.parameter) = v.hi;
    }
    latest = std::max(latest, worst.start + worst.open_ramp + 1.15 * travel_time[i] / level_lo + worst.close_ramp);
  }
  // the slew: its schedule's last point after its latest start
  if (slew_duration > 0.0) {
    double start = o.fixed[kSlewValve].start;
    for (const Variable& v : o.variables)
      if (v.timing() && v.cylinder == kSlewValve) start = v.hi;
    latest = std::max(latest, start + slew_duration);
  }
  return std::ceil(10.0 * (latest + o.settle)) / 10.0;
}

// the starting points: start 0 given (or the centre), the others uniform in the box
std::vector<std::vector<double>> starting_points(const Options& o) {
  const std::size_t n = o.variables.size();
  std::vector<std::vector<double>> x0(o.starts, std::vector<double>(n));
  for (int s = 0; s < o.starts; ++s)
    for (std::size_t j = 0; j < n; ++j) {
      const Variable& v = o.variables[j];
      x0[s][j] = s == 0 ? v.x0 : v.lo + (v.hi - v.lo) * uniform_closed_open(o.seed, s, j);
    }
  return x0;
}

// the starts on worker threads, each start whole on one thread with its share of the
// evaluation budget and what is left of the time budget since t0; the history in
// (start, index) order
void run_starts(const Scenario& base, const Options& o, std::chrono::steady_clock::time_point t0, Result& r) {
  const std::vector<std::vector<double>> x0 = starting_points(o);
  std::mutex mutex;
  long done = 0;
  double best_so_far = kNaN;
  std::vector<StartContext> contexts(o.starts);
  std::vector<StartResult> results(o.starts);
  for (int s = 0; s < o.starts; ++s)
    contexts[s] = {&base, &o, r.target, r.t_end, s, std::isfinite(r.baseline.objective) ? std::abs(r.baseline.objective) : 0.0,
                   nullptr, {}, &mutex, &done, &best_so_far};
  auto run_one = [&](std::size_t s) {
    const long share = o.max_evals / o.starts + (static_cast<long>(s) < o.max_evals % o.starts ? 1 : 0);
    const double left = o.max_time - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    results[s] = run_start(contexts[s], share, left, x0[s]);
  };
  run_jobs(static_cast<std::size_t>(o.starts), worker_threads(o.threads, static_cast<std::size_t>(o.starts)), run_one);
  for (StartContext& c : contexts)
    for (Evaluation& e : c.history) r.history.push_back(std::move(e));
  r.starts = std::move(results);
}

// the sum of the violated constraints
double violation(const Evaluation& e) {
  double v = 0.0;
  for (double g : e.constraints) v += std::max(g, 0.0);
  return v;
}

// the best feasible candidate, else the run with the least violation, else null
const Evaluation* best_candidate(const std::vector<Evaluation>& history) {
  const Evaluation* best = nullptr;
  for (const Evaluation& e : history)
    if (e.feasible && (!best || e.objective < best->objective)) best = &e;
  if (best) return best;
  for (const Evaluation& e : history)
    if (!e.failed && (!best || violation(e) < violation(*best))) best = &e;
  return best;
}

// the status and its sentence, from how the starts ended and the best candidate
void set_status(const Options& o, const Evaluation* best, Result& r) {
  bool budget = false;
  for (const StartResult& s : r.starts) budget |= s.budget;
  if (o.stop_flag && *o.stop_flag) {
    r.status = Status::interrupted;
    r.message = "stopped on request; the best candidate so far is reported";
  } else if (!best || !best->feasible) {
    r.status = Status::infeasible;
    r.message = best ? "no candidate met every constraint; the least violating one is reported"
                     : "every candidate run failed";
  } else if (budget) {
    r.status = Status::budget;
    r.message = fmt::format("the evaluation or time budget ended the search; the best of {} evaluations is reported",
                            r.history.size());
  } else {
    r.status = Status::converged;
    r.message = fmt::format("every start met its tolerance after {} evaluations in all", r.history.size());
  }
}

// a design whose working-range pressure is beyond every relief setting: the sentence says
// why (docs/STUDIES.md §3, working_range_peak_pressure)
void note_beyond_relief(Result& r) {
  const double p = r.best.measures.value("working_range_peak_pressure");
  if (!std::isfinite(p)) return;
  double relief = 0.0;
  bool derived_strokes = false;
  for (const Cylinder& c : r.best_scenario.crane.cylinders) {
    relief = std::max({relief, c.relief_pressure_a, c.relief_pressure_b});
    derived_strokes |= c.stroke == 0.0;
  }
  if (p <= relief) return;
  r.message += fmt::format(
      "; working_range_peak_pressure {:.4g} Pa is beyond every relief setting ({:.4g} Pa): the working range "
      "runs to the ends set by the strokes, the toggle and a lever arm of 1 mm/rad{}",
      p, relief,
      derived_strokes ? ", and the strokes derived from the start pose (stroke = 0) reach past a real cylinder's "
                        "travel: give retracted_length and stroke"
                      : "");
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
  check_bounds_give_scenarios(base, o, r.target);

  // the end of every run (the baseline must reach the target in any case), and the baseline on it
  const std::array<double, 3> travel_time = baseline_travel_times(base, o, r.target);
  const double slew_duration = base.slewing.enabled ? base.slewing.drive.spool.points.back().t : 0.0;
  r.t_end = o.t_end > 0.0 ? o.t_end : automatic_t_end(o, travel_time, slew_duration);
  r.baseline_timings = Timings{};
  r.baseline_scenario = timed_scenario(base, r.target, r.baseline_timings, r.t_end);
  r.baseline = evaluate(r.baseline_scenario, r.target, o);

  // the search, and the best candidate it found
  run_starts(base, o, t0, r);
  const Evaluation* best = best_candidate(r.history);
  if (best) {
    r.best = *best;
    r.best_timings = timings_at(o, best->x);
    r.best_scenario = timed_scenario(design_scenario(base, o, best->x), r.target, r.best_timings, r.t_end);
    r.best_scenario.name = base.name + "-optimized";
  }
  set_status(o, best, r);
  if (best) note_beyond_relief(r);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}
}  // namespace jibsim::optimize
