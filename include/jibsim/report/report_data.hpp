// report_data.hpp - the outputs of a finished run read back from its directory:
// the columns of trajectory.csv and summary.json. The columns report_columns() names
// must be there; every other column of the trajectory's vocabulary (find_column,
// columns.hpp) is read when present and left out when not.
//
// Reading is strict: a missing directory or file, a CSV whose header lacks a
// needed column, a row with the wrong number of cells, a cell that is not a
// number, time that does not increase, or a summary.json that is not JSON or
// lacks the scenario's geometry is an InputError naming the file, the line or
// key and the value.
#pragma once

#include <array>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/model/crane.hpp"

namespace jibsim::report {

/// The trajectory columns a report needs, in SI units.
const std::vector<std::string>& report_columns();

/// The slewing crane's columns its 3-D view draws (slewing_run, report_figures.hpp).
inline constexpr std::array<const char*, 6> kSlewingReportColumns = {
    "phi", "psi", "rope_angle", "cargo_world_x", "cargo_world_y", "cargo_world_z"};

/// One run's outputs as the report sees them.
struct RunOutputs {
  std::string dir;                  ///< the output directory
  std::string scenario_name;        ///< summary.json scenario.name
  std::string hydraulics_model;     ///< scenario.hydraulics.model; "paper" when absent
  Crane crane;                      ///< lengths and linkage from summary.json, the rest default
  /// scenario.vehicle.supports of summary.json, (x, y) in the world frame [m]; empty for a
  /// run without a [vehicle] table
  std::vector<std::array<double, 2>> supports;
  nlohmann::json summary;           ///< the whole of summary.json
  /// Column name -> values, one per CSV row; a non-finite (empty) cell is NaN.
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;             ///< number of samples

  /// The column `name`; asserts that it was read.
  const std::vector<double>& column(const std::string& name) const;
  /// Whether the CSV had the column `name` (always for report_columns()).
  bool has_column(const std::string& name) const { return columns.count(name) != 0; }
};

/// Reads DIR/trajectory.csv and DIR/summary.json. Throws InputError.
RunOutputs read_run_outputs(const std::string& dir);

/// Reads the CSV from `in` line by line (`source` names it in messages) into
/// out.columns and out.rows. Throws InputError.
void parse_trajectory_csv(std::istream& in, const std::string& source, RunOutputs& out);
void parse_trajectory_csv(const std::string& text, const std::string& source, RunOutputs& out);

}  // namespace jibsim::report
