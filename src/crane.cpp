// crane.cpp - spool schedules and the slender-rod inertias of the crane parameters.
#include "jibsim/crane.hpp"

#include <cassert>

namespace jibsim {

double SpoolSchedule::opening(double t) const {
  assert(!points.empty());
  // held before the first and after the last corner
  if (t <= points.front().t) return points.front().opening;
  if (t >= points.back().t) return points.back().opening;
  // linear between the two corners around t (schedules are short: linear search)
  for (std::size_t k = 1; k < points.size(); ++k) {
    if (t <= points[k].t) {
      const SpoolPoint& a = points[k - 1];
      const SpoolPoint& b = points[k];
      const double w = (t - a.t) / (b.t - a.t);
      return a.opening + w * (b.opening - a.opening);
    }
  }
  return points.back().opening;
}

SlenderRodInertias slender_rod_inertias(double l1, double l2, double m1, double m2, double m3) {
  // docs/MODEL.md §10, deviation 2: J1 about the pivot O, J2 and J3 about the centres of mass
  return {m1 * l1 * l1 / 3.0, m2 * l2 * l2 / 12.0, m3 * l2 * l2 / 12.0};
}

}  // namespace jibsim
