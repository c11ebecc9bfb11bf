// test_slewing.cpp - the [slewing] table and the slewing initial keys: what enables the
// slewing crane (a table, --set, with_numbers), the defaults, the round trip through
// the resolved file, and a planar scenario's outputs without a single slewing key.
// The refusals of bad slewing input are in test_bad_inputs.cpp's catalogue.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/scenario_keys.hpp"
#include "jibsim/util/error.hpp"

namespace jibsim {
namespace {

const std::string kVersion = "format_version = 1\n";

TEST(SlewingKeys, WithoutATableTheCraneIsPlanarAndNoSlewingKeyIsWritten) {
  const Scenario s = io::parse_scenario(kVersion, "planar.toml");
  EXPECT_FALSE(s.slewing.enabled);
  const nlohmann::json j = io::to_json(s);
  EXPECT_FALSE(j.contains("slewing"));
  for (const char* key : {"phi", "psi", "phi_dot", "psi_dot"}) EXPECT_FALSE(j.at("initial").contains(key)) << key;
  const std::string toml = io::to_toml(s);
  EXPECT_EQ(toml.find("[slewing]"), std::string::npos);
  EXPECT_EQ(toml.find("\nphi"), std::string::npos);
}

TEST(SlewingKeys, AnEmptyTableIsTheSlewingCraneWithTheDocumentedDefaults) {
  const Scenario s = io::parse_scenario(kVersion + "[slewing]\n", "slewing.toml");
  ASSERT_TRUE(s.slewing.enabled);
  const Slewing d = paper_slewing();
  EXPECT_EQ(s.slewing.j0, d.j0);
  EXPECT_EQ(s.slewing.offset, d.offset);
  EXPECT_EQ(s.slewing.drive.area, d.drive.area);
  EXPECT_EQ(s.slewing.drive.qmax, d.drive.qmax);
  EXPECT_EQ(s.slewing.drive.direction, Direction::extend);
  ASSERT_EQ(s.slewing.drive.spool.points.size(), 1u);  // shut
  EXPECT_EQ(s.slewing.drive.spool.opening(5.0), 0.0);
  EXPECT_EQ(s.slewing.phi_min, -s.slewing.phi_max);
  // the relief settings follow the supply pressure as a cylinder's do
  const Scenario high = io::parse_scenario(kVersion + "[hydraulics]\npn = 30e6\n[slewing]\n", "slewing.toml");
  EXPECT_EQ(high.slewing.drive.relief_pressure_a, 1.25 * 30e6);
  EXPECT_EQ(high.slewing.drive.relief_pressure_b, 1.25 * 30e6);
  EXPECT_FALSE(paper_scenario().slewing.enabled);
}

TEST(SlewingKeys, ASetSlewingKeyEnablesItAsATableDoes) {
  const Scenario set = io::parse_scenario(kVersion, "planar.toml", {"slewing.j0=250.0"});
  EXPECT_TRUE(set.slewing.enabled);
  EXPECT_EQ(set.slewing.j0, 250.0);
  // a sweep's or the optimiser's number by key
  const Scenario numbered = with_numbers(paper_scenario(), {{"slewing.offset", 0.5}}, "sweep");
  EXPECT_TRUE(numbered.slewing.enabled);
  EXPECT_EQ(numbered.slewing.offset, 0.5);
  // a planar number leaves the crane planar
  EXPECT_FALSE(with_numbers(paper_scenario(), {{"crane.m4", 600.0}}, "sweep").slewing.enabled);
  // the slewing initial keys without the table: only their zeros
  EXPECT_THROW(with_numbers(paper_scenario(), {{"initial.psi", 0.1}}, "sweep"), InputError);
  EXPECT_NO_THROW(io::parse_scenario(kVersion + "[initial]\nphi = 0.0\n", "planar.toml"));
}

TEST(SlewingKeys, TheResolvedFileReadsBackToTheSameSlewingCrane) {
  const std::string text = kVersion +
                           "[slewing]\nj0 = 80.0\noffset = 0.25\ndirection = \"negative\"\n"
                           "spool = [[0.0, 0.0], [0.5, 0.8], [4.0, 0.8], [4.5, 0.0]]\nrelief_pressure_b = 22e6\n"
                           "phi_min = -1.0\nphi_max = 2.0\n"
                           "[initial]\nphi = 0.5\npsi = 0.1\npsi_dot = -0.2\n";
  const Scenario s = io::parse_scenario(text, "slewing.toml");
  EXPECT_EQ(s.slewing.drive.direction, Direction::retract);
  const Scenario back = io::parse_scenario(io::to_toml(s), "resolved.toml");
  EXPECT_TRUE(back.slewing.enabled);
  EXPECT_EQ(io::to_json(back), io::to_json(s));
  EXPECT_EQ(io::to_json(s).at("slewing").at("direction"), "negative");
  EXPECT_EQ(io::to_json(s).at("initial").at("psi_dot"), -0.2);
  // an override on the scenario keeps its slewing crane and its given relief setting
  const Scenario more = io::with_override(s, "slewing.toml", "slewing.qmax=2e-4", {});
  EXPECT_TRUE(more.slewing.enabled);
  EXPECT_EQ(more.slewing.drive.qmax, 2e-4);
  EXPECT_EQ(more.slewing.drive.relief_pressure_b, 22e6);
  EXPECT_EQ(more.initial.psi, 0.1);
}

TEST(SlewingKeys, TheNumbersOfTheFormatHoldTheSlewingKeys) {
  const std::vector<std::string> keys = numeric_keys();
  for (const char* k : {"slewing.j0", "slewing.displacement", "slewing.phi_max", "slewing.spool[0].opening",
                        "initial.phi", "initial.psi_dot"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
}

TEST(SlewingKeys, TheTemplateHoldsTheSlewingTableAsAnExampleThatRunsWhenUncommented) {
  const std::string text = io::scenario_template(paper_scenario());
  EXPECT_NE(text.find("\n# [slewing]  # "), std::string::npos);
  EXPECT_NE(text.find("\n# j0 = 100.0\n"), std::string::npos);
  EXPECT_FALSE(io::parse_scenario(text, "mine.toml").slewing.enabled);
  // uncommenting the table and its keys gives the slewing crane with the defaults
  std::string on = text;
  const auto at = on.find("# [slewing]");
  const auto end = on.find("\n# [vehicle]", at);  // the [vehicle] example follows
  std::string block = on.substr(at, end - at);
  for (std::size_t p = 0; (p = block.find("\n# ", p)) != std::string::npos;) {
    const std::size_t eol = block.find('\n', p + 1);
    const std::string line = block.substr(p + 3, eol - p - 3);
    if (line.find(" = ") != std::string::npos && line.find(' ') == line.find(" = ")) block.erase(p + 1, 2);
    ++p;
  }
  block.replace(0, 2, "");
  on.replace(at, end - at, block);
  const Scenario s = io::parse_scenario(on, "mine.toml");
  EXPECT_TRUE(s.slewing.enabled);
  EXPECT_EQ(io::to_json(s).at("slewing"), io::to_json(io::parse_scenario(kVersion + "[slewing]\n", "x")).at("slewing"));
}

}  // namespace
}  // namespace jibsim
