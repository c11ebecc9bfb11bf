// test_plausible_ranges.cpp - the table of plausible magnitudes (plausible_ranges.hpp,
// docs/SCENARIO.md, "Plausible ranges"): every number of the format has a range,
// validate() refuses a value just outside each one naming the source, the key, the value
// and the range, the shipped scenarios lie inside, and the docs hold the table the code
// has.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "jibsim/model/scenario_keys.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/plausible_ranges.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/sim/simulator.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using jibsim::InputError;
using jibsim::PlausibleRange;
using jibsim::plausible_range;

namespace {

// the concrete keys a row of the table stands for, each with a --set that puts `v` there
struct Probe {
  std::string key;       // as a message names it
  std::string override;  // KEY=VALUE
};
std::vector<Probe> probes(const PlausibleRange& r, double v) {
  std::string key(r.key);
  const bool integer = key == "solver.max_steps" || key == "solver.max_samples";
  const std::string x = integer ? fmt::format("{:.0f}", v) : jibsim::io::toml_number(v);
  std::vector<std::string> tables{""};
  if (key.rfind("cylinderN.", 0) == 0) tables = {"cylinder1", "cylinder2", "cylinder3"};
  std::vector<Probe> out;
  for (std::string t : tables) {
    const std::string k = t.empty() ? key : t + key.substr(9);
    if (k.find(".spool[k].") != std::string::npos || k.find(".flow_curve[k].") != std::string::npos)
      t = k.substr(0, k.find('.'));  // [cylinderN], [slewing]
    if (k.ends_with(".spool[k].t"))
      out.push_back({t + ".spool[1].t", t + ".spool=[[0.0, 0.0], [" + x + ", 1.0]]"});
    else if (k.ends_with(".spool[k].opening"))
      out.push_back({t + ".spool[1].opening", t + ".spool=[[0.0, 0.0], [0.1, " + x + "]]"});
    else if (k.ends_with(".flow_curve[k].opening"))
      out.push_back({t + ".flow_curve[0].opening", t + ".flow_curve=[[" + x + ", 0.5]]"});
    else if (k.ends_with(".flow_curve[k].fraction"))
      out.push_back({t + ".flow_curve[0].fraction", t + ".flow_curve=[[0.5, " + x + "]]"});
    else if (k.starts_with("control.path[k]."))
      out.push_back({"control.path[0]." + k.substr(16),
                     k.ends_with(".t")     ? "control.path=[[" + x + ", 5.0, 1.0]]"
                     : k.ends_with(".x")   ? "control.path=[[0.0, " + x + ", 1.0]]"
                     : k.ends_with(".phi") ? "control.path=[[0.0, 5.0, 1.0, " + x + "]]"
                                           : "control.path=[[0.0, 5.0, " + x + "]]"});
    else if (k.starts_with("vehicle.supports[k]."))
      out.push_back({"vehicle.supports[0]." + k.substr(20),
                     k.ends_with(".x") ? "vehicle.supports=[[" + x + ", 0.0]]" : "vehicle.supports=[[0.0, " + x + "]]"});
    else if (k == "vehicle.cg[i]") {
      const jibsim::Vec3 def = jibsim::Scenario{}.vehicle.cg;
      for (int i = 0; i < 3; ++i) {
        std::array<std::string, 3> e;
        for (int j = 0; j < 3; ++j) e[j] = j == i ? x : jibsim::io::toml_number(def[j]);
        out.push_back({fmt::format("vehicle.cg[{}]", i), fmt::format("vehicle.cg=[{}, {}, {}]", e[0], e[1], e[2])});
      }
    } else if (k == "control.target[3]") {
      // the optional fourth entry, the slew angle
      out.push_back({k, "control.target=[-0.3, -1.2, 1.0, " + x + "]"});
    } else if (k.ends_with("[i]") || k.ends_with("]")) {
      // an array of three: the element(s) of the row, the others at their defaults
      const std::string base = k.substr(0, k.find('['));
      const jibsim::Scenario d;
      const std::array<double, 3> def = base == "control.target" ? std::array<double, 3>(d.control.target)
                                        : base == "control.kp"   ? d.control.kp
                                        : base == "control.ki"   ? d.control.ki
                                                                 : d.control.weights;
      for (int i = 0; i < 3; ++i) {
        if (!k.ends_with("[i]") && k != fmt::format("{}[{}]", base, i)) continue;
        std::array<std::string, 3> e;
        for (int j = 0; j < 3; ++j) e[j] = j == i ? x : jibsim::io::toml_number(def[j]);
        out.push_back({fmt::format("{}[{}]", base, i), fmt::format("{}=[{}, {}, {}]", base, e[0], e[1], e[2])});
      }
    } else {
      out.push_back({k, k + "=" + x});
    }
  }
  return out;
}

// a value beyond a bound: half the bound's magnitude further out, or a thousandth of
// the range beyond a bound of 0
double outside_low(const PlausibleRange& r) { return r.lo - (r.lo != 0.0 ? 0.5 * std::abs(r.lo) : 1e-3 * r.hi); }
double outside_high(const PlausibleRange& r) { return r.hi + (r.hi != 0.0 ? 0.5 * std::abs(r.hi) : 1e-3 * -r.lo); }

// the error parse_scenario throws for the paper's case with `set`, or none
std::optional<InputError> refusal(const std::string& set) {
  try {
    jibsim::io::parse_scenario(jibsim::io::embedded_paper_toml(), "<paper>", {set});
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

}  // namespace

TEST(PlausibleRanges, EveryNumberOfTheFormatHasOne) {
  const std::vector<std::string> keys = jibsim::numeric_keys();
  EXPECT_GT(keys.size(), 100u);
  for (const std::string& k : keys) ASSERT_NE(plausible_range(k), nullptr) << k;
  // and every row stands for a key of the format
  std::set<std::string> used;
  for (const std::string& k : keys) used.insert(std::string(plausible_range(k)->key));
  for (const PlausibleRange& r : jibsim::plausible_ranges()) {
    EXPECT_TRUE(used.count(std::string(r.key))) << r.key << " names no key of the format";
    EXPECT_LT(r.lo, r.hi) << r.key;
    EXPECT_FALSE(r.unit.empty()) << r.key;
    EXPECT_FALSE(r.why.empty()) << r.key;
  }
}

TEST(PlausibleRanges, ValuesJustOutsideAreRefusedWithTheRange) {
  int refused = 0;
  for (const PlausibleRange& r : jibsim::plausible_ranges()) {
    for (const double v : {outside_low(r), outside_high(r)}) {
      for (const Probe& p : probes(r, v)) {
        SCOPED_TRACE(p.override);
        const std::optional<InputError> e = refusal(p.override);
        ASSERT_TRUE(e.has_value()) << "accepted";
        EXPECT_EQ(e->source(), jibsim::kOverrideSource);
        EXPECT_EQ(e->key(), p.key) << e->what();
        EXPECT_EQ(e->problem().rfind("must be in [", 0), 0u) << e->what();
        EXPECT_NE(e->problem().find("] " + std::string(r.unit) + " (" + std::string(r.why) + ")"), std::string::npos)
            << e->what();
        ++refused;
      }
    }
  }
  EXPECT_GT(refused, 200);
}

TEST(PlausibleRanges, FromAFileTheMessageNamesTheFile) {
  try {
    jibsim::io::parse_scenario("[crane]\nl3 = 1e-12\n", "case.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "case.toml: crane.l3 = 1e-12: must be in [0.1, 50] m (" + std::string(plausible_range("crane.l3")->why) +
                  ")");
  }
}

TEST(PlausibleRanges, TheShippedScenariosLieInside) {
  // validate() runs on every load; the paper's case is also the struct defaults
  EXPECT_NO_THROW(jibsim::validate(jibsim::paper_scenario(), "defaults"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(JIBSIM_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    EXPECT_NO_THROW(jibsim::io::load_scenario_file(e.path().string())) << e.path();
  }
  EXPECT_GE(files, 3);
}

TEST(PlausibleRanges, TheDocsHoldTheTableOfTheCode) {
  const std::string doc = jibsim::test::read_text(fs::path(JIBSIM_SOURCE_DIR) / "docs" / "SCENARIO.md");
  const std::string table = jibsim::plausible_ranges_markdown();
  EXPECT_NE(doc.find(table), std::string::npos)
      << "docs/SCENARIO.md does not hold the table of src/model/plausible_ranges.cpp; it should read:\n"
      << table;
}

// ---------------------------------------------------------------------------------------
// the corners of the ranges that make the equations stiffest: a sanity time limit, not a
// speed measurement (docs/VERIFICATION.md, "The corners of the plausible ranges";
// bench/ measures speed)

namespace {

struct Corner {
  const char* name;
  std::vector<std::string> sets;
};

// "cylinderN.KEY=V" for all three cylinders
std::vector<std::string> all3(const std::string& key, const std::string& v) {
  return {"cylinder1." + key + "=" + v, "cylinder2." + key + "=" + v, "cylinder3." + key + "=" + v};
}
std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const std::vector<std::string> kLightest{"crane.m1=10", "crane.m2=10", "crane.m3=10", "crane.m4=1", "crane.l3=0.1"};
const std::vector<std::string> kCompressible{"hydraulics.model=\"compressible\"", "hydraulics.air_fraction=0.005"};
const std::vector<std::string> kStiffestOil{"hydraulics.oil_bulk_modulus=3e9", "hydraulics.hose_bulk_modulus=2e11",
                                            "hydraulics.steel_bulk_modulus=2e11"};

const std::vector<Corner>& stiff_corners() {
  static const std::vector<Corner> corners{
      {"lightest crane, shortest rope, strongest gravity", kLightest + std::vector<std::string>{"crane.g=30"}},
      {"lightest crane on the largest cylinders at the highest pressure",
       kLightest + all3("area", "0.05") + std::vector<std::string>{"hydraulics.pn=1e8"}},
      {"compressible: stiffest oil in the smallest volumes, largest cylinders",
       kCompressible + kStiffestOil + all3("dead_volume_a", "1e-5") + all3("dead_volume_b", "1e-5") +
           all3("area", "0.05") + std::vector<std::string>{"hydraulics.pn=1e8"}},
      {"compressible: the telescope into its stiffest end stop",
       kCompressible + std::vector<std::string>{"hydraulics.end_stop_stiffness=1e10", "hydraulics.end_stop_damping=0",
                                                "hydraulics.end_stop_width=1e-5", "cylinder3.retracted_length=0.5",
                                                "cylinder3.stroke=0.6"}},
      {"compressible: tightest tolerances",
       kCompressible + std::vector<std::string>{"solver.rtol=1e-12", "solver.atol=1e-14"}},
  };
  return corners;
}

}  // namespace

TEST(PlausibleRangeCorners, TenSecondRunsEndWithinABoundedNumberOfSteps) {
  // the work of a 10 s run at the stiffest corners of the ranges, in CVODE steps (a
  // count, the same on every machine): the slowest corner takes about 0.9 M steps
  constexpr long kStepBound = 2'000'000;
  for (const Corner& c : stiff_corners()) {
    SCOPED_TRACE(c.name);
    const jibsim::Scenario s = jibsim::io::parse_scenario(jibsim::io::embedded_paper_toml(), "<corner>",
                                                          c.sets + std::vector<std::string>{"solver.output_dt=0.01"});
    ASSERT_EQ(s.solver.t_end, 10.0);
    jibsim::SimulationOptions options;
    options.sample_loads = false;
    options.energy_account = false;
    const jibsim::SimulationResult r = jibsim::simulate(s, options);
    // it ends, one way or another (completed, a geometric limit, or CVODE's own limit of
    // solver.max_steps between two outputs), within the bound
    EXPECT_LT(r.stats.steps, kStepBound) << to_string(r.status.reason);
    std::printf("  %-70s %-15s t = %-10.4g %8ld steps\n", c.name, to_string(r.status.reason), r.status.t,
                r.stats.steps);
  }
}
