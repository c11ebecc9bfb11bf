// optimize_specs.cpp - the specs of an optimisation problem: decision variables
// `cylinderN.PARAM=LO:HI[:X0]`, fixed values `cylinderN.PARAM=VALUE`, the parameter
// table they are checked against, and the objective `w*measure+...`; also the
// timings that the variables and fixed values give (see jibsim/optimize.hpp).
#include "jibsim/optimize.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "jibsim/error.hpp"
#include "optimize_parameters.hpp"

namespace jibsim::optimize {

namespace {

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
  // names of measures.hpp's vocabulary (docs/MEASURES.md), values in SI
  static const std::vector<std::string> names{
      "residual_sway_amplitude", "residual_sway_peak", "largest_sway",   "cycle_time",
      "largest_peak_pressure",   "peak_pressure1",     "peak_pressure2", "peak_pressure3",
      "largest_dynamic_coefficient", "dynamic_coefficient1", "dynamic_coefficient2", "dynamic_coefficient3"};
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
    // the names before the one vocabulary, refused with the name that replaced them
    static const std::pair<const char*, const char*> kOld[] = {
        {"residual_sway", "residual_sway_amplitude"},
        {"residual_peak", "residual_sway_peak"},
        {"peak_pressure", "largest_peak_pressure (in Pa now: an MPa weight times 1e-6)"},
        {"dynamic_coefficient", "largest_dynamic_coefficient"}};
    for (const auto& [old, now] : kOld)
      if (t.name == old)
        throw InputError("--objective", t.name, text, fmt::format("renamed: use {} (docs/MEASURES.md)", now));
    if (std::find(measure_names().begin(), measure_names().end(), t.name) == measure_names().end())
      throw InputError("--objective", t.name, text,
                       "unknown measure; expected one of residual_sway_amplitude, residual_sway_peak, largest_sway, "
                       "cycle_time, largest_peak_pressure, peak_pressure[1-3] (Pa), largest_dynamic_coefficient, "
                       "dynamic_coefficient[1-3]");
    o.terms.push_back(t);
  }
  return o;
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
}  // namespace jibsim::optimize
