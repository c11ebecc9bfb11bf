// test_stability.cpp - stability against overturning (docs/MODEL.md Part IV, (T1)-(T12))
// against formulations of their own: the stability capacity at slew angles 0, pi/2 and
// pi against the moment balance about the facing edge of a rectangle written out here
// from the planar body points; the tipping edge at an oblique angle against every
// edge's balance; the centre of gravity at capacity on the edge's line; the support
// reactions against the equilibrium they must satisfy; the margin against a moment
// balance by hand and against the reactions and the centre of pressure at random
// static loads; every refusal of check_vehicle with its key and value.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/model/stability.hpp"
#include "jibsim/util/error.hpp"

namespace jibsim {
namespace {

// the closed forms and the solver's 3x3 systems agree to rounding: a few hundred ulps of
// moments summed over terms of similar size
constexpr double kRel = 1e-9;

constexpr double kXmin = -3.0, kXmax = 1.2, kYmin = -1.1, kYmax = 1.3;

// the paper's crane on a slewing column, and a vehicle on a rectangle of outriggers,
// its centre of gravity off the axis so that every edge has a capacity of its own
Slewing paper_slewing() {
  Slewing s;
  s.enabled = true;
  s.j0 = 400.0;
  s.offset = 0.35;
  s.column_mass = 250.0;
  return s;
}
Vehicle rectangle_vehicle() {
  Vehicle v;
  v.mass = 3000.0;
  v.cg = Vec3(-0.9, 0.2, -0.8);
  v.supports = {{kXmin, kYmin}, {kXmax, kYmin}, {kXmax, kYmax}, {kXmin, kYmax}};
  v.ground = -1.6;
  v.stability_factor = 1.25;
  return v;
}
// scenarios/paper2020.toml's initial pose at slew angle phi, hanging still
Vec6 start_pose(double phi) {
  Vec6 q;
  q << -0.3, -1.2, 1.0, 0.0, phi, 0.0;
  return q;
}

// the machine's centre of gravity (x, y) with cargo m below the tip, its weight times f,
// written out: the column on the axis adds weight and no moment
Vec2 cg_by_hand(const Crane& c, const Slewing& s, const Vehicle& v, const Vec6& q, double m) {
  const WorldPoints w = world_points(c, s, q);
  const double f = v.stability_factor;
  const Vec2 sum = v.mass * v.cg.head<2>() + c.m1 * w.c1.head<2>() + c.m2 * w.c2.head<2>() +
                   c.m3 * w.c3.head<2>() + f * m * w.tip.head<2>();
  return sum / (v.mass + s.column_mass + c.m1 + c.m2 + c.m3 + f * m);
}

TEST(Stability, CapacityAtZeroHalfPiAndPiIsTheMomentBalanceAboutTheFacingEdge) {
  const Crane c;
  const Slewing s = paper_slewing();
  const Vehicle v = rectangle_vehicle();
  check_vehicle(v, "test");
  // the radii of the sections' centres and the tip from O's planar body points
  Vec4 q4;
  q4 << -0.3, -1.2, 1.0, 0.0;
  const BodyPoints b = body_points(c, q4);
  const double R1 = s.offset + b.c1.x(), R2 = s.offset + b.c2.x(), R3 = s.offset + b.c3.x();
  const double Rt = s.offset + b.tip.x();
  const double f = v.stability_factor;
  struct Facing {
    double phi;
    int edge;
    double edge_distance;   // the edge's line from the axis, along the reach [m]
    double vehicle_inside;  // the vehicle's cg inside that line [m]
  };
  const std::vector<Facing> cases = {
      {0.0, 1, kXmax, kXmax - v.cg.x()},
      {std::numbers::pi / 2, 2, kYmax, kYmax - v.cg.y()},
      {std::numbers::pi, 3, -kXmin, v.cg.x() - kXmin},
  };
  for (const Facing& fc : cases) {
    // stabilising: the vehicle, the column and the sections inside the line; overturning:
    // f m g at the tip beyond it (g cancels)
    const double e = fc.edge_distance;
    const double stabilising =
        v.mass * fc.vehicle_inside + s.column_mass * e + c.m1 * (e - R1) + c.m2 * (e - R2) + c.m3 * (e - R3);
    const double expected = stabilising / (f * (Rt - e));
    const StabilityCapacity got = stability_capacity(c, s, v, start_pose(fc.phi));
    EXPECT_NEAR(got.capacity, expected, kRel * expected) << "phi = " << fc.phi;
    EXPECT_EQ(got.tipping_edge, fc.edge) << "phi = " << fc.phi;
  }
}

TEST(Stability, ObliqueSlewTipsOverAnEdgeOfTheCornerItFaces) {
  const Crane c;
  const Slewing s = paper_slewing();
  const Vehicle v = rectangle_vehicle();
  // the tip beyond the corner (kXmax, kYmax) between edges 1 and 2
  const Vec6 q = start_pose(std::numbers::pi / 4);
  const StabilityCapacity got = stability_capacity(c, s, v, q);
  // brute force: every edge's own zero of the moment, from the centre of gravity's
  // distance inside it at two cargo masses (linear in the mass of the weights)
  const std::vector<SupportEdge> edges = support_polygon(v);
  double best = std::numeric_limits<double>::infinity();
  int best_edge = -1;
  const double W0 = v.mass + s.column_mass + c.m1 + c.m2 + c.m3, f = v.stability_factor;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const double m0 = W0 * inside_distance(edges[k], cg_by_hand(c, s, v, q, 0.0));
    const double m1 = (W0 + f * 1000.0) * inside_distance(edges[k], cg_by_hand(c, s, v, q, 1000.0));
    const double slope = (m1 - m0) / 1000.0;
    if (slope < 0.0 && -m0 / slope < best) {
      best = -m0 / slope;
      best_edge = static_cast<int>(k);
    }
  }
  EXPECT_TRUE(got.tipping_edge == 1 || got.tipping_edge == 2) << got.tipping_edge;
  EXPECT_EQ(got.tipping_edge, best_edge);
  EXPECT_NEAR(got.capacity, best, kRel * best);
  // just below the capacity inside every edge, just above outside the tipping edge
  for (std::size_t k = 0; k < edges.size(); ++k)
    EXPECT_GT(inside_distance(edges[k], cg_by_hand(c, s, v, q, got.capacity * (1.0 - 1e-6))), 0.0);
  EXPECT_LT(inside_distance(edges[got.tipping_edge], cg_by_hand(c, s, v, q, got.capacity * (1.0 + 1e-6))), 0.0);
}

TEST(Stability, CentreOfGravityAtCapacityLiesOnTheTippingEdge) {
  const Crane c;
  const Slewing s = paper_slewing();
  const Vehicle v = rectangle_vehicle();
  for (const double phi : {0.0, 0.4, 1.2, std::numbers::pi / 2, 2.5, std::numbers::pi, -0.8, -2.2}) {
    const Vec6 q = start_pose(phi);
    const StabilityCapacity got = stability_capacity(c, s, v, q);
    ASSERT_GE(got.tipping_edge, 0) << phi;
    const SupportEdge e = support_polygon(v)[got.tipping_edge];
    const double size = (e.to - e.from).norm();
    EXPECT_NEAR(inside_distance(e, cg_by_hand(c, s, v, q, got.capacity)), 0.0, kRel * size) << phi;
    // the library's point of the static check: the same, on the edge's line
    const Vec2 cg = machine_cg(c, s, v, world_points(c, s, q), got.capacity);
    EXPECT_NEAR(inside_distance(e, cg), 0.0, kRel * size) << phi;
  }
}

TEST(Stability, MachineCgIsTheWeightedMeanOfTheMassesWithTheCargoTimesTheFactor) {
  // random poses, slew angles, cargo masses and factors: machine_cg against the sum
  // written out in cg_by_hand
  const Crane c;
  const Slewing s = paper_slewing();
  Vehicle v = rectangle_vehicle();
  std::mt19937_64 rng(1313);
  std::uniform_real_distribution<double> alpha(-0.5, 0.8), beta(-1.5, 0.5), u3(0.0, 1.5),
      slew(-std::numbers::pi, std::numbers::pi), mass(0.0, 3000.0), factor(1.0, 1.6);
  for (int i = 0; i < 100; ++i) {
    Vec6 q;
    q << alpha(rng), beta(rng), u3(rng), 0.0, slew(rng), 0.0;
    const double m = mass(rng);
    v.stability_factor = factor(rng);
    const Vec2 expected = cg_by_hand(c, s, v, q, m), got = machine_cg(c, s, v, world_points(c, s, q), m);
    EXPECT_NEAR(got.x(), expected.x(), kRel * expected.norm()) << i;
    EXPECT_NEAR(got.y(), expected.y(), kRel * expected.norm()) << i;
  }
}

TEST(Stability, CapacityIsZeroWhenTheMachineTipsUnloadedAndInfiniteWhenNoEdgeLimits) {
  const Crane c;
  Slewing s = paper_slewing();
  s.column_mass = 0.0;
  // a light vehicle: the jib alone takes the centre of gravity over the edge x = 0.5
  Vehicle light = rectangle_vehicle();
  light.mass = 10.0;
  light.cg = Vec3(-0.5, 0.0, -0.8);
  light.supports = {{-1.0, -1.0}, {0.5, -1.0}, {0.5, 1.0}, {-1.0, 1.0}};
  check_vehicle(light, "test");
  const StabilityCapacity tipped = stability_capacity(c, s, light, start_pose(0.0));
  EXPECT_EQ(tipped.capacity, 0.0);
  EXPECT_EQ(tipped.tipping_edge, 1);
  // outriggers wider than the reach: the tip inside, no mass tips the machine
  Vehicle wide = rectangle_vehicle();
  wide.supports = {{-9.0, -9.0}, {9.0, -9.0}, {9.0, 9.0}, {-9.0, 9.0}};
  const StabilityCapacity none = stability_capacity(c, s, wide, start_pose(0.7));
  EXPECT_TRUE(std::isinf(none.capacity) && none.capacity > 0.0);
  EXPECT_EQ(none.tipping_edge, -1);
}

// the equilibrium the reactions must hold: sum R = W, sum R x = M_y, sum R y = -M_x
void expect_balance(const Vehicle& v, const Wrench& load, const SupportReactions& r) {
  double sum = 0.0, sx = 0.0, sy = 0.0;
  for (std::size_t k = 0; k < v.supports.size(); ++k) {
    sum += r.reaction[k];
    sx += r.reaction[k] * v.supports[k].x();
    sy += r.reaction[k] * v.supports[k].y();
  }
  const double W = -load.force.z(), L = 4.0;  // L: a length of the polygon's size [m]
  EXPECT_NEAR(sum, W, kRel * W);
  EXPECT_NEAR(sx, load.moment.y(), kRel * W * L);
  EXPECT_NEAR(sy, -load.moment.x(), kRel * W * L);
}

Wrench point_load(double W, double x, double y) {
  // a downward force W at (x, y) on the ground plane, about G0
  const Vec3 F(0.0, 0.0, -W);
  return {F, Vec3(x, y, 0.0).cross(F)};
}

TEST(Stability, SupportReactionsBalanceTheLoad) {
  const Vehicle v = rectangle_vehicle();
  // the vehicle, the column and the crane at rest with a cargo at an oblique slew
  Crane c;
  c.m4 = 300.0;
  const Slewing s = paper_slewing();
  const double phi = 2.2;
  const Vec6 q = start_pose(phi);
  const BearingLoads L = bearing_loads(c, s, q, Vec6::Zero(), Vec6::Zero());
  const Wrench w = weight_wrench(v, s, c.g), b = bearing_wrench(v, L, phi);
  const Wrench load{w.force + b.force, w.moment + b.moment};
  const SupportReactions r = support_reactions(v, load);
  ASSERT_FALSE(r.tipped);
  expect_balance(v, load, r);
  for (const double R : r.reaction) EXPECT_GE(R, 0.0);
}

TEST(Stability, SymmetricLoadOnSymmetricSupportsGivesEqualReactions) {
  Vehicle v = rectangle_vehicle();
  v.supports = {{-2.0, -1.5}, {2.0, -1.5}, {2.0, 1.5}, {-2.0, 1.5}};
  v.cg = Vec3(0.3, 0.0, -0.8);
  const double W = 4.0e4;
  const SupportReactions r = support_reactions(v, point_load(W, 0.0, 0.0));
  ASSERT_FALSE(r.tipped);
  for (const double R : r.reaction) EXPECT_NEAR(R, W / 4.0, kRel * W);
  // a hexagon, symmetric about both axes, loaded at the centre
  Vehicle hex = v;
  hex.supports.clear();
  for (int k = 0; k < 6; ++k) hex.supports.push_back(2.0 * Vec2(std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3)));
  check_vehicle(hex, "test");
  const SupportReactions rh = support_reactions(hex, point_load(W, 0.0, 0.0));
  for (const double R : rh.reaction) EXPECT_NEAR(R, W / 6.0, kRel * W);
}

TEST(Stability, LoadNearAnEdgeLiftsTheFarSupportsAndTheRestStillBalanceIt) {
  // a hexagon loaded near the edge between supports 0 and 1: the linear distribution
  // pulls at the supports 3 and 4 opposite
  Vehicle hex = rectangle_vehicle();
  hex.supports.clear();
  for (int k = 0; k < 6; ++k) hex.supports.push_back(2.0 * Vec2(std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3)));
  hex.cg = Vec3(0.0, 0.0, -0.8);
  const double W = 5.0e4;
  const Vec2 near = 0.9 * 0.5 * (hex.supports[0] + hex.supports[1]);
  const Wrench load = point_load(W, near.x(), near.y());
  const SupportReactions r = support_reactions(hex, load);
  ASSERT_FALSE(r.tipped);
  EXPECT_TRUE(r.lifted[3] && r.lifted[4]);
  EXPECT_FALSE(r.lifted[0] || r.lifted[1]);
  for (std::size_t k = 0; k < r.reaction.size(); ++k) {
    EXPECT_GE(r.reaction[k], 0.0) << k;
    if (r.lifted[k]) EXPECT_EQ(r.reaction[k], 0.0) << k;
  }
  expect_balance(hex, load, r);
  // outside the polygon no distribution holds it: the machine tips
  const Vec2 out = 1.2 * hex.supports[0];
  const SupportReactions t = support_reactions(hex, point_load(W, out.x(), out.y()));
  EXPECT_TRUE(t.tipped);
  for (const double R : t.reaction) EXPECT_EQ(R, 0.0);
}

TEST(Stability, MarginAboveOneExactlyWhenTheSupportsHoldTheStaticLoad) {
  // random static loads: cargo mass and slew angle; three views of one question: the
  // margin, the reactions after lift-off, and the centre of pressure inside the polygon
  const Slewing s = paper_slewing();
  const Vehicle v = rectangle_vehicle();
  const std::vector<SupportEdge> edges = support_polygon(v);
  std::mt19937_64 rng(2828);
  std::uniform_real_distribution<double> mass(0.0, 3000.0), slew(-std::numbers::pi, std::numbers::pi);
  int stable = 0, unstable = 0;
  for (int i = 0; i < 400; ++i) {
    Crane c;
    c.m4 = mass(rng);
    const double phi = slew(rng);
    const BearingLoads L = bearing_loads(c, s, start_pose(phi), Vec6::Zero(), Vec6::Zero());
    const StabilityMargin m = stability_margin(support_polygon(v), weight_wrench(v, s, c.g), bearing_wrench(v, L, phi));
    const Wrench w = weight_wrench(v, s, c.g), b = bearing_wrench(v, L, phi);
    const Wrench load{w.force + b.force, w.moment + b.moment};
    const SupportReactions r = support_reactions(v, load);
    const double W = -load.force.z();
    const Vec2 cop(load.moment.y() / W, -load.moment.x() / W);
    bool inside = true;
    for (const SupportEdge& e : edges) inside = inside && inside_distance(e, cop) > 0.0;
    EXPECT_EQ(m.margin > 1.0, !r.tipped) << "m4 = " << c.m4 << ", phi = " << phi << ", margin " << m.margin;
    EXPECT_EQ(m.margin > 1.0, inside) << "m4 = " << c.m4 << ", phi = " << phi;
    if (!r.tipped) {
      expect_balance(v, load, r);
      for (const double R : r.reaction) EXPECT_GE(R, 0.0);
    }
    (m.margin > 1.0 ? stable : unstable) += 1;
  }
  // both outcomes drawn often enough to test the equivalence
  EXPECT_GT(stable, 50);
  EXPECT_GT(unstable, 50);
}

TEST(Stability, MarginIsTheMomentRatioByHand) {
  // a vehicle on a rectangle, the bearing loaded by a weight Wc at radius R and a
  // horizontal pull H along the reach at phi = 0: about the edge x = kXmax the weights
  // hold m_v g (kXmax - x_v) + m_c g kXmax and the bearing turns out Wc (R - kXmax) + H h
  const Vehicle v = rectangle_vehicle();
  const Slewing s = paper_slewing();
  const double g = 9.81, Wc = 6000.0, R = 4.5, H = 900.0, h = -v.ground;
  BearingLoads L{};
  L.axial_force = Wc;
  L.tilting_moment = Wc * R;
  L.radial_force = H;
  const double stabilising = v.mass * g * (kXmax - v.cg.x()) + s.column_mass * g * kXmax;
  const double overturning = Wc * (R - kXmax) + H * h;
  const StabilityMargin m = stability_margin(support_polygon(v), weight_wrench(v, s, g), bearing_wrench(v, L, 0.0));
  EXPECT_EQ(m.edge, 1);
  EXPECT_NEAR(m.margin, stabilising / overturning, kRel * m.margin);
  // the same loads slewed to pi/2 face the edge y = kYmax
  const StabilityMargin m2 = stability_margin(support_polygon(v), weight_wrench(v, s, g), bearing_wrench(v, L, std::numbers::pi / 2));
  const double stabilising2 = v.mass * g * (kYmax - v.cg.y()) + s.column_mass * g * kYmax;
  EXPECT_EQ(m2.edge, 2);
  EXPECT_NEAR(m2.margin, stabilising2 / (Wc * (R - kYmax) + H * h), kRel * m2.margin);
}

TEST(Stability, MarginIsOneAtTheCapacityWithAFactorOfOne) {
  // the static and the dynamic view of one pose: a cargo of the stability capacity at
  // rest puts the margin at 1 on the tipping edge
  const Slewing s = paper_slewing();
  Vehicle v = rectangle_vehicle();
  v.stability_factor = 1.0;
  for (const double phi : {0.0, 0.9, 2.0, -1.3}) {
    Crane c;
    const StabilityCapacity cap = stability_capacity(c, s, v, start_pose(phi));
    c.m4 = cap.capacity;
    const BearingLoads L = bearing_loads(c, s, start_pose(phi), Vec6::Zero(), Vec6::Zero());
    const StabilityMargin m = stability_margin(support_polygon(v), weight_wrench(v, s, c.g), bearing_wrench(v, L, phi));
    EXPECT_NEAR(m.margin, 1.0, kRel) << phi;
    EXPECT_EQ(m.edge, cap.tipping_edge) << phi;
  }
}

// check_vehicle refuses v, naming the key and the value
void expect_refused(const Vehicle& v, const std::string& key, const std::string& value) {
  try {
    check_vehicle(v, "vehicle.toml");
    ADD_FAILURE() << "accepted, expected a refusal of " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find("vehicle.toml: " + key + " = " + value), std::string::npos) << e.what();
  }
}

TEST(Stability, CheckVehicleRefusesBadInputNamingKeyAndValue) {
  const Vehicle good = rectangle_vehicle();
  EXPECT_NO_THROW(check_vehicle(good, "vehicle.toml"));
  Vehicle v = good;
  v.supports = {{-1.0, -1.0}, {1.0, -1.0}};
  expect_refused(v, "vehicle.supports", "[[-1, -1], [1, -1]]");
  v.supports = {{-1.0, -1.0}, {0.0, 0.0}, {1.0, 1.0}, {2.0, 2.0}};
  expect_refused(v, "vehicle.supports", "[[-1, -1], [0, 0], [1, 1], [2, 2]]");
  v.supports = {{-3, -1.1}, {-3, 1.3}, {1.2, 1.3}, {1.2, -1.1}};  // clockwise
  expect_refused(v, "vehicle.supports", "[[-3, -1.1], [-3, 1.3], [1.2, 1.3], [1.2, -1.1]]");
  v.supports = {{-3, -1.1}, {1.2, -1.1}, {-0.5, 0.0}, {1.2, 1.3}, {-3, 1.3}};  // not convex
  expect_refused(v, "vehicle.supports", "[[-3, -1.1], [1.2, -1.1], [-0.5, 0], [1.2, 1.3], [-3, 1.3]]");
  // a pentagram: every turn to the left, winding twice
  v.supports.clear();
  for (int k = 0; k < 5; ++k) v.supports.push_back(3.0 * Vec2(std::cos(k * 4 * std::numbers::pi / 5), std::sin(k * 4 * std::numbers::pi / 5)));
  EXPECT_THROW(check_vehicle(v, "vehicle.toml"), InputError);
  // a regular polygon of kMaxSupports corners is taken, one of a corner more refused
  // (Sample::support_reaction has kMaxSupports entries)
  for (const int n : {kMaxSupports, kMaxSupports + 1}) {
    v = good;
    v.supports.clear();
    for (int k = 0; k < n; ++k)
      v.supports.push_back(3.0 * Vec2(std::cos(2 * k * std::numbers::pi / n), std::sin(2 * k * std::numbers::pi / n)));
    if (n <= kMaxSupports) {
      EXPECT_NO_THROW(check_vehicle(v, "vehicle.toml"));
      continue;
    }
    try {
      check_vehicle(v, "vehicle.toml");
      ADD_FAILURE() << "accepted " << n << " supports";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "vehicle.supports") << e.what();
      EXPECT_NE(std::string(e.what()).find("has 9 supports, at most 8 are allowed"), std::string::npos) << e.what();
    }
  }
  v = good;
  v.supports = {{0.5, -1.1}, {1.2, -1.1}, {1.2, 1.3}, {0.5, 1.3}};  // the axis outside
  v.cg = Vec3(0.8, 0.0, -0.8);
  expect_refused(v, "vehicle.supports", "[[0.5, -1.1], [1.2, -1.1], [1.2, 1.3], [0.5, 1.3]]");
  v = good;
  v.cg = Vec3(2.0, 0.2, -0.8);
  expect_refused(v, "vehicle.cg", "[2, 0.2, -0.8]");
  v = good;
  v.mass = 0.0;
  expect_refused(v, "vehicle.mass", "0");
  v.mass = -5.0;
  expect_refused(v, "vehicle.mass", "-5");
  v = good;
  v.stability_factor = 0.9;
  expect_refused(v, "vehicle.stability_factor", "0.9");
  v = good;
  v.ground = 0.0;
  expect_refused(v, "vehicle.ground", "0");
  v.ground = 0.4;
  expect_refused(v, "vehicle.ground", "0.4");
}

}  // namespace
}  // namespace jibsim
