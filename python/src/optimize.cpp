// optimize.cpp - jibsim.optimize: the library's valve-timing optimisation
// (studies/optimize.hpp) of a Scenario with the options of `jibsim optimize` as keyword
// arguments, and its result: the summary (result.json's content) and the history
// (convergence.csv's table) from the library's structs (io/optimize_output.hpp), the
// best and baseline scenarios, and the files the command writes, as text.
//
// The search runs with the GIL released and Ctrl-C felt (run_interruptible).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <variant>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/optimize_output.hpp"
#include "jibsim/io/problem_toml.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/studies/optimize.hpp"

namespace jibsim::python {

namespace {

// a finished optimisation: what `jibsim optimize` writes, and the values behind it
struct PyOptimizeResult {
  optimize::Result result;
  std::map<std::string, std::string> files;  ///< file name -> text, as the CLI writes them
};

// a tolerance given as one number or three (alpha, beta [rad], u3 [m])
using Tolerance = std::variant<double, std::array<double, 3>>;

// the problem: the file's (its scenario unless one is given) or the defaults, with the
// keyword arguments laid over it as `jibsim optimize` lays its command line
// (optimize::layered_options); checked before any simulation
PyOptimizeResult run(const std::optional<PyScenario>& sc, const std::optional<std::string>& problem,
                     const optimize::OptionOverrides& overrides) {
  if (!sc && !problem)
    throw InputError("optimize", "scenario", "None", "give a scenario, a problem file, or both");
  io::Problem file;
  if (problem) file = io::load_problem_file(*problem);
  const Scenario base = sc ? sc->scenario : file.base;
  optimize::Options opt = optimize::layered_options(problem ? file.options : optimize::Options{}, overrides);
  try {
    optimize::check(base, opt);
  } catch (const InputError& e) {
    throw file.attributed(e);
  }

  // the search in a worker thread, the GIL released; Ctrl-C sets its stop flag
  volatile bool stop = false;
  opt.stop_flag = &stop;
  PyOptimizeResult out;
  run_interruptible([&] { out.result = optimize::run(base, opt); }, stop);

  // the files of `jibsim optimize`, by its writers
  const optimize::Result& r = out.result;
  if (!r.best.x.empty()) out.files["best.toml"] = io::to_toml(r.best_scenario);
  out.files["problem.toml"] = io::problem_toml(base, opt, r);
  out.files["convergence.csv"] = io::convergence_csv(r);
  out.files["comparison.csv"] = io::comparison_csv(r);
  out.files["comparison.md"] = io::comparison_markdown(r);
  out.files["result.json"] = io::result_json(r);
  return out;
}

}  // namespace

void bind_optimize(py::module_& m) {
  py::class_<PyOptimizeResult>(m, "OptimizeResult",
                               "A finished optimisation: .status and .message, .summary (result.json as a\n"
                               "dict), .history (convergence.csv as {column: numpy array}, one row per\n"
                               "evaluation), .best and .baseline (Scenarios), and .files: the text of\n"
                               "every file `jibsim optimize` writes for the same problem, by its writers.")
      .def_property_readonly(
          "status", [](const PyOptimizeResult& o) { return std::string(optimize::to_string(o.result.status)); },
          "'converged', 'budget' (an evaluation or time budget spent) or 'infeasible'.")
      .def_property_readonly(
          "message", [](const PyOptimizeResult& o) { return o.result.message; }, "How it ended, for people.")
      .def_property_readonly(
          "summary", [](const PyOptimizeResult& o) { return to_python(io::result_summary(o.result)); },
          "result.json as a dict: status, objective, target pose, variables with their best\n"
          "values, the measures of the optimum and of the baseline, the starts (SI units).")
      .def_property_readonly(
          "objective", [](const PyOptimizeResult& o) { return o.result.best.objective; },
          "The objective of the optimum (without penalty).")
      .def_property_readonly(
          "x",
          [](const PyOptimizeResult& o) {
            py::dict x;
            for (std::size_t k = 0; k < o.result.variables.size() && k < o.result.best.x.size(); ++k)
              x[py::str(o.result.variables[k].name())] = o.result.best.x[k];
            return x;
          },
          "The optimum's decision variables as {'cylinder1.start': value} [s, -, rad or m].")
      .def_property_readonly(
          "history",
          [](const PyOptimizeResult& o) {
            const io::ConvergenceTable c = io::convergence_table(o.result);
            py::dict out;
            for (std::size_t k = 0; k < c.columns.size(); ++k) {
              py::array_t<double> a(static_cast<py::ssize_t>(c.rows.size()));
              for (std::size_t i = 0; i < c.rows.size(); ++i) a.mutable_at(i) = c.rows[i][k];
              out[py::str(c.columns[k])] = a;
            }
            return out;
          },
          "convergence.csv as {header: float64 array}: every evaluation in order, its variables,\n"
          "objective, measures, constraints g (<= 0 feasible), feasible, failed, best_so_far\n"
          "(headers name[unit], NaN where the file has an empty cell). pandas.DataFrame(history)\n"
          "makes a table of it.")
      .def_property_readonly(
          "best",
          [](const PyOptimizeResult& o) -> std::optional<PyScenario> {
            if (o.result.best.x.empty()) return std::nullopt;
            return PyScenario::parse(o.files.at("best.toml"), "optimize best.toml");
          },
          "The optimum as a Scenario (best.toml), or None when no candidate was evaluated.")
      .def_property_readonly(
          "baseline",
          [](const PyOptimizeResult& o) {
            return PyScenario::parse(io::to_toml(o.result.baseline_scenario), "optimize baseline");
          },
          "The paper's simultaneous opening to the same target, as a Scenario.")
      .def_property_readonly(
          "evaluations", [](const PyOptimizeResult& o) { return o.result.history.size(); },
          "Simulations of candidates over all starts.")
      .def_property_readonly(
          "files", [](const PyOptimizeResult& o) { return o.files; },
          "{file name: text} of best.toml, problem.toml, convergence.csv, comparison.csv,\n"
          "comparison.md and result.json, as `jibsim optimize -o DIR` writes them.")
      .def(
          "write",
          [](const PyOptimizeResult& o, const std::string& directory) {
            for (const auto& [name, text] : o.files) io::write_file_atomically(directory + "/" + name, text);
          },
          py::arg("directory"), "Writes .files into an existing directory.")
      .def("__repr__", [](const PyOptimizeResult& o) {
        return fmt::format("<jibsim.OptimizeResult {}: objective {} after {} evaluations>",
                           optimize::to_string(o.result.status), o.result.best.objective, o.result.history.size());
      });

  m.def(
      "optimize",
      [](const std::optional<PyScenario>& sc, const std::optional<std::string>& problem,
         const std::vector<std::string>& vary, const std::vector<std::string>& fix,
         std::optional<std::string> objective, std::optional<std::string> method,
         std::optional<double> target_time, std::optional<std::array<double, 3>> target,
         std::optional<double> max_pressure, std::optional<Tolerance> pose_tolerance,
         std::optional<double> settle, std::optional<double> t_end, std::optional<int> starts,
         std::optional<int> threads, std::optional<std::uint64_t> seed, std::optional<long> max_evals,
         std::optional<double> max_time, std::optional<double> xtol,
         std::optional<std::array<int, 3>> chart_grid) {
        optimize::OptionOverrides ov;
        ov.vary = vary;
        ov.fix = fix;
        ov.objective = objective;
        ov.method = method;
        ov.target_time = target_time;
        if (target) ov.target = optimize::TargetPose{(*target)[0], (*target)[1], (*target)[2]};
        ov.max_pressure = max_pressure;
        if (pose_tolerance) {
          if (const double* one = std::get_if<double>(&*pose_tolerance))
            ov.pose_tolerance = std::array<double, 3>{*one, *one, *one};
          else
            ov.pose_tolerance = std::get<std::array<double, 3>>(*pose_tolerance);
        }
        ov.settle = settle;
        ov.t_end = t_end;
        ov.starts = starts;
        if (threads) ov.threads = checked_threads(*threads, "optimize");
        ov.seed = seed;
        ov.max_evals = max_evals;
        ov.max_time = max_time;
        ov.xtol = xtol;
        if (chart_grid) ov.chart_grid = ChartGrid{(*chart_grid)[0], (*chart_grid)[1], (*chart_grid)[2]};
        return run(sc, problem, ov);
      },
      py::arg("scenario") = py::none(), py::kw_only(), py::arg("problem") = py::none(),
      py::arg("vary") = std::vector<std::string>{}, py::arg("fix") = std::vector<std::string>{},
      py::arg("objective") = py::none(), py::arg("method") = py::none(), py::arg("target_time") = py::none(),
      py::arg("target") = py::none(), py::arg("max_pressure") = py::none(),
      py::arg("pose_tolerance") = py::none(), py::arg("settle") = py::none(), py::arg("t_end") = py::none(),
      py::arg("starts") = py::none(), py::arg("threads") = py::none(), py::arg("seed") = py::none(),
      py::arg("max_evals") = py::none(), py::arg("max_time") = py::none(), py::arg("xtol") = py::none(),
      py::arg("chart_grid") = py::none(),
        "Chooses valve timings with NLopt, as `jibsim optimize` does, for a move from the\n"
        "scenario's start pose to a target pose: each valve opens at its start over its\n"
        "opening ramp to its level and closes on its target over its closing ramp; the\n"
        "objective (least residual sway by default) is minimised within the pressure and\n"
        "pose constraints (docs/STUDIES.md §3). Returns an OptimizeResult.\n\n"
        "scenario: the base Scenario; None: the problem file's.\n"
        "problem: a problem file (a scenario file with an [optimize] table, docs/STUDIES.md §3.7,\n"
        "  as `jibsim optimize --problem FILE`); the keywords below are laid over it.\n"
        "vary: decision variables 'NAME=LO:HI[:X0]': cylinderN.PARAM with PARAM one of start,\n"
        "  open_ramp, close_ramp [s], level (0-1], close_shift [rad or m], slewing.start [s]\n"
        "  (the slewing crane: when the scenario's slew schedule starts), or a numeric crane,\n"
        "  linkage or cylinder key of the scenario; each replaces the problem's variable of\n"
        "  that name or adds one.\n"
        "fix: 'cylinderN.PARAM=VALUE', parameters held at other values than the paper's.\n"
        "Keywords of the command line's options (None or absent: the problem's value, else the command's default):\n"
        "  objective='residual_sway_amplitude' (a measure or 'W*NAME+W*NAME'), method='cobyla'\n"
        "  (bobyqa, neldermead, sbplx, isres, direct, crs), target_time=5 [s] or\n"
        "  target=(alpha, beta, u3) [rad, rad, m], max_pressure [Pa], pose_tolerance=0.02\n"
        "  (one number or three), settle=3 [s], t_end [s], starts=4, threads (0: all cores),\n"
        "  seed=0, max_evals=400, max_time [s], xtol=1e-4, chart_grid=(41, 41, 5) (the load\n"
        "  chart's grid of the design measures).\n"
        "Bad options raise InputError (source 'optimize', the option's name as key). The GIL\n"
        "is released while it runs; Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace jibsim::python
