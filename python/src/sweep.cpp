// sweep.cpp - jibsim.sweep: the library's parameter sweep (sweep.hpp) of a Scenario, its
// results.csv as a pandas DataFrame (or a dict of columns without pandas).
//
// The sweep runs on the library's thread pool into a temporary directory, with the GIL
// released and Ctrl-C felt (run_interruptible, interrupt.cpp).
#include <cstdint>
#include <cstdlib>
#include <filesystem>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/studies/sweep.hpp"

namespace jibsim::python {

namespace {

// a temporary directory removed with its content when it goes out of scope
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "jibsim-sweep-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("jibsim.sweep: cannot make a temporary directory");
    path = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// results.csv as a DataFrame, or as {column: list} without pandas
py::object read_results(const std::string& csv) {
  try {
    // round_trip: the numbers exactly as written (the default parser can be an ulp off)
    return py::module_::import("pandas").attr("read_csv")(csv, py::arg("float_precision") = "round_trip");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
  }
  py::module_ csv_module = py::module_::import("csv");
  py::object file = py::module_::import("builtins").attr("open")(csv, "r", py::arg("newline") = "");
  py::object rows = py::module_::import("builtins").attr("list")(csv_module.attr("DictReader")(file));
  file.attr("close")();
  py::dict columns;
  for (const py::handle row : rows)
    for (const auto& [key, value] : row.cast<py::dict>()) {
      if (!columns.contains(key)) columns[key] = py::list();
      columns[key].cast<py::list>().append(value);
    }
  return columns;
}

py::object run(const PyScenario& sc, const std::vector<std::string>& grid,
               const std::vector<std::string>& random, long samples, std::uint64_t seed, int threads) {
  // the definition, as `jibsim sweep` builds it from its options
  sweep::Definition d;
  d.base_source = sc.source;
  d.base_toml = sc.text;
  d.base_overrides = sc.overrides;
  for (const std::string& spec : grid) d.grid.push_back(sweep::parse_grid_axis(spec));
  for (const std::string& spec : random) d.random.push_back(sweep::parse_random_axis(spec));
  d.samples = samples;
  d.seed = seed;
  sweep::check(d);

  // the sweep in a worker thread, the GIL released; Ctrl-C sets its stop flag
  TempDir dir;
  volatile bool stop = false;
  sweep::RunOptions options;
  options.threads = threads;
  options.stop_flag = &stop;
  run_interruptible([&] { sweep::run_sweep(d, dir.path.string(), options); }, stop);
  return read_results((dir.path / "results.csv").string());
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("sweep", &run, py::arg("scenario"), py::kw_only(), py::arg("grid") = std::vector<std::string>{},
        py::arg("random") = std::vector<std::string>{}, py::arg("samples") = 0L,
        py::arg("seed") = std::uint64_t{0}, py::arg("threads") = 1,
        "Runs many cases of `scenario` as `jibsim sweep` does and returns its results.csv: a\n"
        "pandas DataFrame, or {column: list of str} without pandas. One row per case: its\n"
        "index, the varied inputs, status and the run's measures (SI units).\n\n"
        "grid: axes 'key=start:stop:count' (their product, the first varying slowest).\n"
        "random: axes 'key=uniform(a,b)' or 'key=normal(mu,sigma)', drawn `samples` times\n"
        "from `seed`. threads: worker threads of the sweep. A case whose input is refused\n"
        "or whose run ends early is a row with its status. Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace jibsim::python
