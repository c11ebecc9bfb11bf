// test_slewing_charts.cpp - the load, range and lever charts of a slewing crane
// (charts.hpp, "Slewing crane"): `jibsim chart load`, `range` and `levers` of the shipped
// slewing scenario against the same file without its [slewing] table, column by column to
// the bit; the slewing bearing's axial force and tilting moment at the capacity against
// the weights and their radii (world_points); and the capacity a rated bearing
// (slewing.bearing_moment_rating, bearing_axial_rating) limits, against its closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/studies/charts.hpp"
#include "support.hpp"

namespace {

using namespace jibsim;

// relative tolerance of a capacity or load against its closed form: the affine fits of
// two masses 1000 kg apart and the products of world_points round at ~1e-15 relative
constexpr double kClosedForm = 1e-11;

const std::filesystem::path kSlewingFile = std::filesystem::path(JIBSIM_SOURCE_DIR) / "scenarios" / "paper2020_slewing.toml";

// the file's text without its [slewing] table (up to the next table's header)
std::string without_slewing(const std::string& text) {
  const std::size_t from = text.find("\n[slewing]");
  const std::size_t to = text.find("\n[", from + 1);
  EXPECT_NE(from, std::string::npos);
  EXPECT_NE(to, std::string::npos);
  return text.substr(0, from) + text.substr(to);
}

// the weights of the sections and the cargo m4 [kg] and their radii from the slewing axis
// at rest at a pose (phi = 0: the world x), (S2) [m]: the bearing's loads at rest by hand
struct Weights {
  double sections;         // m1 + m2 + m3 [kg]
  double sections_moment;  // sum m_i x_i of the sections [kg m]
  double cargo_radius;     // x of the cargo [m]
};
Weights weights(const Scenario& s, double alpha, double beta, double u3) {
  Vec6 q;
  q << alpha, beta, u3, 0.0, 0.0, 0.0;
  const WorldPoints w = world_points(s.crane, s.slewing, q);
  const Crane& c = s.crane;
  return {c.m1 + c.m2 + c.m3, c.m1 * w.c1.x() + c.m2 * w.c2.x() + c.m3 * w.c3.x(), w.cargo.x()};
}

Scenario slewing_scenario() { return io::load_scenario_file(kSlewingFile.string(), {}); }

TEST(SlewingCharts, BearingLoadsAtTheCapacityAreTheWeightsAndTheirMoments) {
  const Scenario s = slewing_scenario();
  ASSERT_TRUE(s.slewing.enabled);
  for (const auto& [alpha, beta, u3] : {std::tuple{-0.3, -1.2, 1.0}, std::tuple{0.2, -0.5, 1.5}}) {
    const PoseCapacity p = pose_capacity(s, alpha, beta, u3);
    const Weights w = weights(s, alpha, beta, u3);
    const double g = s.crane.g;
    EXPECT_TRUE(p.slewing);
    EXPECT_EQ(p.limit, CapacityLimit::hydraulics);  // not rated: the cylinders limit
    // [N]: g times the masses beyond the column; [N m]: g times their first moments about the axis
    EXPECT_NEAR(p.bearing_axial_force, g * (w.sections + p.capacity), kClosedForm * p.bearing_axial_force);
    EXPECT_NEAR(p.bearing_tilting_moment, g * (w.sections_moment + p.capacity * w.cargo_radius),
                kClosedForm * std::abs(p.bearing_tilting_moment));
    // the cargo's radius is the offset plus the planar outreach
    EXPECT_NEAR(w.cargo_radius, s.slewing.offset + p.outreach, 1e-12);
  }
}

TEST(SlewingCharts, ARatedBearingLimitsTheCapacityAtItsClosedForm) {
  const Scenario s = slewing_scenario();
  const double alpha = s.initial.alpha, beta = s.initial.beta, u3 = s.initial.u3, g = s.crane.g;
  const PoseCapacity free = pose_capacity(s, alpha, beta, u3);
  const Weights w = weights(s, alpha, beta, u3);
  ASSERT_GT(free.capacity, 100.0);

  // the moment rating at half the moment of the free capacity: M(m) = g (S + m x4) = rating
  Scenario rated = s;
  rated.slewing.bearing_moment_rating = 0.5 * free.bearing_tilting_moment;
  const double by_moment = (rated.slewing.bearing_moment_rating / g - w.sections_moment) / w.cargo_radius;
  ASSERT_GT(by_moment, 0.0);
  ASSERT_LT(by_moment, free.capacity);
  PoseCapacity p = pose_capacity(rated, alpha, beta, u3);
  EXPECT_NEAR(p.capacity, by_moment, kClosedForm * by_moment);
  EXPECT_EQ(p.limit, CapacityLimit::bearing);
  EXPECT_EQ(p.limiting, -1);
  EXPECT_NEAR(p.bearing_tilting_moment, rated.slewing.bearing_moment_rating,
              kClosedForm * rated.slewing.bearing_moment_rating);
  // divided by a dynamic factor as the cylinders' capacity is
  EXPECT_NEAR(pose_capacity(rated, alpha, beta, u3, 2.0).capacity, 0.5 * by_moment, kClosedForm * by_moment);

  // the axial rating: g (m1 + m2 + m3 + m) = rating
  rated = s;
  rated.slewing.bearing_axial_rating = g * (w.sections + 0.25 * free.capacity);
  p = pose_capacity(rated, alpha, beta, u3);
  EXPECT_NEAR(p.capacity, 0.25 * free.capacity, kClosedForm * free.capacity);
  EXPECT_EQ(p.limit, CapacityLimit::bearing);
  // an empty crane already beyond the rating holds nothing
  rated.slewing.bearing_axial_rating = 0.5 * g * w.sections;
  EXPECT_EQ(pose_capacity(rated, alpha, beta, u3).capacity, 0.0);

  // ratings above what the cylinders hold change nothing
  rated = s;
  rated.slewing.bearing_moment_rating = 2.0 * free.bearing_tilting_moment;
  rated.slewing.bearing_axial_rating = 2.0 * free.bearing_axial_force;
  p = pose_capacity(rated, alpha, beta, u3);
  EXPECT_EQ(p.capacity, free.capacity);
  EXPECT_EQ(p.limit, CapacityLimit::hydraulics);
  EXPECT_EQ(p.limiting, free.limiting);
}

TEST(SlewingCharts, TheCapacityChartByRatedSectorSaysBearing) {
  // the paper's crane on its vehicle with a bearing rated below every pose's hydraulic
  // capacity: the capacity chart's load capacity is the bearing's wherever stability does not bind
  Scenario s = io::parse_scenario("format_version = 1\n[slewing]\ncolumn_mass = 400.0\n[vehicle]\n", "v.toml");
  const PoseCapacity free = pose_capacity(s, s.initial.alpha, s.initial.beta, s.initial.u3);
  s.slewing.bearing_moment_rating = 0.5 * free.bearing_tilting_moment;
  const CapacityChart chart = capacity_chart(s, {5, 5, 2}, 8, "v.toml");
  int bearing = 0;
  for (const CapacityPoint& c : chart.points) {
    const PoseCapacity& p = chart.load.poses[c.pose];
    EXPECT_EQ(c.load_capacity, p.capacity);
    EXPECT_EQ(c.limit, c.stability_capacity < p.capacity ? CapacityLimit::stability : p.limit);
    bearing += c.limit == CapacityLimit::bearing;
  }
  EXPECT_GT(bearing, 0);
  EXPECT_STREQ(to_string(CapacityLimit::bearing), "bearing");
}

class SlewingChartCommand : public jibsim::test::DirectoryTest {
 protected:
  SlewingChartCommand() : DirectoryTest("jibsim_slewing_chart_") {}
  void SetUp() override {
    DirectoryTest::SetUp();
    jibsim::test::write_text(dir_ / "planar.toml", without_slewing(jibsim::test::read_text(kSlewingFile)));
  }
  // `jibsim chart WHAT` of the slewing file and of its planar twin, into dir_/slewing and dir_/planar
  void chart_both(const std::string& what) {
    for (const auto& [file, out] : {std::pair{kSlewingFile, dir_ / "slewing"}, std::pair{dir_ / "planar.toml", dir_ / "planar"}}) {
      const auto r = jibsim("chart " + what + " " + jibsim::test::quoted(file.string()) + " -o " +
                            jibsim::test::quoted(out.string()));
      ASSERT_EQ(r.code, 0) << what << ": " << r.err;
    }
  }
  // every column of the planar table equal to the bit in the slewing one, which may add columns after them
  void expect_planar_columns(const std::string& csv, std::size_t added) {
    SCOPED_TRACE(csv);
    std::string hp, hs;
    const auto planar = jibsim::test::csv_rows(dir_ / "planar" / csv, &hp);
    const auto slewing = jibsim::test::csv_rows(dir_ / "slewing" / csv, &hs);
    ASSERT_EQ(planar.size(), slewing.size());
    ASSERT_GT(planar.size(), 0u);
    ASSERT_EQ(hs.substr(0, hp.size()), hp);
    for (std::size_t r = 0; r < planar.size(); ++r) {
      ASSERT_EQ(slewing[r].size(), planar[r].size() + added) << "row " << r;
      for (std::size_t k = 0; k < planar[r].size(); ++k) EXPECT_EQ(slewing[r][k], planar[r][k]) << "row " << r << " column " << k;
    }
  }
};

TEST_F(SlewingChartCommand, LoadRangeAndLeverChartsAreThoseOfTheJibPlane) {
  chart_both("load --alpha-points 7 --gamma-points 6 --u3-points 3");
  expect_planar_columns("load_grid.csv", 3);
  expect_planar_columns("load_chart.csv", 3);
  std::string header;
  const auto rows = jibsim::test::csv_rows(dir_ / "slewing" / "load_grid.csv", &header);
  EXPECT_TRUE(header.ends_with(",limit[text],bearing_axial_force[N],bearing_tilting_moment[N m]")) << header;
  // the added columns against the model's bearing loads, by the weights (unrated: hydraulics)
  const Scenario s = slewing_scenario();
  for (const auto& f : rows) {
    const double alpha = std::stod(f[0]), beta = std::stod(f[1]), u3 = std::stod(f[2]), m = std::stod(f[7]);
    const Weights w = weights(s, alpha, beta, u3);
    EXPECT_EQ(f[14], "hydraulics");
    EXPECT_NEAR(std::stod(f[15]), s.crane.g * (w.sections + m), kClosedForm * std::stod(f[15]));
    EXPECT_NEAR(std::stod(f[16]), s.crane.g * (w.sections_moment + m * w.cargo_radius), 1e-9 * std::abs(std::stod(f[16])) + 1e-6);
  }
  chart_both("range --alpha-points 7 --gamma-points 6 --u3-points 3");
  expect_planar_columns("load_grid.csv", 3);
  expect_planar_columns("range_outline.csv", 0);
  chart_both("levers --points 21");
  expect_planar_columns("lever_chart.csv", 0);
}

TEST_F(SlewingChartCommand, ARatedBearingIsTheLimitingCause) {
  // the moment rating at half the start pose's moment at its free capacity
  const Scenario s = slewing_scenario();
  const PoseCapacity free = pose_capacity(s, s.initial.alpha, s.initial.beta, s.initial.u3);
  const auto r = jibsim("chart load " + jibsim::test::quoted(kSlewingFile.string()) + " -o " +
                        jibsim::test::quoted((dir_ / "out").string()) +
                        " --alpha-points 5 --gamma-points 5 --u3-points 2 --report --set slewing.bearing_moment_rating=" +
                        std::to_string(0.5 * free.bearing_tilting_moment));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("limited by the slewing bearing; bearing: axial force"), std::string::npos) << r.out;
  const auto rows = jibsim::test::csv_rows(dir_ / "out" / "load_grid.csv");
  int bearing = 0;
  for (const auto& f : rows) {
    if (f[14] != "bearing") continue;
    ++bearing;
    EXPECT_EQ(f[8], "");  // no cylinder limits
  }
  EXPECT_GT(bearing, 0);
  EXPECT_NE(jibsim::test::read_text(dir_ / "out" / "load_chart.html").find("start pose: limited by"), std::string::npos);
}

}  // namespace
