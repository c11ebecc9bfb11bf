// test_scenario_toml.cpp - scenario files: the embedded paper case, the round trip
// through to_toml, and every kind of bad input (issue 2, tests item 7), each of
// which must be an InputError naming the source and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/scenario.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using jibsim::InputError;
using jibsim::Scenario;
using jibsim::io::parse_scenario;

namespace {

// every field of two scenarios, compared exactly (the files carry exact decimals)
void expect_same_values(const Scenario& a, const Scenario& b) {
  const auto& ca = a.crane;
  const auto& cb = b.crane;
  EXPECT_EQ(ca.l1, cb.l1);
  EXPECT_EQ(ca.l2, cb.l2);
  EXPECT_EQ(ca.l3, cb.l3);
  EXPECT_EQ(ca.m1, cb.m1);
  EXPECT_EQ(ca.m2, cb.m2);
  EXPECT_EQ(ca.m3, cb.m3);
  EXPECT_EQ(ca.m4, cb.m4);
  EXPECT_EQ(ca.J1, cb.J1);
  EXPECT_EQ(ca.J2, cb.J2);
  EXPECT_EQ(ca.J3, cb.J3);
  EXPECT_EQ(ca.g, cb.g);

  const auto& la = ca.linkage;
  const auto& lb = cb.linkage;
  EXPECT_EQ(la.AO, lb.AO);
  EXPECT_EQ(la.OB, lb.OB);
  EXPECT_EQ(la.CD, lb.CD);
  EXPECT_EQ(la.DF, lb.DF);
  EXPECT_EQ(la.FG, lb.FG);
  EXPECT_EQ(la.EG, lb.EG);
  EXPECT_EQ(la.DE, lb.DE);
  EXPECT_EQ(la.theta1, lb.theta1);
  EXPECT_EQ(la.theta2, lb.theta2);
  EXPECT_EQ(la.theta3, lb.theta3);
  EXPECT_EQ(la.theta4, lb.theta4);
  EXPECT_EQ(la.theta5, lb.theta5);

  EXPECT_EQ(ca.hydraulics.pn, cb.hydraulics.pn);
  EXPECT_EQ(ca.hydraulics.rho, cb.hydraulics.rho);
  EXPECT_EQ(ca.hydraulics.smoothing_pressure, cb.hydraulics.smoothing_pressure);
  EXPECT_EQ(ca.hydraulics.flow_floor_fraction, cb.hydraulics.flow_floor_fraction);

  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("cylinder" + std::to_string(i + 1));
    const auto& ya = ca.cylinders[i];
    const auto& yb = cb.cylinders[i];
    EXPECT_EQ(ya.area, yb.area);
    EXPECT_EQ(ya.direction, yb.direction);
    EXPECT_EQ(ya.qmax, yb.qmax);
    ASSERT_EQ(ya.spool.points.size(), yb.spool.points.size());
    for (std::size_t k = 0; k < ya.spool.points.size(); ++k) {
      EXPECT_EQ(ya.spool.points[k].t, yb.spool.points[k].t);
      EXPECT_EQ(ya.spool.points[k].opening, yb.spool.points[k].opening);
    }
  }

  EXPECT_EQ(a.initial.alpha, b.initial.alpha);
  EXPECT_EQ(a.initial.beta, b.initial.beta);
  EXPECT_EQ(a.initial.u3, b.initial.u3);
  EXPECT_EQ(a.initial.nu, b.initial.nu);
  EXPECT_EQ(a.initial.alpha_dot, b.initial.alpha_dot);
  EXPECT_EQ(a.initial.beta_dot, b.initial.beta_dot);
  EXPECT_EQ(a.initial.u3_dot, b.initial.u3_dot);
  EXPECT_EQ(a.initial.nu_dot, b.initial.nu_dot);

  EXPECT_EQ(a.solver.t_end, b.solver.t_end);
  EXPECT_EQ(a.solver.rtol, b.solver.rtol);
  EXPECT_EQ(a.solver.atol, b.solver.atol);
  EXPECT_EQ(a.solver.output_dt, b.solver.output_dt);
  EXPECT_EQ(a.solver.max_steps, b.solver.max_steps);
  EXPECT_EQ(a.solver.max_samples, b.solver.max_samples);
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
  for (const char* bad : {"hydraulics.air_fraction=-0.01", "hydraulics.air_fraction=0.2"}) {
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
