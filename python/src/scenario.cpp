// scenario.cpp - jibsim.Scenario: a scenario from the paper, a file or TOML text, its
// keys read and set by their dotted names through the library's `--set` machinery.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/util/text.hpp"

namespace jibsim::python {

PyScenario PyScenario::parse(std::string text, std::string source) {
  PyScenario s;
  s.scenario = io::parse_scenario(text, source);
  s.text = std::move(text);
  s.source = std::move(source);
  return s;
}

PyScenario PyScenario::from_text(std::string text, std::string source) {
  io::check_scenario_text(text, source, "text");  // as an empty file is refused
  return parse(std::move(text), std::move(source));
}

void PyScenario::set(const std::string& key, const std::string& value_text) {
  // the one override laid over the scenario as it stands: what repeated --set gives
  // (inertias not given still follow the masses, checks see the final values)
  const std::string text = key + "=" + value_text;
  scenario = io::with_override(scenario, source, text, overridden);
  overrides.push_back(text);
  overridden.insert(trim(key));
}

namespace {

// a Python value as the TOML value text an override takes
std::string toml_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return io::toml_number(x);
  }
  if (py::isinstance<py::str>(v)) return io::toml_string(v.cast<std::string>());
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    bool first = true;
    for (const py::handle item : v) {
      if (!first) out += ", ";
      out += toml_value(item);
      first = false;
    }
    return out + "]";
  }
  // numpy scalars and the like: as a float when they convert to one
  if (py::hasattr(v, "__float__")) return toml_value(py::float_(v.attr("__float__")()));
  throw py::type_error("a scenario value is a bool, int, float, str or a list of them, not " +
                       py::str(v.get_type()).cast<std::string>());
}

// the resolved value of a dotted key, from the scenario's JSON (the TOML tables' structure)
const nlohmann::json* find_key(const nlohmann::json& doc, const std::string& dotted) {
  const auto dot = dotted.find('.');
  if (dot == std::string::npos) {
    const auto it = doc.find(dotted);
    return it == doc.end() || it->is_object() ? nullptr : &*it;
  }
  const auto table = doc.find(dotted.substr(0, dot));
  if (table == doc.end() || !table->is_object()) return nullptr;
  const auto it = table->find(dotted.substr(dot + 1));
  return it == table->end() ? nullptr : &*it;
}

// every dotted key of the resolved scenario, in the order of its tables
std::vector<std::string> all_keys(const nlohmann::json& doc) {
  std::vector<std::string> keys;
  for (const auto& [name, value] : doc.items()) {
    if (!value.is_object()) {
      keys.push_back(name);
      continue;
    }
    for (const auto& [key, unused] : value.items()) keys.push_back(name + "." + key);
  }
  return keys;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario",
                         "One simulation case: a crane, its initial state, the valve schedules and\n"
                         "the solver settings, validated like a scenario file. Keys are the file's\n"
                         "dotted names (sc['crane.m4'], sc['solver.t_end']), values in SI units.")
      .def_static(
          "paper", [] { return PyScenario::parse(std::string(io::embedded_paper_toml()), "paper2020.toml"); },
          "The paper's case (scenarios/paper2020.toml, embedded in the module).")
      .def_static(
          "load", [](const std::string& path) { return PyScenario::parse(io::read_input_file(path), path); },
          py::arg("path"), "Reads and validates a scenario file (TOML). Raises InputError naming the file.")
      .def_static("from_toml", &PyScenario::from_text, py::arg("text"), py::arg("source") = "<string>",
                  "Parses and validates a scenario from TOML text; `source` names it in errors.\n"
                  "Text without a key (empty, only comments or whitespace) raises InputError, as an\n"
                  "empty file does.")
      .def(
          "__getitem__",
          [](const PyScenario& s, const std::string& key) {
            const nlohmann::json doc = io::to_json(s.scenario);
            const nlohmann::json* v = find_key(doc, key);
            if (!v) throw py::key_error(key);
            return to_python(*v);
          },
          py::arg("key"),
          "The resolved value of a dotted key (SI units); a spool schedule is a list of [t, opening].")
      .def(
          "__setitem__",
          [](PyScenario& s, const std::string& key, const py::object& value) { s.set(key, toml_value(value)); },
          py::arg("key"), py::arg("value"),
          "Sets a key, checked exactly as `jibsim run --set key=value` checks it (the whole\n"
          "scenario is parsed and validated again); raises InputError and leaves the scenario\n"
          "unchanged when the value is refused.")
      .def(
          "__contains__",
          [](const PyScenario& s, const std::string& key) {
            return find_key(io::to_json(s.scenario), key) != nullptr;
          },
          py::arg("key"))
      .def(
          "keys", [](const PyScenario& s) { return all_keys(io::to_json(s.scenario)); },
          "Every dotted key of the scenario, in the order of its tables.")
      .def(
          "to_toml", [](const PyScenario& s) { return io::to_toml(s.scenario); },
          "The resolved scenario (every value used) as TOML text that Scenario.from_toml reads back.")
      .def(
          "to_dict", [](const PyScenario& s) { return to_python(io::to_json(s.scenario)); },
          "The resolved scenario as nested dicts, the structure of the TOML tables.")
      .def("copy", [](const PyScenario& s) { return s; }, "An independent copy.")
      .def("__copy__", [](const PyScenario& s) { return s; })
      .def("__deepcopy__", [](const PyScenario& s, const py::object&) { return s; }, py::arg("memo"))
      .def_property_readonly(
          "name", [](const PyScenario& s) { return s.scenario.name; }, "The scenario's name.")
      .def_property_readonly(
          "source", [](const PyScenario& s) { return s.source; }, "The file or label it came from.")
      .def_property_readonly(
          "overrides", [](const PyScenario& s) { return s.overrides; },
          "The item assignments made so far, as `--set` texts \"key=value\".")
      .def("__repr__", [](const PyScenario& s) {
        return "<jibsim.Scenario '" + s.scenario.name + "' from " + s.source + ", " +
               std::to_string(s.overrides.size()) + " key(s) set>";
      });
}

}  // namespace jibsim::python
