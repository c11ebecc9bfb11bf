// crane.cpp - spool schedules and the slender-rod inertias of the crane parameters.
#include "jibsim/model/crane.hpp"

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

// ---------------------------------------------------------------------------------------
// the names of the enums in the scenario format: one table each, read and written

namespace {

template <class E>
struct Named {
  E value;
  const char* name;
};

constexpr Named<TargetCoordinate> kCoordinateNames[] = {
    {TargetCoordinate::none, ""},  {TargetCoordinate::alpha, "alpha"}, {TargetCoordinate::beta, "beta"},
    {TargetCoordinate::u3, "u3"},  {TargetCoordinate::u1, "u1"},       {TargetCoordinate::u2, "u2"}};
constexpr Named<HydraulicsModel> kModelNames[] = {{HydraulicsModel::paper, "paper"},
                                                  {HydraulicsModel::compressible, "compressible"}};
constexpr Named<ValveLaw> kValveLawNames[] = {{ValveLaw::orifice, "orifice"}, {ValveLaw::paper, "paper"}};
constexpr Named<Supply> kSupplyNames[] = {{Supply::constant_pressure, "constant_pressure"},
                                          {Supply::load_sensing, "load_sensing"}};
constexpr Named<Compensation> kCompensationNames[] = {{Compensation::pre, "pre"}, {Compensation::post, "post"}};
constexpr Named<HoldingChamber> kHoldingChamberNames[] = {{HoldingChamber::a, "a"}, {HoldingChamber::b, "b"}};

template <class E, std::size_t N>
const char* name_of(const Named<E> (&table)[N], E e) {
  for (const Named<E>& n : table)
    if (n.value == e) return n.name;
  return "?";
}

template <class E, std::size_t N>
bool value_of(const Named<E> (&table)[N], std::string_view name, E& e) {
  for (const Named<E>& n : table)
    if (name == n.name) {
      e = n.value;
      return true;
    }
  return false;
}

}  // namespace

const char* to_string(TargetCoordinate c) { return name_of(kCoordinateNames, c); }
bool from_string(std::string_view name, TargetCoordinate& c) { return value_of(kCoordinateNames, name, c); }
const char* to_string(HydraulicsModel m) { return name_of(kModelNames, m); }
bool from_string(std::string_view name, HydraulicsModel& m) { return value_of(kModelNames, name, m); }
const char* to_string(ValveLaw l) { return name_of(kValveLawNames, l); }
bool from_string(std::string_view name, ValveLaw& l) { return value_of(kValveLawNames, name, l); }
const char* to_string(Supply m) { return name_of(kSupplyNames, m); }
bool from_string(std::string_view name, Supply& m) { return value_of(kSupplyNames, name, m); }
const char* to_string(Compensation c) { return name_of(kCompensationNames, c); }
bool from_string(std::string_view name, Compensation& c) { return value_of(kCompensationNames, name, c); }
const char* to_string(HoldingChamber c) { return name_of(kHoldingChamberNames, c); }
bool from_string(std::string_view name, HoldingChamber& c) { return value_of(kHoldingChamberNames, name, c); }

}  // namespace jibsim
