// stability_charts.cpp - the stability chart and the capacity chart by slew sector of a
// slewing crane on its vehicle (charts.hpp; definitions in docs/STUDIES.md §4).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "jibsim/model/stability.hpp"
#include "jibsim/studies/charts.hpp"
#include "jibsim/util/error.hpp"

namespace jibsim {

namespace {

// what a row of a stability or capacity chart's CSV table takes at most: 10 numbers of
// up to 24 characters and their commas [bytes]
constexpr double kStabilityRowTextBytes = 10 * 25;

// the travel of the slew the grids span: the full turn when the end stops hold it
bool full_turn(const Slewing& w) { return w.phi_min <= -M_PI && w.phi_max >= M_PI; }

}  // namespace

void require_vehicle(const Scenario& s, const std::string& source) {
  if (!s.vehicle.enabled)
    throw InputError(source, "vehicle", "",
                     "the stability needs a [vehicle] table (and a [slewing] table): the vehicle's mass, centre of "
                     "gravity and supports (docs/SCENARIO.md, \"[vehicle]\")");
}

StabilityPoint stability_point(const Scenario& s, double alpha, double beta, double u3, double phi) {
  Vec6 q;
  q << alpha, beta, u3, 0.0, phi, 0.0;
  const StabilityCapacity c = stability_capacity(s.crane, s.slewing, s.vehicle, q);
  return {alpha, beta, u3, phi, c.capacity, c.tipping_edge};
}

std::vector<double> slew_grid(const Slewing& w, int points) {
  if (points < 2) throw InputError("chart", "slew_points", std::to_string(points), "a grid needs at least 2 points");
  std::vector<double> phi(static_cast<std::size_t>(points));
  for (int k = 0; k < points; ++k)
    phi[k] = full_turn(w) ? -M_PI + 2.0 * M_PI * k / points
                          : (k == points - 1 ? w.phi_max : w.phi_min + (w.phi_max - w.phi_min) * k / (points - 1));
  return phi;
}

std::vector<double> sector_middles(const Slewing& w, int sectors) {
  std::vector<double> phi(static_cast<std::size_t>(std::max(sectors, 0)));
  const double lo = full_turn(w) ? -M_PI : w.phi_min, width = (full_turn(w) ? 2.0 * M_PI : w.phi_max - w.phi_min);
  for (int k = 0; k < sectors; ++k) phi[k] = lo + width * (k + 0.5) / sectors;
  return phi;
}

double stability_row_bytes() { return sizeof(CapacityPoint) + kStabilityRowTextBytes; }

std::vector<StabilityPoint> stability_chart(const Scenario& s, const std::vector<std::array<double, 3>>& poses,
                                            const std::vector<double>& slews, const volatile bool* stop_flag) {
  std::vector<StabilityPoint> rows;
  rows.reserve(poses.size() * slews.size());
  for (const std::array<double, 3>& p : poses)
    for (const double phi : slews) {
      if (stop_flag && *stop_flag)
        throw Interrupted(fmt::format("the chart stopped after {} of {} rows", rows.size(), poses.size() * slews.size()));
      rows.push_back(stability_point(s, p[0], p[1], p[2], phi));
    }
  return rows;
}

const char* to_string(CapacityLimit limit) {
  switch (limit) {
    case CapacityLimit::hydraulics: return "hydraulics";
    case CapacityLimit::stability: return "stability";
    case CapacityLimit::bearing: return "bearing";
  }
  return "hydraulics";
}

CapacityChart capacity_chart(const Scenario& s, const ChartGrid& grid, int sectors, const std::string& source,
                             const volatile bool* stop_flag) {
  require_vehicle(s, source);
  if (sectors < 4) throw InputError("chart", "sectors", std::to_string(sectors), "a capacity chart needs at least 4 sectors");
  check_chart_grid(grid, "chart");
  const double poses = double(grid.alpha_points) * grid.gamma_points * grid.u3_points;
  check_chart_memory(poses * sectors, stability_row_bytes(), "rows", "chart", "sectors", std::to_string(sectors));
  CapacityChart chart{load_chart(s, grid, source, 1.0, stop_flag), sector_middles(s.slewing, sectors), {}};
  const std::vector<PoseCapacity>& load = chart.load.poses;
  const std::size_t per_curve = std::size_t(grid.alpha_points) * grid.gamma_points;

  for (const double phi : chart.slews) {
    // every pose's smaller capacity at this slew angle, as a pose of the load chart
    std::vector<PoseCapacity> combined = load;
    std::vector<StabilityPoint> stability(load.size());
    for (std::size_t k = 0; k < load.size(); ++k) {
      if (stop_flag && *stop_flag) throw Interrupted("the chart stopped in the sector at phi = " + fmt::format("{}", phi));
      stability[k] = stability_point(s, load[k].alpha, load[k].beta, load[k].u3, phi);
      combined[k].capacity = std::min(load[k].capacity, stability[k].capacity);
    }
    // each curve's envelope of the smaller capacity
    for (std::size_t c = 0; c < chart.load.u3_values.size(); ++c) {
      std::vector<std::size_t> curve(per_curve);
      for (std::size_t k = 0; k < per_curve; ++k) curve[k] = c * per_curve + k;
      for (const EnvelopePoint& e : capacity_envelope(combined, curve)) {
        const PoseCapacity& p = load[e.pose];
        const StabilityPoint& st = stability[e.pose];
        const CapacityLimit limit =
            st.capacity < p.capacity ? CapacityLimit::stability : p.limit;
        chart.points.push_back({phi, chart.load.u3_values[c], p.outreach, p.capacity, st.capacity, e.capacity, limit,
                                p.limiting, st.tipping_edge, e.pose});
      }
    }
  }
  return chart;
}

}  // namespace jibsim
