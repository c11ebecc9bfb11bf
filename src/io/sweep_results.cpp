// sweep_results.cpp - the row format of a sweep's journal.csv and results.csv: the
// header (case, the varied keys, status and message, the chosen measures, the
// tolerances the case ran with, the solver's counters) and one case's row (see
// jibsim/sweep.hpp; empty fields for measures a case does not reach).
#include "jibsim/studies/sweep.hpp"

#include <fmt/format.h>

#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"

namespace jibsim::sweep {

std::vector<std::size_t> measure_columns(const Definition& d) {
  std::vector<std::size_t> cols;
  const std::vector<MeasureInfo>& table = measure_table();
  if (d.measures.empty()) {
    for (std::size_t k = 0; k < table.size(); ++k)
      if (table[k].outputs & kInSweep) cols.push_back(k);
  } else {
    for (const std::string& name : d.measures) cols.push_back(static_cast<std::size_t>(measure_index(name)));
  }
  return cols;
}

// the columns after the case index and the varied inputs, name[unit]
std::vector<std::string> metric_columns(const Definition& d) {
  std::vector<std::string> c = {"status[text]", "message[text]", "t_final[s]"};
  for (std::size_t k : measure_columns(d)) c.push_back(unit_header(measure_table()[k].name, measure_table()[k].unit));
  // the tolerances the case ran with, then the solver's counters
  for (const char* n : {"rtol[1]", "atol[SI]", "steps[1]", "rhs_evals[1]", "wall_time[s]"}) c.push_back(n);
  return c;
}

std::string csv_header(const Definition& d) {
  // the varied keys are scenario keys in their file units (SI)
  std::string h = "case[1]";
  for (const std::string& k : varied_keys(d)) h += "," + k + "[SI]";
  for (const std::string& c : metric_columns(d)) h += "," + c;
  return h;
}

std::string csv_row(const Definition& d, const CaseResult& r) {
  // appended field by field (comma, then the field)
  std::string line = std::to_string(r.index);
  auto field = [&line](const std::string& f) {
    line.push_back(',');
    line.append(f);
  };
  for (double v : r.inputs) field(csv_number(v));
  field(r.status);
  field(csv_quoted(r.message));
  field(csv_number(r.t_final));
  for (std::size_t k : measure_columns(d)) field(csv_number(r.measures.value(k)));
  field(csv_number(r.rtol));
  field(csv_number(r.atol));
  field(std::to_string(r.steps));
  field(std::to_string(r.rhs_evals));
  field(fmt::format("{:.6g}", r.wall_time_s));
  line.push_back('\n');
  return line;
}

}  // namespace jibsim::sweep
