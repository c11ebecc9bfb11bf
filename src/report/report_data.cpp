// report_data.cpp - reads a run's trajectory.csv and summary.json back for the
// report, checking every cell and every key it uses.
#include "jibsim/report/report_data.hpp"

#include <cassert>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "jibsim/util/error.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"

namespace jibsim::report {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::ifstream open_input(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(path.string(), "", "", "missing (not the output directory of `jibsim run`?)");
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string(), "", "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "", "cannot be opened for reading");
  return in;
}

std::string read_whole_file(const fs::path& path) {
  std::ifstream in = open_input(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// one CSV cell as a number; empty means not finite (the writer's convention)
bool parse_cell(std::string_view cell, double& value) {
  if (cell.empty()) {
    value = kNaN;
    return true;
  }
  const auto [end, err] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return err == std::errc() && end == cell.data() + cell.size() && std::isfinite(value);
}

// splits a line at commas (no quoting: the writer never quotes)
void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(line.substr(start));
      return;
    }
    cells.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

// a positive finite length or angle from the scenario object of summary.json
double scenario_number(const nlohmann::json& scenario, const std::string& source,
                       const std::string& table, const std::string& key, bool positive) {
  const std::string dotted = "scenario." + table + "." + key;
  if (!scenario.contains(table) || !scenario[table].is_object() || !scenario[table].contains(key))
    throw InputError(source, dotted, "", "missing");
  const nlohmann::json& v = scenario[table][key];
  if (!v.is_number()) throw InputError(source, dotted, v.dump(), "not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || (positive && !(x > 0.0)))
    throw InputError(source, dotted, v.dump(), positive ? "must be positive" : "must be finite");
  return x;
}

// the vehicle's supports (x, y) [m] from the scenario object of summary.json: at least
// 3 pairs of finite numbers, as the scenario's check left them
std::vector<std::array<double, 2>> scenario_supports(const nlohmann::json& scenario, const std::string& source) {
  const std::string key = "scenario.vehicle.supports";
  const nlohmann::json& vehicle = scenario["vehicle"];
  if (!vehicle.is_object() || !vehicle.contains("supports")) throw InputError(source, key, "", "missing");
  const nlohmann::json& list = vehicle["supports"];
  if (!list.is_array() || list.size() < 3)
    throw InputError(source, key, list.dump(), "not a list of at least 3 supports [x, y]");
  std::vector<std::array<double, 2>> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const nlohmann::json& p = list[k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() ||
        !std::isfinite(p[0].get<double>()) || !std::isfinite(p[1].get<double>()))
      throw InputError(source, fmt::format("{}[{}]", key, k), p.dump(), "not a pair [x, y] of finite numbers");
    out.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  return out;
}

// the trajectory and the summary are of one run: as many rows as status.samples, and
// the first row at t = 0 in the scenario's initial state (to the CSV's 10 digits);
// a summary without these fields (an older jibsim's) is not checked for them
void check_same_run(const RunOutputs& out, const std::string& csv_source, const std::string& summary_source) {
  const auto mixed = [&](const std::string& what) {
    return InputError(csv_source, "", "",
                      fmt::format("{}: it and {} are not of the same run; run again into an empty directory", what,
                                  summary_source));
  };
  const nlohmann::json& status = out.summary["status"];
  if (status.is_object() && status.contains("samples") && status["samples"].is_number_integer() &&
      status["samples"].get<long long>() != static_cast<long long>(out.rows))
    throw mixed(fmt::format("{} rows, while status.samples of summary.json is {}", out.rows,
                            status["samples"].get<long long>()));
  constexpr double kCsvRelTol = 1e-9;  // 10 significant digits, %.10g: a relative error below 5e-10
  const nlohmann::json& sc = out.summary["scenario"];
  if (!sc.contains("initial") || !sc["initial"].is_object()) return;
  for (const char* key : {"alpha", "beta", "u3", "nu"}) {
    const nlohmann::json& v = sc["initial"].contains(key) ? sc["initial"][key] : nlohmann::json();
    if (!v.is_number() || !out.has_column(key)) continue;
    const double expected = v.get<double>(), row0 = out.column(key).front();
    if (!(std::abs(row0 - expected) <= kCsvRelTol * std::abs(expected) + 1e-12))
      throw mixed(fmt::format("its first row has {} = {}, while scenario.initial.{} of summary.json is {}", key, row0,
                              key, expected));
  }
}

}  // namespace

const std::vector<std::string>& report_columns() {
  static const std::vector<std::string> names = {
      "time",   "alpha",  "beta",   "u3",     "nu",      "alpha_dot", "beta_dot",
      "u3_dot", "nu_dot", "u1",     "u2",     "u1_dot",  "u2_dot",    "p1",
      "p2",     "p3",     "cargo_x", "cargo_y", "tip_x", "tip_y"};
  return names;
}

const std::vector<double>& RunOutputs::column(const std::string& name) const {
  const auto it = columns.find(name);
  assert(it != columns.end());
  return it->second;
}

void parse_trajectory_csv(std::istream& in, const std::string& source, RunOutputs& out) {
  // lines one at a time, so that a long run is never held twice in memory
  std::string text_line;
  bool complete = true;  // the line read last ended with a newline
  auto next_line = [&](std::string_view& line) {
    if (!std::getline(in, text_line)) return false;
    complete = !in.eof();
    line = text_line;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
  };

  // the header: every needed column must be present, once; every other column of the
  // trajectory's vocabulary (find_column) is read when present, at most once, and a
  // column it does not know is left out
  std::string_view line;
  if (!next_line(line) || line.empty()) throw InputError(source, "line 1", "", "empty file, no header row");
  std::vector<std::string_view> cells;
  split(line, cells);
  const std::size_t width = cells.size();
  std::vector<std::string> names(width);                // cell index -> the column read there
  std::vector<std::vector<double>*> target(width, nullptr);  // or null: not read
  for (std::size_t c = 0; c < width; ++c) {
    // every header cell is name[unit] (docs/MEASURES.md); a known column in its unit
    const std::string_view cell = cells[c];
    const std::size_t open = cell.find('[');
    if (open == std::string_view::npos || cell.back() != ']')
      throw InputError(source, "header", std::string(cell.substr(0, 60)),
                       "not name[unit] (trajectory.csv headers carry their unit, e.g. time[s]; docs/MEASURES.md)");
    const std::string name(cell.substr(0, open));
    const std::string_view unit = cell.substr(open + 1, cell.size() - open - 2);
    const Column* known = find_column(name);
    if (!known) continue;
    if (unit != known->unit)
      throw InputError(source, "header", std::string(cell), fmt::format("the unit of {} must be [{}]", name, known->unit));
    if (out.columns.count(name)) throw InputError(source, "header", name, "column appears twice");
    names[c] = name;
    target[c] = &out.columns[name];
  }
  for (const std::string& needed : report_columns())
    if (!out.has_column(needed))
      throw InputError(source, "header", std::string(line.substr(0, 60)), "no column '" + needed + "'");
  const std::vector<double>& time = out.columns["time"];

  // the rows: complete lines, the same number of cells, numbers, time increasing
  std::size_t line_no = 1;
  double t_prev = -std::numeric_limits<double>::infinity();
  while (next_line(line)) {
    ++line_no;
    const std::string where = fmt::format("line {}", line_no);
    if (!complete) throw InputError(source, where, "", "the last line has no newline (file cut short?)");
    if (line.empty()) throw InputError(source, where, "", "empty line inside the data");
    split(line, cells);
    if (cells.size() != width)
      throw InputError(source, where, "", fmt::format("{} cells, the header has {}", cells.size(), width));
    for (std::size_t c = 0; c < width; ++c) {
      if (!target[c]) continue;
      double v;
      if (!parse_cell(cells[c], v))
        throw InputError(source, fmt::format("line {}, column {}", line_no, names[c]),
                         std::string(cells[c].substr(0, 40)), "not a number");
      target[c]->push_back(v);
    }
    const double t = time.back();
    if (!(t > t_prev))
      throw InputError(source, fmt::format("line {}, column time", line_no), fmt::format("{}", t),
                       "time must be finite and increase from row to row");
    t_prev = t;
  }
  if (in.bad()) throw InputError(source, "", "", "read error");
  out.rows = time.size();
  if (out.rows == 0) throw InputError(source, "", "", "no data rows after the header");
}

void parse_trajectory_csv(const std::string& text, const std::string& source, RunOutputs& out) {
  std::istringstream in(text);
  parse_trajectory_csv(in, source, out);
}

RunOutputs read_run_outputs(const std::string& dir) {
  RunOutputs out;
  out.dir = dir;
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw InputError(dir, "", "", "no such directory (give the output directory of `jibsim run -o DIR`)");
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "", "not a directory");

  // summary.json: valid JSON with the scenario's name and geometry
  const fs::path summary_path = fs::path(dir) / "summary.json";
  const std::string source = summary_path.string();
  const std::string summary_text = read_whole_file(summary_path);
  try {
    out.summary = nlohmann::json::parse(summary_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source, "", "", std::string("not valid JSON: ") + e.what());
  }
  if (!out.summary.is_object() || !out.summary.contains("scenario") ||
      !out.summary["scenario"].is_object())
    throw InputError(source, "scenario", "", "missing (not a summary.json of `jibsim run`?)");
  const nlohmann::json& sc = out.summary["scenario"];
  out.scenario_name = sc.contains("name") && sc["name"].is_string() ? sc["name"].get<std::string>() : "unnamed";
  const nlohmann::json* hyd = sc.contains("hydraulics") ? &sc["hydraulics"] : nullptr;
  out.hydraulics_model = hyd && hyd->is_object() && hyd->contains("model") && (*hyd)["model"].is_string()
                             ? (*hyd)["model"].get<std::string>()
                             : "paper";
  for (const char* key : {"status", "solver", "paper_table"})
    if (!out.summary.contains(key)) throw InputError(source, key, "", "missing");

  // the lengths that place the drawing's points
  Crane& c = out.crane;
  c.l1 = scenario_number(sc, source, "crane", "l1", true);
  c.l2 = scenario_number(sc, source, "crane", "l2", true);
  c.l3 = scenario_number(sc, source, "crane", "l3", true);
  LinkageGeometry& g = c.linkage;
  for (auto [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"AO", &g.AO}, {"OB", &g.OB}, {"CD", &g.CD}, {"DF", &g.DF}, {"FG", &g.FG},
           {"EG", &g.EG}, {"DE", &g.DE}})
    *field = scenario_number(sc, source, "linkage", key, true);
  for (auto [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"theta1", &g.theta1}, {"theta2", &g.theta2}, {"theta3", &g.theta3},
           {"theta4", &g.theta4}, {"theta5", &g.theta5}})
    *field = scenario_number(sc, source, "linkage", key, false);

  // the vehicle's supports, for the top view of a run on a vehicle
  if (sc.contains("vehicle")) out.supports = scenario_supports(sc, source);

  // trajectory.csv
  const fs::path csv_path = fs::path(dir) / "trajectory.csv";
  std::ifstream csv = open_input(csv_path);
  parse_trajectory_csv(csv, csv_path.string(), out);
  check_same_run(out, csv_path.string(), source);
  return out;
}

}  // namespace jibsim::report
