// convert.cpp - library values as Python values: JSON through Python's json module, a
// Sample as a dict of its trajectory columns.
#include "bindings.hpp"

#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"

namespace jibsim::python {

py::object to_python(const nlohmann::json& j) {
  // nlohmann writes NaN and infinities as null, as in summary.json
  return py::module_::import("json").attr("loads")(j.dump());
}

py::dict sample_dict(const Scenario& scenario, const Sample& s) {
  py::dict d;
  for (const Column& c : trajectory_columns(scenario)) d[py::str(c.name)] = c.get(s);
  return d;
}

}  // namespace jibsim::python
