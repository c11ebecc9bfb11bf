// parameters.hpp (internal) - the table of the five valve-timing parameters (name,
// physical range, unit) and the field of a ValveTiming each one sets: what the spec
// parsers, fixed_values and the driver's bounds share (see jibsim/studies/optimize.hpp).
#pragma once

#include <array>

#include "jibsim/studies/optimize.hpp"

namespace jibsim::optimize {

struct ParameterInfo {
  Parameter parameter;
  const char* name;
  double min, max;  // physical range, inclusive
  bool open_below;  // the minimum itself is excluded
  const char* unit;
};

/// The five parameters, in the order of Parameter.
const std::array<ParameterInfo, 5>& parameter_infos();

/// The field of `v` that parameter `p` sets.
double& field_of(ValveTiming& v, Parameter p);

}  // namespace jibsim::optimize
