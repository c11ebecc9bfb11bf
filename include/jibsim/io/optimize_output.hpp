// optimize_output.hpp - the optimiser's result as files: convergence.csv (every
// evaluation), comparison.csv (SI) and comparison.md (the baseline beside the optimum)
// and result.json. The writers only turn a finished optimize::Result into text; the
// caller writes the files (atomically, src/io/file_set.hpp).
#pragma once

#include <string>

#include "jibsim/studies/optimize.hpp"

namespace jibsim::optimize {

/// convergence.csv: start, evaluation (global, in file order), index within the
/// start, the variables, objective, every measure, the constraints, feasible,
/// failed, best_so_far (best feasible objective over the rows so far).
std::string convergence_csv(const Result& r);
/// comparison.csv (SI) and comparison.md: the baseline beside the optimum.
std::string comparison_csv(const Result& r);
std::string comparison_markdown(const Result& r);
/// result.json: status, target, variables, best x, objective, measures, starts.
std::string result_json(const Result& r);

}  // namespace jibsim::optimize
