// bindings.hpp - what the files of the Python module share: the Python-side scenario and
// result types, the interruptible advance, and the JSON-to-Python conversion.
//
// The module (module.cpp) binds the library API (include/jibsim/) and adds no physics:
// every number comes from jibsim/sim/simulator.hpp, every check from the scenario
// parser, every summary from io/writers.hpp.
#pragma once

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "jibsim/model/scenario.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim::python {

namespace py = pybind11;

/// A scenario as Python sees it: the TOML text it came from, the item assignments made
/// since (each a "key=value" override, applied as `--set` applies them), and the parsed,
/// validated result of both.
struct PyScenario {
  std::string text;                    ///< the TOML document
  std::string source;                  ///< file path or a label, for messages
  std::vector<std::string> overrides;  ///< "key=value", in the order given
  std::set<std::string> overridden;    ///< the keys the overrides set
  Scenario scenario;                   ///< parse_scenario(text, source, overrides)

  static PyScenario parse(std::string text, std::string source);
  /// The same for text a user gives: text without a key is refused as an empty file is.
  static PyScenario from_text(std::string text, std::string source);
  /// Sets one key through the library's override parser, laid over `scenario` (the
  /// earlier overrides are not parsed again); throws InputError and leaves this scenario
  /// unchanged when the value is refused.
  void set(const std::string& key, const std::string& value_text);
};

/// A finished (or interrupted, or failed) run and the scenario it ran.
struct PyResult {
  std::shared_ptr<const Model> model;
  SimulationResult result;
};

/// Advances `sim` to t [s] with the GIL released, in pieces of wall time of a few tens of
/// milliseconds; between pieces it runs Python's signal handlers (so Ctrl-C raises
/// KeyboardInterrupt, throwing py::error_already_set). Returns the simulator's status.
RunStatus advance_interruptible(Simulator& sim, double t);

/// Runs `work` (a long library call that polls `stop`) in a worker thread with the GIL
/// released; the calling thread runs Python's signal handlers every few tens of
/// milliseconds and on Ctrl-C sets `stop`, waits for `work` to return and raises
/// KeyboardInterrupt (py::error_already_set). An exception of `work` is rethrown here.
void run_interruptible(const std::function<void()>& work, volatile bool& stop);

/// `threads` of a study's keyword arguments, checked as the command line checks --threads
/// (0: one per hardware thread, at most 1024); throws InputError(source, "threads", ...).
int checked_threads(int threads, const std::string& source);

/// A JSON value as the Python value json.loads would give (NaN written as null).
py::object to_python(const nlohmann::json& j);

/// A Sample as {column name: value} over trajectory_columns(scenario).
py::dict sample_dict(const Scenario& scenario, const Sample& s);

/// Imports numpy and looks up its C API once, at the module's import: pybind11 keeps
/// the lookup in a function-local static whose initialiser imports numpy, and a second
/// thread reaching it meanwhile would wait for the static holding the GIL that the
/// import needs (a deadlock of the first two threads making arrays).
void prepare_numpy();

void bind_errors(py::module_& m);
void bind_scenario(py::module_& m);
void bind_result(py::module_& m);
void bind_simulator(py::module_& m);
void bind_sweep(py::module_& m);
void bind_optimize(py::module_& m);
void bind_calibrate(py::module_& m);

}  // namespace jibsim::python
