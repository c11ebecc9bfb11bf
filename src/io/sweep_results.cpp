// sweep_results.cpp - the row format of a sweep's journal.csv and results.csv: the
// header (case, the varied keys, the fixed metric columns) and one case's row
// (see jibsim/sweep.hpp; empty fields for metrics a case does not reach).
#include "jibsim/sweep.hpp"

#include <fmt/format.h>

#include "jibsim/io/text.hpp"

namespace jibsim::sweep {

// the fixed columns after the case index and the varied inputs
const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> cols = {
      "status",       "message",          "t_final",         "nu_abs_max",
      "t_nu_abs_max", "residual_sway",    "p1_abs_max",      "p2_abs_max",
      "p3_abs_max",   "p1_steady",        "p2_steady",       "alpha_dot_steady",
      "beta_dot_steady", "u3_dot_steady", "steps",           "rhs_evals",
      "wall_time_s"};
  return cols;
}

std::string csv_header(const Definition& d) {
  std::string h = "case";
  for (const std::string& k : varied_keys(d)) h += "," + k;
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
  for (double v : {r.t_final, r.nu_abs_max, r.t_nu_abs_max, r.residual_sway, r.p_abs_max[0],
                   r.p_abs_max[1], r.p_abs_max[2], r.p_steady[0], r.p_steady[1],
                   r.alpha_dot_steady, r.beta_dot_steady, r.u3_dot_steady})
    field(io::csv_number(v));
  field(std::to_string(r.steps));
  field(std::to_string(r.rhs_evals));
  field(fmt::format("{:.6g}", r.wall_time_s));
  line.push_back('\n');
  return line;
}

}  // namespace jibsim::sweep
