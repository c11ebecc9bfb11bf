// rows.cpp - the rows of a sweep: its columns (case, the varied keys, status and message,
// the chosen measures, the tolerances the case ran with, the solver's counters) and one
// case's fields, for results.csv and journal.csv as for Python's tables.
#include "jibsim/studies/sweep.hpp"

#include <string>

#include "jibsim/measures/measures.hpp"
#include "jibsim/model/plausible_ranges.hpp"
#include "jibsim/util/text.hpp"

namespace jibsim::sweep {

std::vector<std::size_t> measure_columns(const Definition& d) {
  std::vector<std::size_t> cols;
  const std::vector<MeasureInfo>& table = measure_table();
  if (d.measures.empty()) {
    for (std::size_t k = 0; k < table.size(); ++k)
      // a slewing crane's measures for a base scenario with a [slewing] table
      if ((table[k].outputs & kInSweep) && (d.base ? measure_applies(table[k], *d.base) : !table[k].slewing && !table[k].load_sensing))
        cols.push_back(k);
  } else {
    for (const std::string& name : d.measures) cols.push_back(static_cast<std::size_t>(measure_index(name)));
  }
  return cols;
}

std::vector<std::string> result_columns(const Definition& d) {
  // the varied keys are scenario keys in their file units (SI), named by the key table
  std::vector<std::string> c = {"case[1]"};
  for (const std::string& k : varied_keys(d)) c.push_back(unit_header(k, key_unit(k, "SI")));
  for (const char* n : {"status[text]", "message[text]", "t_final[s]"}) c.push_back(n);
  for (std::size_t k : measure_columns(d)) c.push_back(unit_header(measure_table()[k].name, measure_table()[k].unit));
  // the tolerances the case ran with, then the solver's counters
  for (const char* n : {"rtol[1]", "atol[SI]", "steps[1]", "rhs_evals[1]", "wall_time[s]"}) c.push_back(n);
  return c;
}

std::vector<RowField> result_row(const Definition& d, const CaseResult& r) {
  using K = RowField::Kind;
  std::vector<RowField> row;
  auto integer = [&row](long v) { row.push_back({K::integer, static_cast<double>(v), {}}); };
  auto number = [&row](double v) { row.push_back({K::number, v, {}}); };
  integer(r.index);
  for (double v : r.inputs) number(v);
  row.push_back({K::name, 0.0, r.status});
  row.push_back({K::text, 0.0, r.message});
  number(r.t_final);
  for (std::size_t k : measure_columns(d)) number(r.measures.value(k));
  number(r.rtol);
  number(r.atol);
  integer(r.steps);
  integer(r.rhs_evals);
  number(r.wall_time_s);
  return row;
}

std::string csv_field(const RowField& f) {
  switch (f.kind) {
    case RowField::Kind::integer: return std::to_string(static_cast<long>(f.number));
    case RowField::Kind::number: return csv_number(f.number);
    case RowField::Kind::name: return f.text;
    case RowField::Kind::text: return csv_quoted(f.text);
  }
  return {};
}

}  // namespace jibsim::sweep
