// optimize_output.cpp - the optimiser's files as text: convergence.csv,
// comparison.csv, comparison.md and result.json (see jibsim/io/optimize_output.hpp).
#include "jibsim/io/optimize_output.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/plausible_ranges.hpp"

namespace jibsim::io {

using namespace optimize;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// failed evaluations whose notes result.json lists
constexpr long kListedFailures = 20;

// numbers in SI: an empty CSV field, a JSON null when not finite (docs/MEASURES.md)

// the unit of a decision variable: a scenario key's (its plausible range's), times, the
// level, a close shift in alpha / gamma or u3
std::string unit_of_variable(const Variable& v) {
  if (!v.timing()) return key_unit(v.key, "1");
  switch (v.parameter) {
    case Parameter::level: return "1";
    case Parameter::close_shift: return v.cylinder == 2 ? "m" : "rad";
    default: return "s";
  }
}

// the unit of a measure of the vocabulary
const std::string& unit_of(const std::string& name) { return measure_table()[measure_index(name)].unit; }

// the optimiser's measures that apply to the problem's scenario (measure_applies): the
// slewing crane's only on it
std::vector<std::string> output_measures(const Result& r) {
  std::vector<std::string> out;
  for (const std::string& m : measure_names())
    if (measure_applies(measure_table()[measure_index(m)], r.baseline_scenario)) out.push_back(m);
  return out;
}

}  // namespace

ConvergenceTable convergence_table(const Result& r) {
  // every header name[unit]; the measures under their names, in SI
  ConvergenceTable c;
  c.columns = {"start[1]", "evaluation[1]", "index[1]"};
  for (const Variable& v : r.variables) c.columns.push_back(v.name() + "[" + unit_of_variable(v) + "]");
  c.columns.push_back("objective[1]");
  const std::vector<std::string> measures = output_measures(r);
  for (const std::string& m : measures) c.columns.push_back(unit_header(m, unit_of(m)));
  for (const char* g : kConstraintNames) c.columns.push_back(fmt::format("g_{}[1]", g));
  for (const char* n : {"feasible[1]", "failed[1]", "best_so_far[1]"}) c.columns.push_back(n);
  double best = kNaN;
  long k = 0;
  for (const Evaluation& e : r.history) {
    if (e.feasible && !(e.objective >= best)) best = e.objective;
    std::vector<double>& row = c.rows.emplace_back();
    row.reserve(c.columns.size());
    for (const long i : {static_cast<long>(e.start), ++k, static_cast<long>(e.index)}) row.push_back(static_cast<double>(i));
    row.insert(row.end(), e.x.begin(), e.x.end());
    row.push_back(e.objective);
    for (const std::string& m : measures) row.push_back(e.measures.value(m));
    row.insert(row.end(), e.constraints.begin(), e.constraints.end());
    for (const bool b : {e.feasible, e.failed}) row.push_back(b ? 1.0 : 0.0);
    row.push_back(best);
  }
  return c;
}

std::string convergence_csv(const Result& r) {
  const ConvergenceTable c = convergence_table(r);
  std::string out;
  for (const std::string& name : c.columns) out += (out.empty() ? "" : ",") + name;
  out += "\n";
  for (const std::vector<double>& row : c.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + csv_number(row[i]);
    out += "\n";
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

// the objective, then every measure of the optimiser's outputs (measure_names()),
// pressures shown in MPa in comparison.md
std::vector<ComparisonRow> comparison_rows(const Result& r) {
  std::vector<ComparisonRow> rows{{"objective", "1", r.baseline.objective, r.best.objective, 1.0, "-"}};
  for (const std::string& m : output_measures(r)) {
    const std::string& unit = unit_of(m);
    const bool pressure = unit == "Pa";
    rows.push_back({m, unit, r.baseline.measures.value(m), r.best.measures.value(m), pressure ? 1e-6 : 1.0,
                    pressure ? "MPa" : unit == "1" ? "-" : unit});
  }
  return rows;
}

std::string timing_text(const ValveTiming& v) {
  return fmt::format("start {:.4g} s, open ramp {:.4g} s, level {:.4g}, close ramp {:.4g} s, close shift {:.4g}",
                     v.start, v.open_ramp, v.level, v.close_ramp, v.close_shift);
}

}  // namespace

std::string comparison_csv(const Result& r) {
  std::string out = "quantity[text],unit[text],baseline[SI],optimum[SI]\n";
  for (const ComparisonRow& row : comparison_rows(r))
    out += fmt::format("{},{},{},{}\n", row.quantity, row.unit, csv_number(row.baseline), csv_number(row.optimum));
  return out;
}

std::string comparison_markdown(const Result& r) {
  const bool design = std::any_of(r.variables.begin(), r.variables.end(), [](const Variable& v) { return !v.timing(); });
  std::string out = design ? "# Crane design: the base scenario against the optimum\n\n"
                           : "# Valve timing: the paper's simultaneous opening against the optimum\n\n";
  out += fmt::format("Move from alpha = {:.4f} rad, beta = {:.4f} rad, u3 = {:.4f} m to alpha* = {:.4f} rad, "
                     "beta* = {:.4f} rad, u3* = {:.4f} m (u2* = {:.4f} m); every run ends at t = {:.4g} s.\n\n",
                     r.start_pose.alpha, r.start_pose.beta, r.start_pose.u3, r.target.alpha, r.target.beta,
                     r.target.u3, r.u2_target, r.t_end);
  out += fmt::format("Status: **{}** - {}. Wall time {:.1f} s.\n\n", to_string(r.status), r.message, r.wall_time_s);
  out += "| quantity | unit | baseline | optimum | optimum / baseline |\n|---|---|---:|---:|---:|\n";
  for (const ComparisonRow& row : comparison_rows(r)) {
    const double ratio = row.baseline != 0.0 ? row.optimum / row.baseline : kNaN;
    // an absent measure (not simulated, not reached) as "-", never "nan"
    const auto cell = [](double x) { return std::isfinite(x) ? fmt::format("{:.5g}", x) : std::string("-"); };
    out += fmt::format("| {} | {} | {} | {} | {} |\n", row.quantity, row.md_unit, cell(row.baseline * row.md_scale),
                       cell(row.optimum * row.md_scale), std::isfinite(ratio) ? fmt::format("{:.3g}", ratio) : "-");
  }
  if (design) {
    out += "\nDesign (baseline: the base scenario's values, SI):\n\n";
    for (std::size_t k = 0; k < r.variables.size(); ++k)
      if (!r.variables[k].timing())
        out += fmt::format("- {}: {:.6g} -> {} {} (bounds {:.6g} to {:.6g})\n", r.variables[k].key,
                           design_value(r.baseline_scenario, r.variables[k].key),
                           k < r.best.x.size() ? fmt::format("{:.6g}", r.best.x[k]) : std::string("-"),
                           unit_of_variable(r.variables[k]), r.variables[k].lo, r.variables[k].hi);
  }
  out += "\nTimings (baseline: every valve start 0 s, open ramp 0.1 s, level 1, close ramp 0.1 s):\n\n";
  for (int i = 0; i < 3; ++i) out += fmt::format("- cylinder {}: {}\n", i + 1, timing_text(r.best_timings[i]));
  if (r.baseline_scenario.slewing.enabled)
    out += fmt::format("- slew: the scenario's schedule from {:.4g} s (baseline 0 s)\n", r.best_timings[kSlewValve].start);
  return out;
}

nlohmann::json result_summary(const Result& r) {
  nlohmann::json j;
  j["status"] = to_string(r.status);
  j["message"] = r.message;
  j["objective"] = json_number(r.best.objective);
  j["baseline_objective"] = json_number(r.baseline.objective);
  j["feasible"] = r.best.feasible;
  j["t_end_s"] = r.t_end;
  j["start_pose"] = {{"alpha", r.start_pose.alpha}, {"beta", r.start_pose.beta}, {"u3", r.start_pose.u3}};
  j["target"] = {{"alpha", r.target.alpha}, {"beta", r.target.beta}, {"u3", r.target.u3}, {"u2", r.u2_target}};
  nlohmann::json vars = nlohmann::json::array();
  for (std::size_t k = 0; k < r.variables.size(); ++k) {
    const Variable& v = r.variables[k];
    vars.push_back({{"name", v.name()}, {"unit", unit_of_variable(v)}, {"lo", v.lo}, {"hi", v.hi},
                    {"baseline", v.timing() ? nlohmann::json(nullptr) : json_number(design_value(r.baseline_scenario, v.key))},
                    {"best", k < r.best.x.size() ? json_number(r.best.x[k]) : nlohmann::json(nullptr)}});
  }
  j["variables"] = vars;
  const std::vector<std::string> measures = output_measures(r);
  auto measures_json = [&measures](const Evaluation& e) {
    nlohmann::json m;
    for (const std::string& name : measures) m[name] = json_number(e.measures.value(name));
    nlohmann::json g;
    for (std::size_t k = 0; k < kConstraintNames.size(); ++k) g[kConstraintNames[k]] = json_number(e.constraints[k]);
    return nlohmann::json{{"measures", m}, {"constraints", g}, {"feasible", e.feasible}};
  };
  j["best"] = measures_json(r.best);
  j["baseline"] = measures_json(r.baseline);
  nlohmann::json starts = nlohmann::json::array();
  for (const StartResult& s : r.starts)
    starts.push_back({{"start", s.start}, {"nlopt_result", s.nlopt_result}, {"budget", s.budget},
                      {"evaluations", s.evaluations}});
  j["starts"] = starts;
  // why candidates failed (a refused geometry, a run that ended early), the first few
  nlohmann::json failures = nlohmann::json::array();
  long failed = 0;
  for (const Evaluation& e : r.history)
    if (e.failed && ++failed <= kListedFailures)
      failures.push_back({{"start", e.start}, {"index", e.index}, {"note", e.note}});
  j["failed_evaluations"] = failed;
  j["failures"] = failures;
  j["evaluations"] = r.history.size();
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

std::string result_json(const Result& r) { return result_summary(r).dump(2) + "\n"; }
}  // namespace jibsim::io
