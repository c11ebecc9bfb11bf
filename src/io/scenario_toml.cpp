// scenario_toml.cpp - scenario files (TOML, format_version = 1) to Scenario and back.
//
// One table of bindings ties every dotted key ("crane.m1", "cylinder2.spool", ...) to
// its field of a Scenario and its kind (number, integer, string, direction, spool).
// Reading walks the parsed document and refuses anything the bindings do not know;
// writing (TOML and JSON) walks the bindings, so all three stay in step. Overrides
// ("key=value") are parsed as TOML values and put into the document before conversion.
// Physical checks are jibsim::validate's (scenario.hpp); this file checks form only.
#include "jibsim/io/scenario_toml.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <type_traits>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/error.hpp"
#include "jibsim/io/text.hpp"
#include "jibsim/plausible_ranges.hpp"
#include "toml_shape.hpp"
#include "toml_text.hpp"

namespace jibsim::io {

namespace {

constexpr long kFormatVersion = 1;
constexpr std::uintmax_t kMaxFileBytes = 1024 * 1024;  // larger files are refused [bytes]
constexpr std::size_t kMaxValueText = 80;              // longest value quoted in a message

// ---------------------------------------------------------------------------------------
// bindings: every key of the format, its table and the field it fills

using Target = std::variant<double*, long*, std::string*, Direction*, HydraulicsModel*, ValveLaw*,
                            TargetCoordinate*, SpoolSchedule*,
                            // the [control] table (docs/CONTROL.md §5)
                            bool*, ControlLaw*, std::array<double, 3>*, std::vector<PathPoint>*>;

// the enums with names of their own (crane.hpp's to_string / from_string)
template <class T>
constexpr bool kNamedEnum = std::is_same_v<T, HydraulicsModel> || std::is_same_v<T, ValveLaw> ||
                            std::is_same_v<T, TargetCoordinate>;

// what an unknown name of such an enum is told
const char* choices(HydraulicsModel) { return "must be \"paper\" or \"compressible\""; }
const char* choices(ValveLaw) { return "must be \"orifice\" or \"paper\""; }
const char* choices(TargetCoordinate) {
  return "must be one of \"alpha\", \"beta\", \"u3\", \"u1\", \"u2\" (or \"\" for none)";
}

struct Binding {
  std::string table;  // "" for a top-level key
  std::string key;
  Target target;
  const char* meaning;  // what the value is, for the template (`jibsim new`); units: unit_text()
  bool follows = false;  // left out, it follows other keys (convert()): commented out in the template

  std::string dotted() const { return table.empty() ? key : table + "." + key; }
};

// the tables of the format, in the order they are written, with what each holds
struct TableInfo {
  const char* name;
  const char* meaning;
};
constexpr std::array<TableInfo, 9> kTables{{
    {"crane", "the rigid links and the cargo"},
    {"linkage", "dimensions of Fig. 1-2 of the paper used by (11)-(22): the two drive mechanisms"},
    {"hydraulics", "the supply and, for the compressible model, the oil, the valves and the end stops"},
    {"cylinder1", "lifts the first jib section (triangle A-O-B, (11))"},
    {"cylinder2", "drives the second jib section through the four-bar linkage, (13)-(22)"},
    {"cylinder3", "the telescope: U3 is the coordinate u3 itself"},
    {"initial", "the state at t = 0"},
    {"solver", "CVODE's settings and the size of the output"},
    {"control", "closed-loop control (docs/CONTROL.md); law = \"none\" is open loop and ignores the rest"},
}};

const std::vector<std::string>& table_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const TableInfo& t : kTables) n.push_back(t.name);
    return n;
  }();
  return names;
}

std::vector<Binding> bindings(Scenario& s) {
  Crane& c = s.crane;
  LinkageGeometry& g = c.linkage;
  Hydraulics& h = c.hydraulics;
  InitialState& i = s.initial;
  SolverSettings& o = s.solver;
  std::vector<Binding> b{
      {"", "name", &s.name, "shown in outputs and plot titles"},
      {"crane", "l1", &c.l1, "length of the first jib section"},
      {"crane", "l2", &c.l2, "length of the second jib section"},
      {"crane", "l3", &c.l3, "rope length, boom tip to cargo"},
      {"crane", "m1", &c.m1, "mass of the first jib section"},
      {"crane", "m2", &c.m2, "mass of the second jib section"},
      {"crane", "m3", &c.m3, "mass of the telescopic section"},
      {"crane", "m4", &c.m4, "mass of the cargo, a point mass"},
      {"crane", "J1", &c.J1, "inertia of the first section about the pivot O; left out, m1 l1^2 / 3", true},
      {"crane", "J2", &c.J2,
          "inertia of the second section about its centre of mass; left out, m2 l2^2 / 12", true},
      {"crane", "J3", &c.J3,
          "inertia of the telescope about its centre of mass; left out, m3 l2^2 / 12", true},
      {"crane", "g", &c.g, "gravitational acceleration"},
      {"linkage", "AO", &g.AO, "column anchor A of cylinder 1 to the pivot O"},
      {"linkage", "OB", &g.OB, "pivot O to the rod eye B on the first section"},
      {"linkage", "CD", &g.CD, "cylinder-2 anchor C to the linkage pivot D on the first section"},
      {"linkage", "DF", &g.DF, "rocker D-F; F carries the rod eye of cylinder 2"},
      {"linkage", "FG", &g.FG, "coupler F-G"},
      {"linkage", "EG", &g.EG, "knuckle E to G on the second section"},
      {"linkage", "DE", &g.DE, "D to the knuckle E along the first section"},
      {"linkage", "theta1", &g.theta1, "angle of the paper's Fig. 1, not used by (11)-(22)"},
      {"linkage", "theta2", &g.theta2, "angle in (11)"},
      {"linkage", "theta3", &g.theta3, "angle in (11)"},
      {"linkage", "theta4", &g.theta4, "angle between D-C and the first section, (21)-(22)"},
      {"linkage", "theta5", &g.theta5, "angle of E-G to the second section, (14)"},
      {"hydraulics", "pn", &h.pn, "P_n, supply pressure of the working fluid, (23)"},
      {"hydraulics", "rho", &h.rho, "oil density, (24); kept for reference, qmax replaces (24)"},
      {"hydraulics", "smoothing_pressure", &h.smoothing_pressure,
          "half-width of the smoothing band of sqrt in (23), as a working-chamber pressure"},
      {"hydraulics", "flow_floor_fraction", &h.flow_floor_fraction,
          "flow floor while a valve is open, as a fraction of qmax"},
      {"hydraulics", "model", &h.model,
          "model of the drives: one pressure per cylinder, (23), or two chamber pressures "
          "(docs/HYDRAULICS.md)"},
      {"hydraulics", "valve_law", &h.valve_law,
          "compressible model: orifice edges P-A, B-T, or (23) as a flow law"},
      {"hydraulics", "oil_bulk_modulus", &h.oil_bulk_modulus, "compressible model: K_oil"},
      {"hydraulics", "hose_bulk_modulus", &h.hose_bulk_modulus,
          "compressible model: K_hose; 1/K_eff = 1/K_oil + 1/K_hose + 1/K_steel"},
      {"hydraulics", "steel_bulk_modulus", &h.steel_bulk_modulus,
          "compressible model: K_steel of tubes and barrels"},
      {"hydraulics", "tank_pressure", &h.tank_pressure,
          "compressible model: p_T, return line, gauge like pn"},
      {"hydraulics", "laminar_pressure", &h.laminar_pressure,
          "compressible model: half-width of the laminar band of the orifice law"},
      {"hydraulics", "relief_override", &h.relief_override,
          "compressible model: rise above a relief setting at which it passes qmax"},
      {"hydraulics", "end_stop_stiffness", &h.end_stop_stiffness,
          "compressible model: stiffness k_s of the end stops"},
      {"hydraulics", "end_stop_damping", &h.end_stop_damping,
          "compressible model: damping c_s of the end stops"},
      {"hydraulics", "end_stop_width", &h.end_stop_width,
          "compressible model: penetration over which an end stop ramps in"},
      {"hydraulics", "friction_velocity", &h.friction_velocity,
          "compressible model: v_s of the Coulomb law F_c tanh(U_dot / v_s)"},
      {"hydraulics", "stribeck_velocity", &h.stribeck_velocity,
          "compressible model: v_st, decay of the Stribeck peak exp(-(U_dot / v_st)^2)"},
      {"hydraulics", "air_fraction", &h.air_fraction,
          "compressible model: undissolved air at atmospheric pressure, isothermal"},
  };
  // the three cylinders share one set of keys
  for (std::size_t k = 0; k < c.cylinders.size(); ++k) {
    Cylinder& cyl = c.cylinders[k];
    const std::string t = "cylinder" + std::to_string(k + 1);
    b.push_back({t, "area", &cyl.area, "A_i, piston area of the working chamber"});
    b.push_back({t, "direction", &cyl.direction, "commanded sense of the rod when the spool opens"});
    b.push_back({t, "qmax", &cyl.qmax,
        "valve flow at full opening, replacing (24); `jibsim calibrate` finds it from target speeds"});
    b.push_back({t, "spool", &cyl.spool,
        "relative spool opening over time, [[t, opening], ...], linear between points, held after the "
        "last; [[0.0, 0.0]] keeps the valve shut"});
    b.push_back({t, "reverse_area", &cyl.reverse_area,
        "working area for a spool open the other way (negative opening); 0: the same as area"});
    b.push_back({t, "close_when", &cyl.close_at.coordinate,
        "coordinate whose target closes the valve (a target-based close)"});
    b.push_back({t, "close_at", &cyl.close_at.value,
        "target of close_when: from the instant it is crossed the spool ramps to 0"});
    b.push_back({t, "close_ramp", &cyl.close_at.ramp, "closing time of the spool at the target"});
    b.push_back({t, "rod_area_ratio", &cyl.rod_area_ratio,
        "area of the other chamber over the working area (or its inverse for a retracting cylinder)"});
    b.push_back({t, "retracted_length", &cyl.retracted_length,
        "U_i of the fully retracted rod; used when stroke > 0"});
    b.push_back({t, "stroke", &cyl.stroke,
        "stroke; 0: retracted_length = U_i(0) / 2, stroke = 1.5 U_i(0); both also bound the load charts"});
    b.push_back({t, "dead_volume_a", &cyl.dead_volume_a,
        "compressible model: cap-side volume at x = 0, with hoses and ports"});
    b.push_back({t, "dead_volume_b", &cyl.dead_volume_b,
        "compressible model: rod-side volume at x = stroke, with hoses"});
    b.push_back({t, "relief_pressure_a", &cyl.relief_pressure_a,
        "cap-side relief setting (both models; the paper's drive is capped at it); left out, 1.25 hydraulics.pn", true});
    b.push_back({t, "relief_pressure_b", &cyl.relief_pressure_b,
        "rod-side relief setting (both models; the paper's drive is capped at it); left out, 1.25 hydraulics.pn", true});
    b.push_back({t, "pressure_limit", &cyl.pressure_limit,
        "largest |working pressure| the cylinder may hold statically, the rating of the load charts"});
    b.push_back({t, "leakage", &cyl.leakage,
        "compressible model: internal leakage A -> B per pressure difference"});
    b.push_back({t, "spool_time_constant", &cyl.spool_time_constant,
        "compressible model: first-order lag of the spool, 0 = none"});
    b.push_back({t, "deadband", &cyl.deadband,
        "overlap of the spool, a fraction of its travel in [0, 1): an opening with |opening| <= deadband "
        "is closed; 0 = none"});
    b.push_back({t, "viscous_friction", &cyl.viscous_friction,
        "compressible model: c_v, friction per rod speed"});
    b.push_back({t, "coulomb_friction", &cyl.coulomb_friction, "compressible model: F_c, Coulomb friction"});
    b.push_back({t, "static_friction", &cyl.static_friction,
        "compressible model: F_s, breakaway force of the Stribeck law, 0 = no peak"});
  }
  const std::vector<Binding> rest{
      {"initial", "alpha", &i.alpha, "angle of the first section from the x axis"},
      {"initial", "beta", &i.beta, "angle of the second section from the x axis"},
      {"initial", "u3", &i.u3, "telescope extension U3"},
      {"initial", "nu", &i.nu, "rope angle from the vertical"},
      {"initial", "alpha_dot", &i.alpha_dot, "rate of alpha"},
      {"initial", "beta_dot", &i.beta_dot, "rate of beta"},
      {"initial", "u3_dot", &i.u3_dot, "rate of u3"},
      {"initial", "nu_dot", &i.nu_dot, "rate of nu"},
      {"solver", "t_end", &o.t_end, "end of the run"},
      {"solver", "rtol", &o.rtol, "CVODE relative tolerance"},
      {"solver", "atol", &o.atol, "CVODE absolute tolerance, every state"},
      {"solver", "output_dt", &o.output_dt, "spacing of the trajectory samples"},
      {"solver", "max_steps", &o.max_steps, "CVODE steps allowed between two outputs"},
      {"solver", "max_samples", &o.max_samples, "largest number of trajectory rows a run may produce"},
  };
  b.insert(b.end(), rest.begin(), rest.end());
  // closed-loop control, docs/CONTROL.md §5 (written only when a law is set)
  ControlSettings& k = s.control;
  const std::vector<Binding> control{
      {"control", "law", &k.law,
          "closed-loop law driving the valves; \"none\" leaves them to their spool schedules "
          "(docs/CONTROL.md)"},
      {"control", "period", &k.period, "T, control period: the law is called at t = k T"},
      {"control", "ramp", &k.ramp,
          "ramp of each command from the present opening, 0 = a step; at most period"},
      {"control", "target", &k.target, "law joint: alpha, beta, u3 to reach"},
      {"control", "kp", &k.kp, "law joint: proportional gains on alpha, gamma, u3"},
      {"control", "ki", &k.ki, "law joint: integral gains"},
      {"control", "anti_windup", &k.anti_windup,
          "law joint: true stops an integral while its valve saturates"},
      {"control", "path", &k.path,
          "law tip: the tip path [[t, x, y], ...], linear between points, held after the last"},
      {"control", "tip_kp", &k.tip_kp, "law tip: K, feedback on the tip error"},
      {"control", "weights", &k.weights, "law tip: w_alpha, w_beta, w_u3, relative cost of each joint rate"},
      {"control", "damping", &k.damping, "law tip: lambda of the damped inverse"},
      {"control", "sway_damping", &k.sway_damping,
          "either law: true adds sway damping through the tip speed"},
      {"control", "sway_gain", &k.sway_gain, "either law: k_nu, tip speed l3 k_nu sin(nu) along x"},
      {"control", "sway_rate_gain", &k.sway_rate_gain,
          "either law: k_nu_dot, tip speed l3 k_nu_dot nu_dot along x"},
      {"control", "settle_tolerance", &k.settle_tolerance,
          "band of the settling_time measure: tip distance (tip) or each coordinate's (joint)"},
  };
  b.insert(b.end(), control.begin(), control.end());
  return b;
}

const Binding* find_binding(const std::vector<Binding>& all, std::string_view table,
                            std::string_view key) {
  for (const Binding& b : all)
    if (b.table == table && b.key == key) return &b;
  return nullptr;
}

// "l1, l2, ..." for a message about an unknown key
std::string known_keys(const std::vector<Binding>& all, const std::string& table) {
  std::string list;
  for (const Binding& b : all) {
    if (b.table != table) continue;
    if (!list.empty()) list += ", ";
    list += b.key;
  }
  if (table.empty()) {
    list = "format_version, " + list;
    for (const std::string& t : table_names()) list += ", [" + t + "]";
  }
  return list;
}

// ---------------------------------------------------------------------------------------
// reading values out of the document

const char* direction_name(Direction d) { return d == Direction::extend ? "extend" : "retract"; }

// where values came from: the file, or the overrides for the keys an override replaced
class Provenance {
 public:
  explicit Provenance(std::string source) : source_(std::move(source)) {}

  void set_override(const std::string& dotted, const std::string& raw) { raw_[dotted] = raw; }
  bool overridden(const std::string& dotted) const { return raw_.count(dotted) > 0; }

  // the error for a bad value at a dotted key
  InputError error(const std::string& dotted, const toml::node* n,
                   const std::string& problem) const {
    auto it = raw_.find(dotted);
    if (it != raw_.end()) return InputError(kOverrideSource, dotted, it->second, problem);
    return InputError(source_, dotted, n ? node_text(*n) : "", problem);
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::string, std::string> raw_;
};

double read_number(const toml::node& n, const std::string& dotted, const Provenance& where) {
  double x;
  if (const auto* f = n.as_floating_point())
    x = f->get();
  else if (const auto* i = n.as_integer())
    x = static_cast<double>(i->get());  // integers are accepted where floats are expected
  else
    throw where.error(dotted, &n, "expected a number");
  if (!std::isfinite(x)) throw where.error(dotted, &n, "expected a finite number");
  return x;
}

long read_integer(const toml::node& n, const std::string& dotted, const Provenance& where) {
  const auto* i = n.as_integer();
  if (!i) throw where.error(dotted, &n, "expected an integer");
  return static_cast<long>(i->get());
}

SpoolSchedule read_spool(const toml::node& n, const std::string& dotted,
                         const Provenance& where) {
  const char* shape = "expected an array of [time, opening] pairs, e.g. [[0.0, 0.0], [0.1, 1.0]]";
  const auto* points = n.as_array();
  if (!points) throw where.error(dotted, &n, shape);
  if (points->empty()) throw where.error(dotted, &n, "expected at least one [time, opening] pair");
  SpoolSchedule spool;
  spool.points.clear();
  for (const toml::node& p : *points) {
    const auto* pair = p.as_array();
    if (!pair || pair->size() != 2) throw where.error(dotted, &n, shape);
    spool.points.push_back({read_number(*pair->get(0), dotted, where),
                            read_number(*pair->get(1), dotted, where)});
  }
  return spool;
}

// `[a, b, c]`: three numbers (a control target, gains, weights)
std::array<double, 3> read_triple(const toml::node& n, const std::string& dotted,
                                  const Provenance& where) {
  const auto* a = n.as_array();
  if (!a || a->size() != 3) throw where.error(dotted, &n, "expected an array of three numbers");
  return {read_number(*a->get(0), dotted, where), read_number(*a->get(1), dotted, where),
          read_number(*a->get(2), dotted, where)};
}

// `[[t, x, y], ...]`: a tip path
std::vector<PathPoint> read_path(const toml::node& n, const std::string& dotted,
                                 const Provenance& where) {
  const char* shape = "expected an array of [t, x, y] points, e.g. [[0.0, 5.0, 1.0], [5.0, 6.0, 1.0]]";
  const auto* points = n.as_array();
  if (!points) throw where.error(dotted, &n, shape);
  std::vector<PathPoint> path;
  for (const toml::node& p : *points) {
    const auto* a = p.as_array();
    if (!a || a->size() != 3) throw where.error(dotted, &n, shape);
    path.push_back({read_number(*a->get(0), dotted, where), read_number(*a->get(1), dotted, where),
                    read_number(*a->get(2), dotted, where)});
  }
  return path;
}

// "none" | "joint" | "tip"
ControlLaw read_law(const toml::node& n, const std::string& dotted, const Provenance& where) {
  const auto* text = n.as_string();
  for (ControlLaw law : {ControlLaw::none, ControlLaw::joint, ControlLaw::tip})
    if (text && text->get() == to_string(law)) return law;
  throw where.error(dotted, &n, "expected \"none\", \"joint\" or \"tip\"");
}

// stores the value of node `n` into the field of binding `b`
void read_binding(const Binding& b, const toml::node& n, const Provenance& where) {
  const std::string dotted = b.dotted();
  std::visit(
      [&](auto* field) {
        using Field = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, double>) {
          *field = read_number(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, long>) {
          *field = read_integer(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, std::string>) {
          const auto* text = n.as_string();
          if (!text) throw where.error(dotted, &n, "expected a string");
          *field = text->get();
        } else if constexpr (std::is_same_v<Field, Direction>) {
          const auto* text = n.as_string();
          if (text && text->get() == "extend")
            *field = Direction::extend;
          else if (text && text->get() == "retract")
            *field = Direction::retract;
          else
            throw where.error(dotted, &n, "expected \"extend\" or \"retract\"");
        } else if constexpr (kNamedEnum<Field>) {
          const auto* text = n.as_string();
          if (!text) throw where.error(dotted, &n, "expected a string");
          if (!from_string(text->get(), *field)) throw where.error(dotted, &n, choices(*field));
        } else if constexpr (std::is_same_v<Field, bool>) {
          const auto* flag = n.as_boolean();
          if (!flag) throw where.error(dotted, &n, "expected true or false");
          *field = flag->get();
        } else if constexpr (std::is_same_v<Field, ControlLaw>) {
          *field = read_law(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, std::array<double, 3>>) {
          *field = read_triple(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
          *field = read_path(n, dotted, where);
        } else {
          *field = read_spool(n, dotted, where);
        }
      },
      b.target);
}

// ---------------------------------------------------------------------------------------
// document to Scenario

// the keys that follow others when not given (the bindings marked `follows`)
void fill_followers(Scenario& s, const std::set<std::string>& given) {
  // inertias not given follow the slender-rod formulas of the resolved values
  Crane& c = s.crane;
  const SlenderRodInertias rod = slender_rod_inertias(c.l1, c.l2, c.m1, c.m2, c.m3);
  if (!given.count("crane.J1")) c.J1 = rod.J1;
  if (!given.count("crane.J2")) c.J2 = rod.J2;
  if (!given.count("crane.J3")) c.J3 = rod.J3;
  // relief settings not given follow the supply pressure in use
  for (std::size_t k = 0; k < c.cylinders.size(); ++k) {
    const std::string t = "cylinder" + std::to_string(k + 1);
    if (!given.count(t + ".relief_pressure_a")) c.cylinders[k].relief_pressure_a = kReliefFactor * c.hydraulics.pn;
    if (!given.count(t + ".relief_pressure_b")) c.cylinders[k].relief_pressure_b = kReliefFactor * c.hydraulics.pn;
  }
}

Scenario convert(const toml::table& doc, const Provenance& where, std::string_view extra_table) {
  Scenario s;
  const std::vector<Binding> all = bindings(s);
  std::set<std::string> given;

  // top level: the format version, the name and the known tables
  for (const auto& [k, node] : doc) {
    const std::string key(k.str());
    if (key == "format_version") {
      const auto* v = node.as_integer();
      if (!v || v->get() != kFormatVersion)
        throw where.error(key, &node, "unsupported format_version (this jibsim reads 1)");
      continue;
    }
    if (const Binding* b = find_binding(all, "", key)) {
      read_binding(*b, node, where);
      continue;
    }
    if (!extra_table.empty() && key == extra_table) continue;  // the caller's table
    const bool known_table =
        std::find(table_names().begin(), table_names().end(), key) != table_names().end();
    if (!known_table) {
      std::string known = known_keys(all, "");
      if (!extra_table.empty()) known += ", [" + std::string(extra_table) + "]";
      if (node.is_table()) throw where.error(key, nullptr, "unknown table (known: " + known + ")");
      throw where.error(key, &node, "unknown key (known: " + known + ")");
    }
    const auto* table = node.as_table();
    if (!table) throw where.error(key, &node, "expected a table [" + key + "]");

    // inside a table: only the keys of its bindings
    for (const auto& [sub, value] : *table) {
      const std::string dotted = key + "." + std::string(sub.str());
      const Binding* b = find_binding(all, key, sub.str());
      if (!b)
        throw where.error(dotted, value.is_table() ? nullptr : &value,
                          "unknown key (known in [" + key + "]: " + known_keys(all, key) + ")");
      read_binding(*b, value, where);
      given.insert(dotted);
    }
  }

  fill_followers(s, given);
  return s;
}

// ---------------------------------------------------------------------------------------
// overrides ("key=value" laid over the file)

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

// true when `text` is well-formed UTF-8 (shortest forms, no surrogates, at most U+10FFFF)
bool valid_utf8(std::string_view text) {
  std::size_t k = 0;
  while (k < text.size()) {
    const auto byte = [&](std::size_t j) { return static_cast<unsigned char>(text[j]); };
    const unsigned char b = byte(k);
    std::size_t extra;
    std::uint32_t code;
    if (b < 0x80) { ++k; continue; }
    if ((b & 0xE0) == 0xC0) extra = 1, code = b & 0x1F;
    else if ((b & 0xF0) == 0xE0) extra = 2, code = b & 0x0F;
    else if ((b & 0xF8) == 0xF0) extra = 3, code = b & 0x07;
    else return false;
    if (extra >= text.size() - k) return false;  // cut short
    for (std::size_t j = 1; j <= extra; ++j) {
      if ((byte(k + j) & 0xC0) != 0x80) return false;
      code = (code << 6) | (byte(k + j) & 0x3F);
    }
    static constexpr std::uint32_t kSmallest[4] = {0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[extra] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF))
      return false;
    k += extra + 1;
  }
  return true;
}

// the text with control characters and bytes outside ASCII as \xNN, for a message
std::string printable(std::string_view text) {
  std::string out;
  for (const char ch : text) {
    const auto b = static_cast<unsigned char>(ch);
    if (b < 0x20 || b >= 0x7F)
      out += fmt::format("\\x{:02X}", b);
    else
      out += ch;
  }
  if (out.size() > kMaxValueText) out = out.substr(0, kMaxValueText) + "...";
  return out;
}

// puts one "key=value" into the document; records the key as coming from an override
void apply_override(toml::table& doc, const std::string& text, Provenance& where) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(kOverrideSource, text, "", "expected key=value, e.g. initial.nu=0.3");
  const std::string dotted = trim(std::string_view(text).substr(0, eq));
  const std::string raw = trim(std::string_view(text).substr(eq + 1));

  // the key must be one of the format (a table.key, or the top-level name)
  Scenario scratch;
  const std::vector<Binding> all = bindings(scratch);
  const auto dot = dotted.find('.');
  const std::string table = dot == std::string::npos ? "" : dotted.substr(0, dot);
  const std::string key = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
  if (dotted.empty() || !find_binding(all, table, key))
    throw InputError(kOverrideSource, dotted, raw, "unknown key");

  // the value is a TOML value when it parses as one, else a bare string
  std::optional<toml::table> parsed;
  if (raw.find_first_of("\r\n") == std::string::npos) {
    check_toml_shape(raw, kOverrideSource);  // a dotted key in an inline table, before toml++ recurses
    try {
      parsed = toml::parse(std::string_view("v = " + raw), std::string_view(kOverrideSource));
      if (parsed->size() != 1 || !parsed->get("v")) parsed.reset();
    } catch (const toml::parse_error&) {
      parsed.reset();  // not a TOML value: taken as a string below
    }
  }

  // into the document, creating the table when the file does not have it
  toml::table* target = &doc;
  if (!table.empty()) {
    toml::node* existing = doc.get(table);
    if (!existing) existing = &doc.insert(table, toml::table{}).first->second;
    target = existing->as_table();
    if (!target) throw where.error(table, existing, "expected a table [" + table + "]");
  }
  if (parsed) {
    target->insert_or_assign(key, std::move(*parsed->get("v")));
  } else {
    // a bare string ends up in summary.json and in resolved TOML: text only
    if (!valid_utf8(raw))
      throw InputError(kOverrideSource, dotted, printable(raw), "the value is not valid UTF-8 text");
    target->insert_or_assign(key, raw);
  }
  where.set_override(dotted, raw);
}

// ---------------------------------------------------------------------------------------
// writing

}  // namespace

// a float that reads back exactly (shortest round-trip form) and stays a TOML float
std::string toml_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::string text = fmt::format("{}", x);
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

std::string toml_string(const std::string& text) {
  std::ostringstream os;
  os << toml::value<std::string>(text);
  return os.str();
}

// a value as the user wrote it, short enough for a message
std::string node_text(const toml::node& n) {
  if (n.is_table()) return "{...}";
  std::ostringstream os;
  n.visit([&os](const auto& concrete) { os << concrete; });
  std::string text = os.str();
  if (text.size() > kMaxValueText) text = text.substr(0, kMaxValueText) + "...";
  return text;
}


namespace {

std::string toml_value(const Binding& b) {
  return std::visit(
      [](auto* field) -> std::string {
        using Field = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, double>) {
          return toml_number(*field);
        } else if constexpr (std::is_same_v<Field, long>) {
          return std::to_string(*field);
        } else if constexpr (std::is_same_v<Field, std::string>) {
          return toml_string(*field);
        } else if constexpr (std::is_same_v<Field, Direction>) {
          return toml_string(direction_name(*field));
        } else if constexpr (kNamedEnum<Field>) {
          return toml_string(to_string(*field));
        } else if constexpr (std::is_same_v<Field, bool>) {
          return *field ? "true" : "false";
        } else if constexpr (std::is_same_v<Field, ControlLaw>) {
          return toml_string(to_string(*field));
        } else if constexpr (std::is_same_v<Field, std::array<double, 3>>) {
          return fmt::format("[{}, {}, {}]", toml_number((*field)[0]), toml_number((*field)[1]),
                             toml_number((*field)[2]));
        } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
          std::string out = "[";
          for (std::size_t k = 0; k < field->size(); ++k)
            out += fmt::format("{}[{}, {}, {}]", k ? ", " : "", toml_number((*field)[k].t),
                               toml_number((*field)[k].x), toml_number((*field)[k].y));
          return out + "]";
        } else {
          std::string out = "[";
          for (std::size_t k = 0; k < field->points.size(); ++k) {
            if (k) out += ", ";
            out += fmt::format("[{}, {}]", toml_number(field->points[k].t),
                               toml_number(field->points[k].opening));
          }
          return out + "]";
        }
      },
      b.target);
}

// the keys plausible_range() knows for the numbers of a binding (numeric_keys): the key
// itself, its three elements, or the fields of a list's first point; none for text,
// names and flags
std::vector<std::string> element_keys(const Binding& b) {
  const std::string d = b.dotted();
  std::vector<std::string> keys;
  for (const std::string& k : numeric_keys())
    if (k.rfind(d, 0) == 0 && (k.size() == d.size() || k[d.size()] == '[')) keys.push_back(k);
  return keys;
}

// one text per element, or the one text all elements share: "m", "rad, rad, m"
std::string joined_or_shared(const std::vector<std::string>& parts) {
  if (parts.empty()) return {};
  if (std::all_of(parts.begin(), parts.end(), [&](const std::string& p) { return p == parts[0]; }))
    return parts[0];
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

// the unit of a binding's value as plausible_ranges.cpp gives it, or the names it takes
std::string unit_text(const Binding& b) {
  std::vector<std::string> units;
  for (const std::string& k : element_keys(b))
    if (const PlausibleRange* r = plausible_range(k)) units.emplace_back(r->unit);
  if (!units.empty()) return joined_or_shared(units);
  return std::visit(
      [](auto* field) -> std::string {
        using Field = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, Direction>) return "\"extend\" or \"retract\"";
        else if constexpr (kNamedEnum<Field>) return std::string(choices(*field)).substr(std::string("must be ").size());
        else if constexpr (std::is_same_v<Field, ControlLaw>) return "\"none\", \"joint\" or \"tip\"";
        else if constexpr (std::is_same_v<Field, bool>) return "true or false";
        else return "text";
      },
      b.target);
}

// "lo to hi" of each element's plausible range, or the one range all share
std::string range_text(const Binding& b) {
  std::vector<std::string> ranges;
  for (const std::string& k : element_keys(b))
    if (const PlausibleRange* r = plausible_range(k))
      ranges.push_back(bound_text(r->lo) + " to " + bound_text(r->hi));
  return joined_or_shared(ranges);
}

// `text` as comment lines of at most kTemplateWidth characters, broken at spaces
std::string comment_lines(const std::string& text) {
  constexpr std::size_t kTemplateWidth = 96;  // [characters]
  std::string out, line = "#";
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (line.size() > 2 && line.size() + 1 + w.size() > kTemplateWidth) out += line + "\n", line = "#  ";
    line += " " + w;
  }
  return out + line + "\n";
}

// a number as an engineer writes it, 20.0e6 rather than 20000000.0: the shortest digits
// that read back exactly (as toml_number), the exponent a multiple of three
std::string engineering_number(double x) {
  const double a = std::abs(x);
  if (!std::isfinite(x) || a == 0.0 || (a >= 1e-3 && a < 1e5)) return toml_number(x);
  // "d.ddde-07" -> the digits and the exponent
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, a, std::chars_format::scientific);
  const std::string sci(buf, r.ptr);
  const std::size_t e_at = sci.find('e');
  std::string digits = sci.substr(0, e_at);
  digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
  const int e = std::stoi(sci.substr(e_at + 1));
  // the point moved right by e mod 3
  const int e3 = 3 * static_cast<int>(std::floor(e / 3.0));
  const std::size_t lead = static_cast<std::size_t>(e - e3) + 1;
  if (digits.size() < lead + 1) digits.append(lead + 1 - digits.size(), '0');
  return fmt::format("{}{}.{}e{}", x < 0 ? "-" : "", digits.substr(0, lead), digits.substr(lead), e3);
}

// the value of a binding as the template writes it: as to_toml, numbers as engineers do
std::string template_value(const Binding& b) {
  if (const auto* x = std::get_if<double*>(&b.target)) return engineering_number(**x);
  return toml_value(b);
}

nlohmann::json json_value(const Binding& b) {
  return std::visit(
      [](auto* field) -> nlohmann::json {
        using Field = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, double>) {
          return json_number(*field);
        } else if constexpr (std::is_same_v<Field, long>) {
          return *field;
        } else if constexpr (std::is_same_v<Field, std::string>) {
          return *field;
        } else if constexpr (std::is_same_v<Field, Direction>) {
          return direction_name(*field);
        } else if constexpr (kNamedEnum<Field>) {
          return to_string(*field);
        } else if constexpr (std::is_same_v<Field, bool>) {
          return *field;
        } else if constexpr (std::is_same_v<Field, ControlLaw>) {
          return to_string(*field);
        } else if constexpr (std::is_same_v<Field, std::array<double, 3>>) {
          return {json_number((*field)[0]), json_number((*field)[1]), json_number((*field)[2])};
        } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
          nlohmann::json points = nlohmann::json::array();
          for (const PathPoint& p : *field)
            points.push_back({json_number(p.t), json_number(p.x), json_number(p.y)});
          return points;
        } else {
          nlohmann::json points = nlohmann::json::array();
          for (const SpoolPoint& p : field->points)
            points.push_back({json_number(p.t), json_number(p.opening)});
          return points;
        }
      },
      b.target);
}

// false when the text is only whitespace, comments and a UTF-8 byte-order mark: such a
// file is refused like an empty one rather than read as the paper's scenario
bool holds_toml_content(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  bool comment = false;
  for (const char c : text) {
    if (c == '\n') comment = false;
    else if (c == '#') comment = true;
    else if (!comment && c != ' ' && c != '\t' && c != '\r') return true;
  }
  return false;
}

}  // namespace

// ---------------------------------------------------------------------------------------

namespace {

// the text as a document, reporting syntax errors with their position (keys bounded
// first: toml_shape.hpp)
toml::table parse_document(std::string_view toml_text, const std::string& source) {
  check_toml_shape(toml_text, source);
  try {
    return toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw InputError(source, "(syntax)", "",
                     fmt::format("TOML syntax error at line {}, column {}: {}", at.line, at.column,
                                 e.description()));
  }
}

// the document with its overrides in place to a checked Scenario
Scenario resolve(const toml::table& doc, const Provenance& where, std::string_view extra_table) {
  Scenario s = convert(doc, where, extra_table);

  // physical checks; a bad value that came from an override is reported as such
  try {
    validate(s, where.source());
  } catch (const InputError& e) {
    // "cylinder1.spool[2]" is a point of the key "cylinder1.spool"
    const std::string key = e.key().substr(0, e.key().find('['));
    if (where.overridden(key)) throw InputError(kOverrideSource, e.key(), e.value(), e.problem());
    throw;
  }
  return s;
}

}  // namespace

Scenario parse_scenario(std::string_view toml_text, const std::string& source,
                        const std::vector<std::string>& overrides, std::string_view extra_table) {
  toml::table doc = parse_document(toml_text, source);
  // overrides go into the document, so that they meet the same checks
  Provenance where(source);
  for (const std::string& text : overrides) apply_override(doc, text, where);
  return resolve(doc, where, extra_table);
}

struct ScenarioDocument::Impl {
  toml::table doc;   ///< the text parsed, the first overrides in place
  Provenance where;  ///< the source, and the keys those overrides set
};

ScenarioDocument::ScenarioDocument(std::string_view toml_text, const std::string& source,
                                   const std::vector<std::string>& overrides) {
  auto impl = std::make_unique<Impl>(Impl{parse_document(toml_text, source), Provenance(source)});
  for (const std::string& text : overrides) apply_override(impl->doc, text, impl->where);
  impl_ = std::move(impl);
}

ScenarioDocument::ScenarioDocument(ScenarioDocument&&) noexcept = default;
ScenarioDocument& ScenarioDocument::operator=(ScenarioDocument&&) noexcept = default;
ScenarioDocument::~ScenarioDocument() = default;

Scenario ScenarioDocument::scenario(const std::vector<std::string>& more, std::string_view extra_table) const {
  // a copy of the document for these overrides: the parsed one stays as it is
  toml::table doc = impl_->doc;
  Provenance where = impl_->where;
  for (const std::string& text : more) apply_override(doc, text, where);
  return resolve(doc, where, extra_table);
}

std::string read_input_file(const std::string& path) {
  namespace fs = std::filesystem;

  // only a regular file of sensible size
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)  // a symlink loop, "file.toml/"
    throw InputError(path, "", "", "cannot be opened: " + ec.message());
  if (!fs::exists(status)) throw InputError(path, "", "", "no such file");
  if (!fs::is_regular_file(status)) throw InputError(path, "", "", "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "", "", "cannot read the file size: " + ec.message());
  if (size > kMaxFileBytes)
    throw InputError(path, "", "",
                     fmt::format("file too large ({} bytes; a scenario is at most {} bytes)", size,
                                 kMaxFileBytes));

  // read it, never more than the limit even if it grows meanwhile
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "", "cannot open the file for reading");
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw InputError(path, "", "", "read error");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) throw InputError(path, "", "", "file too large");

  // text only
  if (text.empty()) throw InputError(path, "", "", "file is empty");
  if (text.find('\0') != std::string::npos)
    throw InputError(path, "", "", "binary file (contains NUL bytes), expected a TOML scenario");
  if (!holds_toml_content(text))
    throw InputError(path, "", "", "file holds no key (only whitespace, comments or a byte-order mark)");
  return text;
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scenario(read_input_file(path), path, overrides);
}

std::string to_toml(const Scenario& s) {
  Scenario copy = s;
  const std::vector<Binding> all = bindings(copy);

  // top level first, then one block per table in the order of table_names()
  std::string out = "# resolved scenario written by jibsim " JIBSIM_VERSION " (SI units)\n";
  out += fmt::format("format_version = {}\n", kFormatVersion);
  for (const Binding& b : all)
    if (b.table.empty()) out += b.key + " = " + toml_value(b) + "\n";
  for (const std::string& table : table_names()) {
    if (table == "control" && !s.control.enabled()) continue;  // open loop: no [control]
    out += "\n[" + table + "]\n";
    for (const Binding& b : all)
      if (b.table == table) out += b.key + " = " + toml_value(b) + "\n";
  }
  return out;
}

void for_each_number(const Scenario& s, const std::function<void(const std::string& key, double value)>& f) {
  // the bindings only read here: they point into a Scenario they never write
  for (const Binding& b : bindings(const_cast<Scenario&>(s))) {
    const std::string d = b.dotted();
    std::visit(
        [&](auto* field) {
          using Field = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<Field, double>) {
            f(d, *field);
          } else if constexpr (std::is_same_v<Field, long>) {
            f(d, static_cast<double>(*field));
          } else if constexpr (std::is_same_v<Field, std::array<double, 3>>) {
            for (int i = 0; i < 3; ++i) f(fmt::format("{}[{}]", d, i), (*field)[i]);
          } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
            for (std::size_t k = 0; k < field->size(); ++k) {
              const PathPoint& p = (*field)[k];
              for (const auto& [name, v] : {std::pair{"t", p.t}, {"x", p.x}, {"y", p.y}})
                f(fmt::format("{}[{}].{}", d, k, name), v);
            }
          } else if constexpr (std::is_same_v<Field, SpoolSchedule>) {
            for (std::size_t k = 0; k < field->points.size(); ++k) {
              const SpoolPoint& p = field->points[k];
              for (const auto& [name, v] : {std::pair{"t", p.t}, {"opening", p.opening}})
                f(fmt::format("{}[{}].{}", d, k, name), v);
            }
          }
        },
        b.target);
  }
}

Scenario with_numbers(const Scenario& s, const std::vector<std::pair<std::string, double>>& values,
                      const std::string& source) {
  // the followers that hold the value they follow in `s` count as not given
  Scenario followed = s;
  fill_followers(followed, {});
  Scenario out = s;
  const std::vector<Binding> all = bindings(out);
  const std::vector<Binding> derived = bindings(followed);
  std::set<std::string> given;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k].follows && toml_value(all[k]) != toml_value(derived[k])) given.insert(all[k].dotted());

  // each number through its binding
  for (const auto& [key, value] : values) {
    const auto dot = key.find('.');
    const Binding* b = dot == std::string::npos ? nullptr : find_binding(all, key.substr(0, dot), key.substr(dot + 1));
    double* number = nullptr;
    if (b)
      if (double* const* field = std::get_if<double*>(&b->target)) number = *field;
    if (!number) throw InputError(source, key, fmt::format("{}", value), "not a number of the scenario format");
    *number = value;
    if (b->follows) given.insert(key);
  }
  fill_followers(out, given);
  validate(out, source);
  return out;
}

std::vector<std::string> numeric_keys() {
  // a scenario whose every list has one point: each of its numbers once
  Scenario one;
  one.control.path.assign(1, PathPoint{});
  for (Cylinder& c : one.crane.cylinders) c.spool.points.resize(1);
  std::vector<std::string> keys;
  for_each_number(one, [&](const std::string& key, double) { keys.push_back(key); });
  return keys;
}

std::vector<std::string> scenario_keys() {
  Scenario scratch;
  std::vector<std::string> keys;
  for (const Binding& b : bindings(scratch)) keys.push_back(b.dotted());
  return keys;
}

std::string scenario_template(const Scenario& example) {
  Scenario copy = example;
  const std::vector<Binding> all = bindings(copy);
  // the values the keys marked `follows` take when they are left out
  Scenario followed = example;
  fill_followers(followed, {});
  const std::vector<Binding> derived = bindings(followed);

  // what the file is and how to use it
  std::string out = fmt::format(
      "# {0}.toml - a scenario of a crane of your own (written by `jibsim new`, jibsim " JIBSIM_VERSION ").\n"
      "#\n"
      "# Every key of the format is here, with its meaning, its unit and its plausible range\n"
      "# (docs/RANGES.md) in the comment above it. The values are the paper's case\n"
      "# (scenarios/paper2020.toml): as written, this file runs the paper's crane. Change what\n"
      "# differs for yours; a key you delete takes the paper's value. SI units throughout\n"
      "# (m, kg, s, rad, Pa, m^2, m^3/s); symbols and equation numbers as in docs/MODEL.md.\n"
      "# Keys written as comments follow other keys while they stay comments.\n"
      "#\n"
      "# Next: `jibsim run {0}.toml` checks and runs it; `jibsim calibrate {0}.toml --target ...`\n"
      "# finds the valve flows qmax that give your crane's speeds.\n\n"
      "format_version = {1}\n",
      copy.name, kFormatVersion);

  // one block per table, a comment over each key: the meaning with the unit after its
  // first clause, then the plausible range
  const auto write_key = [&](const Binding& b, const Binding& d) {
    std::string text = b.meaning;
    const std::string unit = unit_text(b);
    if (!unit.empty()) text.insert(std::min(text.find(';'), text.size()), " [" + unit + "]");
    const std::string range = range_text(b);
    if (!range.empty()) text += "; plausible " + range;
    out += comment_lines(text);
    const bool as_comment = b.follows && toml_value(b) == toml_value(d);
    out += (as_comment ? "# " : "") + b.key + " = " + template_value(b) + "\n";
  };
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k].table.empty()) write_key(all[k], derived[k]);
  for (const TableInfo& t : kTables) {
    out += fmt::format("\n[{}]  # {}\n", t.name, t.meaning);
    for (std::size_t k = 0; k < all.size(); ++k)
      if (all[k].table == t.name) write_key(all[k], derived[k]);
  }
  return out;
}

nlohmann::json to_json(const Scenario& s) {
  Scenario copy = s;
  const std::vector<Binding> all = bindings(copy);
  nlohmann::json j;
  j["format_version"] = kFormatVersion;
  for (const Binding& b : all) {
    if (b.table == "control" && !s.control.enabled()) continue;  // open loop: no [control]
    if (b.table.empty())
      j[b.key] = json_value(b);
    else
      j[b.table][b.key] = json_value(b);
  }
  return j;
}

}  // namespace jibsim::io
