// scenario_keys.hpp - the table of scenario keys: every dotted key of the scenario
// format ("crane.m1", "cylinder2.spool", "control.kp", ...) bound to its field of a
// Scenario, with its meaning and whether it follows other keys when left out.
//
// One table drives every reader and writer of a scenario (the TOML and JSON adapters of
// io/scenario_toml.hpp, `jibsim new`'s template) and every study that sets numbers of a
// scenario by key (sweeps, the optimiser): the model sets its own fields and reads no
// file. Units and plausible ranges are plausible_ranges.hpp's, by the same keys.
#pragma once

#include <array>
#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "jibsim/model/scenario.hpp"

namespace jibsim {

/// The field a key sets, by its kind.
using KeyTarget = std::variant<double*, long*, std::string*, Direction*, HydraulicsModel*, ValveLaw*, Supply*, Compensation*, HoldingChamber*,
                               TargetCoordinate*, SpoolSchedule*, FlowCurve*,
                               // the [control] table (docs/CONTROL.md §5)
                               bool*, ControlLaw*, std::array<double, 3>*, JointTarget*, std::vector<PathPoint>*,
                               // the [vehicle] table: its centre of gravity and its supports
                               Vec3*, std::vector<Vec2>*>;

/// One key of the format and the field of one Scenario it is bound to.
struct ScenarioKey {
  std::string table;     ///< "" for a top-level key
  std::string key;
  KeyTarget target;
  const char* meaning;   ///< what the value is, for people; units: plausible_ranges.hpp
  bool follows = false;  ///< left out, it follows other keys (resolve_followers)
  /// a key of the slewing crane ([slewing], initial.phi and the like): read and
  /// numbered always, written only when slewing.enabled
  bool slewing = false;
  /// a key of the [vehicle] table: read and numbered always, written only when
  /// vehicle.enabled
  bool vehicle = false;
  /// a key of the load-sensing supply (docs/MODEL.md Part V): read and numbered always,
  /// written only when hydraulics.supply = "load_sensing"
  bool load_sensing = false;

  std::string dotted() const { return table.empty() ? key : table + "." + key; }
};

/// A table of the format, in the order the tables are written.
struct ScenarioTable {
  const char* name;
  const char* meaning;
};
/// Every table of the format ([crane], [linkage], ..., [control]) in the order of the file.
const std::array<ScenarioTable, 11>& scenario_tables();

/// Every key of the format bound to the fields of `s`, in the order of the file.
std::vector<ScenarioKey> bind_keys(Scenario& s);
/// The key `table`.`key` of `keys`, or null.
const ScenarioKey* find_key(const std::vector<ScenarioKey>& keys, std::string_view table, std::string_view key);
/// "l1, l2, ..." of a table (the top level also names format_version and the tables),
/// for a message about an unknown key.
std::string known_keys(const std::vector<ScenarioKey>& keys, const std::string& table);

/// The name of a drive's direction in the format: "extend" or "retract" for a
/// cylinder's key, "positive" or "negative" (the sense of phi) for the slew drive's.
const char* direction_name(const ScenarioKey& key, Direction d);
/// The direction `name` names for `key` (as direction_name gives it); false for any other text.
bool direction_from_name(const ScenarioKey& key, std::string_view name, Direction& d);
/// "\"extend\" or \"retract\"", or the slew drive's names: the choices of `key`.
std::string direction_choices(const ScenarioKey& key);

/// Sets the keys that follow others and are not in `given` (dotted keys): the inertias
/// J1-J3 by the slender-rod formulas of the lengths and masses, the relief settings (the
/// cylinders' and the slew drive's) by kReliefFactor times hydraulics.pn.
void resolve_followers(Scenario& s, const std::set<std::string>& given);

/// Calls f(key, value) for every number of `s` in the order of the format: "crane.l1",
/// "control.kp[0]" to "[2]", each point of a list as "cylinder1.spool[3].t"; integers as
/// doubles. Strings, names and flags are not numbers. The slewing keys too when
/// s.slewing is not enabled (unused then, their values checked all the same).
void for_each_number(const Scenario& s, const std::function<void(const std::string& key, double value)>& f);

/// `s` with some of its numbers set, as `--set` would set them in its file: each
/// (key, value) is a number of the format as for_each_number names it ("linkage.OB",
/// "crane.l1"; not the points of a list), a slewing.* key enabling the slewing crane as
/// a [slewing] table in a file does; the keys that follow others when left out (J1-J3,
/// the relief settings) follow again where `s` holds the value they follow; then
/// validate(result, source). Throws InputError(source, key, value, ...) for a key that is
/// not such a number, and validate's InputError for a scenario it refuses.
Scenario with_numbers(const Scenario& s, const std::vector<std::pair<std::string, double>>& values,
                      const std::string& source);

/// The key of every number of the format as plausible_range() (plausible_ranges.hpp)
/// names it: "crane.l1", "control.kp[0]" to "[2]", and for a list the fields of its
/// first point, "cylinder1.spool[0].t". Strings, names and flags have none.
std::vector<std::string> numeric_keys();

/// Every dotted key of the format ("name", "crane.l1", ..., "control.settle_tolerance"),
/// in the order of the file.
std::vector<std::string> scenario_keys();

}  // namespace jibsim
