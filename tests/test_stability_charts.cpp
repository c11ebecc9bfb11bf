// test_stability_charts.cpp - the [vehicle] table (read, written back, --set, refused
// without [slewing]) and the stability and capacity charts by slew angle (charts.hpp)
// against the model's stability_capacity and pose_capacity called on their own; the
// commands `jibsim chart stability` and `jibsim chart capacity`.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/stability.hpp"
#include "jibsim/studies/charts.hpp"
#include "jibsim/util/error.hpp"
#include "support.hpp"

namespace {

using namespace jibsim;

// the paper's crane on its default slewing column and vehicle
constexpr const char* kVehicleToml = "format_version = 1\n[slewing]\ncolumn_mass = 400.0\n[vehicle]\n";

Scenario vehicle_scenario() { return io::parse_scenario(kVehicleToml, "vehicle.toml"); }

// the stability capacity of a pose at a slew angle, from the model's function itself
StabilityCapacity model_capacity(const Scenario& s, double alpha, double beta, double u3, double phi) {
  Vec6 q;
  q << alpha, beta, u3, 0.0, phi, 0.0;
  return stability_capacity(s.crane, s.slewing, s.vehicle, q);
}

TEST(VehicleTable, IsReadWrittenBackAndSetByOverride) {
  const Scenario s = io::parse_scenario(
      "format_version = 1\n[slewing]\ncolumn_mass = 350.0\n[vehicle]\nmass = 7000.0\ncg = [0.5, 0.1, -1.0]\n"
      "supports = [[-0.5, -2.2], [3.5, -1.0], [3.5, 1.0], [-0.5, 2.2]]\nground = -1.8\nstability_factor = 1.3\n",
      "v.toml");
  EXPECT_TRUE(s.vehicle.enabled);
  EXPECT_EQ(s.slewing.column_mass, 350.0);
  EXPECT_EQ(s.vehicle.mass, 7000.0);
  EXPECT_EQ(s.vehicle.cg, Vec3(0.5, 0.1, -1.0));
  ASSERT_EQ(s.vehicle.supports.size(), 4u);
  EXPECT_EQ(s.vehicle.supports[1], Vec2(3.5, -1.0));
  EXPECT_EQ(s.vehicle.ground, -1.8);
  EXPECT_EQ(s.vehicle.stability_factor, 1.3);
  // the resolved file holds the table and reads back to the same vehicle
  const std::string toml = io::to_toml(s);
  EXPECT_NE(toml.find("\n[vehicle]\nmass = 7000.0\ncg = [0.5, 0.1, -1.0]\n"
                      "supports = [[-0.5, -2.2], [3.5, -1.0], [3.5, 1.0], [-0.5, 2.2]]\n"),
            std::string::npos)
      << toml;
  const Scenario back = io::parse_scenario(toml, "back.toml");
  EXPECT_TRUE(back.vehicle.enabled);
  EXPECT_EQ(back.vehicle.supports, s.vehicle.supports);
  EXPECT_EQ(back.vehicle.cg, s.vehicle.cg);
  EXPECT_EQ(io::to_json(back)["vehicle"]["supports"][3][1], 2.2);
  // --set like any key; a vehicle key enables the table as the table does
  const Scenario set = io::parse_scenario("format_version = 1\n[slewing]\n", "s.toml", {"vehicle.mass=6500"});
  EXPECT_TRUE(set.vehicle.enabled);
  EXPECT_EQ(set.vehicle.mass, 6500.0);
  // the planar crane's file has none of it
  const Scenario planar = paper_scenario();
  EXPECT_FALSE(planar.vehicle.enabled);
  EXPECT_EQ(io::to_toml(planar).find("vehicle"), std::string::npos);
  EXPECT_FALSE(io::to_json(planar).contains("vehicle"));
}

TEST(VehicleTable, NeedsTheSlewingTable) {
  try {
    io::parse_scenario("format_version = 1\n[vehicle]\n", "v.toml");
    FAIL() << "a [vehicle] table without [slewing] was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "vehicle");
    EXPECT_NE(std::string(e.what()).find("needs a [slewing] table"), std::string::npos) << e.what();
  }
}

TEST(StabilityChart, RowsAreTheModelsCapacityAtEveryPoseAndSlewAngle) {
  const Scenario s = vehicle_scenario();
  const std::vector<std::array<double, 3>> poses{{-0.3, -1.2, 1.0}, {0.2, -0.5, 1.5}};
  const std::vector<double> slews = slew_grid(s.slewing, 12);
  ASSERT_EQ(slews.size(), 12u);
  EXPECT_EQ(slews[0], -std::numbers::pi);
  EXPECT_NEAR(slews[3], -std::numbers::pi / 2, 1e-15);
  const std::vector<StabilityPoint> rows = stability_chart(s, poses, slews);
  ASSERT_EQ(rows.size(), 24u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& p = poses[k / slews.size()];
    const StabilityCapacity c = model_capacity(s, p[0], p[1], p[2], slews[k % slews.size()]);
    EXPECT_EQ(rows[k].phi, slews[k % slews.size()]);
    EXPECT_EQ(rows[k].alpha, p[0]);
    EXPECT_EQ(rows[k].capacity, c.capacity) << k;
    EXPECT_EQ(rows[k].tipping_edge, c.tipping_edge) << k;
  }
  // end stops short of a turn: the grid spans them, both ends included
  Slewing stops = s.slewing;
  stops.phi_min = -1.0;
  stops.phi_max = 2.0;
  const std::vector<double> limited = slew_grid(stops, 4);
  EXPECT_EQ(limited, (std::vector<double>{-1.0, 0.0, 1.0, 2.0}));
  EXPECT_EQ(sector_middles(stops, 3), (std::vector<double>{-0.5, 0.5, 1.5}));
  EXPECT_THROW(slew_grid(s.slewing, 1), InputError);
}

TEST(CapacityChart, LimitSwitchesFromHydraulicsToStabilityWhereTheCapacitiesCross) {
  // the default vehicle, a light truck: over its rear and its sides the cylinders limit
  // the full reach, over the cab (the pads' edge 0.3 m from the axis) the vehicle tips first
  const Scenario s = vehicle_scenario();
  const int sectors = 36;
  const CapacityChart chart = capacity_chart(s, ChartGrid{9, 9, 2}, sectors, "vehicle.toml");
  ASSERT_EQ(chart.slews.size(), std::size_t(sectors));
  // each sector's point of the longest telescope at its largest outreach: one pose, the
  // farthest-reaching one, in every sector
  const double u3 = chart.load.u3_values.back();
  std::vector<const CapacityPoint*> far(sectors, nullptr);
  for (const CapacityPoint& c : chart.points) {
    if (c.u3 != u3) continue;
    const auto k = std::size_t(std::find(chart.slews.begin(), chart.slews.end(), c.phi) - chart.slews.begin());
    ASSERT_LT(k, far.size());
    if (!far[k] || c.outreach > far[k]->outreach) far[k] = &c;
  }
  for (const CapacityPoint* c : far) {
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->pose, far[0]->pose);
  }
  // the crossing: a sector the hydraulics limit next to one the stability limits
  int crossing = -1;
  for (int k = 0; k < sectors && crossing < 0; ++k)
    if (far[k]->limit == CapacityLimit::hydraulics && far[(k + 1) % sectors]->limit == CapacityLimit::stability)
      crossing = k;
  ASSERT_GE(crossing, 0) << "no sector where the limit switches from hydraulics to stability";
  const PoseCapacity& p = chart.load.poses[far[crossing]->pose];
  const PoseCapacity load = pose_capacity(s, p.alpha, p.beta, p.u3);
  const double phi_h = chart.slews[crossing], phi_s = chart.slews[(crossing + 1) % sectors];
  const StabilityCapacity at_h = model_capacity(s, p.alpha, p.beta, p.u3, phi_h);
  const StabilityCapacity at_s = model_capacity(s, p.alpha, p.beta, p.u3, phi_s);
  // both capacities there as the model gives them, the smaller the chart's
  for (const auto& [c, st] : {std::pair{far[crossing], at_h}, std::pair{far[(crossing + 1) % sectors], at_s}}) {
    EXPECT_EQ(c->load_capacity, load.capacity);
    EXPECT_EQ(c->limiting_cylinder, load.limiting);
    EXPECT_EQ(c->stability_capacity, st.capacity);
    EXPECT_EQ(c->tipping_edge, st.tipping_edge);
    EXPECT_EQ(c->capacity, std::min(load.capacity, st.capacity));
  }
  EXPECT_LE(load.capacity, at_h.capacity);
  EXPECT_LT(at_s.capacity, load.capacity);
  // the two capacities cross between the sectors: bisection on the slew angle finds
  // where the stability capacity falls to the load chart's
  double lo = phi_h, hi = phi_s < phi_h ? phi_s + 2.0 * std::numbers::pi : phi_s;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (model_capacity(s, p.alpha, p.beta, p.u3, mid).capacity >= load.capacity ? lo : hi) = mid;
  }
  EXPECT_NEAR(model_capacity(s, p.alpha, p.beta, p.u3, lo).capacity, load.capacity, 1e-6 * load.capacity);
  EXPECT_GT(lo, phi_h);
  EXPECT_LT(hi, phi_s < phi_h ? phi_s + 2.0 * std::numbers::pi : phi_s);
}

TEST(CapacityChart, NeedsAVehicle) {
  Scenario s = paper_scenario();
  s.slewing.enabled = true;
  try {
    capacity_chart(s, ChartGrid{3, 3, 2}, 8, "s.toml");
    FAIL() << "a capacity chart without a vehicle";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "vehicle");
  }
  EXPECT_THROW(capacity_chart(vehicle_scenario(), ChartGrid{3, 3, 2}, 3, "s.toml"), InputError);
}

class StabilityChartCommand : public jibsim::test::DirectoryTest {
 protected:
  StabilityChartCommand() : DirectoryTest("jibsim_stability_chart_") {}
  void SetUp() override {
    DirectoryTest::SetUp();
    jibsim::test::write_text(dir_ / "vehicle.toml", kVehicleToml);
  }
  std::string out() const { return jibsim::test::quoted((dir_ / "out").string()); }
  std::string scenario() const { return jibsim::test::quoted((dir_ / "vehicle.toml").string()); }
};

TEST_F(StabilityChartCommand, WritesOneRowPerPoseAndSlewAngleGiven) {
  const auto r = jibsim("chart stability " + scenario() + " -o " + out() +
                        " --pose -0.3:-1.2:1 --pose 0.2:-0.5:1.5 --slew 0 --slew 1.5707963267948966 --slew 3.141592653589793");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 poses at 3 slew angles: 6 rows"), std::string::npos) << r.out;
  std::string header;
  const auto rows = jibsim::test::csv_rows(dir_ / "out" / "stability_chart.csv", &header);
  EXPECT_EQ(header, "alpha[rad],beta[rad],u3[m],phi[rad],stability_capacity[kg],tipping_edge[1]");
  ASSERT_EQ(rows.size(), 6u);
  const Scenario s = vehicle_scenario();
  for (const auto& f : rows) {
    ASSERT_EQ(f.size(), 6u);
    const StabilityCapacity c = model_capacity(s, std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[3]));
    EXPECT_EQ(std::stod(f[4]), c.capacity);
    EXPECT_EQ(std::stoi(f[5]), c.tipping_edge);
  }
  // over the rear (phi = 0) the rear wheels' edge 1 tips, over the cab (pi) the pads' edge 3
  EXPECT_EQ(rows[0][5], "1");
  EXPECT_EQ(rows[2][5], "3");
  // outriggers wider than the reach: no edge limits, inf and -1
  const auto wide = jibsim("chart stability " + scenario() + " -o " + out() +
                           " --set 'vehicle.supports=[[-9.0, -9.0], [9.0, -9.0], [9.0, 9.0], [-9.0, 9.0]]' --pose -0.3:-1.2:1 "
                           "--slew 0.5");
  ASSERT_EQ(wide.code, 0) << wide.err;
  const auto unlimited = jibsim::test::csv_rows(dir_ / "out" / "stability_chart.csv");
  ASSERT_EQ(unlimited.size(), 1u);
  EXPECT_EQ(unlimited[0][4], "inf");
  EXPECT_EQ(unlimited[0][5], "-1");
  // without --pose and --slew: the working range's grid at the grid of slew angles
  const auto grid = jibsim("chart stability " + scenario() + " -o " + out() +
                           " --alpha-points 3 --gamma-points 3 --u3-points 2 --slew-points 8");
  ASSERT_EQ(grid.code, 0) << grid.err;
  EXPECT_EQ(jibsim::test::csv_rows(dir_ / "out" / "stability_chart.csv").size(), 3u * 3u * 2u * 8u);
}

TEST_F(StabilityChartCommand, CapacityChartWritesItsFilesAndPage) {
  const auto r = jibsim("chart capacity " + scenario() + " -o " + out() +
                        " --alpha-points 5 --gamma-points 5 --u3-points 2 --sectors 12 --report");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"capacity_chart.csv", "capacity_chart.svg", "capacity_chart.pdf", "capacity_chart.png",
                        "capacity_chart.html"})
    EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / f)) << f;
  std::string header;
  const auto rows = jibsim::test::csv_rows(dir_ / "out" / "capacity_chart.csv", &header);
  EXPECT_EQ(header,
            "phi[rad],u3[m],outreach[m],load_capacity[kg],stability_capacity[kg],capacity[kg],limit[text],"
            "limiting_cylinder[1],tipping_edge[1],alpha[rad],beta[rad]");
  ASSERT_FALSE(rows.empty());
  for (const auto& f : rows) {
    ASSERT_EQ(f.size(), 11u);
    const double load = std::stod(f[3]), stability = std::stod(f[4]);
    EXPECT_EQ(std::stod(f[5]), std::min(load, stability));
    EXPECT_EQ(f[6], stability < load ? "stability" : "hydraulics");
  }
  EXPECT_NE(jibsim::test::read_text(dir_ / "out" / "capacity_chart.html").find("support polygon"), std::string::npos);
}

TEST_F(StabilityChartCommand, BadInputIsExitThreeNamingTheKeyAndTheValue) {
  const struct {
    std::string args, expected;
  } cases[] = {
      {"chart stability --pose -0.3:-1.2:1 --slew 0", ": vehicle: the stability needs a [vehicle] table"},
      {"chart capacity", ": vehicle: the stability needs a [vehicle] table"},
      {"chart stability " + scenario() + " --slew 9", "--slew 9: outside the slew's end stops"},
      {"chart stability " + scenario() + " --slew x", "--slew x: expected a slew angle PHI in rad"},
      {"chart stability " + scenario() + " --pose 3:0:1", "--pose 3:0:1: outside the working range"},
      {"chart stability " + scenario() + " --slew-points 1", "--slew-points 1: a grid needs at least 2 points"},
      {"chart capacity " + scenario() + " --sectors 3", "--sectors 3: a capacity chart needs at least 4 sectors"},
      {"chart capacity " + scenario() + " --set vehicle.stability_factor=0.5",
       "--set: vehicle.stability_factor = 0.5: must be in [1, 10]"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = jibsim(c.args + " -o " + out());
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "stability_chart.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "capacity_chart.csv"));
  }
}

}  // namespace
