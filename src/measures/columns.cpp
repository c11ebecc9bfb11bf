// columns.cpp - the trajectory columns and their extremes.
#include "jibsim/measures/columns.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <span>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"

namespace jibsim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

const std::vector<Column>& trajectory_columns() {
  static const std::vector<Column> cols = {
      {"time", "s", [](const Sample& s) { return s.t; }},
      {"alpha", "rad", [](const Sample& s) { return s.alpha; }},
      {"beta", "rad", [](const Sample& s) { return s.beta; }},
      {"u3", "m", [](const Sample& s) { return s.u3; }},
      {"nu", "rad", [](const Sample& s) { return s.nu; }},
      {"alpha_dot", "rad/s", [](const Sample& s) { return s.alpha_dot; }},
      {"beta_dot", "rad/s", [](const Sample& s) { return s.beta_dot; }},
      {"u3_dot", "m/s", [](const Sample& s) { return s.u3_dot; }},
      {"nu_dot", "rad/s", [](const Sample& s) { return s.nu_dot; }},
      {"u1", "m", [](const Sample& s) { return s.u[0]; }},
      {"u2", "m", [](const Sample& s) { return s.u[1]; }},
      {"u1_dot", "m/s", [](const Sample& s) { return s.u_dot[0]; }},
      {"u2_dot", "m/s", [](const Sample& s) { return s.u_dot[1]; }},
      {"f1", "N", [](const Sample& s) { return s.f[0]; }, true},
      {"f2", "N", [](const Sample& s) { return s.f[1]; }, true},
      {"f3", "N", [](const Sample& s) { return s.f[2]; }, true},
      {"p1", "Pa", [](const Sample& s) { return s.p[0]; }, true},
      {"p2", "Pa", [](const Sample& s) { return s.p[1]; }, true},
      {"p3", "Pa", [](const Sample& s) { return s.p[2]; }, true},
      {"cargo_x", "m", [](const Sample& s) { return s.cargo_x; }},
      {"cargo_y", "m", [](const Sample& s) { return s.cargo_y; }},
      {"alpha_ddot", "rad/s^2", [](const Sample& s) { return s.alpha_ddot; }, true},
      {"beta_ddot", "rad/s^2", [](const Sample& s) { return s.beta_ddot; }, true},
      {"u3_ddot", "m/s^2", [](const Sample& s) { return s.u3_ddot; }, true},
      {"nu_ddot", "rad/s^2", [](const Sample& s) { return s.nu_ddot; }, true},
      {"opening1", "1", [](const Sample& s) { return s.opening[0]; }},
      {"opening2", "1", [](const Sample& s) { return s.opening[1]; }},
      {"opening3", "1", [](const Sample& s) { return s.opening[2]; }},
      {"flow1", "m^3/s", [](const Sample& s) { return s.flow[0]; }},
      {"flow2", "m^3/s", [](const Sample& s) { return s.flow[1]; }},
      {"flow3", "m^3/s", [](const Sample& s) { return s.flow[2]; }},
      {"tip_x", "m", [](const Sample& s) { return s.tip_x; }},
      {"tip_y", "m", [](const Sample& s) { return s.tip_y; }},
      // control.law = tip (docs/CONTROL.md), else empty
      {"tip_x_command", "m", [](const Sample& s) { return s.tip_x_command; }, false, true},
      {"tip_y_command", "m", [](const Sample& s) { return s.tip_y_command; }, false, true},
      {"tip_error", "m", [](const Sample& s) { return tip_error(s); }, false, true},
      {"reaction_O_x", "N", [](const Sample& s) { return s.reaction_O_x; }, true},
      {"reaction_O_y", "N", [](const Sample& s) { return s.reaction_O_y; }, true},
      {"reaction_E_x", "N", [](const Sample& s) { return s.reaction_E_x; }, true},
      {"reaction_E_y", "N", [](const Sample& s) { return s.reaction_E_y; }, true},
      {"rope_tension", "N", [](const Sample& s) { return s.rope_tension; }, true},
      {"energy", "J", [](const Sample& s) { return s.energy; }},
      {"work", "J", [](const Sample& s) { return s.work; }},
      // chambers (docs/MODEL.md §18); for the paper's model its equivalents, never NaN
      {"pA1", "Pa", [](const Sample& s) { return s.pa[0]; }, true},
      {"pB1", "Pa", [](const Sample& s) { return s.pb[0]; }, true},
      {"pA2", "Pa", [](const Sample& s) { return s.pa[1]; }, true},
      {"pB2", "Pa", [](const Sample& s) { return s.pb[1]; }, true},
      {"pA3", "Pa", [](const Sample& s) { return s.pa[2]; }, true},
      {"pB3", "Pa", [](const Sample& s) { return s.pb[2]; }, true},
      {"QA1", "m^3/s", [](const Sample& s) { return s.qa[0]; }, true},
      {"QB1", "m^3/s", [](const Sample& s) { return s.qb[0]; }, true},
      {"QA2", "m^3/s", [](const Sample& s) { return s.qa[1]; }, true},
      {"QB2", "m^3/s", [](const Sample& s) { return s.qb[1]; }, true},
      {"QA3", "m^3/s", [](const Sample& s) { return s.qa[2]; }, true},
      {"QB3", "m^3/s", [](const Sample& s) { return s.qb[2]; }, true},
      {"relief1", "m^3/s", [](const Sample& s) { return s.q_relief[0]; }, true},
      {"relief2", "m^3/s", [](const Sample& s) { return s.q_relief[1]; }, true},
      {"relief3", "m^3/s", [](const Sample& s) { return s.q_relief[2]; }, true},
      // energy since t = 0 over all cylinders (docs/MODEL.md §19)
      {"energy_supplied", "J", [](const Sample& s) { return s.energy_supplied; }},
      {"energy_dissipated", "J", [](const Sample& s) { return s.energy_dissipated; }},
  };
  return cols;
}

namespace {

// the slew drive's chambers on the compressible model (docs/MODEL.md (S18)-(S23)), named
// as the cylinders' with the suffix _slew of the slew drive's columns
std::vector<Column> slew_chamber_columns() {
  std::vector<Column> cols{
      {"pA_slew", "Pa", [](const Sample& s) { return s.pa_slew; }, true},
      {"pB_slew", "Pa", [](const Sample& s) { return s.pb_slew; }, true},
      {"QA_slew", "m^3/s", [](const Sample& s) { return s.qa_slew; }, true},
      {"QB_slew", "m^3/s", [](const Sample& s) { return s.qb_slew; }, true},
      {"relief_slew", "m^3/s", [](const Sample& s) { return s.q_relief_slew; }, true},
  };
  for (Column& c : cols) c.group = ColumnGroup::slewing;
  return cols;
}

// the slewing crane's columns (docs/MODEL.md Part III), after the planar ones
std::vector<Column> slewing_columns() {
  std::vector<Column> cols = {
      {"phi", "rad", [](const Sample& s) { return s.phi; }},
      {"psi", "rad", [](const Sample& s) { return s.psi; }},
      {"phi_dot", "rad/s", [](const Sample& s) { return s.phi_dot; }},
      {"psi_dot", "rad/s", [](const Sample& s) { return s.psi_dot; }},
      {"phi_ddot", "rad/s^2", [](const Sample& s) { return s.phi_ddot; }, true},
      {"psi_ddot", "rad/s^2", [](const Sample& s) { return s.psi_ddot; }, true},
      {"p_slew", "Pa", [](const Sample& s) { return s.p_slew; }, true},
      {"torque_slew", "N m", [](const Sample& s) { return s.torque_slew; }, true},
      {"opening_slew", "1", [](const Sample& s) { return s.opening_slew; }},
      {"flow_slew", "m^3/s", [](const Sample& s) { return s.flow_slew; }},
      {"cargo_world_x", "m", [](const Sample& s) { return s.cargo_world[0]; }},
      {"cargo_world_y", "m", [](const Sample& s) { return s.cargo_world[1]; }},
      {"cargo_world_z", "m", [](const Sample& s) { return s.cargo_world[2]; }},
      {"tip_world_x", "m", [](const Sample& s) { return s.tip_world[0]; }},
      {"tip_world_y", "m", [](const Sample& s) { return s.tip_world[1]; }},
      {"tip_world_z", "m", [](const Sample& s) { return s.tip_world[2]; }},
      {"rope_angle", "rad", [](const Sample& s) { return s.rope_angle; }},
      {"bearing_axial_force", "N", [](const Sample& s) { return s.bearing_axial_force; }, true},
      {"bearing_radial_force", "N", [](const Sample& s) { return s.bearing_radial_force; }, true},
      {"bearing_lateral_force", "N", [](const Sample& s) { return s.bearing_lateral_force; }, true},
      {"bearing_tilting_moment", "N m", [](const Sample& s) { return s.bearing_tilting_moment; }, true},
      {"bearing_lateral_moment", "N m", [](const Sample& s) { return s.bearing_lateral_moment; }, true},
      {"bearing_slewing_torque", "N m", [](const Sample& s) { return s.bearing_slewing_torque; }, true},
  };
  for (Column& c : cols) c.group = ColumnGroup::slewing;
  return cols;
}

// the load-sensing supply's columns (docs/MODEL.md Part V): the pump line, then per
// section its demanded and granted flow (32.7) and its compensator's drop (32.4), (32.6);
// on the slewing crane the slew valve's, the fourth section (§36a), after them
std::vector<Column> load_sensing_columns(bool slewing) {
  std::vector<Column> cols = {
      {"pump_pressure", "Pa", [](const Sample& s) { return s.pump_pressure; }},
      {"pump_flow", "m^3/s", [](const Sample& s) { return s.pump_flow; }},
  };
  for (int i = 0; i < 3; ++i)
    cols.push_back({fmt::format("flow_demand{}", i + 1), "m^3/s", [i](const Sample& s) { return s.flow_demand[i]; }});
  for (int i = 0; i < 3; ++i)
    cols.push_back(
        {fmt::format("flow_granted{}", i + 1), "m^3/s", [i](const Sample& s) { return s.flow_granted[i]; }, true});
  for (int i = 0; i < 3; ++i)
    cols.push_back(
        {fmt::format("compensator_drop{}", i + 1), "Pa", [i](const Sample& s) { return s.compensator_drop[i]; }, true});
  if (slewing) {
    cols.push_back({"flow_demand_slew", "m^3/s", [](const Sample& s) { return s.flow_demand_slew; }});
    cols.push_back({"flow_granted_slew", "m^3/s", [](const Sample& s) { return s.flow_granted_slew; }, true});
    cols.push_back({"compensator_drop_slew", "Pa", [](const Sample& s) { return s.compensator_drop_slew; }, true});
  }
  for (Column& c : cols) c.group = ColumnGroup::load_sensing;
  return cols;
}

// the vehicle's columns (docs/MODEL.md Part IV): the stability margin (T10), its edge and
// the reaction (T11)-(T12) of each of the scenario's `supports`, from the bearing's loads;
// then the machine's centre of gravity at rest (T13)
std::vector<Column> vehicle_columns(int supports) {
  std::vector<Column> cols = {
      {"stability_margin", "1", [](const Sample& s) { return s.stability_margin; }, true},
      {"stability_edge", "1", [](const Sample& s) { return s.stability_edge; }, true},
  };
  for (int k = 0; k < supports; ++k)
    cols.push_back({"support_reaction_" + std::to_string(k), "N",
                    [k](const Sample& s) { return s.support_reaction[k]; }, true});
  cols.push_back({"machine_cg_x", "m", [](const Sample& s) { return s.machine_cg_x; }});
  cols.push_back({"machine_cg_y", "m", [](const Sample& s) { return s.machine_cg_y; }});
  for (Column& c : cols) c.group = ColumnGroup::vehicle;
  return cols;
}

// the counterbalance valves' openings x (docs/MODEL.md (19a.1)), one column per cylinder
// that has a valve: bit i of `cylinders` for cylinder i + 1
std::vector<Column> counterbalance_columns(unsigned cylinders) {
  std::vector<Column> cols;
  for (int i = 0; i < 3; ++i)
    if (cylinders & (1u << i))
      cols.push_back({fmt::format("cb_opening{}", i + 1), "1", [i](const Sample& s) { return s.cb_opening[i]; }});
  for (Column& c : cols) c.group = ColumnGroup::counterbalance;
  return cols;
}

// the cylinders with a counterbalance valve, bit i for cylinder i + 1
unsigned counterbalance_cylinders(const Scenario& s) {
  unsigned bits = 0;
  for (int i = 0; i < 3; ++i)
    if (s.crane.cylinders[i].counterbalance) bits |= 1u << i;
  return bits;
}

// what of a scenario decides its columns
struct ColumnFeatures {
  bool slewing = false;
  bool slew_chambers = false;  // the slewing crane on the compressible model
  bool load_sensing = false;
  int supports = 0;  // the [vehicle]'s, 0 without one
  unsigned counterbalance = 0;  // bit i: cylinder i + 1 has a counterbalance valve
  auto operator<=>(const ColumnFeatures&) const = default;
};

ColumnFeatures column_features(const Scenario& s) {
  return {.slewing = s.slewing.enabled,
          .slew_chambers = s.slewing.enabled && s.crane.hydraulics.compressible(),
          .load_sensing = s.crane.hydraulics.load_sensing(),
          .supports = s.vehicle.enabled ? static_cast<int>(s.vehicle.supports.size()) : 0,
          .counterbalance = counterbalance_cylinders(s)};
}

// every feature a scenario can have, at its largest
constexpr ColumnFeatures kEveryFeature{
    .slewing = true, .slew_chambers = true, .load_sensing = true, .supports = kMaxSupports, .counterbalance = 7u};

std::vector<Column> columns_of(const ColumnFeatures& f) {
  std::vector<Column> cols = trajectory_columns();
  const auto add = [&cols](std::vector<Column> group) {
    cols.insert(cols.end(), std::make_move_iterator(group.begin()), std::make_move_iterator(group.end()));
  };
  if (f.slewing) add(slewing_columns());
  if (f.slew_chambers) add(slew_chamber_columns());
  if (f.load_sensing) add(load_sensing_columns(f.slewing));
  if (f.supports > 0) add(vehicle_columns(f.supports));
  if (f.counterbalance) add(counterbalance_columns(f.counterbalance));
  return cols;
}

// the column list of each set of features asked for, built once; a list is never removed,
// so the references handed out stay valid
const std::vector<Column>& cached_columns(const ColumnFeatures& f) {
  if (f == ColumnFeatures{}) return trajectory_columns();
  static std::mutex mutex;
  static std::map<ColumnFeatures, std::vector<Column>> lists;
  std::lock_guard lock(mutex);
  auto it = lists.find(f);
  if (it == lists.end()) it = lists.emplace(f, columns_of(f)).first;
  return it->second;
}

}  // namespace

const std::vector<Column>& trajectory_columns(const Scenario& s) { return cached_columns(column_features(s)); }

const Column* find_column(std::string_view name) {
  for (const Column& c : cached_columns(kEveryFeature))
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<Extremum> column_extremes(const std::vector<Sample>& samples) {
  return column_extremes(samples, trajectory_columns());
}

std::vector<Extremum> column_extremes(const std::vector<Sample>& samples, const std::vector<Column>& cols) {
  std::vector<Extremum> out(cols.size(), Extremum{kNaN, kNaN, kNaN, kNaN});
  // one pass over the samples, every column of each: whether a sample lies at a valve
  // instant is asked once per sample, not once per column
  for (const Sample& s : samples) {
    const bool instant = at_valve_instant(s);
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c].jumps && instant) continue;
      const double v = cols[c].get(s);
      Extremum& e = out[c];
      if (std::isnan(e.min) || v < e.min) e.min = v, e.t_min = s.t;
      if (std::isnan(e.max) || v > e.max) e.max = v, e.t_max = s.t;
    }
  }
  return out;
}

}  // namespace jibsim
