// test_scenario_toml.cpp - scenario files: the embedded paper case, the round trip
// through to_toml, and every kind of bad input, each of
// which must be an InputError naming the source and the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/model/scenario_keys.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/plausible_ranges.hpp"
#include "jibsim/model/scenario.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using jibsim::InputError;
using jibsim::Scenario;
using jibsim::io::parse_scenario;

namespace {

// Every key of the format: to_json writes one entry per row of the bindings table of
// src/io/scenario_toml.cpp, the table that reading and to_toml walk too, so a key
// added to the format is compared here without a change to this file.
std::vector<std::string> format_keys(const nlohmann::json& j) {
  std::vector<std::string> keys;
  for (const auto& [name, value] : j.items()) {
    if (name == "format_version") continue;
    if (!value.is_object()) {
      keys.push_back(name);
      continue;
    }
    for (const auto& entry : value.items()) keys.push_back(name + "." + entry.key());
  }
  return keys;
}

// the value of a dotted key ("crane.m1", "name") in to_json's document
const nlohmann::json& value_of(const nlohmann::json& j, const std::string& dotted) {
  const std::size_t dot = dotted.find('.');
  if (dot == std::string::npos) return j.at(dotted);
  return j.at(dotted.substr(0, dot)).at(dotted.substr(dot + 1));
}

// the number of keys of format_version 1: 1 top-level, 11 crane, 12 linkage,
// 18 hydraulics, 31 per cylinder (with deadband, flow_curve, tank_edge_drop and the seven counterbalance
// keys), 8 initial, 6 solver
constexpr std::size_t kFormatKeys = 1 + 11 + 12 + 18 + 3 * 31 + 8 + 6;

// every key of two scenarios except the name, compared exactly (the files carry
// exact decimals)
void expect_same_values(const Scenario& a, const Scenario& b) {
  const nlohmann::json ja = jibsim::io::to_json(a), jb = jibsim::io::to_json(b);
  const std::vector<std::string> keys = format_keys(ja);
  EXPECT_EQ(keys.size(), kFormatKeys);
  EXPECT_EQ(keys, format_keys(jb));
  for (const std::string& key : keys) {
    if (key == "name") continue;
    EXPECT_EQ(value_of(ja, key), value_of(jb, key)) << key;
  }
}

// the InputError a parse throws; fails the test when there is none
InputError parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scenario(text, "test.toml", overrides);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", "", "", "none");
}

// a fresh directory for files, removed at the end of the test
class ScenarioFiles : public jibsim::test::DirectoryTest {
 protected:
  ScenarioFiles() : DirectoryTest("jibsim_toml_") {}

  std::string write(const std::string& name, const std::string& content) {
    const fs::path p = dir_ / name;
    jibsim::test::write_text(p, content);
    return p.string();
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------
// the shipped scenario and the round trip

TEST(ScenarioToml, EmbeddedPaperScenarioEqualsTheDefaults) {
  const Scenario parsed = parse_scenario(jibsim::io::embedded_paper_toml(), "<embedded>");
  EXPECT_EQ(parsed.name, "paper2020");
  expect_same_values(parsed, Scenario{});
}

TEST(ScenarioToml, EveryKeyIsRead) {
  // each key of the format, alone in a document with a value other than its default,
  // comes back from parsing with that value: no key of the bindings table is ignored
  const nlohmann::json defaults = jibsim::io::to_json(Scenario{});
  const std::vector<std::string> keys = format_keys(defaults);
  ASSERT_EQ(keys.size(), kFormatKeys);
  for (const std::string& dotted : keys) {
    SCOPED_TRACE(dotted);
    const std::size_t dot = dotted.find('.');
    const std::string table = dot == std::string::npos ? "" : dotted.substr(0, dot);
    const std::string key = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
    const nlohmann::json& old = value_of(defaults, dotted);

    // a valid value of the same kind, not the default
    nlohmann::json value;
    if (key == "name") value = "other";
    else if (key == "model") value = "compressible";
    else if (key == "valve_law") value = old == "paper" ? "orifice" : "paper";
    else if (key == "direction") value = old == "extend" ? "retract" : "extend";
    else if (key == "close_when") value = "alpha";
    else if (key == "cb_chamber") value = "b";
    else if (old.is_boolean()) value = !old.get<bool>();
    else if (key == "spool") value = nlohmann::json::array({{0.0, 0.0}, {0.25, 0.5}});
    else if (key == "flow_curve") value = nlohmann::json::array({{0.5, 0.25}});
    else if (key == "stroke") value = 2.5;           // 0 means "from the start pose"
    else if (key == "retracted_length") value = 0.5;  // 0 likewise
    else if (old.is_number_integer()) value = old.get<long>() - 1;  // max_samples is at its cap
    else if (old.is_number() && old.get<double>() != 0.0) value = old.get<double>() * (1.0 + 1.0 / 64);
    else value = std::min(1e-3, jibsim::plausible_range(dotted)->hi);  // within its range
    ASSERT_NE(value, old);

    // the document: the value as TOML text under its table
    std::string text;
    if (value.is_boolean()) {
      text = value.get<bool>() ? "true" : "false";
    } else if (value.is_string()) {
      text = jibsim::io::toml_string(value.get<std::string>());
    } else if (value.is_array()) {
      text = key == "flow_curve" ? "[[0.5, 0.25]]" : "[[0.0, 0.0], [0.25, 0.5]]";
    } else if (value.is_number_integer()) {
      text = std::to_string(value.get<long>());
    } else {
      text = jibsim::io::toml_number(value.get<double>());
    }
    // a counterbalance valve needs the compressible model's chambers
    const std::string model = key == "counterbalance" ? "[hydraulics]\nmodel = \"compressible\"\n" : "";
    const std::string doc = model + (table.empty() ? "" : "[" + table + "]\n") + key + " = " + text + "\n";
    Scenario parsed;
    try {
      parsed = parse_scenario(doc, "key.toml");
    } catch (const InputError& e) {
      ADD_FAILURE() << doc << e.what();
      continue;
    }
    EXPECT_EQ(value_of(jibsim::io::to_json(parsed), dotted), value) << doc;
  }
}

TEST(ScenarioToml, ReliefSettingsNotGivenFollowTheSupply) {
  // left out: kReliefFactor times the pn in use, the paper's 25 MPa for its 20 MPa
  const Scenario paper = parse_scenario(jibsim::io::embedded_paper_toml(), "paper.toml");
  for (const jibsim::Cylinder& c : paper.crane.cylinders) {
    EXPECT_EQ(c.relief_pressure_a, 25e6);
    EXPECT_EQ(c.relief_pressure_b, 25e6);
  }
  const Scenario higher = parse_scenario(jibsim::io::embedded_paper_toml(), "paper.toml", {"hydraulics.pn=30e6"});
  for (const jibsim::Cylinder& c : higher.crane.cylinders) {
    EXPECT_EQ(c.relief_pressure_a, 1.25 * 30e6);
    EXPECT_EQ(c.relief_pressure_b, 1.25 * 30e6);
  }
  // given: kept, in the file or by an override
  const Scenario given = parse_scenario("[hydraulics]\npn = 30e6\n[cylinder2]\nrelief_pressure_a = 28e6\n", "given.toml",
                                        {"cylinder3.relief_pressure_b=35e6"});
  EXPECT_EQ(given.crane.cylinders[1].relief_pressure_a, 28e6);
  EXPECT_EQ(given.crane.cylinders[1].relief_pressure_b, 37.5e6);
  EXPECT_EQ(given.crane.cylinders[2].relief_pressure_b, 35e6);
  // the values in use are what the scenario writes: TOML and JSON read back the same
  EXPECT_EQ(jibsim::io::to_json(given)["cylinder2"]["relief_pressure_b"], 37.5e6);
  const Scenario back = parse_scenario(jibsim::io::to_toml(given), "back.toml", {"hydraulics.pn=20e6"});
  EXPECT_EQ(back.crane.cylinders[0].relief_pressure_a, 37.5e6);  // written, so given: kept
}

TEST(ScenarioToml, ShippedFileEqualsTheEmbeddedText) {
  std::ifstream in(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020.toml", std::ios::binary);
  ASSERT_TRUE(in);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, std::string(jibsim::io::embedded_paper_toml()));
}

TEST(ScenarioToml, EmptyDocumentTakesDefaultsWithSlenderRodInertias) {
  const Scenario s = parse_scenario("", "empty.toml");
  expect_same_values(s, Scenario{});

  // inertias not given follow the masses and lengths in use
  const Scenario heavy = parse_scenario("[crane]\nm1 = 400\nl2 = 3.0\n", "heavy.toml");
  EXPECT_DOUBLE_EQ(heavy.crane.J1, 400.0 * 16.0 / 3.0);
  EXPECT_DOUBLE_EQ(heavy.crane.J2, 155.0 * 9.0 / 12.0);
  EXPECT_DOUBLE_EQ(heavy.crane.J3, 65.0 * 9.0 / 12.0);

  // given inertias are kept
  const Scenario pinned = parse_scenario("[crane]\nm1 = 400\nJ1 = 2000\n", "pinned.toml");
  EXPECT_EQ(pinned.crane.J1, 2000.0);
}

TEST(ScenarioToml, ToTomlRoundTripIsExact) {
  // a scenario with awkward values in every kind of field
  Scenario s;
  s.name = "round \"trip\" \\ test";
  s.crane.l1 = 4.0 / 3.0;
  s.crane.m4 = 123.456789012345678;
  s.crane.J2 = 1.0 / 7.0;
  s.crane.g = 9.80665;
  s.crane.linkage.theta5 = 3.14159265358979 / 2.0;
  s.crane.hydraulics.pn = 2.1e7 + 1.0 / 3.0;
  s.crane.cylinders[1].direction = jibsim::Direction::extend;
  s.crane.cylinders[2].qmax = 1.0703e-4 * (1.0 + 1e-15);
  s.crane.cylinders[0].spool.points = {{0.0, 0.0}, {0.05, 0.3}, {0.25, 1.0}};
  s.crane.cylinders[2].spool.points = {{0.0, 0.0}};
  s.crane.hydraulics.oil_bulk_modulus = 1.4e9 / 3.0;
  s.crane.hydraulics.air_fraction = 1.0 / 3.0e3;
  s.crane.cylinders[0].close_at = {jibsim::TargetCoordinate::u1, 1.3 + 1.0 / 3.0, 0.07};
  s.crane.cylinders[1].dead_volume_a = 5e-4 / 3.0;
  s.crane.cylinders[2].static_friction = 100.0 / 7.0;
  s.initial.nu = 0.1 + 0.2;
  s.initial.u3 = 1e-3;
  s.solver.t_end = 2.5;
  s.solver.atol = 1e-12;
  s.solver.max_steps = 123456;

  const std::string text = jibsim::io::to_toml(s);
  const Scenario back = parse_scenario(text, "roundtrip.toml");
  EXPECT_EQ(back.name, s.name);
  expect_same_values(back, s);

  // and the document is stable: writing it again gives the same text
  EXPECT_EQ(jibsim::io::to_toml(back), text);
}

// ---------------------------------------------------------------------------------------
// the template of `jibsim new`

namespace {

// the [control] table of a scenario as to_json writes it once a law is set
nlohmann::json control_json(Scenario s) {
  s.control.law = jibsim::ControlLaw::joint;
  return jibsim::io::to_json(s).at("control");
}

// "table.key" of every line "key = value" or "# key = value" of a TOML text, with the
// comment lines between it and the key or table before it (one text, joined by spaces)
struct TemplateKey {
  std::string dotted;
  bool commented = false;
  std::string comment;
};
std::vector<TemplateKey> template_keys(const std::string& text) {
  std::vector<TemplateKey> keys;
  std::istringstream in(text);
  std::string table, comment;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("[", 0) == 0 || line.rfind("# [", 0) == 0) {  // a table, or a table as an example
      const std::size_t open = line.find('[');
      table = line.substr(open + 1, line.find(']') - open - 1);
      comment.clear();
      continue;
    }
    const bool commented = line.rfind("# ", 0) == 0;
    const std::string body = commented ? line.substr(2) : line;
    const std::size_t eq = body.find(" = ");
    if (eq == std::string::npos || body.find(' ') < eq) {  // prose, not a key
      if (commented) comment += body.substr(body.find_first_not_of(' ')) + " ";
      continue;
    }
    const std::string key = body.substr(0, eq);
    if (key != "format_version") keys.push_back({table.empty() ? key : table + "." + key, commented, comment});
    comment.clear();
  }
  return keys;
}

}  // namespace

TEST(ScenarioToml, TemplateReadsBackAsThePapersScenario) {
  Scenario paper = parse_scenario(jibsim::io::embedded_paper_toml(), "<embedded>");
  paper.name = "mine";
  const std::string text = jibsim::io::scenario_template(paper);
  const Scenario back = parse_scenario(text, "mine.toml");
  EXPECT_EQ(back.name, "mine");
  expect_same_values(back, Scenario{});
  EXPECT_EQ(back.control.law, jibsim::ControlLaw::none);
  EXPECT_EQ(control_json(back), control_json(Scenario{}));
}

TEST(ScenarioToml, TemplateHasEveryKeyWithItsUnitAndRange) {
  const std::string text = jibsim::io::scenario_template(Scenario{});
  const std::vector<TemplateKey> found = template_keys(text);

  // every key of the format, in its order: those of scenario_keys() and, independently,
  // those to_toml writes for a slewing scenario with a control law
  std::vector<std::string> dotted;
  for (const TemplateKey& k : found) dotted.push_back(k.dotted);
  EXPECT_EQ(dotted, jibsim::scenario_keys());
  Scenario controlled;
  controlled.control.law = jibsim::ControlLaw::joint;
  controlled.slewing.enabled = true;
  controlled.vehicle.enabled = true;
  std::vector<std::string> written;
  for (const TemplateKey& k : template_keys(jibsim::io::to_toml(controlled))) written.push_back(k.dotted);
  EXPECT_EQ(dotted, written);

  // a meaning above each key; a number's unit and plausible range as plausible_ranges.hpp has them
  for (const TemplateKey& k : found) {
    SCOPED_TRACE(k.dotted);
    EXPECT_GT(k.comment.size(), 12u);
    if (const jibsim::PlausibleRange* r = jibsim::plausible_range(k.dotted)) {
      EXPECT_NE(k.comment.find("[" + std::string(r->unit) + "]"), std::string::npos) << k.comment;
      EXPECT_NE(k.comment.find("plausible " + jibsim::bound_text(r->lo) + " to " + jibsim::bound_text(r->hi)),
                std::string::npos)
          << k.comment;
    }
  }
  // (J1-J3 and the relief settings follow other keys, and the planar crane's file holds
  // the slewing and the vehicle keys, and the constant-pressure supply's file the
  // load-sensing keys, as an example: they are written as comments)
  const std::vector<std::string> slewing_initial{"initial.phi", "initial.psi", "initial.phi_dot", "initial.psi_dot"};
  jibsim::Scenario probe;
  const std::vector<jibsim::ScenarioKey> bound = jibsim::bind_keys(probe);
  const auto load_sensing = [&](const std::string& dotted) {
    for (const jibsim::ScenarioKey& b : bound)
      if (b.dotted() == dotted) return b.load_sensing;
    return false;
  };
  for (const TemplateKey& k : found) {
    const bool slewing = k.dotted.rfind("slewing.", 0) == 0 || k.dotted.rfind("vehicle.", 0) == 0 ||
                         std::find(slewing_initial.begin(), slewing_initial.end(), k.dotted) != slewing_initial.end();
    EXPECT_EQ(k.commented, slewing || load_sensing(k.dotted) || k.dotted.find(".J") != std::string::npos ||
                               k.dotted.find(".relief_pressure_") != std::string::npos)
        << k.dotted;
  }
}

TEST(ScenarioToml, TemplateWritesKeysThatFollowOthersWhenTheyDoNot) {
  // an inertia and a relief setting other than those they follow are written as keys,
  // and every value reads back exactly (numbers in the template's 20.0e6 form too)
  Scenario s = parse_scenario(jibsim::io::embedded_paper_toml(), "<embedded>");
  s.crane.J1 = 2000.0 / 3.0;
  s.crane.cylinders[1].relief_pressure_b = 2.2e7 + 1.0 / 7.0;
  s.crane.hydraulics.pn = 1.0 / 3.0 * 6.1e7;
  s.crane.cylinders[0].qmax = 4.8151978695831576e-4 * (1.0 + 1e-15);
  s.solver.atol = 1.2345678901234567e-11;
  const std::string text = jibsim::io::scenario_template(s);
  EXPECT_NE(text.find("\nJ1 = "), std::string::npos);
  EXPECT_NE(text.find("\n# J2 = "), std::string::npos);
  const Scenario back = parse_scenario(text, "pinned.toml");
  expect_same_values(back, s);
}

TEST(ScenarioToml, ToJsonHasTheTablesOfTheFile) {
  const nlohmann::json j = jibsim::io::to_json(Scenario{});
  EXPECT_EQ(j.at("format_version"), 1);
  EXPECT_EQ(j.at("name"), "paper2020");
  EXPECT_EQ(j.at("crane").at("m4"), 500.0);
  EXPECT_EQ(j.at("linkage").at("DE"), 0.255);
  EXPECT_EQ(j.at("cylinder2").at("direction"), "retract");
  EXPECT_EQ(j.at("cylinder1").at("spool"), nlohmann::json::parse("[[0.0, 0.0], [0.1, 1.0]]"));
  EXPECT_EQ(j.at("solver").at("max_steps"), 500000);
  EXPECT_TRUE(j.at("initial").contains("nu_dot"));
}

// ---------------------------------------------------------------------------------------
// --set overrides

TEST(ScenarioToml, OverridesAreApplied) {
  const Scenario s = parse_scenario(
      jibsim::io::embedded_paper_toml(), "<embedded>",
      {"initial.nu=0.3", "cylinder2.direction=extend", "solver.t_end=2", "name = my run",
       "cylinder3.spool=[[0.0, 0.0]]", "crane.m1=400"});
  EXPECT_EQ(s.initial.nu, 0.3);
  EXPECT_EQ(s.crane.cylinders[1].direction, jibsim::Direction::extend);
  EXPECT_EQ(s.solver.t_end, 2.0);  // an integer where a float is expected
  EXPECT_EQ(s.name, "my run");
  ASSERT_EQ(s.crane.cylinders[2].spool.points.size(), 1u);
  EXPECT_EQ(s.crane.m1, 400.0);
}

TEST(ScenarioToml, OverrideCreatesAMissingTable) {
  const Scenario s = parse_scenario("", "empty.toml", {"hydraulics.pn=2.5e7"});
  EXPECT_EQ(s.crane.hydraulics.pn, 2.5e7);
}

TEST(ScenarioToml, OverrideOfAnUnknownKeyIsRefused) {
  const InputError e = parse_error("", {"crane.m9=3"});
  EXPECT_EQ(e.source(), jibsim::kOverrideSource);
  EXPECT_EQ(e.key(), "crane.m9");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST(ScenarioToml, MalformedOverrideIsRefused) {
  const InputError e = parse_error("", {"initial.nu"});
  EXPECT_EQ(e.source(), jibsim::kOverrideSource);
}

TEST(ScenarioToml, OverrideWithAWrongTypeNamesTheOverride) {
  const InputError e = parse_error("", {"initial.nu=abc"});
  EXPECT_EQ(e.source(), jibsim::kOverrideSource);
  EXPECT_EQ(e.key(), "initial.nu");
  EXPECT_EQ(e.value(), "abc");
  EXPECT_NE(e.problem().find("expected a number"), std::string::npos);
}

TEST(ScenarioToml, NonPhysicalOverrideNamesTheOverride) {
  const InputError e = parse_error("", {"crane.m1=-1"});
  EXPECT_EQ(e.source(), jibsim::kOverrideSource);
  EXPECT_EQ(e.key(), "crane.m1");
}

TEST(ScenarioToml, AirFractionOutsideItsRangeIsRefused) {
  for (const char* bad : {"hydraulics.air_fraction=-0.01", "hydraulics.air_fraction=0.25"}) {
    const InputError e = parse_error("", {bad});
    EXPECT_EQ(e.key(), "hydraulics.air_fraction") << bad;
  }
  EXPECT_NO_THROW(parse_scenario("", "s.toml", {"hydraulics.air_fraction=0.01"}));
}

TEST(ScenarioToml, StribeckPeakBelowTheCoulombLevelIsRefused) {
  const InputError e =
      parse_error("", {"cylinder2.coulomb_friction=3000", "cylinder2.static_friction=1000"});
  EXPECT_EQ(e.key(), "cylinder2.static_friction");
  EXPECT_EQ(e.value(), "1000");
  EXPECT_NE(e.problem().find("at least cylinder2.coulomb_friction = 3000 N"), std::string::npos)
      << e.problem();
  EXPECT_EQ(parse_error("", {"hydraulics.stribeck_velocity=0"}).key(), "hydraulics.stribeck_velocity");
  // 0 means no peak; a peak at or above the Coulomb level is fine
  EXPECT_NO_THROW(parse_scenario("", "s.toml", {"cylinder2.coulomb_friction=3000"}));
  EXPECT_NO_THROW(parse_scenario(
      "", "s.toml", {"cylinder2.coulomb_friction=3000", "cylinder2.static_friction=3000"}));
}

// ---------------------------------------------------------------------------------------
// bad input in the file

TEST(ScenarioToml, UnknownKeyIsRefused) {
  const InputError e = parse_error("[crane]\nl1 = 4.0\nmass1 = 350.0\n");
  EXPECT_EQ(e.source(), "test.toml");
  EXPECT_EQ(e.key(), "crane.mass1");
  EXPECT_EQ(e.value(), "350.0");
  EXPECT_NE(e.problem().find("unknown key"), std::string::npos);
}

TEST(ScenarioToml, UnknownTableIsRefused) {
  const InputError e = parse_error("[cylinder4]\narea = 0.01\n");
  EXPECT_EQ(e.key(), "cylinder4");
  EXPECT_NE(e.problem().find("unknown table"), std::string::npos);
}

TEST(ScenarioToml, UnknownTopLevelKeyIsRefused) {
  EXPECT_EQ(parse_error("title = \"x\"\n").key(), "title");
  EXPECT_EQ(parse_error("[crane.extra]\nx = 1\n").key(), "crane.extra");
}

TEST(ScenarioToml, WrongTypeIsRefused) {
  InputError e = parse_error("[crane]\nm1 = \"heavy\"\n");
  EXPECT_EQ(e.key(), "crane.m1");
  EXPECT_NE(e.problem().find("expected a number"), std::string::npos);

  e = parse_error("[cylinder1]\ndirection = \"up\"\n");
  EXPECT_EQ(e.key(), "cylinder1.direction");

  e = parse_error("[solver]\nmax_steps = 1.5\n");
  EXPECT_EQ(e.key(), "solver.max_steps");
  EXPECT_NE(e.problem().find("expected an integer"), std::string::npos);

  e = parse_error("[cylinder3]\nspool = [[0.0, 0.0, 1.0]]\n");
  EXPECT_EQ(e.key(), "cylinder3.spool");

  e = parse_error("crane = 5\n");
  EXPECT_EQ(e.key(), "crane");

  e = parse_error("name = 5\n");
  EXPECT_EQ(e.key(), "name");
}

TEST(ScenarioToml, NonFiniteIsRefused) {
  InputError e = parse_error("[initial]\nnu = nan\n");
  EXPECT_EQ(e.key(), "initial.nu");
  EXPECT_EQ(e.value(), "nan");

  e = parse_error("[crane]\ng = inf\n");
  EXPECT_EQ(e.key(), "crane.g");
}

TEST(ScenarioToml, NonPositiveMassLengthAreaAreRefused) {
  // these come from jibsim::validate; the message must name the key
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[crane]\nm1 = 0\n", "crane.m1"},
      {"[crane]\nm4 = -500.0\n", "crane.m4"},
      {"[crane]\nl2 = -2.0\n", "crane.l2"},
      {"[linkage]\nOB = 0.0\n", "linkage.OB"},
      {"[cylinder2]\narea = 0.0\n", "cylinder2.area"},
      {"[solver]\nt_end = 0\n", "solver.t_end"},
  };
  for (const auto& [text, key] : cases) {
    SCOPED_TRACE(text);
    const InputError e = parse_error(text);
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos);
    EXPECT_EQ(e.source(), "test.toml");
  }
}

TEST(ScenarioToml, FormatVersionMustBeOne) {
  EXPECT_NO_THROW(parse_scenario("format_version = 1\n", "v1.toml"));
  EXPECT_EQ(parse_error("format_version = 2\n").key(), "format_version");
  EXPECT_EQ(parse_error("format_version = \"1\"\n").key(), "format_version");
}

TEST(ScenarioToml, SyntaxErrorNamesTheLine) {
  const InputError e = parse_error("[crane]\nl1 = 4.0\nm1 = = 350\n");
  EXPECT_EQ(e.source(), "test.toml");
  EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
}

TEST(ScenarioToml, DuplicateKeyIsASyntaxError) {
  const InputError e = parse_error("[crane]\nl1 = 4.0\nl1 = 5.0\n");
  EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
}

// ---------------------------------------------------------------------------------------
// files

TEST_F(ScenarioFiles, LoadsAFile) {
  const std::string path = write("ok.toml", "[initial]\nnu = 0.3\n");
  const Scenario s = jibsim::io::load_scenario_file(path, {"solver.t_end=1"});
  EXPECT_EQ(s.initial.nu, 0.3);
  EXPECT_EQ(s.solver.t_end, 1.0);
}

TEST_F(ScenarioFiles, MissingFileIsRefused) {
  const std::string path = (dir_ / "nope.toml").string();
  try {
    jibsim::io::load_scenario_file(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
  }
}

TEST_F(ScenarioFiles, DirectoryIsRefused) {
  EXPECT_THROW(jibsim::io::load_scenario_file(dir_.string()), InputError);
}

TEST_F(ScenarioFiles, EmptyFileIsRefused) {
  const std::string path = write("empty.toml", "");
  try {
    jibsim::io::load_scenario_file(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(e.problem().find("empty"), std::string::npos);
  }
}

TEST_F(ScenarioFiles, BinaryFileIsRefused) {
  const std::string path = write("binary.toml", std::string("[crane]\nl1 = 4\0\x01\x02", 17));
  try {
    jibsim::io::load_scenario_file(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(e.problem().find("binary"), std::string::npos);
  }
}

TEST_F(ScenarioFiles, OversizedFileIsRefused) {
  const std::string path = write("big.toml", std::string(1024 * 1024 + 10, '#'));
  try {
    jibsim::io::load_scenario_file(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(e.problem().find("too large"), std::string::npos);
  }
}

TEST_F(ScenarioFiles, ErrorsInAFileNameThePath) {
  const std::string path = write("bad.toml", "[crane]\nm2 = -1\n");
  try {
    jibsim::io::load_scenario_file(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.key(), "crane.m2");
  }
}

TEST(ScenarioToml, UnknownNamesOfTheEnumsAreRefusedWithTheChoices) {
  struct Case {
    const char* text;
    const char* key;
    const char* problem;
  };
  const Case cases[] = {
      {"[hydraulics]\nmodel = \"stiff\"\n", "hydraulics.model", "must be \"paper\" or \"compressible\""},
      {"[hydraulics]\nvalve_law = \"linear\"\n", "hydraulics.valve_law", "must be \"orifice\" or \"paper\""},
      {"[cylinder3]\nclose_when = \"gamma\"\nclose_at = 1.0\n", "cylinder3.close_when",
       "must be one of \"alpha\", \"beta\", \"u3\", \"u1\", \"u2\" (or \"\" for none)"},
      {"[hydraulics]\nmodel = 1\n", "hydraulics.model", "expected a string"},
  };
  for (const Case& c : cases) {
    const InputError e = parse_error(c.text);
    EXPECT_EQ(e.source(), "test.toml") << c.text;
    EXPECT_EQ(e.key(), c.key) << c.text;
    EXPECT_EQ(e.problem(), c.problem) << c.text;
  }
}

TEST(ScenarioToml, EveryNameOfTheEnumsReadsBackAsItsValue) {
  for (const char* name : {"paper", "compressible"}) {
    const jibsim::Scenario s = parse_scenario(std::string("[hydraulics]\nmodel = \"") + name + "\"\n", "t.toml");
    EXPECT_STREQ(jibsim::to_string(s.crane.hydraulics.model), name);
  }
  for (const char* name : {"orifice", "paper"}) {
    const jibsim::Scenario s = parse_scenario(std::string("[hydraulics]\nvalve_law = \"") + name + "\"\n", "t.toml");
    EXPECT_STREQ(jibsim::to_string(s.crane.hydraulics.valve_law), name);
  }
  jibsim::TargetCoordinate c;
  for (const char* name : {"", "alpha", "beta", "u3", "u1", "u2"}) {
    ASSERT_TRUE(jibsim::from_string(name, c)) << name;
    EXPECT_STREQ(jibsim::to_string(c), name);
  }
  EXPECT_FALSE(jibsim::from_string("gamma", c));
}

TEST(ScenarioToml, NumbersSetInAScenarioFollowAsThoseOfSetDo) {
  // with_numbers is --set without the text: the same scenario to the bit, J1-J3 following
  // the changed lengths and masses, the same checks
  const std::string paper(jibsim::io::embedded_paper_toml());
  const Scenario set = parse_scenario(paper, "test", {"crane.l1=4.5", "linkage.OB=0.55"});
  const Scenario with = jibsim::with_numbers(parse_scenario(paper, "test"), {{"crane.l1", 4.5}, {"linkage.OB", 0.55}}, "test");
  EXPECT_EQ(jibsim::io::to_toml(with), jibsim::io::to_toml(set));
  EXPECT_NE(with.crane.J1, parse_scenario(paper, "test").crane.J1);  // J1 = m1 l1^2 / 3 followed l1
  // a J1 that the scenario gives is kept
  const Scenario given = parse_scenario(paper, "test", {"crane.J1=2000"});
  EXPECT_EQ(jibsim::with_numbers(given, {{"crane.l1", 4.5}}, "test").crane.J1, 2000.0);
  // not a number of the format, or a value the checks refuse
  try {
    jibsim::with_numbers(given, {{"crane.name", 1.0}}, "test");
    ADD_FAILURE() << "accepted crane.name";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "crane.name");
  }
  try {
    jibsim::with_numbers(given, {{"linkage.OB", -0.5}}, "test");
    ADD_FAILURE() << "accepted OB < 0";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "linkage.OB") << e.what();
  }
}
