// optimize_output.hpp - the optimiser's result as files: convergence.csv (every
// evaluation), comparison.csv (SI) and comparison.md (the baseline beside the optimum)
// and result.json. The writers only turn a finished optimize::Result into text; the
// caller writes the files (atomically, write_files_atomically of io/writers.hpp).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "jibsim/studies/optimize.hpp"

namespace jibsim::io {

/// Every evaluation as a row of numbers under the columns (name[unit]): start,
/// evaluation (global, in file order), index within the start, the variables,
/// objective, every measure (NaN where absent), the constraints, feasible, failed (1 or
/// 0), best_so_far (best feasible objective over the rows so far).
struct ConvergenceTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};
ConvergenceTable convergence_table(const optimize::Result& r);
/// convergence.csv: convergence_table as CSV (empty fields where NaN).
std::string convergence_csv(const optimize::Result& r);
/// comparison.csv (SI) and comparison.md: the baseline beside the optimum.
std::string comparison_csv(const optimize::Result& r);
std::string comparison_markdown(const optimize::Result& r);
/// result.json: status, target, variables, best x, objective, measures, starts; as JSON
/// and as the file's text.
nlohmann::json result_summary(const optimize::Result& r);
std::string result_json(const optimize::Result& r);

}  // namespace jibsim::io
