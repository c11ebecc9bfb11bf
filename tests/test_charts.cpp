// test_charts.cpp - the design charts (charts.hpp) against hand statics, a held
// simulation and a brute-force search; the working range; bad input of `jibsim chart`.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "jibsim/studies/charts.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/sim/simulator.hpp"
#include "support.hpp"

namespace {

using namespace jibsim;

// hand statics and the chart's affine holding pressures differ by rounding only
constexpr double kStaticsTol = 1e-9;
// a held run integrates a state at rest: its pressure is the statics' to the solver's
// tolerances (rtol 1e-8)
constexpr double kHeldTol = 1e-6;

// the holding pressures of docs/MODEL.md §5 and §11 by hand: the weights' moments
// G_alpha + G_beta = F1 U1', G_beta = F2 U2', G_u3 = F3, with the cargo at the tip
// hanging straight down; p_i = d_i F_i / A_i. Returns {a_i, b_i} with p_i = a_i + b_i m4.
std::array<std::array<double, 2>, 3> hand_pressures(const Scenario& s, double alpha, double beta, double u3) {
  const Crane& c = s.crane;
  const double g = c.g;
  const double U1p = cylinder1_kinematics(c.linkage, alpha).dU1_dalpha;
  const double U2p = cylinder2_kinematics(c.linkage, beta - alpha).dU2_dgamma;
  // moments per cargo kg and without cargo
  const double Ga0 = g * std::cos(alpha) * (c.m1 * c.l1 / 2 + (c.m2 + c.m3) * c.l1);
  const double Ga1 = g * std::cos(alpha) * c.l1;
  const double Gb0 = g * std::cos(beta) * (c.m2 * c.l2 / 2 + c.m3 * (c.l2 / 2 + u3));
  const double Gb1 = g * std::cos(beta) * (c.l2 + u3);
  const double Gu0 = g * std::sin(beta) * c.m3, Gu1 = g * std::sin(beta);
  const double F[3][2] = {{(Ga0 + Gb0) / U1p, (Ga1 + Gb1) / U1p}, {Gb0 / U2p, Gb1 / U2p}, {Gu0, Gu1}};
  std::array<std::array<double, 2>, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = c.cylinders[i];
    const double d = sign_of(cyl.direction);
    out[i] = {d * F[i][0] / cyl.area, d * F[i][1] / cyl.area};
  }
  return out;
}

TEST(Charts, CapacityAtTheStartPoseIsTheHandStatics) {
  const Scenario s = paper_scenario();
  const InitialState& x = s.initial;
  const auto hand = hand_pressures(s, x.alpha, x.beta, x.u3);
  const HoldingPressures h = holding_pressures(s, x.alpha, x.beta, x.u3);
  double m = INFINITY;
  int limiting = -1;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(h.empty[i], hand[i][0], kStaticsTol * std::abs(hand[i][0])) << i;
    EXPECT_NEAR(h.per_kg[i], hand[i][1], kStaticsTol * std::abs(hand[i][1])) << i;
    // the largest m4 with |a + b m4| <= limit
    const double limit = s.crane.cylinders[i].pressure_limit;
    const double mi = hand[i][1] > 0 ? (limit - hand[i][0]) / hand[i][1] : (-limit - hand[i][0]) / hand[i][1];
    if (mi < m) m = mi, limiting = i;
  }
  const PoseCapacity c = pose_capacity(s, x.alpha, x.beta, x.u3);
  EXPECT_NEAR(c.capacity, m, kStaticsTol * m);
  EXPECT_EQ(c.limiting, limiting);
  // docs/MODEL.md §11: 7.99 MPa holds 500 kg in cylinder 1, so cylinder 1 limits first
  EXPECT_EQ(c.limiting, 0);
  EXPECT_NEAR(std::abs(c.pressure[0]), s.crane.cylinders[0].pressure_limit, kStaticsTol * 20e6);
  EXPECT_NEAR(c.lifting_moment, m * s.crane.g * c.outreach, 1e-9 * c.lifting_moment);
}

TEST(Charts, AHeldRunAtTheCapacityHasItsLimitingPressureAtTheLimit) {
  Scenario s = paper_scenario();
  const PoseCapacity c = pose_capacity(s, s.initial.alpha, s.initial.beta, s.initial.u3);
  s.crane.m4 = c.capacity;
  for (Cylinder& cyl : s.crane.cylinders) cyl.spool.points = {{0.0, 0.0}};  // every valve closed
  s.solver.t_end = 0.5;
  s.solver.output_dt = 0.05;
  const SimulationResult r = simulate(s);
  ASSERT_FALSE(r.samples.empty());
  const double limit = s.crane.cylinders[c.limiting].pressure_limit;
  for (const Sample& m : r.samples) {
    EXPECT_NEAR(std::abs(m.p[c.limiting]), limit, kHeldTol * limit) << m.t;
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(m.p[i]), limit * (1 + kHeldTol)) << i;
  }
}

// the standard move's factor against a run of that move: the scenario's own schedule
// carrying the mass the factor names; its peak |f_i| over the hand statics' holding
// force at the start, the largest over the cylinders, is the factor, and that mass is
// the start's static capacity divided by it (samples at a valve's switching instant
// left out, as the measures leave them out)
TEST(Charts, MoveFactorIsTheDynamicCoefficientOfARunOfTheMove) {
  const Scenario paper = paper_scenario();
  const MoveFactor f = standard_move_factor(paper, "test");
  EXPECT_GT(f.factor, 1.0);
  EXPECT_NEAR(f.carried * f.factor, f.static_capacity, 2 * kMoveFactorTol * f.static_capacity);
  EXPECT_DOUBLE_EQ(f.static_capacity,
                   pose_capacity(paper, paper.initial.alpha, paper.initial.beta, paper.initial.u3).capacity);

  Scenario s = paper;
  s.crane.m4 = f.carried;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const auto hand = hand_pressures(s, s.initial.alpha, s.initial.beta, s.initial.u3);
  double k = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = s.crane.cylinders[i];
    const double held = std::abs((hand[i][0] + hand[i][1] * f.carried) * cyl.area);  // |F_i| = |p_i| A_i
    for (const Sample& m : r.samples)
      if (!at_valve_instant(m)) k = std::max(k, std::abs(m.f[i]) / held);  // as the peaks of measures.hpp
  }
  // the measures locate the peak force in continuous time: at least the samples' peak,
  // above it by the crest between two 1 ms samples (a few 1e-9 here)
  constexpr double kBetweenSamples = 1e-6;  // relative
  EXPECT_GE(f.factor, k * (1.0 - kStaticsTol));
  EXPECT_NEAR(f.factor, k, kBetweenSamples * k);
  // the rated capacity of every pose is its static one divided by the factor, with the
  // pressures at it
  const PoseCapacity stat = pose_capacity(paper, -0.2, -1.0, 1.5), rated = pose_capacity(paper, -0.2, -1.0, 1.5, f.factor);
  EXPECT_NEAR(rated.capacity * f.factor, stat.capacity, 1e-12 * stat.capacity);
  EXPECT_EQ(rated.limiting, stat.limiting);
  const HoldingPressures h = holding_pressures(paper, -0.2, -1.0, 1.5);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(rated.pressure[i], h.empty[i] + h.per_kg[i] * rated.capacity);
  EXPECT_LT(std::abs(rated.pressure[rated.limiting]), paper.crane.cylinders[rated.limiting].pressure_limit);
}

// the brute-force load chart: the largest capacity over `poses` of outreach >= r
double best_beyond(const std::vector<PoseCapacity>& poses, double r) {
  double best = -1.0;
  for (const PoseCapacity& p : poses)
    if (p.outreach >= r) best = std::max(best, p.capacity);
  return best;
}

TEST(Charts, EnvelopeAgainstABruteForceSearchOverAFinerGrid) {
  const Scenario s = paper_scenario();
  const ChartGrid coarse{9, 9, 3};
  const LoadChart chart = load_chart(s, coarse, "test");
  const WorkingRange& w = chart.range;
  // a finer grid that holds every coarse point: 4 fine steps per coarse step
  const int na = 4 * (coarse.alpha_points - 1) + 1, ng = 4 * (coarse.gamma_points - 1) + 1;
  for (std::size_t k = 0; k < chart.u3_values.size(); ++k) {
    SCOPED_TRACE(k);
    const double u3 = chart.u3_values[k];
    std::vector<PoseCapacity> fine;
    for (int j = 0; j < ng; ++j)
      for (int i = 0; i < na; ++i) {
        const double a = w.alpha.lo + (w.alpha.hi - w.alpha.lo) * i / (na - 1);
        const double gm = w.gamma.lo + (w.gamma.hi - w.gamma.lo) * j / (ng - 1);
        fine.push_back(pose_capacity(s, a, a + gm, u3));
      }
    // the resolution of the coarse grid: the largest change of outreach and of capacity
    // from a coarse pose to its neighbour, over both directions (a cell's diagonal)
    const std::size_t base = k * coarse.alpha_points * coarse.gamma_points;
    double dr = 0, dc = 0;
    for (int dir = 0; dir < 2; ++dir) {
      double dr_dir = 0, dc_dir = 0;
      for (int j = 0; j < coarse.gamma_points; ++j)
        for (int i = 0; i < coarse.alpha_points; ++i) {
          const int i2 = i + (dir == 0), j2 = j + (dir == 1);
          if (i2 >= coarse.alpha_points || j2 >= coarse.gamma_points) continue;
          const PoseCapacity& p = chart.poses[base + j * coarse.alpha_points + i];
          const PoseCapacity& q = chart.poses[base + j2 * coarse.alpha_points + i2];
          dr_dir = std::max(dr_dir, std::abs(p.outreach - q.outreach));
          dc_dir = std::max(dc_dir, std::abs(p.capacity - q.capacity));
        }
      dr += dr_dir, dc += dc_dir;
    }
    // the chart's curve as a function: the largest capacity of its points at or beyond r
    const std::vector<EnvelopePoint>& curve = chart.curves[k];
    ASSERT_FALSE(curve.empty());
    auto chart_at = [&](double r) {
      const double c = capacity_at(curve, r);
      return std::isnan(c) ? -1.0 : c;
    };
    for (const PoseCapacity& p : fine) {
      const double r = p.outreach;
      const double brute = best_beyond(fine, r);
      // never above the brute force, and below it by the grid's resolution at most
      EXPECT_LE(chart_at(r), brute * (1 + 1e-12)) << r;
      EXPECT_GE(chart_at(r - dr) + dc, brute) << r;
    }
    // the curve rises toward shorter outreach and holds only poses of this extension
    for (std::size_t e = 1; e < curve.size(); ++e) {
      EXPECT_LT(curve[e - 1].outreach, curve[e].outreach);
      EXPECT_GT(curve[e - 1].capacity, curve[e].capacity);
    }
    for (const EnvelopePoint& e : curve) EXPECT_EQ(chart.poses[e.pose].u3, u3);
  }
}

// every pose of a chart lies within the strokes, before the toggle and away from the
// lever-arm loss
void expect_inside(const Scenario& s, const LoadChart& chart) {
  const LinkageGeometry& g = s.crane.linkage;
  const double u0[3] = {cylinder1_kinematics(g, s.initial.alpha).U1,
                        cylinder2_kinematics(g, s.initial.beta - s.initial.alpha).U2, s.initial.u3};
  for (const PoseCapacity& p : chart.poses) {
    const Cylinder1Kinematics k1 = cylinder1_kinematics(g, p.alpha);
    const Cylinder2Kinematics k2 = cylinder2_kinematics(g, p.beta - p.alpha);
    EXPECT_GE(k1.dU1_dalpha, kChartMinLeverArm) << p.alpha;
    EXPECT_LE(k2.dU2_dgamma, -kChartMinLeverArm) << p.beta - p.alpha;  // before the toggle
    EXPECT_GT(k2.closing_margin, kLinkageMarginStop);
    const double u[3] = {k1.U1, k2.U2, p.u3};
    for (int i = 0; i < 3; ++i) {
      const ChamberGeometry geo = chamber_geometry(s.crane.cylinders[i], u0[i]);
      EXPECT_GE(u[i], geo.u_retracted) << i;
      EXPECT_LE(u[i], geo.u_retracted + geo.stroke) << i;
    }
    EXPECT_TRUE(outside_working_range(s, p.alpha, p.beta, p.u3).empty());
  }
}

TEST(Charts, PosesPastTheToggleOrTheLeverArmLossOrOutsideTheStrokesAreNeverInAChart) {
  // the paper's crane: derived strokes, so the lever-arm losses and the toggle bound it
  const Scenario paper = paper_scenario();
  const LoadChart a = load_chart(paper, {21, 21, 3}, "test");
  expect_inside(paper, a);
  const double toggle = find_toggle_gamma(paper.crane.linkage, -0.9, 3.0);
  EXPECT_LT(a.range.gamma.hi, toggle);
  EXPECT_GT(a.range.gamma.hi, toggle - 0.05);  // the toggle, not a stroke, ends it
  EXPECT_GT(a.range.alpha.lo, paper.crane.linkage.theta3 - paper.crane.linkage.theta2);

  // given strokes that cut the range: the chart's ends lie on them
  Scenario s = paper_scenario();
  s.crane.cylinders[0].retracted_length = 1.2, s.crane.cylinders[0].stroke = 0.6;   // U1 in [1.2, 1.8]
  s.crane.cylinders[1].retracted_length = 1.5, s.crane.cylinders[1].stroke = 0.45;  // U2 in [1.5, 1.95]
  s.crane.cylinders[2].retracted_length = 0.8, s.crane.cylinders[2].stroke = 0.9;   // u3 in [0.8, 1.7]
  const LoadChart b = load_chart(s, {21, 21, 3}, "test");
  expect_inside(s, b);
  const LinkageGeometry& g = s.crane.linkage;
  EXPECT_NEAR(cylinder1_kinematics(g, b.range.alpha.lo).U1, 1.2, 1e-9);
  EXPECT_NEAR(cylinder1_kinematics(g, b.range.alpha.hi).U1, 1.8, 1e-9);
  EXPECT_NEAR(cylinder2_kinematics(g, b.range.gamma.lo).U2, 1.95, 1e-9);
  EXPECT_NEAR(cylinder2_kinematics(g, b.range.gamma.hi).U2, 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(b.u3_values.front(), 0.8);
  EXPECT_DOUBLE_EQ(b.u3_values.back(), 1.7);
  // a pose just outside a stroke, and one past the toggle, are refused by name
  EXPECT_NE(outside_working_range(s, b.range.alpha.hi + 1e-3, b.range.alpha.hi + 1e-3 + b.range.gamma.lo, 1.0)
                .find("cylinder 1's stroke"),
            std::string::npos);
  EXPECT_NE(outside_working_range(paper, 0.0, toggle + 0.01, 1.0).find("toggle"), std::string::npos);
}

// the outline of a sector of a finer grid, against the chart's: the finer grid holds
// every coarse pose, so its outer bound reaches at least as far and its inner bound
// as near; the coarse one is short of it by at most the coarse grid's resolution
TEST(Charts, RangeOutlineAgainstABruteForceSearchOverAFinerGrid) {
  const Scenario s = paper_scenario();
  const ChartGrid coarse{9, 9, 3};
  constexpr int kSectors = 36;
  const RangeChart chart = range_chart(s, coarse, kSectors, "test");
  const WorkingRange& w = chart.load.range;
  const int na = 4 * (coarse.alpha_points - 1) + 1, ng = 4 * (coarse.gamma_points - 1) + 1,
            nu = 4 * (coarse.u3_points - 1) + 1;
  std::vector<std::array<double, 2>> tips, cargo;
  for (int k = 0; k < nu; ++k)
    for (int j = 0; j < ng; ++j)
      for (int i = 0; i < na; ++i) {
        const double a = w.alpha.lo + (w.alpha.hi - w.alpha.lo) * i / (na - 1);
        const double gm = w.gamma.lo + (w.gamma.hi - w.gamma.lo) * j / (ng - 1);
        const double u3 = w.u3.lo + (w.u3.hi - w.u3.lo) * k / (nu - 1);
        const PoseCapacity p = pose_capacity(s, a, a + gm, u3);
        tips.push_back({p.tip_x, p.tip_y});
        cargo.push_back({p.outreach, p.height});
      }
  // the coarse grid's resolution: the largest step between neighbouring poses' points,
  // over the three directions of the grid (a cell's diagonal)
  const int ca = coarse.alpha_points, cg = coarse.gamma_points, cu = coarse.u3_points;
  auto resolution = [&](auto point) {
    double res = 0.0;
    for (int dir = 0; dir < 3; ++dir) {
      double d = 0.0;
      for (int k = 0; k < cu; ++k)
        for (int j = 0; j < cg; ++j)
          for (int i = 0; i < ca; ++i) {
            const int i2 = i + (dir == 0), j2 = j + (dir == 1), k2 = k + (dir == 2);
            if (i2 >= ca || j2 >= cg || k2 >= cu) continue;
            const auto p = point(chart.load.poses[(k * cg + j) * ca + i]);
            const auto q = point(chart.load.poses[(k2 * cg + j2) * ca + i2]);
            d = std::max(d, std::hypot(p[0] - q[0], p[1] - q[1]));
          }
      res += d;
    }
    return res;
  };
  struct Case {
    const char* name;
    const ReachOutline& outline;
    const std::vector<std::array<double, 2>>& fine;
    double resolution;
  } cases[] = {
      {"tip", chart.tip, tips, resolution([](const PoseCapacity& p) { return std::array{p.tip_x, p.tip_y}; })},
      {"cargo", chart.cargo, cargo, resolution([](const PoseCapacity& p) { return std::array{p.outreach, p.height}; })},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const ReachOutline brute = reach_outline(c.fine, kSectors);
    ASSERT_FALSE(c.outline.outer.empty());
    EXPECT_EQ(c.outline.outer.size(), c.outline.inner.size());
    // the sector of a direction, as the outline's definition
    auto sector = [](double direction) { return int(std::floor((direction + M_PI) / (2 * M_PI / kSectors))); };
    for (std::size_t b = 0; b < brute.outer.size(); ++b) {
      const int k = sector(brute.outer[b].direction);
      const auto same = std::find_if(c.outline.outer.begin(), c.outline.outer.end(),
                                     [&](const OutlinePoint& o) { return sector(o.direction) == k; });
      if (same == c.outline.outer.end()) {
        // a sector the coarse grid misses: a coarse point lies within the resolution
        double nearest = INFINITY;
        for (const OutlinePoint& o : c.outline.outer)
          nearest = std::min(nearest, std::hypot(o.x - brute.outer[b].x, o.y - brute.outer[b].y));
        EXPECT_LE(nearest, c.resolution) << k;
        continue;
      }
      const OutlinePoint& inner = c.outline.inner[same - c.outline.outer.begin()];
      EXPECT_LE(same->distance, brute.outer[b].distance * (1 + 1e-12)) << k;
      EXPECT_GE(same->distance + c.resolution, brute.outer[b].distance) << k;
      EXPECT_GE(inner.distance * (1 + 1e-12), brute.inner[b].distance) << k;
      EXPECT_LE(inner.distance, brute.inner[b].distance + c.resolution) << k;
    }
    // the outline's points are grid points of their own sectors, in order
    for (std::size_t e = 0; e < c.outline.outer.size(); ++e) {
      const auto p = c.name[0] == 't' ? std::array{chart.load.poses[c.outline.outer[e].pose].tip_x,
                                                   chart.load.poses[c.outline.outer[e].pose].tip_y}
                                      : std::array{chart.load.poses[c.outline.outer[e].pose].outreach,
                                                   chart.load.poses[c.outline.outer[e].pose].height};
      EXPECT_EQ(p[0], c.outline.outer[e].x);
      EXPECT_EQ(p[1], c.outline.outer[e].y);
      if (e) EXPECT_LT(sector(c.outline.outer[e - 1].direction), sector(c.outline.outer[e].direction));
    }
  }
  // the cargo hangs l3 below the tip
  for (const PoseCapacity& p : chart.load.poses) {
    EXPECT_NEAR(p.outreach, p.tip_x, 1e-12);
    EXPECT_NEAR(p.height, p.tip_y - s.crane.l3, 1e-12);
  }
}

TEST(Charts, LeverChartMarksTheLossesAndHoldsTheRatedLoad) {
  const Scenario s = paper_scenario();
  const LeverChart c = lever_chart(s, 101, "test");
  // the lever arms are those of linkage.hpp and vanish at the marked losses
  EXPECT_NEAR(cylinder1_kinematics(s.crane.linkage, c.lever_loss_alpha[0]).dU1_dalpha, 0.0, 1e-12);
  EXPECT_NEAR(cylinder2_kinematics(s.crane.linkage, c.toggle_gamma).dU2_dgamma, 0.0, 1e-9);
  // at the start pose's alpha the row's pressure is the hand statics at m4
  const auto hand = hand_pressures(s, s.initial.alpha, s.initial.beta, s.initial.u3);
  for (int i = 0; i < 3; ++i) {
    for (const LeverRow& r : c.rows[i]) EXPECT_TRUE(std::isfinite(r.length));
    EXPECT_FALSE(c.rows[i].empty());
  }
  const LeverRow& last3 = c.rows[2].back();  // the telescope at its longest
  const auto at = hand_pressures(s, s.initial.alpha, s.initial.beta, last3.q);
  EXPECT_NEAR(last3.pressure, at[2][0] + at[2][1] * s.crane.m4, kStaticsTol * std::abs(last3.pressure));
  (void)hand;
}

// ---------------------------------------------------------------------------------------
// the command

class ChartCommand : public jibsim::test::DirectoryTest {
 protected:
  ChartCommand() : DirectoryTest("jibsim_chart_") {}
  std::string out() const { return jibsim::test::quoted((dir_ / "out").string()); }

  // each case of `command` is exit 3 with the expected text and leaves no `file`
  struct BadCase {
    std::string args, expected;
  };
  void expect_exit_three(const std::string& command, const std::vector<BadCase>& cases, const char* file) {
    for (const BadCase& c : cases) {
      SCOPED_TRACE(c.args);
      const auto r = jibsim(command + " -o " + out() + " " + c.args);
      EXPECT_EQ(r.code, 3);
      EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
      EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / file));
    }
  }
};

TEST_F(ChartCommand, WritesTheChartAndTheGivenPoses) {
  const auto r = jibsim("chart load -o " + out() + " --alpha-points 11 --gamma-points 11 --u3-points 3 --pose -0.3:-1.2:1");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"load_grid.csv", "load_chart.csv", "load_chart.svg", "load_poses.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / f)) << f;
  const std::string poses = jibsim::test::read_text(dir_ / "out" / "load_poses.csv");
  EXPECT_EQ(poses.substr(0, poses.find('\n')),
            "alpha[rad],beta[rad],u3[m],outreach[m],height[m],tip_x[m],tip_y[m],capacity[kg],"
            "limiting_cylinder[1],p1[Pa],p2[Pa],p3[Pa],lifting_moment[N m],dynamic_factor[1]");
  // the given pose's capacity is the library's
  const Scenario s = paper_scenario();
  const PoseCapacity c = pose_capacity(s, -0.3, -1.2, 1.0);
  std::vector<std::string> f;
  const std::string row = poses.substr(poses.find('\n') + 1);
  ASSERT_TRUE(split_csv(row.substr(0, row.find('\n')), f));
  ASSERT_EQ(f.size(), 14u);
  EXPECT_DOUBLE_EQ(std::stod(f[7]), c.capacity);
  EXPECT_EQ(f[8], "1");
  EXPECT_EQ(f[13], "1");
  // a given dynamic factor divides every capacity and is in its column
  const auto d = jibsim("chart load -o " + out() + " --alpha-points 3 --gamma-points 3 --u3-points 2 --pose -0.3:-1.2:1 "
                        "--dynamic-factor 1.25");
  ASSERT_EQ(d.code, 0) << d.err;
  const std::string divided = jibsim::test::read_text(dir_ / "out" / "load_poses.csv");
  const std::string drow = divided.substr(divided.find('\n') + 1);
  ASSERT_TRUE(split_csv(drow.substr(0, drow.find('\n')), f));
  ASSERT_EQ(f.size(), 14u);
  EXPECT_DOUBLE_EQ(std::stod(f[7]), c.capacity / 1.25);
  EXPECT_EQ(f[13], "1.25");
  const auto v = jibsim("chart levers -o " + out());
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / "lever_chart.svg"));
}

using jibsim::test::csv_rows;

TEST_F(ChartCommand, EveryReachablePointOfTheRangeChartComesFromAFeasiblePose) {
  const auto r = jibsim("chart range -o " + out() + " --alpha-points 7 --gamma-points 6 --u3-points 3 --sectors 24");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / "range_chart.svg"));
  const Scenario s = paper_scenario();
  // every grid row: a pose inside the working range, its tip and cargo where the pose puts them
  const auto grid = csv_rows(dir_ / "out" / "load_grid.csv");
  EXPECT_EQ(grid.size(), 7u * 6u * 3u);
  for (const auto& f : grid) {
    ASSERT_EQ(f.size(), 14u);
    const double alpha = std::stod(f[0]), beta = std::stod(f[1]), u3 = std::stod(f[2]);
    EXPECT_EQ(outside_working_range(s, alpha, beta, u3), "") << f[0] << " " << f[1] << " " << f[2];
    const PoseCapacity p = pose_capacity(s, alpha, beta, u3);
    EXPECT_DOUBLE_EQ(std::stod(f[3]), p.outreach);
    EXPECT_DOUBLE_EQ(std::stod(f[5]), p.tip_x);
    EXPECT_DOUBLE_EQ(std::stod(f[6]), p.tip_y);
  }
  // every outline row: a feasible pose whose tip or cargo is the row's point
  std::string header;
  const auto outline = csv_rows(dir_ / "out" / "range_outline.csv", &header);
  EXPECT_EQ(header, "point[text],bound[text],direction[rad],distance[m],x[m],y[m],alpha[rad],beta[rad],u3[m],"
                    "capacity[kg]");
  ASSERT_FALSE(outline.empty());
  for (const auto& f : outline) {
    ASSERT_EQ(f.size(), 10u);
    const double alpha = std::stod(f[6]), beta = std::stod(f[7]), u3 = std::stod(f[8]);
    EXPECT_EQ(outside_working_range(s, alpha, beta, u3), "");
    const PoseCapacity p = pose_capacity(s, alpha, beta, u3);
    const bool tip = f[0] == "tip";
    EXPECT_TRUE(tip || f[0] == "cargo");
    EXPECT_DOUBLE_EQ(std::stod(f[4]), tip ? p.tip_x : p.outreach);
    EXPECT_DOUBLE_EQ(std::stod(f[5]), tip ? p.tip_y : p.height);
    EXPECT_DOUBLE_EQ(std::stod(f[9]), p.capacity);
  }
}

TEST_F(ChartCommand, ReportPagesHoldTheFigureAndTheChartsNumbers) {
  const auto r = jibsim("chart load -o " + out() + " --alpha-points 9 --gamma-points 9 --u3-points 2 --report");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = jibsim::test::read_text(dir_ / "out" / "load_chart.html");
  EXPECT_NE(html.find("src=\"data:image/svg+xml;base64,"), std::string::npos);
  // the table's row at 4 m outreach: the library's chart read at 4 m, in t to 3 digits
  const LoadChart chart = load_chart(paper_scenario(), {9, 9, 2}, "test");
  std::string row = "<tr><td>4</td>";
  for (const auto& curve : chart.curves) row += fmt::format("<td class=\"num\">{:.3g}</td>", capacity_at(curve, 4.0) * 1e-3);
  EXPECT_NE(html.find(row + "</tr>"), std::string::npos) << row;
  // every figure comes as PDF and PNG too, two journal columns (7 in) wide at 300 dpi
  const std::string png = jibsim::test::read_text(dir_ / "out" / "load_chart.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const auto be32 = [&](std::size_t at) {
    return std::uint32_t(static_cast<unsigned char>(png[at])) << 24 | std::uint32_t(static_cast<unsigned char>(png[at + 1])) << 16 |
           std::uint32_t(static_cast<unsigned char>(png[at + 2])) << 8 | std::uint32_t(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 2100u);                 // IHDR width [px]: 7 in at 300 dpi
  EXPECT_EQ(png.compare(37, 4, "pHYs"), 0);   // right after IHDR
  EXPECT_EQ(be32(41), 11811u);                // [1/m]: 300 dpi
  EXPECT_EQ(jibsim::test::read_text(dir_ / "out" / "load_chart.pdf").substr(0, 5), "%PDF-");
  for (const char* c : {"range", "levers"}) {
    const auto p = jibsim(std::string("chart ") + c + " -o " + out() + " --report");
    ASSERT_EQ(p.code, 0) << p.err;
  }
  for (const char* f : {"range_chart.html", "range_chart.png", "range_chart.pdf", "lever_chart.html", "lever_chart.png",
                        "lever_chart.pdf"})
    EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / f)) << f;
  EXPECT_NE(jibsim::test::read_text(dir_ / "out" / "lever_chart.html").find("toggle"), std::string::npos);
}

TEST_F(ChartCommand, RangeBadInputIsExitThree) {
  expect_exit_three("chart range",
                    {
                        {"--sectors 3", "--sectors 3: an outline needs at least 4 sectors"},
                        {"--gamma-points 1", "--gamma-points 1: a grid needs at least 2 points"},
                        {"--set cylinder2.retracted_length=2.0 --set cylinder2.stroke=1",
                         "cylinder2.retracted_length = 2"},
                        {"--set cylinder3.pressure_limit=0", "cylinder3.pressure_limit = 0: "},
                    },
                    "range_outline.csv");
}

TEST_F(ChartCommand, BadInputIsExitThreeNamingTheKeyAndTheValue) {
  expect_exit_three("chart load", {
      {"--set cylinder2.pressure_limit=0", "cylinder2.pressure_limit = 0: "},
      {"--set cylinder1.pressure_limit=-2e7", "cylinder1.pressure_limit = -20000000: "},
      {"--alpha-points 0", "--alpha-points 0: a grid needs at least 2 points"},
      {"--u3-points 1", "--u3-points 1: a grid needs at least 2 points"},
      {"--pose 3:0:1", "--pose 3:0:1: outside the working range"},
      {"--pose -0.3:-1.2:5", "--pose -0.3:-1.2:5: outside the working range: u3 = 5 m"},
      {"--pose -0.3:x:1", "--pose -0.3:x:1: expected ALPHA:BETA:U3"},
      {"--dynamic-factor 0.5", "--dynamic-factor 0.5: expected a number >= 1 or `move`"},
      {"--dynamic-factor nan", "--dynamic-factor nan: expected a number >= 1 or `move`"},
      {"--dynamic-factor moves", "--dynamic-factor moves: expected a number >= 1 or `move`"},
      // u3 = 1 m lies outside the stroke [0.2, 0.7] m, under the paper's model too
      {"--set cylinder3.retracted_length=0.2 --set cylinder3.stroke=0.5", "cylinder3.stroke = 0.5"},
  }, "load_chart.csv");
  // the stroke check holds for a run of the paper's model as well
  const auto r = jibsim("run -o " + out() + " --set cylinder1.retracted_length=1.3 --set cylinder1.stroke=0.5");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("cylinder1.retracted_length = 1.3"), std::string::npos) << r.err;
}

}  // namespace
