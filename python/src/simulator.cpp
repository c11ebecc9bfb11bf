// simulator.cpp - jibsim.simulate and jibsim.Simulator: runs integrated with the GIL
// released, in pieces between which Python's signal handlers run (Ctrl-C), and a Python
// controller called at a control period that commands the valves.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "jibsim/util/error.hpp"

namespace jibsim::python {

namespace {

// wall time of one piece of integration between two signal checks [s]: short enough
// that Ctrl-C is felt at once, long enough that taking the GIL back costs nothing
constexpr double kPieceWallMin = 0.01;
constexpr double kPieceWallMax = 0.05;
// simulated time of the first piece [s]; later pieces adapt to the wall time they take
constexpr double kFirstPiece = 0.02;

SimulationOptions options_of(bool analytic_jacobian, bool sample_loads, bool energy_account) {
  SimulationOptions o;
  o.analytic_jacobian = analytic_jacobian;
  o.sample_loads = sample_loads;
  o.energy_account = energy_account;
  return o;
}

// what a controller may return, for the messages about an answer it may not
constexpr const char* kAnswers =
    "a controller returns None, three openings (four on a slewing crane, the slew valve's last) or "
    "{valve: opening} with valves 1, 2, 3 and \"slew\"";
constexpr const char* kValveNames = "a valve is cylinder 1, 2 or 3, or \"slew\" (the slew drive's)";

// a Python value as a message shows it
std::string repr_of(const py::handle& v) { return py::repr(v).cast<std::string>(); }

// the index in ValveCommands of a valve as Python names it: the cylinders 1, 2, 3 (as the
// scenario's [cylinderN] tables number them), "slew" for the slew valve (kSlewValve)
std::size_t valve_index(const py::handle& valve, const char* source) {
  if (py::isinstance<py::str>(valve)) {
    if (valve.cast<std::string>() == "slew") return kSlewValve;
  } else if (py::isinstance<py::int_>(valve) && !py::isinstance<py::bool_>(valve)) {
    const long c = valve.cast<long>();
    if (c >= 1 && c <= 3) return static_cast<std::size_t>(c - 1);
  }
  throw InputError(source, "valve", repr_of(valve), kValveNames);
}

// the name of the opening of a valve in messages: opening1..3, as the trajectory's columns
// name them, and opening_slew
std::string opening_key(std::size_t i) {
  return i == kSlewValve ? std::string("opening_slew") : "opening" + std::to_string(i + 1);
}

// the opening a controller returned for one valve, or none (keep it as it is)
std::optional<double> opening_of(const py::handle& v, const std::string& key) {
  if (v.is_none()) return std::nullopt;
  // a number (an int, a float, a numpy scalar), not a text or a bool
  if (py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v) || py::isinstance<py::bool_>(v) ||
      !py::hasattr(v, "__float__"))
    throw InputError("controller", key, repr_of(v), "an opening is a number in [-1, 1] or None");
  return v.attr("__float__")().cast<double>();
}

// the controller's answer as new openings: None, a sequence of three (None entries keep
// a valve as it is), of four on a slewing crane (the slew valve's last), or a dict
// {valve: opening}; a valve the answer does not name keeps its plan
ValveCommands commands_of(const py::object& answer, bool slewing) {
  ValveCommands out;
  if (answer.is_none()) return out;
  if (py::isinstance<py::dict>(answer)) {
    for (const auto& [key, value] : answer.cast<py::dict>()) {
      const std::size_t i = valve_index(key, "controller");
      out[i] = opening_of(value, opening_key(i));
    }
    return out;
  }
  if (py::isinstance<py::str>(answer) || py::isinstance<py::bytes>(answer) || !py::isinstance<py::sequence>(answer))
    throw InputError("controller", "openings", repr_of(answer), kAnswers);
  const py::sequence seq = answer.cast<py::sequence>();
  const std::size_t n = slewing ? 4 : 3;
  if (seq.size() != 3 && seq.size() != n)
    throw InputError("controller", "openings", std::to_string(seq.size()) + " values",
                     slewing ? kAnswers
                             : "a controller of the planar crane returns None, three openings or {valve: opening} with valves 1, 2, 3");
  for (std::size_t i = 0; i < seq.size(); ++i) out[i] = opening_of(seq[i], opening_key(i));
  return out;
}

// the model of a scenario a Simulator steps: open loop (simulate runs a [control] law)
std::shared_ptr<const Model> stepped_model(const Scenario& s) {
  if (s.control.enabled())
    throw InputError("simulator", "control.law", to_string(s.control.law),
                     "a Simulator steps a run open loop, and this scenario's [control] law drives the "
                     "valves; jibsim.simulate(scenario) runs the law as `jibsim run` does (or set "
                     "control.law = \"none\" to step the scenario, commanding the valves with set_valve "
                     "or run(controller, period))");
  return Model::of_validated(s);
}

// jibsim.Simulator: the library's Simulator and the model it runs. Calls from several
// threads take turns: each holds `busy` (lock_of) while it reads or advances the run.
struct PySimulator {
  std::shared_ptr<const Model> model;
  Simulator sim;
  SimulationOptions options;
  // recursive: a controller called from run() may read the simulator it drives
  mutable std::recursive_mutex busy;

  PySimulator(std::shared_ptr<const Model> m, const SimulationOptions& o)
      : model(m), sim(std::move(m), o), options(o) {}

  // calls `controller(t, sample)` at time(), time() + period, ... before t_end and
  // applies the openings it returns; integrates in between
  PyResult run(const py::function& controller, double period) {
    if (!(period > 0.0) || !std::isfinite(period))
      throw InputError("simulator", "period", fmt::format("{}", period),
                       "the control period must be a positive number of seconds");
    const double t0 = sim.time(), t_end = model->scenario().solver.t_end;
    for (long k = 0; !sim.finished(); ++k) {
      // the controller's commands at this control instant, sent together (one restart,
      // none when every valve already holds its command)
      sim.set_valves(commands_of(controller(sim.time(), sample_dict(model->scenario(), sim.sample())),
                                  model->scenario().slewing.enabled));
      // on to the next instant (t0 + k period, not a running sum: no drift)
      advance_interruptible(sim, std::min(t0 + static_cast<double>(k + 1) * period, t_end));
    }
    return PyResult{model, sim.result()};
  }
};

// the simulator's lock, waited for with the GIL released: its holder takes the GIL
// back between pieces of integration, so a thread must not wait holding it
std::unique_lock<std::recursive_mutex> lock_of(const PySimulator& s) {
  std::unique_lock<std::recursive_mutex> lock(s.busy, std::try_to_lock);
  if (!lock.owns_lock()) {
    py::gil_scoped_release release;
    lock.lock();
  }
  return lock;
}

}  // namespace

RunStatus advance_interruptible(Simulator& sim, double t) {
  // a target the simulator refuses, or nothing to do: its own answer
  const double t_end = sim.model().scenario().solver.t_end;
  if (sim.finished() || !(t > sim.time()) || !(t <= t_end)) return sim.advance_to(t);

  // pieces with the GIL released; signal handlers between them
  double piece = kFirstPiece;
  while (!sim.finished() && sim.time() < t) {
    const double target = std::min(t, sim.time() + piece);
    const auto start = std::chrono::steady_clock::now();
    {
      py::gil_scoped_release release;
      sim.advance_to(target);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // KeyboardInterrupt
    if (wall < kPieceWallMin) piece *= 2.0;
    else if (wall > kPieceWallMax) piece *= 0.5;
  }
  return sim.status();
}

void bind_simulator(py::module_& m) {
  m.def(
      "simulate",
      [](const PyScenario& sc, bool analytic_jacobian, bool sample_loads, bool energy_account) {
        // the library's simulate(), as `jibsim run` calls it (open loop, or closed by the
        // [control] law), on a copy: the scenario is read without the GIL
        auto model = Model::of_validated(sc.scenario);
        SimulationOptions o = options_of(analytic_jacobian, sample_loads, energy_account);
        volatile bool stop = false;
        o.stop_flag = &stop;
        SimulationResult r;
        run_interruptible([&] { r = simulate(model->scenario(), o); }, stop);
        return PyResult{model, std::move(r)};
      },
      py::arg("scenario"), py::kw_only(), py::arg("analytic_jacobian") = true,
      py::arg("sample_loads") = true, py::arg("energy_account") = true,
      "Integrates `scenario` from t = 0 to solver.t_end with SUNDIALS CVODE (BDF, dense\n"
      "Newton), as `jibsim run` does (closed loop under the scenario's [control] law), and\n"
      "returns a Result: result.time and result['nu']\n"
      "as numpy arrays (SI units, every solver.output_dt), result.summary (summary.json),\n"
      "result.status. The GIL is released while it integrates; Ctrl-C raises\n"
      "KeyboardInterrupt. A run that ends early (a geometric limit, a solver failure) is a\n"
      "status, not an exception.\n\n"
      "analytic_jacobian: False uses CVODE's difference quotients.\n"
      "sample_loads: False leaves joint reactions, rope tension and energy out (NaN).\n"
      "energy_account: False skips the energy integrals (NaN).");

  py::class_<PySimulator>(m, "Simulator",
                          "A run you step: advance_to(t), read state / sample, command valves with\n"
                          "set_valve between two steps, or let run(controller, period) call a Python\n"
                          "controller. Stepping without commands gives simulate()'s samples bit for\n"
                          "bit. Cylinders are numbered 1, 2, 3 as in the paper. A scenario with a\n"
                          "[control] law is refused (InputError): simulate() runs it. Calls from\n"
                          "several threads take turns, each whole.")
      .def(py::init([](const PyScenario& sc, bool analytic_jacobian, bool sample_loads, bool energy_account) {
             auto model = stepped_model(sc.scenario);
             const SimulationOptions o = options_of(analytic_jacobian, sample_loads, energy_account);
             py::gil_scoped_release release;
             return std::make_unique<PySimulator>(std::move(model), o);
           }),
           py::arg("scenario"), py::kw_only(), py::arg("analytic_jacobian") = true,
           py::arg("sample_loads") = true, py::arg("energy_account") = true,
           "A run of `scenario` at t = 0 with its first sample recorded; options as for simulate().")
      .def(
          "advance_to", [](PySimulator& s, double t) {
            const auto lock = lock_of(s);
            return advance_interruptible(s.sim, t);
          },
          py::arg("t"),
          "Integrates up to t [s] (time <= t <= solver.t_end) with the GIL released and returns\n"
          "the status: 'running' when t was reached, 'completed' at t_end, else why the run\n"
          "ended. Raises InputError for a t outside [time, t_end]; Ctrl-C raises KeyboardInterrupt\n"
          "and leaves the run where it got to.")
      .def_property_readonly(
          "time",
          [](const PySimulator& s) {
            const auto lock = lock_of(s);
            return s.sim.time();
          },
          "Current time [s].")
      .def_property_readonly(
          "state",
          [](const PySimulator& s) {
            const auto lock = lock_of(s);
            const std::vector<double> y = s.sim.state();
            return py::array_t<double>(static_cast<py::ssize_t>(y.size()), y.data());
          },
          "The state y at time: (alpha, beta, u3, nu, their rates, W) and for the compressible\n"
          "model pA1, pB1, pA2, pB2, pA3, pB3 [Pa] and the three spool openings (then the pump\n"
          "line's pressure p_P [Pa] on the load-sensing supply), for the slewing crane phi, psi,\n"
          "phi_dot, psi_dot; SI units.")
      .def_property_readonly(
          "sample",
          [](const PySimulator& s) {
            const auto lock = lock_of(s);
            return sample_dict(s.model->scenario(), s.sim.sample());
          },
          "Every output at time as {column: value} (a row of trajectory.csv, Result.units).")
      .def_property_readonly(
          "status",
          [](const PySimulator& s) {
            const auto lock = lock_of(s);
            return s.sim.status();
          },
          "The status so far.")
      .def_property_readonly(
          "finished",
          [](const PySimulator& s) {
            const auto lock = lock_of(s);
            return s.sim.finished();
          },
          "True once the run has ended (t_end, a limit, a solver failure).")
      .def(
          "opening",
          [](const PySimulator& s, const py::object& valve) {
            const std::size_t i = valve_index(valve, "simulator");
            const auto lock = lock_of(s);
            return i == kSlewValve ? s.sim.slew_opening() : s.sim.opening(static_cast<int>(i) + 1);
          },
          py::arg("valve"),
          "The commanded spool opening of a valve at time [-]: cylinder 1, 2 or 3's, or \"slew\",\n"
          "the slew drive's (a slewing crane only).")
      .def(
          "set_valve",
          [](PySimulator& s, const py::object& valve, double opening, double ramp) {
            ValveCommands c;
            c[valve_index(valve, "simulator")] = opening;
            const auto lock = lock_of(s);
            s.sim.set_valves(c, ramp);
          },
          py::arg("valve"), py::arg("opening"), py::arg("ramp") = 0.0,
          "From time on, a valve (cylinder 1, 2 or 3's, or \"slew\" on a slewing crane) goes linearly\n"
          "to `opening` in [-1, 1] over `ramp` seconds (0: a step) and holds it; the rest of its\n"
          "schedule is dropped. Raises InputError for values out of range or a run that has ended.")
      .def(
          "run",
          [](PySimulator& s, const py::function& controller, double period) {
            const auto lock = lock_of(s);
            return s.run(controller, period);
          },
          py::arg("controller"), py::arg("period"),
          "Closes the loop to t_end: calls controller(t, sample) at time, time + period, ...\n"
          "(sample as Simulator.sample) and applies what it returns: None (no change), three\n"
          "openings (four on a slewing crane, the slew valve's last; None keeps a valve) or\n"
          "{valve (1, 2, 3, \"slew\"): opening}; a valve whose opening changes\n"
          "gets a step there. Returns the Result of the whole run. Ctrl-C raises KeyboardInterrupt.")
      .def(
          "reset",
          [](PySimulator& s, const std::optional<PyScenario>& sc) {
            // the other scenario's model made with the GIL held: the Python object is read here only
            std::shared_ptr<const Model> model = sc ? stepped_model(sc->scenario) : nullptr;
            const auto lock = lock_of(s);
            py::gil_scoped_release release;
            if (model) {
              s.model = std::move(model);
              s.sim.reset(s.model, s.options);
            } else {
              s.sim.reset();
            }
          },
          py::arg("scenario") = py::none(),
          "Back to t = 0 with the model's own schedules (or another scenario's); a reset run\n"
          "repeats the first bit for bit.")
      .def(
          "result",
          [](const PySimulator& s) {
            const auto lock = lock_of(s);
            return PyResult{s.model, s.sim.result()};
          },
          "Everything so far as a Result (the samples recorded up to time).")
      .def("__repr__", [](const PySimulator& s) {
        const auto lock = lock_of(s);
        return "<jibsim.Simulator '" + s.model->scenario().name + "' at t = " +
               py::repr(py::float_(s.sim.time())).cast<std::string>() + " s, " +
               to_string(s.sim.status().reason) + ">";
      });
}

}  // namespace jibsim::python
