// sweep.cpp - jibsim.sweep: the library's parameter sweep (studies/sweep.hpp) of a
// Scenario, its rows in memory as a pandas DataFrame (or a dict of columns without pandas)
// with the columns and fields of results.csv.
//
// The cases run on the library's thread pool with the GIL released and Ctrl-C felt
// (run_interruptible, interrupt.cpp).
#include <cmath>
#include <cstdint>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "jibsim/studies/sweep.hpp"

namespace jibsim::python {

namespace {

// the rows as {column: values} in the order of result_columns: a DataFrame of numpy
// columns (integers, floats with NaN where absent, str with NaN where empty, as
// results.csv reads), or without pandas {column: list of str}, each field as results.csv
// holds it (a text unquoted)
py::object rows_table(const sweep::Definition& d, const std::vector<sweep::CaseResult>& cases) {
  using K = sweep::RowField::Kind;
  const std::vector<std::string> columns = sweep::result_columns(d);
  std::vector<std::vector<sweep::RowField>> rows;
  rows.reserve(cases.size());
  for (const sweep::CaseResult& r : cases) rows.push_back(sweep::result_row(d, r));
  py::object pandas;
  try {
    pandas = py::module_::import("pandas");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
  }
  py::dict table;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const K kind = rows.empty() ? K::number : rows.front()[c].kind;
    if (!pandas) {
      py::list values;
      for (const auto& row : rows) values.append(row[c].kind == K::text ? row[c].text : sweep::csv_field(row[c]));
      table[py::str(columns[c])] = values;
    } else if (kind == K::integer) {
      py::array_t<std::int64_t> a(static_cast<py::ssize_t>(rows.size()));
      for (std::size_t i = 0; i < rows.size(); ++i) a.mutable_at(i) = static_cast<std::int64_t>(rows[i][c].number);
      table[py::str(columns[c])] = a;
    } else if (kind == K::number) {
      py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
      for (std::size_t i = 0; i < rows.size(); ++i) a.mutable_at(i) = rows[i][c].number;
      table[py::str(columns[c])] = a;
    } else {
      py::list values;
      for (const auto& row : rows)
        values.append(row[c].text.empty() ? py::object(py::float_(std::nan(""))) : py::object(py::str(row[c].text)));
      table[py::str(columns[c])] = values;
    }
  }
  if (!pandas) return table;
  return pandas.attr("DataFrame")(table, py::arg("columns") = columns);
}

py::object run(const PyScenario& sc, const std::vector<std::string>& grid,
               const std::vector<std::string>& random, long samples, std::uint64_t seed, int threads) {
  // the definition, as `jibsim sweep` builds it from its options
  sweep::Definition d;
  d.base_source = sc.source;
  d.base = sc.scenario;
  d.base_toml = sc.text;
  d.base_overrides = sc.overrides;
  for (const std::string& spec : grid) d.grid.push_back(sweep::parse_grid_axis(spec));
  for (const std::string& spec : random) d.random.push_back(sweep::parse_random_axis(spec));
  d.samples = samples;
  d.seed = seed;
  sweep::check(d);

  // the cases in a worker thread, the GIL released; Ctrl-C sets its stop flag
  const sweep::CaseScenarios cases(d);
  volatile bool stop = false;
  sweep::CaseRunOptions options;
  options.threads = checked_threads(threads, "sweep");
  options.stop_flag = &stop;
  std::vector<sweep::CaseResult> rows;
  run_interruptible([&] { rows = sweep::run_cases(cases, options); }, stop);
  return rows_table(d, rows);
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("sweep", &run, py::arg("scenario"), py::kw_only(), py::arg("grid") = std::vector<std::string>{},
        py::arg("random") = std::vector<std::string>{}, py::arg("samples") = 0L,
        py::arg("seed") = std::uint64_t{0}, py::arg("threads") = 1,
        "Runs many cases of `scenario` as `jibsim sweep` does and returns the rows of its\n"
        "results.csv: a pandas DataFrame, or {column: list of str} without pandas. One row\n"
        "per case: its index, the varied inputs, status and the run's measures (SI units).\n\n"
        "grid: axes 'key=start:stop:count' (their product, the first varying slowest).\n"
        "random: axes 'key=uniform(a,b)' or 'key=normal(mu,sigma)', drawn `samples` times\n"
        "from `seed`. threads: worker threads of the sweep. A case whose input is refused\n"
        "or whose run ends early is a row with its status. Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace jibsim::python
