// calibrate.cpp - jibsim.calibrate: the valve flows qmax that give target mean rates
// (calibrate.hpp), with the options of `jibsim calibrate` as keyword arguments, as the
// dict of the command's calibration.json (jibsim/io/calibrate_output.hpp).
//
// The calibration runs with the GIL released; Ctrl-C stops it after the simulation
// under way (the library polls no stop flag: its progress callback, called after every
// simulation, ends it with an exception of this file).
#include <map>
#include <optional>
#include <utility>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "jibsim/studies/calibrate.hpp"
#include "jibsim/io/calibrate_output.hpp"

namespace jibsim::python {

namespace {

// thrown from the progress callback once Ctrl-C has set the stop flag
struct Stopped {};

py::dict run(const PyScenario& sc, const std::optional<std::map<std::string, double>>& targets,
             const std::optional<std::pair<double, double>>& window, const std::optional<double>& rel_tol,
             const std::optional<int>& max_iterations) {
  // a copy of the scenario: the worker reads it without the GIL, while Python may change
  // the original
  const Scenario scenario = sc.scenario;
  // the request over CalibrationRequest's defaults; targets in cylinder order, as the
  // command puts them (the library checks what they mean)
  CalibrationRequest req;
  if (targets) {
    req.targets.clear();
    for (const auto& [rate, value] : *targets) req.targets.push_back({rate, value});
    order_by_cylinder(req.targets);
  }
  if (window) std::tie(req.window_start, req.window_end) = *window;
  if (rel_tol) req.rel_tol = *rel_tol;
  if (max_iterations) req.max_iterations = *max_iterations;

  // the search in a worker thread; Ctrl-C ends it after the simulation under way
  volatile bool stop = false;
  req.progress = [&stop](int, int, double) {
    if (stop) throw Stopped{};
  };
  CalibrationResult r;
  run_interruptible(
      [&] {
        try {
          r = calibrate(scenario, req);
        } catch (const Stopped&) {
        }
      },
      stop);

  // calibration.json of `jibsim calibrate -o DIR`, as a dict
  return py::cast<py::dict>(to_python(io::calibration_json(scenario, req, r)));
}

}  // namespace

void bind_calibrate(py::module_& m) {
  m.def("calibrate", &run, py::arg("scenario"), py::kw_only(), py::arg("targets") = py::none(),
        py::arg("window") = py::none(), py::arg("rel_tol") = py::none(), py::arg("max_iterations") = py::none(),
        "Finds the valve flows qmax [m^3/s] of one to three cylinders that give target mean\n"
        "rates over a time window, as `jibsim calibrate` does (Newton's method on whole\n"
        "simulations; the cylinders without a target keep their flows).\n\n"
        "targets: {rate: value}, rate one of alpha_dot, beta_dot [rad/s], u3_dot, u1_dot,\n"
        "  u2_dot [m/s], at most one per cylinder, and phi_dot [rad/s] (the slew drive's\n"
        "  slewing.qmax) on the slewing crane; default: the paper's steady speeds.\n"
        "window: (start, end) [s] of the mean, default (0.2, 0.4).\n"
        "rel_tol (1e-9, in (0, 1)), max_iterations (30, at least 1): when Newton stops.\n"
        "Returns calibration.json of `jibsim calibrate -o DIR` as a dict: scenario, window_s,\n"
        "converged, iterations, simulations, message, targets (each a dict of rate, unit,\n"
        "cylinder 1-4, 4 the slew, target, achieved, relative_error), cylinders (each a dict of\n"
        "cylinder, qmax_m3_per_s, calibrated) and on the slewing crane slew (qmax_m3_per_s,\n"
        "calibrated). Not converged is\n"
        "converged=False with the last iterate, not an exception; bad targets, a window\n"
        "outside [0, solver.t_end] or bad stopping options raise InputError. The GIL is released; Ctrl-C raises KeyboardInterrupt after the simulation\n"
        "under way.");
}

}  // namespace jibsim::python
