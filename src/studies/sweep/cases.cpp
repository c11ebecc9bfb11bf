// cases.cpp - the cases of a sweep: the definition checked against its base
// scenario, case k's values (grid point in mixed radix, random draws from the
// counter-based generator), its overrides and scenario, and the definition as JSON
// with the hash that names the sweep (studies/sweep.hpp).
#include "jibsim/studies/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "util/counter_random.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/model/scenario_keys.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"

namespace jibsim::sweep {

namespace {

constexpr double kPi = 3.14159265358979323846;
// refuse sweeps whose case count would not be a sensible batch
constexpr long kMaxCases = 1'000'000'000'000L;

// FNV-1a, 64 bits, as 16 hex digits
std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return fmt::format("{:016x}", h);
}

}  // namespace

const Scenario& base_of(const Definition& d) {
  if (!d.base) throw std::invalid_argument("sweep::Definition::base is not set (io::parse_sweep_base)");
  return *d.base;
}

void check(const Definition& d) {
  // every varied key names a number of the scenario, once
  Scenario scratch = base_of(d);
  const std::vector<ScenarioKey> keys = bind_keys(scratch);
  std::set<std::string> seen;
  auto check_key = [&](const char* option, const std::string& key) {
    const auto dot = key.find('.');
    const ScenarioKey* b = dot == std::string::npos ? nullptr : find_key(keys, key.substr(0, dot), key.substr(dot + 1));
    if (!b || !(std::holds_alternative<double*>(b->target) || std::holds_alternative<long*>(b->target)))
      throw InputError("sweep", option, key, "not a numeric key of the scenario format (e.g. crane.m4, initial.nu)");
    if (!seen.insert(key).second) throw InputError("sweep", option, key, "the key is varied twice");
  };
  for (const GridAxis& g : d.grid) check_key("grid", g.key);
  for (const RandomAxis& r : d.random) check_key("random", r.key);
  if (!d.random.empty() && d.samples < 1)
    throw InputError("sweep", "samples", std::to_string(d.samples), "the random axes need at least one sample");
  if (d.random.empty() && d.samples != 0)
    throw InputError("sweep", "samples", std::to_string(d.samples), "there is no random axis to draw samples of");

  // the chosen measure columns: measures of the vocabulary, each once
  std::set<std::string> chosen;
  for (const std::string& name : d.measures) {
    if (measure_index(name) < 0)
      throw InputError("sweep", "measures", name, "not a measure (docs/MEASURES.md lists them, e.g. cycle_time)");
    if (!(measure_table()[measure_index(name)].outputs & kInSweep))
      throw InputError("sweep", "measures", name, "a design measure of the load chart, not of a run (jibsim optimize)");
    if (!chosen.insert(name).second) throw InputError("sweep", "measures", name, "the measure is chosen twice");
  }

  // a batch of a size that can be counted
  double n = std::max<double>(1.0, static_cast<double>(d.samples));
  for (const GridAxis& g : d.grid) n *= static_cast<double>(g.count);
  if (n > static_cast<double>(kMaxCases))
    throw InputError("sweep", "grid", fmt::format("{:.3g} cases", n), "too many cases");
}

std::vector<std::string> varied_keys(const Definition& d) {
  std::vector<std::string> keys;
  for (const GridAxis& g : d.grid) keys.push_back(g.key);
  for (const RandomAxis& r : d.random) keys.push_back(r.key);
  return keys;
}

long case_count(const Definition& d) {
  long n = std::max<long>(1, d.samples);
  for (const GridAxis& g : d.grid) n *= g.count;
  return n;
}

std::vector<double> case_values(const Definition& d, long k) {
  const long draws = std::max<long>(1, d.samples);
  long point = k / draws;
  const long draw = k % draws;

  // grid point in mixed radix, the last axis fastest
  std::vector<double> values(d.grid.size() + d.random.size());
  for (std::size_t a = d.grid.size(); a-- > 0;) {
    values[a] = d.grid[a].value(point % d.grid[a].count);
    point /= d.grid[a].count;
  }
  // random draws: two streams per axis, shared by every grid point
  for (std::size_t a = 0; a < d.random.size(); ++a) {
    const RandomAxis& r = d.random[a];
    const double u1 = uniform_open_closed(d.seed, draw, 2 * a);
    double v;
    if (r.distribution == Distribution::uniform) {
      v = r.a + (r.b - r.a) * (1.0 - u1);  // in [a, b)
    } else {
      // Box-Muller
      const double u2 = uniform_open_closed(d.seed, draw, 2 * a + 1);
      v = r.a + r.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
    }
    values[d.grid.size() + a] = v;
  }
  return values;
}

std::vector<std::string> case_overrides(const Definition& d, long k) {
  const std::vector<std::string> keys = varied_keys(d);
  const std::vector<double> values = case_values(d, k);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < keys.size(); ++i) out.push_back(keys[i] + "=" + number_text(values[i]));
  return out;
}

Scenario case_scenario(const Definition& d, long k) { return CaseScenarios(d).scenario(k); }

CaseScenarios::CaseScenarios(const Definition& d) : d_(d) { base_of(d); }

Scenario CaseScenarios::scenario(long k) const {
  const std::vector<std::string> keys = varied_keys(d_);
  const std::vector<double> values = case_values(d_, k);
  std::vector<std::pair<std::string, double>> set;
  for (std::size_t i = 0; i < keys.size(); ++i) set.emplace_back(keys[i], values[i]);
  try {
    return with_numbers(*d_.base, set, d_.base_source);
  } catch (const InputError& e) {
    // a varied key's value: the axis's error, "grid" "crane.m4=-100"
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == e.key())
        throw InputError("sweep", i < d_.grid.size() ? "grid" : "random", keys[i] + "=" + number_text(values[i]),
                         e.problem());
    throw;
  }
}

nlohmann::json definition_json(const Definition& d) {
  nlohmann::json j;
  j["format"] = "jibsim-sweep";
  j["format_version"] = 1;
  j["jibsim_version"] = JIBSIM_VERSION;
  j["base"] = {{"source", d.base_source}, {"toml", d.base_toml}, {"overrides", d.base_overrides}};
  j["grid"] = nlohmann::json::array();
  for (const GridAxis& g : d.grid)
    j["grid"].push_back({{"key", g.key}, {"start", g.start}, {"stop", g.stop}, {"count", g.count}});
  j["random"] = nlohmann::json::array();
  for (const RandomAxis& r : d.random) {
    if (r.distribution == Distribution::uniform)
      j["random"].push_back({{"key", r.key}, {"distribution", "uniform"}, {"a", r.a}, {"b", r.b}});
    else
      j["random"].push_back({{"key", r.key}, {"distribution", "normal"}, {"mu", r.a}, {"sigma", r.b}});
  }
  j["samples"] = d.samples;
  j["seed"] = d.seed;
  j["measures"] = nlohmann::json::array();
  for (std::size_t k : measure_columns(d)) j["measures"].push_back(measure_table()[k].name);
  j["cases"] = case_count(d);
  return j;
}

std::string definition_hash(const Definition& d) {
  // the source path only shapes messages: the same text under another path is the same sweep
  nlohmann::json j = definition_json(d);
  j["base"].erase("source");
  return fnv1a_hex(j.dump());
}

}  // namespace jibsim::sweep
