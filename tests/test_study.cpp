// test_study.cpp - the combination study: the all-at-once strategy ends on the
// target pose within the closing ramp's travel, one-after-another strategies take
// longer than all at once, every strategy gives one row whose measures meet their
// relations (the cycle, the energy of the displaced oil, peaks over areas and holding
// forces), the standard study gives the table docs/STUDIES.md prints, bad options and
// unreachable targets are refused by name, and `jibsim study combinations` writes its
// files. Targets are short (1 s of motion) to keep the runs quick, except the standard
// study's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/report/study_output.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/studies/study.hpp"
#include "support.hpp"

namespace jibsim {
namespace {

namespace fs = std::filesystem;

// a short study: the target is where the all-at-once motion is after about a second
study::Options short_study(std::vector<std::string> strategies) {
  study::Options o;
  o.target_time = 1.0;
  o.settle = 0.5;
  o.strategies = std::move(strategies);
  return o;
}

const study::StrategyResult& row(const study::StudyResult& r, const std::string& name) {
  for (const study::StrategyResult& w : r.rows)
    if (w.strategy.name == name) return w;
  throw std::runtime_error("no row " + name);
}

TEST(Study, AllAtOnceEndsOnTheTargetWithinTheRampsTravel) {
  const Scenario base;
  const study::StudyResult r = study::run_study(base, short_study({"all-at-once"}));
  ASSERT_EQ(r.rows.size(), 1u);
  const study::StrategyResult& w = r.rows.front();
  ASSERT_TRUE(w.status.ok()) << w.status.message;
  EXPECT_TRUE(w.all_closed);
  EXPECT_TRUE(w.target_reached);
  // the motion up to the targets is the one the target was taken from, so all three
  // links reach their targets at that time and are shut one ramp later (to a sample)
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(w.close_time[i], r.target.from_time + 0.1, 2e-3) << i;
  EXPECT_NEAR(w.measures.value("cycle_time"), r.target.from_time + 0.1, 2e-3);
  // the closing ramp lets each link run on by less than its rate times the ramp; the
  // tolerances are those rates from the run, so check them against an independent
  // bound: the rates of the links never exceed the flow-limited rod speeds
  const Crane& c = base.crane;
  const double w1 = c.cylinders[0].qmax / c.cylinders[0].area;  // rod speeds [m/s]
  const double w3 = c.cylinders[2].qmax / c.cylinders[2].area;
  const double lever1 = std::abs(cylinder1_kinematics(c.linkage, r.target.alpha).dU1_dalpha);
  EXPECT_GT(w.final_error[0], 0.0);  // overshoot in the sense of motion
  EXPECT_LT(w.final_error[0], 1.5 * w1 / lever1 * 0.1);
  EXPECT_GT(w.final_error[2], 0.0);
  EXPECT_LT(w.final_error[2], w3 * 0.1);
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(w.final_error[k]), w.tolerance[k]) << k;
}

TEST(Study, OneAfterAnotherTakesLongerThanAllAtOnce) {
  const study::StudyResult r = study::run_study(Scenario{}, short_study({"all-at-once", "sequential", "pair"}));
  const study::StrategyResult& all = row(r, "all-at-once");
  ASSERT_TRUE(all.target_reached);
  for (const study::StrategyResult& w : r.rows) {
    if (w.strategy.kind == study::StrategyKind::simultaneous) continue;
    ASSERT_TRUE(w.target_reached) << w.strategy.name << ": " << w.note;
    // the links run in turn, each over a good part of the time all of them take together
    EXPECT_GT(w.measures.value("cycle_time"), all.measures.value("cycle_time") + 0.5) << w.strategy.name;
    // a later stage opens only once the one before has shut (up to the snap of an
    // opening time onto the output grid, 1e-9 relative)
    const auto& stages = w.strategy.stages;
    for (std::size_t k = 1; k < stages.size(); ++k)
      for (const study::StageValve& later : stages[k])
        for (const study::StageValve& before : stages[k - 1])
          EXPECT_GE(w.open_time[later.cylinder], w.close_time[before.cylinder] * (1.0 - 1e-9)) << w.strategy.name;
  }
}

TEST(Study, EveryStrategyGivesOneRowWhoseMeasuresMeetTheirRelations) {
  const Scenario base;
  const Crane& c = base.crane;
  const study::StudyResult r = study::run_study(base, short_study({}));
  const std::vector<study::Strategy> all = study::standard_strategies(r.options.stagger_delays);
  ASSERT_EQ(r.rows.size(), all.size());
  EXPECT_EQ(all.size(), 3u + 6u + 3u + 1u + 2u);
  // the rod lengths at the start pose and at a final pose (kinematics, docs/MODEL.md §4)
  auto lengths = [&](double alpha, double beta, double u3) {
    return std::array<double, 3>{cylinder1_kinematics(c.linkage, alpha).U1,
                                 cylinder2_kinematics(c.linkage, beta - alpha).U2, u3};
  };
  const std::array<double, 3> u_start = lengths(r.start.alpha, r.start.beta, r.start.u3);
  const std::array<double, 3> holding = holding_forces(base, r.start.alpha, r.start.beta, r.start.u3);
  std::set<std::string> names;
  for (const study::StrategyResult& w : r.rows) {
    SCOPED_TRACE(w.strategy.name);
    names.insert(w.strategy.name);
    EXPECT_TRUE(w.status.ok()) << w.status.message;
    EXPECT_TRUE(w.all_closed);
    EXPECT_EQ(w.target_reached, w.strategy.kind != study::StrategyKind::single);
    const Measures& m = w.measures;
    // the cycle ends when the last valve that opened is shut
    double last_close = 0.0;
    for (int i = 0; i < 3; ++i)
      if (std::isfinite(w.close_time[i])) last_close = std::max(last_close, w.close_time[i]);
    EXPECT_NEAR(m.value("cycle_time"), last_close, 1e-9);
    // the paper's drive takes Pn A_i from the supply per metre each rod runs in its
    // commanded sense, so the hydraulic energy is Pn times the displaced oil of the
    // start and final poses (every rod runs one way; to the integration's tolerance)
    const std::array<double, 3> u_end = lengths(r.target.alpha + w.final_error[0], r.target.beta + w.final_error[1],
                                                r.target.u3 + w.final_error[2]);
    double displaced = 0.0;
    for (int i = 0; i < 3; ++i) displaced += c.cylinders[i].area * std::abs(u_end[i] - u_start[i]);
    EXPECT_NEAR(m.value("hydraulic_energy"), c.hydraulics.pn * displaced, 1e-6 * c.hydraulics.pn * displaced);
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      // p_i = d_i F_i / A_i: the peaks of one are the other's over the area
      EXPECT_NEAR(m.value("peak_pressure" + n), m.value("peak_force" + n) / c.cylinders[i].area,
                  1e-9 * m.value("peak_pressure" + n))
          << n;
      // the dynamic coefficient over the statics at the start pose, from the Lagrangian
      EXPECT_NEAR(m.value("dynamic_coefficient" + n), m.value("peak_force" + n) / std::abs(holding[i]),
                  1e-6 * m.value("dynamic_coefficient" + n))
          << n;
    }
    // the cargo: a swing above the hanging weight, the residual within the largest
    EXPECT_GT(m.value("max_rope_tension"), c.m4 * c.g);
    EXPECT_LE(m.value("residual_sway_peak"), m.value("largest_sway") + 1e-12);
    // the reactions: at least the statics at the start pose (docs/STUDIES.md §2.1)
    EXPECT_GT(m.value("peak_reaction_O"), 87.5e3);
    EXPECT_GT(m.value("peak_reaction_E"), 15.4e3);
  }
  EXPECT_EQ(names.size(), r.rows.size());

  // the CSV: a header and one row per strategy, every row as wide as the header, and
  // numbers everywhere but in the opening and closing times of valves that stay shut
  std::istringstream csv(report::study_csv(r));
  const auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream in(l);
    for (std::string x; std::getline(in, x, ',');) f.push_back(x);
    if (!l.empty() && l.back() == ',') f.push_back("");
    return f;
  };
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split(line);
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = split(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    ASSERT_LT(rows, r.rows.size());
    const study::StrategyResult& w = r.rows[rows];
    for (std::size_t k = 0; k < f.size(); ++k) {
      // every header is name[unit]; a measure's field is empty exactly when it is absent
      ASSERT_EQ(header[k].back(), ']') << header[k];
      const std::string name = header[k].substr(0, header[k].find('['));
      const int m = measure_index(name);
      if (m >= 0)
        EXPECT_EQ(f[k].empty(), !w.measures.present(m)) << name << " in " << line;
      else if (name.rfind("open", 0) != 0 && name.rfind("close", 0) != 0 && name != "note")
        EXPECT_FALSE(f[k].empty()) << name << " in " << line;
      EXPECT_NE(f[k], "nan") << name;
    }
    ++rows;
  }
  EXPECT_EQ(rows, r.rows.size());
}

// ---------------------------------------------------------------------------------------
// the standard study of the paper's crane against the table docs/STUDIES.md §2.1 prints
// (README.md's table summarises it): every number of every row, to its printed digits

// a documented number with the tolerance of its printed digits: half a unit of the last
// digit, and a little for the rounding of the value the docs were made from
struct Printed {
  double value, tol;
};
Printed printed(const std::string& text, double unit) {
  const auto dot = text.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
  return {std::stod(text) * unit, 0.51 * std::pow(10.0, -decimals) * unit};
}

std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line.substr(1));
  for (std::string c; std::getline(in, c, '|');) {
    const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  return cells;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');) out.push_back(x.substr(x.find_first_not_of(' ')));
  return out;
}

TEST(Study, TheStandardStudyGivesTheDocumentedTable) {
  const std::string doc = test::read_text(fs::path(JIBSIM_SOURCE_DIR) / "docs" / "STUDIES.md");
  const auto at = doc.find("| strategy | cycle [s] | target reached |");
  ASSERT_NE(at, std::string::npos) << "docs/STUDIES.md has no table of the study";
  std::istringstream in(doc.substr(at));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = table_cells(line);
  std::getline(in, line);  // |---|...

  study::Options o;  // the documented study: the target where all at once is at 5 s
  const study::StudyResult r = study::run_study(Scenario{}, o);
  constexpr double kDeg = M_PI / 180.0;
  int rows = 0;
  while (std::getline(in, line) && line.rfind("| ", 0) == 0) {
    const std::vector<std::string> c = table_cells(line);
    ASSERT_EQ(c.size(), header.size()) << line;
    SCOPED_TRACE(c[0]);
    const study::StrategyResult& w = row(r, c[0]);
    const Measures& m = w.measures;
    auto expect = [&](const char* measure, const std::string& text, double unit) {
      const Printed p = printed(text, unit);
      EXPECT_NEAR(m.value(measure), p.value, p.tol) << measure << ", documented " << text;
    };
    expect("cycle_time", c[1], 1.0);
    EXPECT_EQ(c[2], w.target_reached ? "yes" : "one link");
    expect("largest_sway", c[3], kDeg);
    expect("residual_sway_peak", c[4], kDeg);
    expect("residual_sway_amplitude", c[5], kDeg);
    const std::vector<std::string> p = split_list(c[6]), k = split_list(c[7]), kl = split_list(c[8]);
    ASSERT_EQ(p.size(), 3u);
    ASSERT_EQ(k.size(), 3u);
    ASSERT_EQ(kl.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      expect(("peak_pressure" + n).c_str(), p[i], 1e6);
      expect(("dynamic_coefficient" + n).c_str(), k[i], 1.0);
      expect(("dynamic_coefficient_larger_holding" + n).c_str(), kl[i], 1.0);
    }
    expect("peak_reaction_O", c[9], 1e3);
    expect("peak_reaction_E", c[10], 1e3);
    expect("max_rope_tension", c[11], 1e3);
    expect("hydraulic_energy", c[12], 1e3);
    expect("dissipated_energy", c[13], 1e3);
    EXPECT_EQ(c[14], to_string(w.status.reason));
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(r.rows.size()));
}

void expect_refused(const study::Options& o, const std::string& key) {
  try {
    study::run_study(Scenario{}, o);
    ADD_FAILURE() << "accepted a bad " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.source(), "study");
  }
}

TEST(Study, BadOptionsAndUnreachableTargetsAreRefused) {
  study::Options o = short_study({"all-at-once"});
  o.target_alpha = 3.0;  // past the lever-arm loss of cylinder 1
  expect_refused(o, "target-alpha");
  o = short_study({"all-at-once"});
  o.target_alpha = 0.0;
  o.target_beta = 2.5;  // gamma = 2.5 rad: past the toggle or where the linkage opens
  expect_refused(o, "target-beta");
  o = short_study({"all-at-once"});
  o.target_u3 = -2.0;
  expect_refused(o, "target-u3");
  o = short_study({"all-at-once"});
  o.close_ramp = 0.0;
  expect_refused(o, "ramp");
  o = short_study({"no-such-strategy"});
  expect_refused(o, "strategies");
  o = short_study({"all-at-once"});
  o.target_time = 60.0;  // the all-at-once motion runs into a limit long before
  expect_refused(o, "target-time");
}

// the tool in a fresh directory: exit code, files
// every row of two studies, bit for bit (NaN equal to NaN)
void expect_same_rows(const study::StudyResult& a, const study::StudyResult& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    const study::StrategyResult &x = a.rows[k], &y = b.rows[k];
    ASSERT_EQ(x.strategy.name, y.strategy.name);
    EXPECT_EQ(x.status.reason, y.status.reason) << x.strategy.name;
    EXPECT_EQ(x.runs, y.runs) << x.strategy.name;
    EXPECT_EQ(x.note, y.note) << x.strategy.name;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(same(x.open_time[i], y.open_time[i])) << x.strategy.name;
      EXPECT_TRUE(same(x.close_time[i], y.close_time[i])) << x.strategy.name;
    }
    for (std::size_t m = 0; m < measure_table().size(); ++m)
      EXPECT_TRUE(same(x.measures.value(m), y.measures.value(m)))
          << x.strategy.name << " " << measure_table()[m].name << ": " << x.measures.value(m) << " against "
          << y.measures.value(m);
  }
}

TEST(Study, TwoThreadsGiveTheRowsOfOneAndReportEachStrategyDone) {
  // strategies whose stages repeat each other's runs (seq-2-1-3 starts as single-2)
  study::Options o = short_study({"single", "seq-2-1-3", "pair"});
  o.threads = 1;
  const study::StudyResult one = study::run_study(Scenario{}, o);
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  o.threads = 2;
  o.progress = [&calls](std::size_t done, std::size_t total) { calls.emplace_back(done, total); };
  const study::StudyResult two = study::run_study(Scenario{}, o);
  ASSERT_EQ(one.rows.size(), 7u);
  expect_same_rows(one, two);
  // one call per strategy, the count rising by one, the total fixed
  ASSERT_EQ(calls.size(), 7u);
  for (std::size_t k = 0; k < calls.size(); ++k) {
    EXPECT_EQ(calls[k].first, k + 1);
    EXPECT_EQ(calls[k].second, 7u);
  }
}

TEST(Study, ASetStopFlagEndsTheStudyWithInterrupted) {
  study::Options o = short_study({"all-at-once", "single"});
  volatile bool stop = true;
  o.stop_flag = &stop;
  for (int threads : {1, 2}) {
    o.threads = threads;
    EXPECT_THROW(study::run_study(Scenario{}, o), Interrupted) << threads << " threads";
  }
}

class StudyCli : public test::DirectoryTest {
 protected:
  StudyCli() : DirectoryTest("jibsim_study_") {}
};

TEST_F(StudyCli, WritesTheTableTheJsonAndTheFigure) {
  const fs::path out = dir_ / "study";
  const test::Outcome r =
      jibsim("study combinations -o '" + out.string() + "' --target-time 1 --settle 0.5 --strategies all-at-once,seq-1-2-3");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"study.csv", "study.md", "study.json", "figures/study_comparison.svg", "figures/study_comparison.pdf",
                        "figures/study_comparison.png"})
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  const std::string md = test::read_text(out / "study.md");
  EXPECT_NE(md.find("| all-at-once |"), std::string::npos);
  EXPECT_NE(md.find("| seq-1-2-3 |"), std::string::npos);
  // the same table as one self-contained page with the figure inlined
  const std::string html = test::read_text(out / "study.html");
  EXPECT_NE(html.find("<td>all-at-once</td>"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org"));  // only SVG namespaces
  EXPECT_EQ(html.find("<script"), std::string::npos);
  // no temporaries left behind: neither the files' nor the figure's directory
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    EXPECT_NE(e.path().filename().string().rfind(".study-figure", 0), 0u) << e.path();
  }
}

TEST_F(StudyCli, ShowsProgressOnATerminalOnly) {
  // on a terminal (script(1) runs the command on a pseudo-terminal): the progress line
  // up to the last strategy
  const std::string cmd = test::quoted(JIBSIM_BINARY) + " study combinations -o " + test::quoted((dir_ / "a").string()) +
                          " --target-time 1 --settle 0.5 --strategies single --threads 2";
  test::Outcome r = shell("script -qec " + test::quoted(cmd) + " /dev/null");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("study: ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3/3 strategies"), std::string::npos) << r.out;
  // not on a terminal: no progress line, the same table
  r = jibsim("study combinations -o '" + (dir_ / "b").string() +
             "' --target-time 1 --settle 0.5 --strategies single --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("study:"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_text(dir_ / "a" / "study.csv"), test::read_text(dir_ / "b" / "study.csv"));
}

TEST_F(StudyCli, BadInputIsExitCodeThreeWithTheOptionsName) {
  test::Outcome r = jibsim("study combinations -o '" + (dir_ / "s").string() + "' --target-alpha 3");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("target-alpha"), std::string::npos) << r.err;
  r = jibsim("study combinations -o '" + (dir_ / "s").string() + "' --strategies bogus");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("strategies"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "s" / "study.csv"));
}


// ---------------------------------------------------------------------------------------
// the slewing crane: the slew's schedule is a fourth movement

// the shipped slewing crane with a short slew (0.6 s: open over 0.3 s, shut over 0.3 s)
// and `set` applied
Scenario short_slewing(std::vector<std::string> set = {}) {
  set.insert(set.begin(), "slewing.spool=[[0.0, 0.0], [0.3, 1.0], [0.6, 0.0]]");
  return io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml", set);
}

long factorial(int n) { return n <= 1 ? 1 : n * factorial(n - 1); }
long binomial(int n, int k) { return factorial(n) / (factorial(k) * factorial(n - k)); }

TEST(StudySlewing, TheCasesAreBuiltOverFourMovements) {
  // the rule: each movement alone, every order of all of them, every group of at least
  // two and fewer than all with the rest after it, all at once, one stagger per delay
  const std::vector<double> delays{0.25, 0.5};
  for (int n : {3, 4}) {
    long groups = 0;
    for (int k = 2; k < n; ++k) groups += binomial(n, k);
    const long expected = n + factorial(n) + groups + 1 + static_cast<long>(delays.size());
    const std::vector<study::Strategy> all = study::standard_strategies(delays, n);
    EXPECT_EQ(static_cast<long>(all.size()), expected) << n;  // 14 and 41
    std::set<std::string> names;
    std::set<std::vector<int>> orders;
    for (const study::Strategy& st : all) {
      EXPECT_TRUE(names.insert(st.name).second) << st.name;
      // every movement once, none twice
      std::vector<int> seen(n, 0);
      for (const auto& stage : st.stages)
        for (const study::StageValve& v : stage) ++seen.at(v.cylinder);
      const int moved = static_cast<int>(std::count(seen.begin(), seen.end(), 1));
      EXPECT_EQ(moved + std::count(seen.begin(), seen.end(), 0), n) << st.name;
      EXPECT_EQ(moved, st.kind == study::StrategyKind::single ? 1 : n) << st.name;
      if (st.kind == study::StrategyKind::sequential) {
        std::vector<int> order;
        for (const auto& stage : st.stages) order.push_back(stage.at(0).cylinder);
        orders.insert(order);
      }
    }
    EXPECT_EQ(static_cast<long>(orders.size()), factorial(n)) << n;  // every order, once
  }

  // the study of the slewing crane runs them all; the planar study its 14
  const Scenario base = short_slewing();
  study::Options o = short_study({});
  const study::StudyResult r = study::run_study(base, o);
  EXPECT_EQ(r.movements, 4);
  ASSERT_EQ(r.rows.size(), 41u);
  for (const study::StrategyResult& w : r.rows) {
    EXPECT_TRUE(w.status.ok()) << w.strategy.name << ": " << w.note;
    EXPECT_TRUE(w.all_closed) << w.strategy.name << ": " << w.note;
    EXPECT_EQ(w.target_reached, w.strategy.kind != study::StrategyKind::single) << w.strategy.name;
  }
  // the slew starts in a sequence when the movement before it has shut its valve
  const study::StrategyResult& seq = row(r, "seq-4-1-2-3");
  EXPECT_EQ(seq.open_time[kSlewValve], 0.0);
  EXPECT_NEAR(seq.close_time[kSlewValve], 0.6, 1e-9);
  EXPECT_GE(seq.open_time[0], seq.close_time[kSlewValve] - 1e-9);
  const study::StrategyResult& last = row(r, "seq-1-2-3-4");
  EXPECT_GE(last.open_time[kSlewValve], last.close_time[2] - 1e-9);
  EXPECT_NEAR(last.close_time[kSlewValve] - last.open_time[kSlewValve], 0.6, 1e-9);

  // the table: every planar column and the slewing crane's measures
  const std::string csv = report::study_csv(r);
  const std::string head = csv.substr(0, csv.find('\n'));
  for (const char* c : {"open_time4[s]", "close_time4[s]", "largest_rope_angle[rad]", "residual_rope_angle_peak[rad]",
                        "peak_slewing_torque[N m]", "peak_tilting_moment[N m]", "cycle_time[s]", "peak_reaction_O[N]"})
    EXPECT_NE(head.find(c), std::string::npos) << c;
  const std::string md = report::study_markdown(r);
  EXPECT_NE(md.find("slewing torque peak [kN m]"), std::string::npos);
  EXPECT_NE(md.find("| triple-123-then-4 |"), std::string::npos);
}

class StudySlewingCli : public test::DirectoryTest {
 protected:
  StudySlewingCli() : DirectoryTest("jibsim_study_slewing_") {}
};

TEST_F(StudySlewingCli, TheSlewAloneIsTheRunOfItsScheduleWithTheCylindersShut) {
  const Scenario base = short_slewing();
  const study::StudyResult r = study::run_study(base, short_study({"alone-4", "all-at-once"}));
  const study::StrategyResult& w = row(r, "alone-4");
  ASSERT_TRUE(w.all_closed) << w.note;

  // the same schedule written by hand: the cylinders shut, the slew's as the scenario
  // gives it, run by `jibsim run` to the row's end
  Scenario s = base;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  s.solver.t_end = w.t_end;
  test::write_text(dir_ / "slew.toml", io::to_toml(s));
  const test::Outcome run = jibsim("run '" + (dir_ / "slew.toml").string() + "' -o '" + (dir_ / "run").string() + "'");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(test::read_text(dir_ / "run" / "summary.json"));

  // every measure of the row is the run's, the slewing crane's among them
  int compared = 0;
  for (const MeasureInfo& i : measure_table()) {
    if (!(i.outputs & kInStudy) || !measure_applies(i, base)) continue;
    const bool present = w.measures.absent_reason(i.name).empty();
    ASSERT_EQ(summary["measures"].contains(i.name), present) << i.name;
    if (!present) continue;
    EXPECT_EQ(w.measures.value(i.name), summary["measures"][i.name].get<double>()) << i.name;
    ++compared;
  }
  EXPECT_GT(compared, 40);
  for (const char* n : {"largest_rope_angle", "residual_rope_angle_peak", "peak_slewing_torque", "peak_tilting_moment"})
    EXPECT_TRUE(w.measures.absent_reason(n).empty()) << n;

  // the links held: the cylinders do no work, all the drives' work is the slew's (the
  // trapezoid over 1 ms samples of a smooth power: to 1e-4 of the work)
  SimulationOptions so;
  const SimulationResult direct = simulate(s, so);
  ASSERT_TRUE(direct.status.ok());
  double slew_work = 0.0, cylinder_work = 0.0;
  for (std::size_t k = 1; k < direct.samples.size(); ++k) {
    const Sample &e = direct.samples[k], &b = direct.samples[k - 1];
    slew_work += 0.5 * (e.torque_slew * e.phi_dot + b.torque_slew * b.phi_dot) * (e.t - b.t);
    for (int i = 0; i < 3; ++i) cylinder_work += 0.5 * (e.f[i] * e.u_dot[i] + b.f[i] * b.u_dot[i]) * (e.t - b.t);
  }
  ASSERT_GT(slew_work, 1.0);  // [J]
  EXPECT_LT(std::abs(cylinder_work), 1e-12 * slew_work);  // a locked rod: rates of rounding only
  EXPECT_NEAR(w.measures.value("final_alpha"), base.initial.alpha, 1e-12);
  EXPECT_NEAR(w.measures.value("final_u3"), base.initial.u3, 1e-12);
  EXPECT_NEAR(w.measures.value("cylinder_work"), slew_work, 1e-4 * slew_work);
  // and the slewing torque is the slew's alone: the same peak as the direct run's
  double peak = 0.0;
  for (const Sample& e : direct.samples)
    if (!at_valve_instant(e)) peak = std::max(peak, std::abs(e.torque_slew));
  EXPECT_EQ(w.measures.value("peak_slewing_torque"), peak);
  // moving the links as well loads the slew otherwise
  EXPECT_NE(row(r, "all-at-once").measures.value("peak_slewing_torque"), peak);
}

class StudyLoadSensingCli : public test::DirectoryTest {
 protected:
  StudyLoadSensingCli() : DirectoryTest("jibsim_study_load_sensing_") {}
};

TEST_F(StudyLoadSensingCli, EachRowCarriesThePumpsMeasuresOfItsRun) {
  // the paper's crane on one load-sensing pump (scenarios/paper2020_load_sensing.toml)
  const Scenario base =
      io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_load_sensing.toml");
  const study::Options o = short_study({"alone-2", "all-at-once"});
  const study::StudyResult r = study::run_study(base, o);
  const char* pump[] = {"largest_pump_pressure", "pump_saturated_time", "pump_energy", "hydraulic_efficiency"};
  for (const char* name : {"alone-2", "all-at-once"}) {
    SCOPED_TRACE(name);
    const study::StrategyResult& w = row(r, name);
    ASSERT_TRUE(w.all_closed) << w.note;
    // the row's schedule run by `jibsim run`: every study measure equal, the pump's among them
    const Scenario s = study::strategy_scenario(base, r.target, w.open_time, o.open_ramp, o.close_ramp, w.t_end);
    test::write_text(dir_ / "case.toml", io::to_toml(s));
    const test::Outcome run = jibsim("run '" + (dir_ / "case.toml").string() + "' -o '" + (dir_ / name).string() + "'");
    ASSERT_EQ(run.code, 0) << run.err;
    const nlohmann::json summary = nlohmann::json::parse(test::read_text(dir_ / name / "summary.json"));
    for (const char* n : pump) {
      ASSERT_TRUE(w.measures.absent_reason(n).empty()) << n;
      EXPECT_EQ(w.measures.value(n), summary["measures"][n].get<double>()) << n;
    }
    // (36.3): the efficiency is the cylinders' work over the pump's energy
    EXPECT_NEAR(w.measures.value("hydraulic_efficiency"),
                w.measures.value("cylinder_work") / w.measures.value("pump_energy"), 1e-12);
    EXPECT_TRUE(summary["physical"].get<bool>()) << summary["physical_reasons"].dump();
  }
  // the three valves ask the pump for 92.6 L/min, more than its 90: all at once holds it
  // at its limit longer than cylinder 2 alone (58.6 L/min)
  double demand = 0.0;
  for (const Cylinder& c : base.crane.cylinders) demand += c.qmax;
  ASSERT_GT(demand, base.crane.hydraulics.pump_max_flow);
  ASSERT_LT(base.crane.cylinders[1].qmax, base.crane.hydraulics.pump_max_flow);
  EXPECT_GT(row(r, "all-at-once").measures.value("pump_saturated_time"),
            row(r, "alone-2").measures.value("pump_saturated_time") + 0.1);

  // study.csv and study.md show them; a constant-pressure study does not
  const std::string csv = report::study_csv(r);
  for (const char* col : {"largest_pump_pressure[Pa]", "pump_saturated_time[s]", "pump_energy[J]", "hydraulic_efficiency[1]"})
    EXPECT_NE(csv.find(col), std::string::npos) << col;
  // the rankings are among the rows that reach the target: both rows taken as reaching it
  study::StudyResult reached = r;
  for (study::StrategyResult& w : reached.rows) w.target_reached = true;
  const std::string md = report::study_markdown(reached);
  const study::StrategyResult& lower = row(r, "alone-2");
  const study::StrategyResult& efficient =
      row(r, "alone-2").measures.value("hydraulic_efficiency") > row(r, "all-at-once").measures.value("hydraulic_efficiency")
          ? row(r, "alone-2") : row(r, "all-at-once");
  for (const std::string& text :
       {std::string("| pump pressure peak [MPa] | pump saturated [s] | pump energy [kJ] | efficiency |"),
        fmt::format("- least time with the pump saturated: alone-2 ({:.3g} s)", lower.measures.value("pump_saturated_time")),
        fmt::format("- highest hydraulic efficiency: {} ({:.3g})", efficient.strategy.name,
                    efficient.measures.value("hydraulic_efficiency"))})
    EXPECT_NE(md.find(text), std::string::npos) << text << "\n" << md;
  // every row of the table has as many cells as the header
  std::istringstream lines(md);
  std::size_t cells = 0;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("| ", 0) == 0 || line.rfind("|---", 0) == 0) {
      const std::size_t n = std::count(line.begin(), line.end(), '|');
      if (cells == 0) cells = n;
      EXPECT_EQ(n, cells) << line;
    }
  const study::StudyResult plain = study::run_study(Scenario{}, short_study({"all-at-once"}));
  EXPECT_EQ(report::study_csv(plain).find("pump_"), std::string::npos);
  EXPECT_EQ(report::study_markdown(plain).find("pump"), std::string::npos);
}

TEST_F(StudySlewingCli, ASlewScheduleThatDoesNotEndShutIsRefusedByName) {
  const fs::path out = dir_ / "s";
  const std::string scenario = std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml";
  const test::Outcome r = jibsim("study combinations '" + scenario + "' -o '" + out.string() +
                                 "' --set 'slewing.spool=[[0.0, 0.0], [0.2, 0.6]]'");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("slewing.spool = [[0, 0], [0.2, 0.6]]: the slew is a movement of the move"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "study.csv"));
}

}  // namespace
}  // namespace jibsim
