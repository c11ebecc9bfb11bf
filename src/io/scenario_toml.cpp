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

#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/model/plausible_ranges.hpp"
#include "jibsim/model/scenario_keys.hpp"
#include "io/toml_shape.hpp"
#include "io/toml_text.hpp"

namespace jibsim::io {

namespace {

constexpr long kFormatVersion = 1;
constexpr std::uintmax_t kMaxFileBytes = 1024 * 1024;  // larger files are refused [bytes]
constexpr std::size_t kMaxValueText = 80;              // longest value quoted in a message

// ---------------------------------------------------------------------------------------
// the kinds of the table of scenario keys (model/scenario_keys.hpp)

// the enums with names of their own (crane.hpp's to_string / from_string)
template <class T>
constexpr bool kNamedEnum = std::is_same_v<T, HydraulicsModel> || std::is_same_v<T, ValveLaw> ||
                            std::is_same_v<T, Supply> || std::is_same_v<T, Compensation> ||
                            std::is_same_v<T, HoldingChamber> || std::is_same_v<T, TargetCoordinate>;

// what an unknown name of such an enum is told
const char* choices(HydraulicsModel) { return "must be \"paper\" or \"compressible\""; }
const char* choices(ValveLaw) { return "must be \"orifice\" or \"paper\""; }
const char* choices(Supply) { return "must be \"constant_pressure\" or \"load_sensing\""; }
const char* choices(Compensation) { return "must be \"pre\" or \"post\""; }
const char* choices(HoldingChamber) { return "must be \"a\" or \"b\""; }
const char* choices(TargetCoordinate) {
  return "must be one of \"alpha\", \"beta\", \"u3\", \"u1\", \"u2\" (or \"\" for none)";
}

// ---------------------------------------------------------------------------------------
// reading values out of the document

// where values came from: the file, or the overrides for the keys an override replaced
class Provenance {
 public:
  explicit Provenance(std::string source) : source_(std::move(source)) {}

  void set_override(const std::string& dotted, const std::string& raw) { raw_[dotted] = raw; }
  bool overridden(const std::string& dotted) const { return raw_.count(dotted) > 0; }

  // the error for a bad value at a dotted key, or at an element of one
  // ("control.path[1].x": the element's own value, from the override of the whole array)
  InputError error(const std::string& dotted, const toml::node* n,
                   const std::string& problem) const {
    const std::string whole = dotted.substr(0, dotted.find('['));
    auto it = raw_.find(whole);
    if (it != raw_.end())
      return InputError(kOverrideSource, dotted, whole == dotted || !n ? it->second : node_text(*n), problem);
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
    const std::string at = fmt::format("{}[{}]", dotted, spool.points.size());
    spool.points.push_back({read_number(*pair->get(0), at + ".t", where),
                            read_number(*pair->get(1), at + ".opening", where)});
  }
  return spool;
}

// `[a, b, c]`: three numbers (a control target, gains, weights)
std::array<double, 3> read_triple(const toml::node& n, const std::string& dotted,
                                  const Provenance& where) {
  const auto* a = n.as_array();
  if (!a || a->size() != 3) throw where.error(dotted, &n, "expected an array of three numbers");
  return {read_number(*a->get(0), dotted + "[0]", where), read_number(*a->get(1), dotted + "[1]", where),
          read_number(*a->get(2), dotted + "[2]", where)};
}

// `[x, y, z]`: a point in space
Vec3 read_point3(const toml::node& n, const std::string& dotted, const Provenance& where) {
  const std::array<double, 3> p = read_triple(n, dotted, where);
  return {p[0], p[1], p[2]};
}

// `[[a, b, ...], ...]`: a list of points of N numbers each, the fields named `names` in
// the messages ("control.path[1].x"); anything else is refused with `shape`
template <std::size_t N>
std::vector<std::array<double, N>> read_points(const toml::node& n, const std::string& dotted, const Provenance& where,
                                               const char* shape, const std::array<const char*, N>& names) {
  const auto* points = n.as_array();
  if (!points) throw where.error(dotted, &n, shape);
  std::vector<std::array<double, N>> out;
  for (const toml::node& p : *points) {
    const auto* a = p.as_array();
    if (!a || a->size() != N) throw where.error(dotted, &n, shape);
    const std::string at = fmt::format("{}[{}]", dotted, out.size());
    std::array<double, N> v{};
    for (std::size_t i = 0; i < N; ++i) v[i] = read_number(*a->get(i), at + "." + names[i], where);
    out.push_back(v);
  }
  return out;
}

// `[[opening, fraction], ...]`: a spool's flow curve; [] is the linear metering
FlowCurve read_flow_curve(const toml::node& n, const std::string& dotted, const Provenance& where) {
  FlowCurve curve;
  for (const auto& [opening, fraction] :
       read_points<2>(n, dotted, where,
                      "expected an array of [opening, fraction] points, e.g. [[0.5, 0.3], [0.8, 0.7]], or []",
                      {"opening", "fraction"}))
    curve.points.push_back({opening, fraction});
  return curve;
}

// `[[x, y], ...]`: points of a plane
std::vector<Vec2> read_points2(const toml::node& n, const std::string& dotted, const Provenance& where) {
  std::vector<Vec2> out;
  for (const auto& [x, y] : read_points<2>(n, dotted, where,
                                           "expected an array of [x, y] points, e.g. [[-1.0, -2.0], [3.0, -1.0], "
                                           "[3.0, 1.0]]",
                                           {"x", "y"}))
    out.emplace_back(x, y);
  return out;
}

// `[a, b, c]` or `[a, b, c, d]`: the joint law's target, the slew angle last
JointTarget read_target(const toml::node& n, const std::string& dotted, const Provenance& where) {
  const auto* a = n.as_array();
  if (!a || (a->size() != 3 && a->size() != 4))
    throw where.error(dotted, &n, "expected an array of three or four numbers, [alpha, beta, u3] or [alpha, beta, u3, phi]");
  JointTarget q(read_number(*a->get(0), dotted + "[0]", where), read_number(*a->get(1), dotted + "[1]", where),
                read_number(*a->get(2), dotted + "[2]", where));
  if (a->size() == 4) q.phi = read_number(*a->get(3), dotted + "[3]", where);
  return q;
}

// `[[t, x, y], ...]` or `[[t, x, y, phi], ...]`: a tip path
std::vector<PathPoint> read_path(const toml::node& n, const std::string& dotted, const Provenance& where) {
  constexpr const char* shape =
      "expected an array of [t, x, y] or [t, x, y, phi] points, e.g. [[0.0, 5.0, 1.0], [5.0, 6.0, 1.0]]";
  const auto* points = n.as_array();
  if (!points) throw where.error(dotted, &n, shape);
  std::vector<PathPoint> path;
  for (const toml::node& p : *points) {
    const auto* a = p.as_array();
    if (!a || (a->size() != 3 && a->size() != 4)) throw where.error(dotted, &n, shape);
    const std::string at = fmt::format("{}[{}]", dotted, path.size());
    PathPoint q{read_number(*a->get(0), at + ".t", where), read_number(*a->get(1), at + ".x", where),
                read_number(*a->get(2), at + ".y", where)};
    if (a->size() == 4) q.phi = read_number(*a->get(3), at + ".phi", where);
    path.push_back(q);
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
void read_binding(const ScenarioKey& b, const toml::node& n, const Provenance& where) {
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
          if (!(text && direction_from_name(b, text->get(), *field)))
            throw where.error(dotted, &n, "expected " + direction_choices(b));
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
        } else if constexpr (std::is_same_v<Field, JointTarget>) {
          *field = read_target(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
          *field = read_path(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, Vec3>) {
          *field = read_point3(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, std::vector<Vec2>>) {
          *field = read_points2(n, dotted, where);
        } else if constexpr (std::is_same_v<Field, FlowCurve>) {
          *field = read_flow_curve(n, dotted, where);
        } else {
          *field = read_spool(n, dotted, where);
        }
      },
      b.target);
}

// ---------------------------------------------------------------------------------------
// document to Scenario


Scenario convert(const toml::table& doc, const Provenance& where, std::string_view extra_table) {
  Scenario s;
  const std::vector<ScenarioKey> all = bind_keys(s);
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
    if (const ScenarioKey* b = find_key(all, "", key)) {
      read_binding(*b, node, where);
      continue;
    }
    if (!extra_table.empty() && key == extra_table) continue;  // the caller's table
    const bool known_table =
        std::any_of(scenario_tables().begin(), scenario_tables().end(), [&](const ScenarioTable& t) { return key == t.name; });
    if (!known_table) {
      std::string known = known_keys(all, "");
      if (!extra_table.empty()) known += ", [" + std::string(extra_table) + "]";
      if (node.is_table()) throw where.error(key, nullptr, "unknown table (known: " + known + ")");
      throw where.error(key, &node, "unknown key (known: " + known + ")");
    }
    const auto* table = node.as_table();
    if (!table) throw where.error(key, &node, "expected a table [" + key + "]");
    if (key == "slewing") s.slewing.enabled = true;  // the table, even empty: the slewing crane
    if (key == "vehicle") s.vehicle.enabled = true;  // the table, even empty: the stability

    // inside a table: only the keys of its bindings
    for (const auto& [sub, value] : *table) {
      const std::string dotted = key + "." + std::string(sub.str());
      const ScenarioKey* b = find_key(all, key, sub.str());
      if (!b)
        throw where.error(dotted, value.is_table() ? nullptr : &value,
                          "unknown key (known in [" + key + "]: " + known_keys(all, key) + ")");
      read_binding(*b, value, where);
      given.insert(dotted);
    }
  }

  resolve_followers(s, given);
  for (const ScenarioKey& b : all)
    if (b.follows && given.count(b.dotted())) s.given_followers.insert(b.dotted());
  return s;
}

// ---------------------------------------------------------------------------------------
// overrides ("key=value" laid over the file)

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
  const std::vector<ScenarioKey> all = bind_keys(scratch);
  const auto dot = dotted.find('.');
  const std::string table = dot == std::string::npos ? "" : dotted.substr(0, dot);
  const std::string key = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
  if (dotted.empty() || !find_key(all, table, key))
    throw InputError(kOverrideSource, dotted, raw, "unknown key");

  // the value is a TOML value when it parses as one, as in a file (a multi-line string
  // too), else a bare string; a text that would add a key of its own is no value
  std::optional<toml::table> parsed;
  check_toml_shape(raw, kOverrideSource);  // a dotted key in an inline table, before toml++ recurses
  try {
    parsed = toml::parse(std::string_view("v = " + raw), std::string_view(kOverrideSource));
    if (parsed->size() != 1 || !parsed->get("v")) parsed.reset();
  } catch (const toml::parse_error&) {
    parsed.reset();  // not a TOML value: taken as a string below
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
  // a literal string where it holds the text as it is (no apostrophe, no control
  // character), else a basic string with escapes: any text reads back as it was
  // (text that is not UTF-8, such as a file name of any bytes, has its bytes above 0x7F
  // escaped: TOML holds UTF-8 only)
  const bool utf8 = valid_utf8(text);
  const auto plain = [utf8](char c) {
    const auto b = static_cast<unsigned char>(c);
    return c != '\'' && b >= 0x20 && b != 0x7F && (utf8 || b < 0x80);
  };
  if (std::all_of(text.begin(), text.end(), plain)) return "'" + text + "'";
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F || (!utf8 && static_cast<unsigned char>(c) > 0x7F))
          out += fmt::format("\\u{:04X}", static_cast<unsigned char>(c));
        else
          out += c;
    }
  }
  return out + "\"";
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

std::string toml_value(const ScenarioKey& b) {
  return std::visit(
      [&b](auto* field) -> std::string {
        using Field = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, double>) {
          return toml_number(*field);
        } else if constexpr (std::is_same_v<Field, long>) {
          return std::to_string(*field);
        } else if constexpr (std::is_same_v<Field, std::string>) {
          return toml_string(*field);
        } else if constexpr (std::is_same_v<Field, Direction>) {
          return toml_string(direction_name(b, *field));
        } else if constexpr (kNamedEnum<Field>) {
          return toml_string(to_string(*field));
        } else if constexpr (std::is_same_v<Field, bool>) {
          return *field ? "true" : "false";
        } else if constexpr (std::is_same_v<Field, ControlLaw>) {
          return toml_string(to_string(*field));
        } else if constexpr (std::is_same_v<Field, std::array<double, 3>>) {
          return fmt::format("[{}, {}, {}]", toml_number((*field)[0]), toml_number((*field)[1]),
                             toml_number((*field)[2]));
        } else if constexpr (std::is_same_v<Field, JointTarget>) {
          std::string out = fmt::format("[{}, {}, {}", toml_number(field->alpha), toml_number(field->beta),
                                        toml_number(field->u3));
          if (field->has_phi()) out += ", " + toml_number(field->phi);
          return out + "]";
        } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
          std::string out = "[";
          for (std::size_t k = 0; k < field->size(); ++k) {
            const PathPoint& p = (*field)[k];
            out += fmt::format("{}[{}, {}, {}", k ? ", " : "", toml_number(p.t), toml_number(p.x), toml_number(p.y));
            if (p.has_phi()) out += ", " + toml_number(p.phi);
            out += "]";
          }
          return out + "]";
        } else if constexpr (std::is_same_v<Field, Vec3>) {
          return fmt::format("[{}, {}, {}]", toml_number(field->x()), toml_number(field->y()), toml_number(field->z()));
        } else if constexpr (std::is_same_v<Field, std::vector<Vec2>>) {
          std::string out = "[";
          for (std::size_t k = 0; k < field->size(); ++k)
            out += fmt::format("{}[{}, {}]", k ? ", " : "", toml_number((*field)[k].x()), toml_number((*field)[k].y()));
          return out + "]";
        } else if constexpr (std::is_same_v<Field, FlowCurve>) {
          std::string out = "[";
          for (std::size_t k = 0; k < field->points.size(); ++k)
            out += fmt::format("{}[{}, {}]", k ? ", " : "", toml_number(field->points[k].opening),
                               toml_number(field->points[k].fraction));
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
std::vector<std::string> element_keys(const ScenarioKey& b) {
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
std::string unit_text(const ScenarioKey& b) {
  std::vector<std::string> units;
  for (const std::string& k : element_keys(b))
    if (const PlausibleRange* r = plausible_range(k)) units.emplace_back(r->unit);
  if (!units.empty()) return joined_or_shared(units);
  return std::visit(
      [&b](auto* field) -> std::string {
        using Field = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, Direction>) return direction_choices(b);
        else if constexpr (kNamedEnum<Field>) return std::string(choices(*field)).substr(std::string("must be ").size());
        else if constexpr (std::is_same_v<Field, ControlLaw>) return "\"none\", \"joint\" or \"tip\"";
        else if constexpr (std::is_same_v<Field, bool>) return "true or false";
        else return "text";
      },
      b.target);
}

// "lo to hi" of each element's plausible range, or the one range all share
std::string range_text(const ScenarioKey& b) {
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
std::string template_value(const ScenarioKey& b) {
  if (const auto* x = std::get_if<double*>(&b.target)) return engineering_number(**x);
  return toml_value(b);
}

nlohmann::json json_value(const ScenarioKey& b) {
  return std::visit(
      [&b](auto* field) -> nlohmann::json {
        using Field = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, double>) {
          return json_number(*field);
        } else if constexpr (std::is_same_v<Field, long>) {
          return *field;
        } else if constexpr (std::is_same_v<Field, std::string>) {
          return *field;
        } else if constexpr (std::is_same_v<Field, Direction>) {
          return direction_name(b, *field);
        } else if constexpr (kNamedEnum<Field>) {
          return to_string(*field);
        } else if constexpr (std::is_same_v<Field, bool>) {
          return *field;
        } else if constexpr (std::is_same_v<Field, ControlLaw>) {
          return to_string(*field);
        } else if constexpr (std::is_same_v<Field, std::array<double, 3>>) {
          return {json_number((*field)[0]), json_number((*field)[1]), json_number((*field)[2])};
        } else if constexpr (std::is_same_v<Field, JointTarget>) {
          nlohmann::json q = {json_number(field->alpha), json_number(field->beta), json_number(field->u3)};
          if (field->has_phi()) q.push_back(json_number(field->phi));
          return q;
        } else if constexpr (std::is_same_v<Field, std::vector<PathPoint>>) {
          nlohmann::json points = nlohmann::json::array();
          for (const PathPoint& p : *field) {
            nlohmann::json point = {json_number(p.t), json_number(p.x), json_number(p.y)};
            if (p.has_phi()) point.push_back(json_number(p.phi));
            points.push_back(point);
          }
          return points;
        } else if constexpr (std::is_same_v<Field, Vec3>) {
          return {json_number(field->x()), json_number(field->y()), json_number(field->z())};
        } else if constexpr (std::is_same_v<Field, std::vector<Vec2>>) {
          nlohmann::json points = nlohmann::json::array();
          for (const Vec2& p : *field) points.push_back({json_number(p.x()), json_number(p.y())});
          return points;
        } else if constexpr (std::is_same_v<Field, FlowCurve>) {
          nlohmann::json points = nlohmann::json::array();
          for (const FlowPoint& p : field->points) points.push_back({json_number(p.opening), json_number(p.fraction)});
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

  check_scenario_text(text, path);
  return text;
}

void check_scenario_text(std::string_view text, const std::string& source, std::string_view what) {
  if (text.empty()) throw InputError(source, "", "", fmt::format("{} is empty", what));
  if (text.find('\0') != std::string_view::npos)
    throw InputError(source, "", "", fmt::format("binary {} (contains NUL bytes), expected a TOML scenario", what));
  if (!holds_toml_content(text))
    throw InputError(source, "", "",
                     fmt::format("{} holds no key (only whitespace, comments or a byte-order mark)", what));
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scenario(read_input_file(path), path, overrides);
}

namespace {

// What a scenario's document holds: every value used (a resolved file), or what parses
// back to the scenario itself (every table, and a key that follows others only where it
// was given, so that it follows again).
enum class Document { resolved, restorable };

// the scenario as TOML: top level first, then one block per table in the order of
// scenario_tables()
std::string document_text(const Scenario& s, Document kind) {
  Scenario copy = s;
  const std::vector<ScenarioKey> all = bind_keys(copy);
  const auto written = [&](const ScenarioKey& b) {
    return kind == Document::resolved || !b.follows || s.given_followers.count(b.dotted());
  };
  std::string out = fmt::format("format_version = {}\n", kFormatVersion);
  for (const ScenarioKey& b : all)
    if (b.table.empty() && written(b)) out += b.key + " = " + toml_value(b) + "\n";
  for (const ScenarioTable& tab : scenario_tables()) {
    const std::string table = tab.name;
    // open loop: no [control] in a resolved file; the planar crane: no [slewing] in any
    if (kind == Document::resolved && table == "control" && !s.control.enabled()) continue;
    if (table == "slewing" && !s.slewing.enabled) continue;
    if (table == "vehicle" && !s.vehicle.enabled) continue;
    out += "\n[" + table + "]\n";
    for (const ScenarioKey& b : all)
      if (b.table == table && written(b) && (s.slewing.enabled || !b.slewing))
        out += b.key + " = " + toml_value(b) + "\n";
  }
  return out;
}

}  // namespace

std::string to_toml(const Scenario& s) {
  return "# resolved scenario written by jibsim " JIBSIM_VERSION " (SI units)\n" +
         document_text(s, Document::resolved);
}

Scenario with_override(const Scenario& s, const std::string& source, const std::string& override_text,
                       const std::set<std::string>& overridden) {
  toml::table doc = parse_document(document_text(s, Document::restorable), source);
  Provenance where(source);
  for (const std::string& key : overridden) where.set_override(key, "");
  apply_override(doc, override_text, where);
  return resolve(doc, where, {});
}


namespace {

// text safe inside a TOML comment, which ends at a line break and holds UTF-8 without
// control characters but tab: those as \xNN, and every byte above 0x7F too when the
// text is not UTF-8 (a file name may be any bytes)
std::string comment_safe(std::string_view text) {
  const bool utf8 = valid_utf8(text);
  std::string out;
  for (const char ch : text) {
    const auto b = static_cast<unsigned char>(ch);
    if ((b < 0x20 && b != '\t') || b == 0x7F || (b > 0x7F && !utf8))
      out += fmt::format("\\x{:02X}", b);
    else
      out += ch;
  }
  return out;
}

}  // namespace

std::string scenario_template(const Scenario& example) {
  Scenario copy = example;
  const std::vector<ScenarioKey> all = bind_keys(copy);
  // the values the keys marked `follows` take when they are left out
  Scenario followed = example;
  resolve_followers(followed, {});
  const std::vector<ScenarioKey> derived = bind_keys(followed);

  // what the file is and how to use it
  std::string out = fmt::format(
      "# {0}.toml - a scenario of a crane of your own (written by `jibsim new`, jibsim " JIBSIM_VERSION ").\n"
      "#\n"
      "# Every key of the format is here, with its meaning, its unit and its plausible range\n"
      "# (docs/SCENARIO.md) in the comment above it. The values are the paper's case\n"
      "# (scenarios/paper2020.toml): as written, this file runs the paper's crane. Change what\n"
      "# differs for yours; a key you delete takes the paper's value. SI units throughout\n"
      "# (m, kg, s, rad, Pa, m^2, m^3/s); symbols and equation numbers as in docs/MODEL.md.\n"
      "# Keys written as comments follow other keys while they stay comments.\n"
      "#\n"
      "# Next: `jibsim run {0}.toml` checks and runs it; `jibsim calibrate {0}.toml --target ...`\n"
      "# finds the valve flows qmax that give your crane's speeds.\n\n"
      "format_version = {1}\n",
      comment_safe(copy.name), kFormatVersion);

  // one block per table, a comment over each key: the meaning with the unit after its
  // first clause, then the plausible range
  const auto write_key = [&](const ScenarioKey& b, const ScenarioKey& d) {
    std::string text = b.meaning;
    const std::string unit = unit_text(b);
    if (!unit.empty()) text.insert(std::min(text.find(';'), text.size()), " [" + unit + "]");
    const std::string range = range_text(b);
    if (!range.empty()) text += "; plausible " + range;
    out += comment_lines(text);
    // the planar crane's file holds the slewing keys as comments, an example to uncomment
    const bool as_comment = (b.follows && toml_value(b) == toml_value(d)) || (b.slewing && !copy.slewing.enabled) ||
                            (b.vehicle && !copy.vehicle.enabled) ||
                            (b.load_sensing && !copy.crane.hydraulics.load_sensing());
    out += (as_comment ? "# " : "") + b.key + " = " + template_value(b) + "\n";
  };
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k].table.empty()) write_key(all[k], derived[k]);
  for (const ScenarioTable& t : scenario_tables()) {
    const bool slewing_example = std::string_view(t.name) == "slewing" && !copy.slewing.enabled;
    const bool vehicle_example = std::string_view(t.name) == "vehicle" && !copy.vehicle.enabled;
    out += fmt::format("\n{}[{}]  # {}\n", slewing_example || vehicle_example ? "# " : "", t.name, t.meaning);
    if (slewing_example)
      out += "# (uncomment this table, its keys and initial.phi to initial.psi_dot for the slewing crane)\n";
    if (vehicle_example) out += "# (uncomment this table and its keys, with [slewing], for the stability)\n";
    for (std::size_t k = 0; k < all.size(); ++k)
      if (all[k].table == t.name) write_key(all[k], derived[k]);
  }
  return out;
}

nlohmann::json to_json(const Scenario& s) {
  Scenario copy = s;
  const std::vector<ScenarioKey> all = bind_keys(copy);
  nlohmann::json j;
  j["format_version"] = kFormatVersion;
  for (const ScenarioKey& b : all) {
    if (b.table == "control" && !s.control.enabled()) continue;  // open loop: no [control]
    if (b.slewing && !s.slewing.enabled) continue;                 // the planar crane: no slewing keys
    if (b.vehicle && !s.vehicle.enabled) continue;                 // no [vehicle]: no vehicle keys
    if (b.load_sensing && !s.crane.hydraulics.load_sensing()) continue;  // no load-sensing keys
    if (b.table.empty())
      j[b.key] = json_value(b);
    else
      j[b.table][b.key] = json_value(b);
  }
  return j;
}

}  // namespace jibsim::io
