// result.cpp - jibsim.Result and jibsim.RunStatus: a run's trajectory as numpy arrays
// filled in C++ (one array per column, no Python object per sample), its summary as
// summary.json has it, and how it ended.
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"

namespace jibsim::python {

namespace {

// the column of the run's trajectory_columns(s) named `name`, or null
const Column* find_column(const PyResult& r, const std::string& name) {
  for (const Column& c : trajectory_columns(r.model->scenario()))
    if (name == c.name) return &c;
  return nullptr;
}

// one column over every sample, as a new float64 array
py::array_t<double> column_array(const std::vector<Sample>& samples, const Column& c) {
  py::array_t<double> a(static_cast<py::ssize_t>(samples.size()));
  double* out = a.mutable_data();
  for (std::size_t k = 0; k < samples.size(); ++k) out[k] = c.get(samples[k]);
  return a;
}

py::list column_names(const PyResult& r) {
  py::list names;
  for (const Column& c : trajectory_columns(r.model->scenario())) names.append(py::str(c.name));
  return names;
}

}  // namespace

void prepare_numpy() {
  // an empty array: the first one made initialises pybind11's numpy API
  (void)py::array_t<double>(0);
}

void bind_result(py::module_& m) {
  py::class_<RunStatus>(m, "RunStatus",
                        "How a run ended: reason ('completed', 'toggle', 'lever_arm_lost',\n"
                        "'linkage_open', 'solver_failure', 'interrupted', or 'running' for a\n"
                        "Simulator between two advance_to), the time t [s], CVODE's flag name\n"
                        "for a solver failure, and a sentence for people.")
      .def_property_readonly(
          "reason", [](const RunStatus& s) { return std::string(to_string(s.reason)); })
      .def_readonly("t", &RunStatus::t, "Time at which the run ended (or stands) [s].")
      .def_readonly("cvode_flag", &RunStatus::cvode_flag, "CVODE's flag for solver_failure, else ''.")
      .def_readonly("message", &RunStatus::message)
      .def_property_readonly("ok", &RunStatus::ok, "True when completed (or still running).")
      .def("__bool__", &RunStatus::ok)
      .def("__repr__", [](const RunStatus& s) {
        return "<jibsim.RunStatus " + std::string(to_string(s.reason)) + " at t = " +
               py::repr(py::float_(s.t)).cast<std::string>() + " s>";
      });

  py::class_<PyResult>(m, "Result",
                       "A run: the trajectory (one numpy array per column of trajectory.csv,\n"
                       "SI units: result['nu'], result.time), the summary as summary.json has it,\n"
                       "and the status. Solver trouble is result.status, never an exception.")
      .def_property_readonly(
          "time", [](const PyResult& r) { return column_array(r.result.samples, *find_column(r, "time")); },
          "Sample times [s] (every solver.output_dt, and the final time), a float64 array.")
      .def(
          "__getitem__",
          [](const PyResult& r, const std::string& name) {
            const Column* c = find_column(r, name);
            if (!c) throw py::key_error(name + " (no such column; see Result.columns)");
            return column_array(r.result.samples, *c);
          },
          py::arg("column"), "One column over the run as a float64 array, in the unit of Result.units.")
      .def(
          "__contains__", [](const PyResult& r, const std::string& name) { return find_column(r, name) != nullptr; },
          py::arg("column"))
      .def("__len__", [](const PyResult& r) { return r.result.samples.size(); }, "Number of samples.")
      .def_property_readonly(
          "columns", [](const PyResult& r) { return column_names(r); },
          "The column names in trajectory.csv's order, 'time' first.")
      .def_property_readonly(
          "units",
          [](const PyResult& r) {
            py::dict units;
            for (const Column& c : trajectory_columns(r.model->scenario())) units[py::str(c.name)] = c.unit;
            return units;
          },
          "{column: unit} (SI: 's', 'rad', 'm', 'N', 'Pa', ...).")
      .def_property_readonly(
          "status", [](const PyResult& r) { return r.result.status; }, "How the run ended (RunStatus).")
      .def_property_readonly(
          "summary",
          [](const PyResult& r) { return to_python(io::summary_json(r.model->scenario(), r.result)); },
          "summary.json of `jibsim run` as a dict: the resolved scenario, units, status, solver\n"
          "statistics, extremes of every column, loads, energy, the paper's table.")
      .def_property_readonly(
          "measures",
          [](const PyResult& r) {
            // the measures module's section of summary.json (docs/MEASURES.md)
            const nlohmann::json summary = io::summary_json(r.model->scenario(), r.result);
            const auto it = summary.find("measures");
            if (it == summary.end())
              throw py::attribute_error("this build's summary.json has no \"measures\"");
            return to_python(*it);
          },
          "summary.json's \"measures\": {name: value} of every measure of the run\n"
          "(measures.hpp, docs/MEASURES.md), SI units; an absent measure is None, its reason\n"
          "in summary['measures_absent'], the units in summary['measure_units'].")
      .def(
          "to_pandas",
          [](const PyResult& r) {
            // pandas is optional: a clear message when it is not there
            py::module_ pandas;
            try {
              pandas = py::module_::import("pandas");
            } catch (py::error_already_set& e) {
              if (!e.matches(PyExc_ImportError)) throw;
              throw py::import_error(
                  "Result.to_pandas needs pandas (Debian: apt-get install python3-pandas); "
                  "result[column] gives numpy arrays without it");
            }
            py::dict data;
            for (const Column& c : trajectory_columns(r.model->scenario())) data[py::str(c.name)] = column_array(r.result.samples, c);
            return pandas.attr("DataFrame")(data);
          },
          "The trajectory as a pandas DataFrame, one column per trajectory.csv column (SI units).\n"
          "Raises ImportError when pandas is not installed.")
      .def("__repr__", [](const PyResult& r) {
        return "<jibsim.Result " + std::string(to_string(r.result.status.reason)) + ", " +
               std::to_string(r.result.samples.size()) + " samples>";
      });
}

}  // namespace jibsim::python
