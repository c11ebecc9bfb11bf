// optimize.cpp - valve timing optimisation with NLopt: the decision variables and
// objective parsed from their specs, the candidate scenario of a set of timings,
// its evaluation (one simulation), the multi-start driver on worker threads, and
// the text of the output files. See jibsim/optimize.hpp for the problem.
#include "jibsim/optimize.hpp"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/error.hpp"
#include "jibsim/linkage.hpp"
#include "jibsim/target_move.hpp"

namespace jibsim::optimize {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// a drive this close to its target length does not move [m]
constexpr double kStill = 1e-9;

// whole-string number parse; false for junk or non-finite values
bool parse_finite(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (;;) {
    const std::size_t at = text.find(sep, from);
    parts.push_back(text.substr(from, at - from));
    if (at == std::string::npos) return parts;
    from = at + 1;
  }
}

struct ParameterInfo {
  Parameter parameter;
  const char* name;
  double min, max;  // physical range, inclusive
  bool open_below;  // the minimum itself is excluded
  const char* unit;
};

const std::array<ParameterInfo, 5>& parameter_infos() {
  static const std::array<ParameterInfo, 5> infos{{
      {Parameter::start, "start", 0.0, 60.0, false, "s"},
      {Parameter::open_ramp, "open_ramp", 1e-3, 10.0, false, "s"},
      {Parameter::close_ramp, "close_ramp", 1e-3, 10.0, false, "s"},
      {Parameter::level, "level", 0.0, 1.0, true, "-"},
      {Parameter::close_shift, "close_shift", -0.5, 0.5, false, "rad or m"},
  }};
  return infos;
}

double& field_of(ValveTiming& v, Parameter p) {
  switch (p) {
    case Parameter::start: return v.start;
    case Parameter::open_ramp: return v.open_ramp;
    case Parameter::close_ramp: return v.close_ramp;
    case Parameter::level: return v.level;
    case Parameter::close_shift: return v.close_shift;
  }
  return v.start;
}

// "cylinderN.param" -> cylinder index and parameter; throws InputError(source, spec, ...)
void parse_key(const std::string& key, const std::string& source, const std::string& spec,
               int& cylinder, const ParameterInfo*& info) {
  const std::size_t dot = key.find('.');
  const std::string head = key.substr(0, dot);
  if (dot == std::string::npos || head.size() != 9 || head.rfind("cylinder", 0) != 0 ||
      head[8] < '1' || head[8] > '3')
    throw InputError(source, key, spec,
                     "expected cylinderN.PARAM with N = 1, 2 or 3, e.g. cylinder1.start");
  cylinder = head[8] - '1';
  const std::string param = key.substr(dot + 1);
  for (const ParameterInfo& i : parameter_infos())
    if (param == i.name) {
      info = &i;
      return;
    }
  throw InputError(source, key, spec,
                   "unknown parameter; expected start, open_ramp, close_ramp, level or close_shift");
}

bool in_range(const ParameterInfo& i, double v) {
  return (i.open_below ? v > i.min : v >= i.min) && v <= i.max;
}

std::string range_text(const ParameterInfo& i) {
  return fmt::format("{}{}, {}] {}", i.open_below ? "(" : "[", i.min, i.max, i.unit);
}

// splitmix64: a counter-based generator, same numbers on every platform
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double uniform01(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  const std::uint64_t h = splitmix64(splitmix64(splitmix64(seed) ^ a) ^ (b * 0x632be59bd9b4e019ULL));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// time after which valve i stays shut in a run, NaN while open at the end
double valve_close_time(const std::vector<Sample>& v, int i) {
  if (v.empty() || v.back().opening[i] != 0.0) return kNaN;
  for (std::size_t k = v.size(); k-- > 0;)
    if (v[k].opening[i] != 0.0) return v[std::min(k + 1, v.size() - 1)].t;
  return 0.0;
}

// the static working-chamber pressures at a pose, every valve closed [Pa]
std::array<double, 3> static_pressures(const Scenario& s, double alpha, double beta, double u3) {
  const std::array<double, 3> f = holding_forces(s, alpha, beta, u3);
  std::array<double, 3> p{};
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    p[i] = sign_of(c.direction) * f[i] / c.area;
  }
  return p;
}

nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
std::string csv_num(double x) { return std::isfinite(x) ? fmt::format("{}", x) : "nan"; }

}  // namespace

const char* to_string(Parameter p) {
  for (const ParameterInfo& i : parameter_infos())
    if (i.parameter == p) return i.name;
  return "?";
}

std::string parameter_name(int cylinder, Parameter p) {
  return fmt::format("cylinder{}.{}", cylinder + 1, to_string(p));
}
std::string Variable::name() const { return parameter_name(cylinder, parameter); }
std::string Fixed::name() const { return parameter_name(cylinder, parameter); }

Variable parse_variable(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos)
    throw InputError("--vary", spec, spec, "expected cylinderN.PARAM=LO:HI, e.g. cylinder1.start=0:2");
  Variable v;
  v.spec = spec;
  const ParameterInfo* info = nullptr;
  parse_key(spec.substr(0, eq), "--vary", spec, v.cylinder, info);
  v.parameter = info->parameter;
  const std::vector<std::string> parts = split(spec.substr(eq + 1), ':');
  if (parts.size() < 2 || parts.size() > 3 || !parse_finite(parts[0], v.lo) ||
      !parse_finite(parts[1], v.hi) || (parts.size() == 3 && !parse_finite(parts[2], v.x0)))
    throw InputError("--vary", v.name(), spec,
                     "bounds must be finite numbers LO:HI or LO:HI:X0, e.g. 0:2 or 0:2:0.5");
  v.has_x0 = parts.size() == 3;
  if (!(v.lo < v.hi))
    throw InputError("--vary", v.name(), spec, "the lower bound must be below the upper bound");
  if (!in_range(*info, v.lo) || !in_range(*info, v.hi))
    throw InputError("--vary", v.name(), spec,
                     fmt::format("bounds outside the physical range {} of {}", range_text(*info), info->name));
  if (v.has_x0 && (v.x0 < v.lo || v.x0 > v.hi))
    throw InputError("--vary", v.name(), spec, "the initial value X0 must lie within LO:HI");
  if (!v.has_x0) v.x0 = 0.5 * (v.lo + v.hi);
  return v;
}

Fixed parse_fixed(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos)
    throw InputError("--fix", spec, spec, "expected cylinderN.PARAM=VALUE, e.g. cylinder2.level=0.8");
  Fixed f;
  f.spec = spec;
  const ParameterInfo* info = nullptr;
  parse_key(spec.substr(0, eq), "--fix", spec, f.cylinder, info);
  f.parameter = info->parameter;
  if (!parse_finite(spec.substr(eq + 1), f.value))
    throw InputError("--fix", spec.substr(0, eq), spec, "the value must be a finite number");
  if (!in_range(*info, f.value))
    throw InputError("--fix", spec.substr(0, eq), spec,
                     fmt::format("outside the physical range {} of {}", range_text(*info), info->name));
  return f;
}

void apply_fixed(const Fixed& f, Timings& timings) { field_of(timings[f.cylinder], f.parameter) = f.value; }

const std::vector<std::string>& measure_names() {
  static const std::vector<std::string> names{
      "residual_sway",        "residual_peak",        "largest_sway",        "cycle_time",
      "peak_pressure",        "peak_pressure1",       "peak_pressure2",      "peak_pressure3",
      "dynamic_coefficient",  "dynamic_coefficient1", "dynamic_coefficient2", "dynamic_coefficient3"};
  return names;
}

Objective parse_objective(const std::string& text) {
  Objective o;
  o.text = text;
  std::string compact;
  for (char c : text)
    if (c != ' ' && c != '\t') compact += c;
  if (compact.empty()) throw InputError("--objective", "", text, "empty objective");
  // terms are split at '+' signs that do not belong to a number's exponent
  std::vector<std::string> pieces;
  std::string piece;
  for (std::size_t k = 0; k < compact.size(); ++k) {
    const char c = compact[k];
    const bool exponent_sign = k > 0 && (compact[k - 1] == 'e' || compact[k - 1] == 'E') && k >= 2 &&
                               (std::isdigit(static_cast<unsigned char>(compact[k - 2])) || compact[k - 2] == '.');
    if (c == '+' && !exponent_sign) {
      pieces.push_back(piece);
      piece.clear();
    } else {
      piece += c;
    }
  }
  pieces.push_back(piece);
  for (const std::string& p : pieces) {
    Term t;
    const std::size_t star = p.find('*');
    t.name = star == std::string::npos ? p : p.substr(star + 1);
    if (star != std::string::npos && (!parse_finite(p.substr(0, star), t.weight) || t.weight < 0.0))
      throw InputError("--objective", p, text, "a weight must be a finite number >= 0, as in 0.1*cycle_time");
    if (std::find(measure_names().begin(), measure_names().end(), t.name) == measure_names().end())
      throw InputError("--objective", t.name, text,
                       "unknown measure; expected one of residual_sway, residual_peak, largest_sway, "
                       "cycle_time, peak_pressure[1-3], dynamic_coefficient[1-3]");
    o.terms.push_back(t);
  }
  return o;
}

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

TargetPose target_pose(const Scenario& base, const Options& o) {
  if (o.has_target) return o.target;
  if (!(o.target_time > 0.0) || !std::isfinite(o.target_time))
    throw InputError("--target-time", "target_time", fmt::format("{}", o.target_time), "must be a positive time");
  // the simultaneous opening (every valve opened over 0.1 s at t = 0, no target
  // closes) run to target_time
  const Scenario s = simultaneous_opening(base, 0.1, o.target_time);
  SimulationOptions so;
  so.stop_flag = o.stop_flag;
  so.energy_account = false;  // the objective reads states, pressures and loads only
  const SimulationResult r = simulate(s, so);
  if (!r.status.ok() || r.samples.empty())
    throw InputError("--target-time", "target_time", fmt::format("{}", o.target_time),
                     fmt::format("the base scenario's own motion ends early at t = {:.4g} s ({})",
                                 r.status.t, r.status.message));
  const Sample& m = r.samples.back();
  return {m.alpha, m.beta, m.u3};
}

Scenario timed_scenario(const Scenario& base, const TargetPose& target, const Timings& timings,
                        double t_end) {
  std::array<TargetMove, 3> moves;
  for (int i = 0; i < 3; ++i) {
    const ValveTiming& v = timings[i];
    moves[i] = {v.start, v.start > 0.0 ? v.start + v.open_ramp : v.open_ramp, v.level, v.close_ramp, v.close_shift};
  }
  Scenario s = target_move_scenario(base, {target.alpha, target.beta, target.u3}, moves, kStill, t_end);
  validate(s, "optimize");
  return s;
}

std::vector<Fixed> fixed_values(const Options& o) {
  std::vector<Fixed> out;
  for (int i = 0; i < 3; ++i)
    for (const ParameterInfo& info : parameter_infos()) {
      ValveTiming given = o.fixed[i], baseline;
      const double value = field_of(given, info.parameter);
      const bool varied = std::any_of(o.variables.begin(), o.variables.end(), [&](const Variable& v) {
        return v.cylinder == i && v.parameter == info.parameter;
      });
      if (!varied && value != field_of(baseline, info.parameter))
        out.push_back({i, info.parameter, value, fmt::format("{}={}", parameter_name(i, info.parameter), value)});
    }
  return out;
}

Timings timings_at(const Options& o, const std::vector<double>& x) {
  Timings t = o.fixed;
  for (std::size_t j = 0; j < o.variables.size(); ++j)
    field_of(t[o.variables[j].cylinder], o.variables[j].parameter) = x[j];
  return t;
}

double measure(const Measures& m, const std::string& name) {
  if (name == "residual_sway") return m.residual_sway;
  if (name == "residual_peak") return m.residual_peak;
  if (name == "largest_sway") return m.largest_sway;
  if (name == "cycle_time") return m.cycle_time;
  if (name == "peak_pressure")
    return 1e-6 * std::max({m.peak_pressure[0], m.peak_pressure[1], m.peak_pressure[2]});
  if (name == "dynamic_coefficient")
    return std::max({m.dynamic_coefficient[0], m.dynamic_coefficient[1], m.dynamic_coefficient[2]});
  const int i = name.back() - '1';
  if (name.rfind("peak_pressure", 0) == 0) return 1e-6 * m.peak_pressure[i];
  return m.dynamic_coefficient[i];
}

Evaluation evaluate(const Scenario& scenario, const TargetPose& target, const Options& o) {
  Evaluation e;
  SimulationOptions so;
  so.stop_flag = o.stop_flag;
  so.energy_account = false;  // the objective reads states, pressures and loads only
  const SimulationResult r = simulate(scenario, so);
  if (!r.status.ok()) {
    e.failed = true;
    e.note = fmt::format("run ended early at t = {:.4g} s: {}", r.status.t, r.status.message);
    return e;
  }
  const LoadSummary L = load_summary(scenario, r);
  if (!std::isfinite(L.t_all_closed)) {
    e.failed = true;
    e.note = "a valve had not closed by t_end";
    return e;
  }
  Measures& m = e.measures;
  m.residual_sway = L.residual_amplitude;
  m.residual_peak = L.residual_sway;
  m.largest_sway = L.largest_sway;
  m.cycle_time = L.t_all_closed;
  for (int i = 0; i < 3; ++i) {
    m.peak_pressure[i] = L.cylinders[i].peak_pressure;
    m.dynamic_coefficient[i] = L.cylinders[i].dynamic_coefficient;
  }
  const Sample& last = r.samples.back();
  m.final_pose = {last.alpha, last.beta, last.u3};
  e.objective = 0.0;
  for (const Term& t : o.objective.terms) e.objective += t.weight * measure(m, t.name);
  // constraints, g <= 0 when met
  const double p_peak = std::max({m.peak_pressure[0], m.peak_pressure[1], m.peak_pressure[2]});
  e.constraints[0] = o.max_pressure > 0.0 ? p_peak / o.max_pressure - 1.0 : -1.0;
  const std::array<double, 3> goal{target.alpha, target.beta, target.u3};
  for (int k = 0; k < 3; ++k)
    e.constraints[k + 1] = std::abs(m.final_pose[k] - goal[k]) / o.pose_tolerance[k] - 1.0;
  e.feasible = std::isfinite(e.objective);
  for (double g : e.constraints) e.feasible &= g <= kFeasibilityTolerance;
  return e;
}

void check(const Scenario& base, const Options& o) {
  if (o.variables.empty())
    throw InputError("--vary", "", "",
                     "no decision variables; give at least one --vary cylinderN.PARAM=LO:HI "
                     "(or vary = [...] in the [optimize] table of a problem file)");
  for (std::size_t a = 0; a < o.variables.size(); ++a)
    for (std::size_t b = a + 1; b < o.variables.size(); ++b)
      if (o.variables[a].name() == o.variables[b].name())
        throw InputError("--vary", o.variables[b].name(), o.variables[b].spec, "this variable is given twice");
  if (std::find(method_names().begin(), method_names().end(), o.method) == method_names().end())
    throw InputError("--method", "method", o.method,
                     "unknown method; expected cobyla, bobyqa, neldermead, sbplx, isres, direct or crs");
  if (o.starts < 1) throw InputError("--starts", "starts", fmt::format("{}", o.starts), "must be at least 1");
  if (o.max_evals < o.starts)
    throw InputError("--max-evals", "max_evals", fmt::format("{}", o.max_evals),
                     fmt::format("must allow at least one evaluation per start ({} starts)", o.starts));
  if (o.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    throw InputError("--seed", "seed", fmt::format("{}", o.seed), "must be below 2^63 (a TOML integer)");
  if (!(o.max_time >= 0.0) || !std::isfinite(o.max_time))
    throw InputError("--max-time", "max_time", fmt::format("{}", o.max_time), "must be a time >= 0 (0: none)");
  if (!(o.max_pressure >= 0.0) || !std::isfinite(o.max_pressure))
    throw InputError("--max-pressure", "max_pressure", fmt::format("{}", o.max_pressure),
                     "must be a pressure > 0 in Pa (0: none)");
  for (int k = 0; k < 3; ++k)
    if (!(o.pose_tolerance[k] > 0.0) || !std::isfinite(o.pose_tolerance[k]))
      throw InputError("--pose-tolerance", "pose_tolerance", fmt::format("{}", o.pose_tolerance[k]),
                       "must be positive");
  if (!(o.xtol >= 0.0) || !std::isfinite(o.xtol))
    throw InputError("--xtol", "xtol", fmt::format("{}", o.xtol), "must be a relative step >= 0");
  if (!(o.settle > 0.0) || !std::isfinite(o.settle))
    throw InputError("--settle", "settle", fmt::format("{}", o.settle), "must be a positive time");
  if (!(o.t_end >= 0.0) || !std::isfinite(o.t_end))
    throw InputError("--t-end", "t_end", fmt::format("{}", o.t_end), "must be a time > 0 (0: automatic)");

  // a pressure limit below what the crane needs to hold its cargo at rest can never be met
  if (o.max_pressure > 0.0) {
    const TargetPose t = target_pose(base, o);
    const InitialState& x = base.initial;
    const std::array<std::array<double, 3>, 2> poses{
        static_pressures(base, x.alpha, x.beta, x.u3), static_pressures(base, t.alpha, t.beta, t.u3)};
    for (int w = 0; w < 2; ++w)
      for (int i = 0; i < 3; ++i)
        if (poses[w][i] >= o.max_pressure)
          throw InputError("--max-pressure", "max_pressure", fmt::format("{}", o.max_pressure),
                           fmt::format("infeasible: cylinder {} needs {:.4g} MPa just to hold the cargo at "
                                       "rest at the {} pose, above the limit of {:.4g} MPa",
                                       i + 1, 1e-6 * poses[w][i], w == 0 ? "start" : "target",
                                       1e-6 * o.max_pressure));
  }
}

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
      x0[s][j] = s == 0 ? v.x0 : v.lo + (v.hi - v.lo) * uniform01(o.seed, s, j);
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
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int s; (s = next.fetch_add(1)) < o.starts;) {
      const long share = o.max_evals / o.starts + (s < o.max_evals % o.starts ? 1 : 0);
      const double left = deadline - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      results[s] = run_start(contexts[s], share, left, x0[s]);
    }
  };
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, o.starts);
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();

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

std::string convergence_csv(const Result& r) {
  std::string out = "start,evaluation,index";
  for (const Variable& v : r.variables) out += "," + v.name();
  out += ",objective";
  for (const std::string& m : measure_names()) out += "," + m;
  for (const char* g : kConstraintNames) out += fmt::format(",g_{}", g);
  out += ",feasible,failed,best_so_far\n";
  double best = kNaN;
  long k = 0;
  for (const Evaluation& e : r.history) {
    if (e.feasible && !(e.objective >= best)) best = e.objective;
    out += fmt::format("{},{},{}", e.start, ++k, e.index);
    for (double x : e.x) out += "," + csv_num(x);
    out += "," + csv_num(e.objective);
    for (const std::string& m : measure_names()) out += "," + (e.failed ? "nan" : csv_num(measure(e.measures, m)));
    for (double g : e.constraints) out += "," + csv_num(g);
    out += fmt::format(",{},{},{}\n", e.feasible ? 1 : 0, e.failed ? 1 : 0, csv_num(best));
  }
  return out;
}

namespace {

struct ComparisonRow {
  std::string quantity, unit;
  double baseline, optimum;
  double md_scale;
  std::string md_unit;
};

std::vector<ComparisonRow> comparison_rows(const Result& r) {
  const Measures& b = r.baseline.measures;
  const Measures& o = r.best.measures;
  std::vector<ComparisonRow> rows{
      {"objective", "-", r.baseline.objective, r.best.objective, 1.0, "-"},
      {"cycle_time", "s", b.cycle_time, o.cycle_time, 1.0, "s"},
      {"largest_sway", "rad", b.largest_sway, o.largest_sway, 1.0, "rad"},
      {"residual_sway", "rad", b.residual_sway, o.residual_sway, 1.0, "rad"},
      {"residual_peak", "rad", b.residual_peak, o.residual_peak, 1.0, "rad"},
  };
  for (int i = 0; i < 3; ++i)
    rows.push_back({fmt::format("peak_pressure{}", i + 1), "Pa", b.peak_pressure[i], o.peak_pressure[i], 1e-6, "MPa"});
  for (int i = 0; i < 3; ++i)
    rows.push_back({fmt::format("dynamic_coefficient{}", i + 1), "-", b.dynamic_coefficient[i],
                    o.dynamic_coefficient[i], 1.0, "-"});
  const std::array<const char*, 3> pose{"final_alpha", "final_beta", "final_u3"};
  const std::array<const char*, 3> unit{"rad", "rad", "m"};
  for (int k = 0; k < 3; ++k) rows.push_back({pose[k], unit[k], b.final_pose[k], o.final_pose[k], 1.0, unit[k]});
  return rows;
}

std::string timing_text(const ValveTiming& v) {
  return fmt::format("start {:.4g} s, open ramp {:.4g} s, level {:.4g}, close ramp {:.4g} s, close shift {:.4g}",
                     v.start, v.open_ramp, v.level, v.close_ramp, v.close_shift);
}

}  // namespace

std::string comparison_csv(const Result& r) {
  std::string out = "quantity,unit,baseline,optimum\n";
  for (const ComparisonRow& row : comparison_rows(r))
    out += fmt::format("{},{},{},{}\n", row.quantity, row.unit, csv_num(row.baseline), csv_num(row.optimum));
  return out;
}

std::string comparison_markdown(const Result& r) {
  std::string out = "# Valve timing: the paper's simultaneous opening against the optimum\n\n";
  out += fmt::format("Move from alpha = {:.4f} rad, beta = {:.4f} rad, u3 = {:.4f} m to alpha* = {:.4f} rad, "
                     "beta* = {:.4f} rad, u3* = {:.4f} m (u2* = {:.4f} m); every run ends at t = {:.4g} s.\n\n",
                     r.start_pose.alpha, r.start_pose.beta, r.start_pose.u3, r.target.alpha, r.target.beta,
                     r.target.u3, r.u2_target, r.t_end);
  out += fmt::format("Status: **{}** - {}. Wall time {:.1f} s.\n\n", r.status, r.message, r.wall_time_s);
  out += "| quantity | unit | baseline | optimum | optimum / baseline |\n|---|---|---:|---:|---:|\n";
  for (const ComparisonRow& row : comparison_rows(r)) {
    const double ratio = row.baseline != 0.0 ? row.optimum / row.baseline : kNaN;
    out += fmt::format("| {} | {} | {:.5g} | {:.5g} | {} |\n", row.quantity, row.md_unit, row.baseline * row.md_scale,
                       row.optimum * row.md_scale, std::isfinite(ratio) ? fmt::format("{:.3g}", ratio) : "-");
  }
  out += "\nTimings (baseline: every valve start 0 s, open ramp 0.1 s, level 1, close ramp 0.1 s):\n\n";
  for (int i = 0; i < 3; ++i) out += fmt::format("- cylinder {}: {}\n", i + 1, timing_text(r.best_timings[i]));
  return out;
}

std::string result_json(const Result& r) {
  nlohmann::json j;
  j["status"] = r.status;
  j["message"] = r.message;
  j["objective"] = num(r.best.objective);
  j["baseline_objective"] = num(r.baseline.objective);
  j["feasible"] = r.best.feasible;
  j["t_end_s"] = r.t_end;
  j["start_pose"] = {{"alpha", r.start_pose.alpha}, {"beta", r.start_pose.beta}, {"u3", r.start_pose.u3}};
  j["target"] = {{"alpha", r.target.alpha}, {"beta", r.target.beta}, {"u3", r.target.u3}, {"u2", r.u2_target}};
  nlohmann::json vars = nlohmann::json::array();
  for (std::size_t k = 0; k < r.variables.size(); ++k) {
    const Variable& v = r.variables[k];
    vars.push_back({{"name", v.name()}, {"lo", v.lo}, {"hi", v.hi},
                    {"best", k < r.best.x.size() ? num(r.best.x[k]) : nlohmann::json(nullptr)}});
  }
  j["variables"] = vars;
  auto measures_json = [](const Evaluation& e) {
    nlohmann::json m;
    for (const std::string& name : measure_names()) m[name] = e.failed ? nlohmann::json(nullptr) : num(measure(e.measures, name));
    nlohmann::json g;
    for (std::size_t k = 0; k < kConstraintNames.size(); ++k) g[kConstraintNames[k]] = num(e.constraints[k]);
    return nlohmann::json{{"measures", m}, {"constraints", g}, {"feasible", e.feasible}};
  };
  j["best"] = measures_json(r.best);
  j["baseline"] = measures_json(r.baseline);
  nlohmann::json starts = nlohmann::json::array();
  for (const StartResult& s : r.starts)
    starts.push_back({{"start", s.start}, {"nlopt_result", s.nlopt_result}, {"budget", s.budget},
                      {"evaluations", s.evaluations}});
  j["starts"] = starts;
  j["evaluations"] = r.history.size();
  j["wall_time_s"] = r.wall_time_s;
  return j.dump(2) + "\n";
}

}  // namespace jibsim::optimize
