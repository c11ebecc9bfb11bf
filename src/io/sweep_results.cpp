// sweep_results.cpp - the row format of a sweep's journal.csv and results.csv: the
// header (case, the varied keys, the fixed metric columns) and one case's row
// (see jibsim/sweep.hpp; empty fields for metrics a case does not reach).
#include "jibsim/sweep.hpp"

#include <fmt/format.h>

#include "jibsim/io/text.hpp"
#include "jibsim/measures.hpp"

namespace jibsim::sweep {

// the fixed columns after the case index and the varied inputs, name[unit]
const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"status[text]", "message[text]", "t_final[s]"};
    for (const MeasureInfo& m : measure_table())
      if (m.outputs & kInSweep) c.push_back(unit_header(m.name, m.unit));
    for (const char* n : {"steps[1]", "rhs_evals[1]", "wall_time[s]"}) c.push_back(n);
    return c;
  }();
  return cols;
}

std::string csv_header(const Definition& d) {
  // the varied keys are scenario keys in their file units (SI)
  std::string h = "case[1]";
  for (const std::string& k : varied_keys(d)) h += "," + k + "[SI]";
  for (const std::string& c : metric_columns()) h += "," + c;
  return h;
}

std::string csv_row(const CaseResult& r) {
  // appended field by field (comma, then the field)
  std::string line = std::to_string(r.index);
  auto field = [&line](const std::string& f) {
    line.push_back(',');
    line.append(f);
  };
  for (double v : r.inputs) field(io::csv_number(v));
  field(r.status);
  field(io::csv_quoted(r.message));
  field(io::csv_number(r.t_final));
  const std::vector<MeasureInfo>& table = measure_table();
  for (std::size_t k = 0; k < table.size(); ++k)
    if (table[k].outputs & kInSweep) field(io::csv_number(r.measures.value(k)));
  field(std::to_string(r.steps));
  field(std::to_string(r.rhs_evals));
  field(fmt::format("{:.6g}", r.wall_time_s));
  line.push_back('\n');
  return line;
}

}  // namespace jibsim::sweep
