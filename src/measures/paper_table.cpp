// paper_table.cpp - the paper's table on the measures of a run.
#include "jibsim/measures/paper_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include <fmt/format.h>

#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"

namespace jibsim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::vector<PaperRow> paper_table(const Measures& m) {
  // the reported values are read off the paper's figures (docs/MODEL.md §11)
  std::vector<PaperRow> rows;
  auto row = [&](const char* quantity, const char* measure, double reported, const char* at, const char* role) {
    const MeasureInfo& info = measure_table()[measure_index(measure)];
    rows.push_back({quantity, measure, info.unit, reported, m.value(measure), at ? m.value(at) : kNaN, role});
  };
  row("telescope rod speed u3_dot (mean over window)", "mean_u3_dot", 0.058, nullptr, "calibrated");
  row("first section angular speed alpha_dot (mean over window)", "mean_alpha_dot", 0.077, nullptr, "calibrated");
  row("second section angular speed beta_dot (mean over window)", "mean_beta_dot", 0.2, nullptr, "calibrated");
  // start pressures: the first sample, taken once the valves have begun to open
  row("pressure at the start of motion p1", "start_pressure1", 2e7, nullptr, "predicted");
  row("pressure at the start of motion p2", "start_pressure2", 2e7, nullptr, "predicted");
  row("pressure at the start of motion p3", "start_pressure3", 2e7, nullptr, "predicted");
  for (PaperRow& r : std::span(rows).last(3)) r.at_time = std::isnan(r.computed) ? kNaN : 0.0;
  row("steady pressure p1 (mean over window)", "mean_p1", 5e6, nullptr, "predicted");
  row("steady pressure p2 (mean over window)", "mean_p2", 5e6, nullptr, "predicted");
  row("largest cargo deviation |nu|", "largest_sway", 0.34, "t_largest_sway", "predicted");
  return rows;
}

}  // namespace jibsim
