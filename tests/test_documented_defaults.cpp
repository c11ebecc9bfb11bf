// test_documented_defaults.cpp - every default docs/SCENARIO.md states ("The keys": one
// table per [table], the column `default`) against the value a scenario takes when its
// file leaves the key out, key by key through the table of scenario keys
// (scenario_keys.hpp, bind_keys): the text of the docs is parsed here, so the docs and
// the code are read by one test and either one changed alone fails it.
//
// A default is TOML text in backticks (for `cylinderN.` either one value for the three
// cylinders or three separated by commas, in the order 1, 2, 3); a key that follows
// others reads "left out: FORMULA", and the formula is evaluated here. Every key of the
// format must have its row, and every row a key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <toml++/toml.h>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/scenario_keys.hpp"
#include "support.hpp"

namespace jibsim {
namespace {

// the docs write each default as TOML text that reads back to the double (shortest
// round trip, or a short decimal that is the default itself)
constexpr double kSameNumber = 1e-15;  // relative

struct DocRow {
  std::string key;      ///< dotted, cylinderN. expanded to cylinder1..3
  std::string default_text;  ///< the TOML text, or the formula after "left out: "
  bool follows = false;
};

// the cells of a markdown table row; "\|" is a | inside a cell
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += '|', ++i;
    } else if (line[i] == '|') {
      const auto b = cur.find_first_not_of(' '), e = cur.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cur.substr(b, e - b + 1));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return cells;
}

std::string strip_backticks(const std::string& s) {
  if (s.size() >= 2 && s.front() == '`' && s.back() == '`') return s.substr(1, s.size() - 2);
  return s;
}

// "a, [b, c], 'd'" as its items at the top level: "a", "[b, c]", "'d'"
std::vector<std::string> top_level_items(const std::string& text) {
  std::vector<std::string> items;
  std::string cur;
  int depth = 0;
  bool quoted = false;
  for (char ch : text) {
    if (ch == '\'' || ch == '"') quoted = !quoted;
    if (!quoted && ch == '[') ++depth;
    if (!quoted && ch == ']') --depth;
    if (!quoted && depth == 0 && ch == ',') {
      items.push_back(cur);
      cur.clear();
      continue;
    }
    if (!(cur.empty() && ch == ' ')) cur += ch;
  }
  items.push_back(cur);
  return items;
}

// the rows of the tables under "## The keys" of docs/SCENARIO.md
std::vector<DocRow> documented_defaults() {
  const std::string doc = test::read_text(std::filesystem::path(JIBSIM_SOURCE_DIR) / "docs" / "SCENARIO.md");
  const auto begin = doc.find("\n## The keys");
  const auto end = doc.find("\n## ", begin + 1);
  EXPECT_NE(begin, std::string::npos) << "docs/SCENARIO.md has no section \"The keys\"";
  std::istringstream in(doc.substr(begin, end - begin));
  std::vector<DocRow> rows;
  std::string line;
  int default_column = -1;
  while (std::getline(in, line)) {
    if (line.rfind("| key |", 0) == 0) {
      const std::vector<std::string> h = cells_of(line);
      default_column = -1;
      for (std::size_t c = 0; c < h.size(); ++c)
        if (h[c] == "default") default_column = static_cast<int>(c);
      EXPECT_GE(default_column, 0) << "a table of keys without a default column: " << line;
      continue;
    }
    if (line.rfind("| `", 0) != 0 || default_column < 0) continue;
    const std::vector<std::string> c = cells_of(line);
    if (static_cast<int>(c.size()) <= default_column) {
      ADD_FAILURE() << "a row without its default: " << line;
      continue;
    }
    const std::string key = strip_backticks(c[0]);
    const std::string def = c[default_column];
    DocRow row;
    if (def.rfind("left out: ", 0) == 0) {
      row.follows = true;
      row.default_text = def.substr(10);
    } else {
      EXPECT_TRUE(def.size() >= 2 && def.front() == '`' && def.back() == '`') << key << ": default " << def;
      row.default_text = strip_backticks(def);
    }
    if (key.rfind("cylinderN.", 0) == 0) {
      // one value for the three, or three in order
      const std::vector<std::string> values = row.follows ? std::vector<std::string>{} : top_level_items(row.default_text);
      for (int i = 0; i < 3; ++i) {
        DocRow r = row;
        r.key = "cylinder" + std::to_string(i + 1) + key.substr(9);
        if (values.size() == 3) r.default_text = values[i];
        rows.push_back(r);
      }
    } else {
      row.key = key;
      rows.push_back(row);
    }
  }
  return rows;
}

toml::node_view<const toml::node> parsed(const toml::table& t) { return t["v"]; }

// the formulas of the keys that follow others, as the docs write them
double follower_value(const std::string& formula, const Scenario& s) {
  const Crane& c = s.crane;
  static const std::map<std::string, std::function<double(const Scenario&)>> formulas{
      {"m1 l1^2 / 3", [](const Scenario& x) { return x.crane.m1 * x.crane.l1 * x.crane.l1 / 3.0; }},
      {"m2 l2^2 / 12", [](const Scenario& x) { return x.crane.m2 * x.crane.l2 * x.crane.l2 / 12.0; }},
      {"m3 l2^2 / 12", [](const Scenario& x) { return x.crane.m3 * x.crane.l2 * x.crane.l2 / 12.0; }},
      {"1.25 hydraulics.pn", [](const Scenario& x) { return 1.25 * x.crane.hydraulics.pn; }},
  };
  (void)c;
  const auto it = formulas.find(formula);
  if (it == formulas.end()) {
    ADD_FAILURE() << "a follower's formula this test does not know: " << formula;
    return std::nan("");
  }
  return it->second(s);
}

bool same_number(double documented, double actual) {
  return documented == actual || std::abs(documented - actual) <= kSameNumber * std::abs(actual);
}

// a documented list of [a, b] points against `n` points of a field, point k as pair(k)
template <class Pair>
void expect_pairs(toml::node_view<const toml::node> v, std::size_t n, Pair&& pair) {
  const toml::array* a = v.as_array();
  ASSERT_TRUE(a);
  ASSERT_EQ(a->size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    const toml::array* p = a->get(k)->as_array();
    ASSERT_TRUE(p && p->size() == 2);
    const auto [x, y] = pair(k);
    EXPECT_TRUE(same_number(p->get(0)->value<double>().value(), x)) << k;
    EXPECT_TRUE(same_number(p->get(1)->value<double>().value(), y)) << k;
  }
}

// the documented default of one key against its field of `s`
void check_key(const ScenarioKey& key, const DocRow& row, const Scenario& s) {
  const std::string d = key.dotted();
  SCOPED_TRACE(d + ", documented " + row.default_text);
  if (row.follows) {
    EXPECT_TRUE(key.follows) << "the docs say it follows others; the table of keys does not";
    const double* v = std::get_if<double*>(&key.target) ? *std::get_if<double*>(&key.target) : nullptr;
    ASSERT_NE(v, nullptr);
    EXPECT_TRUE(same_number(follower_value(row.default_text, s), *v)) << *v;
    return;
  }
  EXPECT_FALSE(key.follows) << "the table of keys says it follows others; the docs give a value";
  toml::table t;
  try {
    t = toml::parse("v = " + row.default_text);
  } catch (const toml::parse_error& e) {
    FAIL() << "not TOML: " << e.what();
  }
  const auto v = parsed(t);
  std::visit(
      [&](auto* field) {
        using F = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<F, double>) {
          ASSERT_TRUE(v.is_number());
          EXPECT_TRUE(same_number(v.value<double>().value(), *field)) << "the code's default is " << *field;
        } else if constexpr (std::is_same_v<F, long>) {
          ASSERT_TRUE(v.is_integer());
          EXPECT_EQ(v.value<long>().value(), *field);
        } else if constexpr (std::is_same_v<F, std::string>) {
          EXPECT_EQ(v.value<std::string>().value_or("?"), *field);
        } else if constexpr (std::is_same_v<F, bool>) {
          ASSERT_TRUE(v.is_boolean());
          EXPECT_EQ(v.value<bool>().value(), *field);
        } else if constexpr (std::is_same_v<F, Direction>) {
          EXPECT_EQ(v.value<std::string>().value_or("?"), direction_name(key, *field));
        } else if constexpr (std::is_same_v<F, HydraulicsModel> || std::is_same_v<F, ValveLaw> ||
                             std::is_same_v<F, Supply> || std::is_same_v<F, Compensation> ||
                             std::is_same_v<F, HoldingChamber> || std::is_same_v<F, TargetCoordinate> || std::is_same_v<F, ControlLaw>) {
          EXPECT_EQ(v.value<std::string>().value_or("?"), to_string(*field));
        } else if constexpr (std::is_same_v<F, std::array<double, 3>>) {
          const toml::array* a = v.as_array();
          ASSERT_TRUE(a && a->size() == 3);
          for (int i = 0; i < 3; ++i)
            EXPECT_TRUE(same_number(a->get(i)->value<double>().value(), (*field)[i])) << i << ": " << (*field)[i];
        } else if constexpr (std::is_same_v<F, JointTarget>) {
          const toml::array* a = v.as_array();
          ASSERT_TRUE(a && a->size() == field->size());
          for (std::size_t i = 0; i < field->size(); ++i)
            EXPECT_TRUE(same_number(a->get(i)->value<double>().value(), (*field)[i])) << i << ": " << (*field)[i];
        } else if constexpr (std::is_same_v<F, SpoolSchedule>) {
          expect_pairs(v, field->points.size(), [&](std::size_t k) { return std::pair{field->points[k].t, field->points[k].opening}; });
        } else if constexpr (std::is_same_v<F, std::vector<PathPoint>>) {
          const toml::array* a = v.as_array();
          ASSERT_TRUE(a);
          EXPECT_EQ(a->size(), field->size());
        } else if constexpr (std::is_same_v<F, Vec3>) {
          const toml::array* a = v.as_array();
          ASSERT_TRUE(a && a->size() == 3);
          for (int i = 0; i < 3; ++i)
            EXPECT_TRUE(same_number(a->get(i)->value<double>().value(), (*field)[i])) << i << ": " << (*field)[i];
        } else if constexpr (std::is_same_v<F, std::vector<Vec2>>) {
          expect_pairs(v, field->size(), [&](std::size_t k) { return std::pair{(*field)[k].x(), (*field)[k].y()}; });
        } else if constexpr (std::is_same_v<F, FlowCurve>) {
          expect_pairs(v, field->points.size(),
                       [&](std::size_t k) { return std::pair{field->points[k].opening, field->points[k].fraction}; });
        } else {
          static_assert(sizeof(F) == 0, "a kind of key this test does not compare");
        }
      },
      key.target);
}

// the defaults of a scenario against the docs, every key of the table
void check_defaults(Scenario s) {
  const std::vector<DocRow> rows = documented_defaults();
  std::map<std::string, const DocRow*> by_key;
  for (const DocRow& r : rows) {
    EXPECT_FALSE(by_key.count(r.key)) << "documented twice: " << r.key;
    by_key[r.key] = &r;
  }
  const std::vector<ScenarioKey> keys = bind_keys(s);
  for (const ScenarioKey& k : keys) {
    const auto it = by_key.find(k.dotted());
    if (it == by_key.end()) {
      ADD_FAILURE() << "docs/SCENARIO.md has no default for " << k.dotted();
      continue;
    }
    check_key(k, *it->second, s);
  }
  for (const DocRow& r : rows) {
    const auto dot = r.key.find('.');
    const bool known = dot == std::string::npos ? find_key(keys, "", r.key) != nullptr
                                                : find_key(keys, r.key.substr(0, dot), r.key.substr(dot + 1)) != nullptr;
    EXPECT_TRUE(known) << "docs/SCENARIO.md documents " << r.key << ", which is not a key of the format";
  }
  EXPECT_EQ(rows.size(), keys.size());  // every cylinder's keys expanded
}

TEST(DocumentedDefaults, AFileThatLeavesEveryKeyOutGetsTheDocumentedValues) {
  check_defaults(io::parse_scenario("format_version = 1\n", "<defaults>"));
}

TEST(DocumentedDefaults, TheScenarioStructHoldsTheDocumentedValues) {
  // a Scenario built in code: the same defaults, the followers resolved
  Scenario s;
  resolve_followers(s, {});
  check_defaults(s);
}

TEST(DocumentedDefaults, AFollowerFollowsItsKeyWhenTheFileChangesIt) {
  // the formulas of the docs hold for other values than the defaults too
  Scenario s = io::parse_scenario("format_version = 1\n[crane]\nm1 = 400.0\nl2 = 2.5\nm3 = 80.0\n"
                                  "[hydraulics]\npn = 16.0e6\n",
                                  "<followers>");
  for (ScenarioKey& k : bind_keys(s)) {
    if (!k.follows) continue;
    const std::vector<DocRow> rows = documented_defaults();
    for (const DocRow& r : rows)
      if (r.key == k.dotted()) {
        SCOPED_TRACE(r.key);
        EXPECT_TRUE(r.follows);
        EXPECT_TRUE(same_number(follower_value(r.default_text, s), **std::get_if<double*>(&k.target)));
      }
  }
}

}  // namespace
}  // namespace jibsim
