// specs.cpp - the specs of an optimisation problem: decision variables
// `cylinderN.PARAM=LO:HI[:X0]` or `KEY=LO:HI[:X0]` (a scenario key), fixed values
// `cylinderN.PARAM=VALUE`, the parameter table and the plausible ranges they are
// checked against, and the objective `w*measure+...`; also the timings and the
// scenario that the variables and fixed values give (see jibsim/studies/optimize.hpp).
#include "jibsim/studies/optimize.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "jibsim/util/error.hpp"
#include "jibsim/model/scenario_keys.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/plausible_ranges.hpp"
#include "studies/optimize/parameters.hpp"

namespace jibsim::optimize {

namespace {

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

}  // namespace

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

namespace {

// "cylinderN.param" -> cylinder index and parameter; throws InputError("optimize", option, spec, ...)
void parse_key(const std::string& key, const char* option, const std::string& spec,
               int& cylinder, const ParameterInfo*& info) {
  const std::size_t dot = key.find('.');
  const std::string head = key.substr(0, dot);
  // the slew valve runs the scenario's slew schedule: its start is its one parameter
  if (dot != std::string::npos && head == "slewing" && key.substr(dot + 1) == "start") {
    cylinder = kSlewValve;
    info = &parameter_infos()[static_cast<std::size_t>(Parameter::start)];
    return;
  }
  if (head == "slewing")
    throw InputError("optimize", option, spec,
                     "the slew valve runs the scenario's slew schedule: its one parameter is slewing.start, the "
                     "time the schedule starts [s]");
  if (dot == std::string::npos || head.size() != 9 || head.rfind("cylinder", 0) != 0 ||
      head[8] < '1' || head[8] > '3')
    throw InputError("optimize", option, spec,
                     std::string(option) == "vary"
                         ? "unknown parameter or key; expected cylinderN.PARAM with N = 1, 2 or 3 (e.g. cylinder1.start) or a "
                           "number of [crane], [linkage] or [cylinderN] (e.g. linkage.OB)"
                         : "expected cylinderN.PARAM with N = 1, 2 or 3, e.g. cylinder1.start (a scenario key is "
                           "held with --set KEY=VALUE)");
  cylinder = head[8] - '1';
  const std::string param = key.substr(dot + 1);
  for (const ParameterInfo& i : parameter_infos())
    if (param == i.name) {
      info = &i;
      return;
    }
  throw InputError("optimize", option, spec,
                   std::string(option) == "vary"
                       ? "unknown parameter or key; expected a valve's start, open_ramp, close_ramp, level or close_shift, or a "
                         "number of [crane], [linkage] or [cylinderN] (e.g. linkage.OB)"
                       : "unknown parameter; expected start, open_ramp, close_ramp, level or close_shift (a scenario "
                         "key is held with --set KEY=VALUE)");
}

bool in_range(const ParameterInfo& i, double v) {
  return (i.open_below ? v > i.min : v >= i.min) && v <= i.max;
}

std::string range_text(const ParameterInfo& i) {
  return fmt::format("{}{}, {}] {}", i.open_below ? "(" : "[", i.min, i.max, i.unit);
}

}  // namespace

const char* to_string(Parameter p) {
  for (const ParameterInfo& i : parameter_infos())
    if (i.parameter == p) return i.name;
  return "?";
}

std::string parameter_name(int cylinder, Parameter p) {
  if (cylinder == kSlewValve) return fmt::format("slewing.{}", to_string(p));
  return fmt::format("cylinder{}.{}", cylinder + 1, to_string(p));
}
std::string Variable::name() const { return timing() ? parameter_name(cylinder, parameter) : key; }
std::string Fixed::name() const { return parameter_name(cylinder, parameter); }

namespace {

// the parts of `cylinderN.PARAM=X[:Y[:Z]]` that a variable and a fixed value share
struct Spec {
  int cylinder = 0;
  const ParameterInfo* info = nullptr;
  std::vector<double> numbers;  ///< X, Y, Z as given
};

// what a spec of one kind looks like, for its messages
struct SpecForm {
  const char* option;       ///< "vary" or "fix"
  const char* syntax;       ///< message when there is no '='
  std::size_t min_numbers, max_numbers;
  const char* bad_numbers;  ///< message when the numbers are not min..max finite numbers
};

// splits and checks a spec: the key, then min..max finite numbers separated by ':',
// each within the parameter's physical range; throws InputError("optimize", form.option, spec, ...)
Spec parse_spec(const std::string& spec, const SpecForm& form) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos) throw InputError("optimize", form.option, spec, form.syntax);
  Spec out;
  parse_key(spec.substr(0, eq), form.option, spec, out.cylinder, out.info);
  const std::vector<std::string> parts = split(spec.substr(eq + 1), ':');
  bool ok = parts.size() >= form.min_numbers && parts.size() <= form.max_numbers;
  for (std::size_t k = 0; ok && k < parts.size(); ++k) ok = parse_double(parts[k], out.numbers.emplace_back());
  if (!ok) throw InputError("optimize", form.option, spec, form.bad_numbers);
  return out;
}

// a value outside the parameter's physical range throws InputError("optimize", option, spec, ...)
void check_range(const Spec& s, double value, const char* option, const std::string& spec, const char* what) {
  if (!in_range(*s.info, value))
    throw InputError("optimize", option, spec,
                     fmt::format("{}outside the physical range {} of {}", what, range_text(*s.info), s.info->name));
}

}  // namespace

namespace {

// the scenario keys a design variable may name: the numbers of [crane], [linkage] and
// [cylinderN], one definition of them (numeric_keys), without the points of a list
// and without a cylinder's close_at and close_ramp: every candidate's valve schedule is
// the timings' (timed_scenario), and the valve parameter close_ramp has that name
const std::vector<std::string>& design_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    for (const std::string& k : numeric_keys()) {
      const std::string table = k.substr(0, k.find('.')), field = k.substr(k.find('.') + 1);
      const bool cylinder = table.rfind("cylinder", 0) == 0;
      const bool timing = cylinder && (field == "close_at" || field == "close_ramp");
      const bool design = table == "crane" || table == "linkage" || cylinder;
      if (design && !timing && k.find('[') == std::string::npos) out.push_back(k);
    }
    return out;
  }();
  return keys;
}

bool is_design_key(const std::string& key) {
  return std::find(design_keys().begin(), design_keys().end(), key) != design_keys().end();
}

// the bounds and X0 of a variable from LO:HI[:X0] (numbers already finite):
// LO < HI, each bound accepted by `check_bound`, X0 (default the centre) within them;
// throws InputError("optimize", "vary", spec, ...)
template <class CheckBound>
void set_bounds(Variable& v, const std::string& spec, const std::vector<double>& x, CheckBound check_bound) {
  v.spec = spec;
  v.lo = x[0];
  v.hi = x[1];
  v.has_x0 = x.size() == 3;
  if (!(v.lo < v.hi)) throw InputError("optimize", "vary", spec, "the lower bound must be below the upper bound");
  check_bound(v.lo);
  check_bound(v.hi);
  v.x0 = v.has_x0 ? x[2] : 0.5 * (v.lo + v.hi);
  if (v.has_x0 && (v.x0 < v.lo || v.x0 > v.hi))
    throw InputError("optimize", "vary", spec, "the initial value X0 must lie within LO:HI");
}

// `KEY=LO:HI[:X0]` of a scenario key, its bounds within the key's plausible range
Variable parse_design_variable(const std::string& spec, const std::string& key) {
  Variable v;
  v.key = key;
  const std::vector<std::string> parts = split(spec.substr(spec.find('=') + 1), ':');
  std::vector<double> x;
  bool ok = parts.size() == 2 || parts.size() == 3;
  for (std::size_t k = 0; ok && k < parts.size(); ++k) ok = parse_double(parts[k], x.emplace_back());
  if (!ok) throw InputError("optimize", "vary", spec, "bounds must be finite numbers LO:HI or LO:HI:X0, e.g. 0.4:0.6");
  const PlausibleRange* r = plausible_range(key);
  set_bounds(v, spec, x, [&](double b) {
    if (r && (b < r->lo || b > r->hi))
      throw InputError("optimize", "vary", spec,
                       fmt::format("bounds outside the plausible range [{}, {}] {} of {} ({})", bound_text(r->lo),
                                   bound_text(r->hi), r->unit, key, r->why));
  });
  return v;
}

}  // namespace

Variable parse_variable(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  if (eq != std::string::npos && is_design_key(trim(spec.substr(0, eq))))
    return parse_design_variable(spec, trim(spec.substr(0, eq)));
  const SpecForm form{"vary", "expected cylinderN.PARAM=LO:HI, e.g. cylinder1.start=0:2", 2, 3,
                      "bounds must be finite numbers LO:HI or LO:HI:X0, e.g. 0:2 or 0:2:0.5"};
  const Spec s = parse_spec(spec, form);
  Variable v;
  v.cylinder = s.cylinder;
  v.parameter = s.info->parameter;
  set_bounds(v, spec, s.numbers, [&](double b) { check_range(s, b, "vary", spec, "bounds "); });
  return v;
}

Fixed parse_fixed(const std::string& spec) {
  const SpecForm form{"fix", "expected cylinderN.PARAM=VALUE, e.g. cylinder2.level=0.8", 1, 1,
                      "the value must be a finite number"};
  const Spec s = parse_spec(spec, form);
  check_range(s, s.numbers[0], "fix", spec, "");
  return {s.cylinder, s.info->parameter, s.numbers[0], spec};
}

void apply_fixed(const Fixed& f, Timings& timings) { field_of(timings[f.cylinder], f.parameter) = f.value; }

bool maximised(std::string_view measure) { return measure == "full_outreach_capacity"; }

const std::vector<std::string>& measure_names() {
  // the optimiser's part of measures.hpp's vocabulary (docs/MEASURES.md), values in SI
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const MeasureInfo& m : measure_table())
      if (m.outputs & kInOptimize) out.push_back(m.name);
    return out;
  }();
  return names;
}

Objective parse_objective(const std::string& text) {
  Objective o;
  o.text = text;
  std::string compact;
  for (char c : text)
    if (c != ' ' && c != '\t') compact += c;
  if (compact.empty()) throw InputError("optimize", "objective", text, "empty objective");
  // terms are split at '+' and '-' signs that do not belong to a number's exponent; a
  // '-' starts the next term's weight (a - 2*b is a + -2*b)
  std::vector<std::string> pieces;
  std::string piece;
  for (std::size_t k = 0; k < compact.size(); ++k) {
    const char c = compact[k];
    const bool exponent_sign = k > 0 && (compact[k - 1] == 'e' || compact[k - 1] == 'E') && k >= 2 &&
                               (std::isdigit(static_cast<unsigned char>(compact[k - 2])) || compact[k - 2] == '.');
    if (c == '+' && !exponent_sign) {
      pieces.push_back(piece);
      piece.clear();
    } else if (c == '-' && !exponent_sign && !piece.empty()) {
      pieces.push_back(piece);
      piece = "-";
    } else {
      piece += c;
    }
  }
  pieces.push_back(piece);
  for (const std::string& p : pieces) {
    Term t;
    const std::size_t star = p.find('*');
    t.name = star == std::string::npos ? p : p.substr(star + 1);
    if (star == std::string::npos && !t.name.empty() && t.name[0] == '-') t.name.erase(0, 1), t.weight = -1.0;
    if (star != std::string::npos && !parse_double(p.substr(0, star), t.weight))
      throw InputError("optimize", "objective", text,
                       "the weight of " + p + " must be a finite number, as in 0.1*cycle_time");
    // the objective is minimised: a measure better when larger takes a negative weight
    if (maximised(t.name) && !(t.weight < 0.0))
      throw InputError("optimize", "objective", text,
                       fmt::format("{} is maximised: give it a negative weight (the objective is minimised), "
                                   "as in -1e-3*{}",
                                   t.name, t.name));
    if (!maximised(t.name) && t.weight < 0.0)
      throw InputError("optimize", "objective", text,
                       "the weight of " + p + " must be a finite number >= 0, as in 0.1*cycle_time");
    // the names before the one vocabulary, refused with the name that replaced them
    static const std::pair<const char*, const char*> kOld[] = {
        {"residual_sway", "residual_sway_amplitude"},
        {"residual_peak", "residual_sway_peak"},
        {"peak_pressure", "largest_peak_pressure (in Pa now: an MPa weight times 1e-6)"},
        {"dynamic_coefficient", "largest_dynamic_coefficient"}};
    for (const auto& [old, now] : kOld)
      if (t.name == old)
        throw InputError("optimize", "objective", text,
                         fmt::format("{} is renamed: use {} (docs/MEASURES.md)", old, now));
    if (std::find(measure_names().begin(), measure_names().end(), t.name) == measure_names().end())
      throw InputError("optimize", "objective", text,
                       fmt::format("unknown measure {}; expected one of {} (SI, docs/MEASURES.md)", t.name,
                                   fmt::join(measure_names(), ", ")));
    t.measure = static_cast<std::size_t>(measure_index(t.name));
    o.terms.push_back(t);
  }
  return o;
}

std::vector<Fixed> fixed_values(const Options& o) {
  std::vector<Fixed> out;
  for (int i = 0; i < kValves; ++i)
    for (const ParameterInfo& info : parameter_infos()) {
      ValveTiming given = o.fixed[i], baseline;
      const double value = field_of(given, info.parameter);
      const bool varied = std::any_of(o.variables.begin(), o.variables.end(), [&](const Variable& v) {
        return v.timing() && v.cylinder == i && v.parameter == info.parameter;
      });
      if (!varied && value != field_of(baseline, info.parameter))
        out.push_back({i, info.parameter, value, fmt::format("{}={}", parameter_name(i, info.parameter), value)});
    }
  return out;
}

Timings timings_at(const Options& o, const std::vector<double>& x) {
  Timings t = o.fixed;
  for (std::size_t j = 0; j < o.variables.size(); ++j)
    if (o.variables[j].timing()) field_of(t[o.variables[j].cylinder], o.variables[j].parameter) = x[j];
  return t;
}

Scenario design_scenario(const Scenario& base, const Options& o, const std::vector<double>& x) {
  std::vector<std::pair<std::string, double>> values;
  for (std::size_t j = 0; j < o.variables.size(); ++j)
    if (!o.variables[j].timing()) values.emplace_back(o.variables[j].key, x[j]);
  return values.empty() ? base : with_numbers(base, values, "optimize");
}

double design_value(const Scenario& s, const std::string& key) {
  double value = std::numeric_limits<double>::quiet_NaN();
  for_each_number(s, [&](const std::string& k, double v) {
    if (k == key) value = v;
  });
  return value;
}

bool needs_chart(const Options& o) {
  return std::any_of(o.objective.terms.begin(), o.objective.terms.end(),
                     [](const Term& t) { return measure_table()[t.measure].needs == MeasureNeeds::chart; });
}

bool needs_run(const Options& o) {
  return o.max_pressure > 0.0 ||
         std::any_of(o.objective.terms.begin(), o.objective.terms.end(),
                     [](const Term& t) { return measure_table()[t.measure].needs != MeasureNeeds::chart; });
}
}  // namespace jibsim::optimize
