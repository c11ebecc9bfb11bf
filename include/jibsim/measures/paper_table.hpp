// paper_table.hpp - the paper's table: the values the paper reports beside the
// measures of a run (docs/MODEL.md §11).
#pragma once

#include <string>
#include <vector>

namespace jibsim {

class Measures;  // measures.hpp

/// One row of the paper's table: a measure beside the value the paper reports.
struct PaperRow {
  std::string quantity;   ///< for people
  std::string measure;    ///< the measure's name (measures.hpp)
  std::string unit;       ///< SI
  double reported;        ///< read off the paper's Fig. 4-7 (docs/MODEL.md §11)
  double computed;        ///< the measure; NaN when it is absent
  double at_time;         ///< time of the computed value where meaningful, else NaN [s]
  std::string role;       ///< "calibrated" (an input) or "predicted"
};

/// The paper's table on the measures of a run: the mean rates and pressures over
/// kPaperWindow, the start pressures and the largest sway with its time.
std::vector<PaperRow> paper_table(const Measures& m);

}  // namespace jibsim
