// problem_toml.cpp - optimisation problem files: a scenario file with an [optimize]
// table. The scenario tables go to parse_scenario (which leaves [optimize] alone);
// every key of [optimize] is read here by its kind (number, integer, string, list of
// specs, triple) into optimize::Options, and the specs are parsed by the optimiser's
// own parsers, whose errors are re-addressed to the file and key. Writing walks the
// same keys in the order of problem_keys().
#include "jibsim/io/problem_toml.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "jibsim/io/scenario_toml.hpp"
#include "io/toml_text.hpp"

namespace jibsim::io {

namespace {

constexpr const char* kTable = "optimize";

// one value of [optimize]: its dotted key, the node, and readers by kind
class Value {
 public:
  Value(const std::string& source, const std::string& key, const toml::node& n)
      : source_(source), dotted_(std::string(kTable) + "." + key), node_(n) {}

  InputError error(const std::string& problem) const {
    return InputError(source_, dotted_, node_text(node_), problem);
  }
  // an error about one entry of a list (the entry as the value)
  InputError error(const std::string& entry, const std::string& problem) const {
    return InputError(source_, dotted_, entry, problem);
  }

  double number() const { return number_of(node_); }

  std::int64_t integer(std::int64_t lo, std::int64_t hi) const {
    const auto* i = node_.as_integer();
    if (!i) throw error("expected an integer");
    if (i->get() < lo || i->get() > hi) throw error(fmt::format("expected an integer from {} to {}", lo, hi));
    return i->get();
  }

  std::string string() const {
    const auto* s = node_.as_string();
    if (!s) throw error("expected a string");
    return s->get();
  }

  std::vector<std::string> strings() const {
    const auto* a = node_.as_array();
    if (!a) throw error("expected an array of strings, e.g. [\"cylinder1.start=0:2\"]");
    std::vector<std::string> out;
    for (const toml::node& e : *a) {
      const auto* s = e.as_string();
      if (!s) throw error(node_text(e), "expected a string");
      out.push_back(s->get());
    }
    return out;
  }

  // three numbers [A, B, C], or (allow_single) one number for all three
  std::array<double, 3> triple(bool allow_single) const {
    if (allow_single && !node_.is_array()) {
      const double x = number();
      return {x, x, x};
    }
    const auto* a = node_.as_array();
    if (!a || a->size() != 3)
      throw error(allow_single ? "expected a number or three, [A, B, C]" : "expected three numbers [ALPHA, BETA, U3]");
    return {number_of(*a->get(0)), number_of(*a->get(1)), number_of(*a->get(2))};
  }

  // three integers [A, B, C] from lo up
  std::array<int, 3> integers(int lo) const {
    const auto* a = node_.as_array();
    std::array<int, 3> out{};
    bool ok = a && a->size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      const auto* i = a->get(k)->as_integer();
      ok = i && i->get() >= lo && i->get() <= std::numeric_limits<int>::max();
      if (ok) out[k] = static_cast<int>(i->get());
    }
    if (!ok) throw error(fmt::format("expected three integers >= {}, e.g. [41, 41, 5]", lo));
    return out;
  }

  // a spec parsed by the optimiser's parser; its error names this file and key
  template <typename Parse>
  auto spec(const std::string& text, Parse parse) const {
    try {
      return parse(text);
    } catch (const InputError& e) {
      throw error(text, e.problem());
    }
  }

 private:
  double number_of(const toml::node& n) const {
    double x;
    if (const auto* f = n.as_floating_point())
      x = f->get();
    else if (const auto* i = n.as_integer())
      x = static_cast<double>(i->get());
    else
      throw error("expected a number");
    if (!std::isfinite(x)) throw error("expected a finite number");
    return x;
  }

  const std::string& source_;
  std::string dotted_;
  const toml::node& node_;
};

// reads one key of [optimize] into the options
void read_key(const std::string& key, const Value& v, optimize::Options& o) {
  using namespace optimize;
  if (key == "vary") {
    for (const std::string& s : v.strings()) {
      const Variable var = v.spec(s, parse_variable);
      for (const Variable& other : o.variables)
        if (other.name() == var.name()) throw v.error(s, "this variable is given twice");
      o.variables.push_back(var);
    }
  } else if (key == "fix") {
    for (const std::string& s : v.strings()) apply_fixed(v.spec(s, parse_fixed), o.fixed);
  } else if (key == "objective") {
    o.objective = v.spec(v.string(), parse_objective);
  } else if (key == "method") {
    o.method = v.spec(v.string(), parse_method);
  } else if (key == "target_time") {
    o.target_time = v.number();
  } else if (key == "target") {
    const std::array<double, 3> t = v.triple(false);
    o.has_target = true;
    o.target = {t[0], t[1], t[2]};
  } else if (key == "max_pressure") {
    o.max_pressure = v.number();
  } else if (key == "pose_tolerance") {
    o.pose_tolerance = v.triple(true);
  } else if (key == "settle") {
    o.settle = v.number();
  } else if (key == "t_end") {
    o.t_end = v.number();
  } else if (key == "starts") {
    o.starts = static_cast<int>(v.integer(1, std::numeric_limits<int>::max()));
  } else if (key == "seed") {
    o.seed = static_cast<std::uint64_t>(v.integer(0, std::numeric_limits<std::int64_t>::max()));
  } else if (key == "max_evals") {
    o.max_evals = static_cast<long>(v.integer(1, std::numeric_limits<long>::max()));
  } else if (key == "max_time") {
    o.max_time = v.number();
  } else if (key == "xtol") {
    o.xtol = v.number();
  } else if (key == "chart_grid") {
    const std::array<int, 3> n = v.integers(2);
    o.chart_grid = {n[0], n[1], n[2]};
  }
}

std::string number_list(const std::array<double, 3>& x) {
  return fmt::format("[{}, {}, {}]", toml_number(x[0]), toml_number(x[1]), toml_number(x[2]));
}

// a list of specs, one a line
std::string spec_list(const std::vector<std::string>& specs) {
  if (specs.empty()) return "[]";
  std::string out = "[\n";
  for (const std::string& s : specs) out += "  " + toml_string(s) + ",\n";
  return out + "]";
}

}  // namespace

const std::vector<std::string>& problem_keys() {
  static const std::vector<std::string> keys{
      "vary",     "fix",   "objective", "method", "target_time", "target",    "max_pressure", "pose_tolerance",
      "settle",   "t_end", "starts",    "seed",   "max_evals",   "max_time",  "xtol",         "chart_grid"};
  return keys;
}

InputError Problem::attributed(const InputError& e) const {
  for (const std::string& key : given) {
    if (e.source() != "optimize" || e.key() != key) continue;
    // a variable: only when the file's list holds the spec
    const bool from_file = key != "vary" || std::any_of(options.variables.begin(), options.variables.end(),
                                                        [&](const optimize::Variable& v) { return v.spec == e.value(); });
    if (from_file) return InputError(source, std::string(kTable) + "." + key, e.value(), e.problem());
  }
  return e;
}

Problem parse_problem(std::string_view toml_text, const std::string& source,
                      const std::vector<std::string>& overrides) {
  Problem p;
  p.source = source;

  // the scenario tables (this also reports syntax errors), then [optimize]
  p.base = parse_scenario(toml_text, source, overrides, kTable);
  const toml::table doc = toml::parse(toml_text, source);
  const toml::node* node = doc.get(kTable);
  if (!node)
    throw InputError(source, kTable, "", "no [optimize] table: a problem file is a scenario file with an [optimize] table");
  const toml::table* table = node->as_table();
  if (!table) throw InputError(source, kTable, node_text(*node), "expected a table [optimize]");

  // every key by its kind; unknown keys refused
  for (const auto& [k, n] : *table) {
    const std::string key(k.str());
    const Value v(source, key, n);
    if (std::find(problem_keys().begin(), problem_keys().end(), key) == problem_keys().end()) {
      std::string known;
      for (const std::string& name : problem_keys()) known += (known.empty() ? "" : ", ") + name;
      throw v.error("unknown key (known in [optimize]: " + known + ")");
    }
    read_key(key, v, p.options);
    p.given.insert(key);
  }

  // the target pose is given one way
  if (p.given.count("target") && p.given.count("target_time"))
    throw Value(source, "target_time", *table->get("target_time")).error("give target or target_time, not both");
  // a parameter is varied or fixed, and fixed once
  if (p.given.count("fix")) {
    const Value v(source, "fix", *table->get("fix"));
    std::set<std::string> fixed;
    for (const std::string& s : v.strings()) {
      const std::string name = optimize::parse_fixed(s).name();
      if (!fixed.insert(name).second) throw v.error(s, name + " is fixed twice");
      for (const optimize::Variable& var : p.options.variables)
        if (var.name() == name) throw v.error(s, name + " is also in vary; a parameter is either varied or fixed");
    }
  }
  return p;
}

Problem load_problem_file(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_problem(read_input_file(path), path, overrides);
}

std::string problem_toml(const Scenario& base, const optimize::Options& o, const optimize::Result& r) {
  std::string out =
      "# optimisation problem written by jibsim optimize: the base scenario and [optimize];\n"
      "# `jibsim optimize --problem problem.toml -o DIR` runs it again\n";
  out += to_toml(base);

  // [optimize], every key in the order of problem_keys()
  std::vector<std::string> vary, fix;
  for (const optimize::Variable& v : o.variables) vary.push_back(v.spec);
  for (const optimize::Fixed& f : optimize::fixed_values(o)) fix.push_back(f.spec);
  out += "\n[optimize]\n";
  out += "vary = " + spec_list(vary) + "\n";
  out += "fix = " + spec_list(fix) + "\n";
  out += "objective = " + toml_string(o.objective.text) + "\n";
  out += "method = " + toml_string(optimize::to_string(o.method)) + "\n";
  const std::string resolved = fmt::format("alpha* = {:.6g} rad, beta* = {:.6g} rad, u3* = {:.6g} m", r.target.alpha,
                                           r.target.beta, r.target.u3);
  if (o.has_target)
    out += "target = " + number_list({o.target.alpha, o.target.beta, o.target.u3}) + "  # [rad, rad, m]\n";
  else
    out += "target_time = " + toml_number(o.target_time) + "  # [s]; the target pose: " + resolved + "\n";
  out += "max_pressure = " + toml_number(o.max_pressure) + "  # [Pa]; 0: none\n";
  out += "pose_tolerance = " + number_list(o.pose_tolerance) + "  # [rad, rad, m]\n";
  out += "settle = " + toml_number(o.settle) + "  # [s]\n";
  out += "t_end = " + toml_number(o.t_end) +
         (o.t_end > 0.0 ? "  # [s]\n" : fmt::format("  # [s]; 0: automatic, {} s in this run\n", r.t_end));
  out += fmt::format("starts = {}\nseed = {}\nmax_evals = {}\n", o.starts, o.seed, o.max_evals);
  out += "max_time = " + toml_number(o.max_time) + "  # [s]; 0: none\n";
  out += "xtol = " + toml_number(o.xtol) + "\n";
  out += fmt::format("chart_grid = [{}, {}, {}]  # alpha, gamma, u3 points of the design measures' load chart\n",
                     o.chart_grid.alpha_points, o.chart_grid.gamma_points, o.chart_grid.u3_points);
  return out;
}

}  // namespace jibsim::io
