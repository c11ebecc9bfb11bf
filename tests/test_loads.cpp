// test_loads.cpp - joint reactions and rope tension against Newton-Euler: the
// reactions come from the force equations; the moment equations about the pivot
// O, about the knuckle E and along the telescope, which loads.cpp does not use,
// must then hold for the Lagrange solution, at rest and in motion.
#include <gtest/gtest.h>

#include <cmath>

#include "jibsim/model/crane_pose.hpp"
#include "jibsim/model/loads.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/model/target_move.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

struct Residuals {
  double moment_O, moment_E, along_telescope, across_rope;  // [N m, N m, N, N]
  double scale_moment, scale_force;
};

// the Newton-Euler equations the loads do not use, as residuals
Residuals newton_euler(const Crane& c, const Sample& m) {
  const Vec4 q(m.alpha, m.beta, m.u3, m.nu), qd(m.alpha_dot, m.beta_dot, m.u3_dot, m.nu_dot),
      qdd(m.alpha_ddot, m.beta_ddot, m.u3_ddot, m.nu_ddot);
  const PointAccelerations a = point_accelerations(c, q, qd, qdd);
  const JointLoads L = joint_loads(c, q, qd, qdd, m.f);
  const BodyPoints p = body_points(c, q);
  const CranePose pose = crane_pose(c, m.alpha, m.beta, m.u3, m.nu);
  const Vec2 g(0, -c.g), B(pose.B.x, pose.B.y), G(pose.G.x, pose.G.y), E = p.knuckle;
  const Vec2 b(std::cos(m.beta), std::sin(m.beta));
  Residuals r{};
  // outer boom about E: rate of angular momentum = moments of gravity and coupler
  const double outer = cross(p.c2 - E, c.m2 * (a.c2 - g)) + cross(p.c3 - E, c.m3 * (a.c3 - g)) +
                       cross(p.cargo - E, c.m4 * (a.cargo - g)) + (c.J2 + c.J3) * m.beta_ddot;
  r.moment_E = outer - cross(G - E, L.coupler_on_G);
  // whole boom about O: the first section turns about O with J1
  const double whole = c.J1 * m.alpha_ddot - cross(p.c1, c.m1 * g) + cross(p.c2, c.m2 * (a.c2 - g)) +
                       cross(p.c3, c.m3 * (a.c3 - g)) + cross(p.cargo, c.m4 * (a.cargo - g)) +
                       (c.J2 + c.J3) * m.beta_ddot;
  r.moment_O = whole - cross(B, L.cylinder1_on_B);
  // telescope and cargo along the jib: only cylinder 3 acts that way
  r.along_telescope = (c.m3 * (a.c3 - g) + c.m4 * (a.cargo - g)).dot(b) - m.f[2];
  // the cargo across its rope: no force
  r.across_rope = c.m4 * (a.cargo - g).dot(Vec2(std::cos(m.nu), std::sin(m.nu)));
  r.scale_moment = (c.m1 + c.m2 + c.m3 + c.m4) * c.g * (c.l1 + c.l2 + m.u3);
  r.scale_force = (c.m3 + c.m4) * c.g;
  return r;
}

// 1e-8 relative; the two formulations share only q, q_dot, q_ddot
constexpr double kRel = 1e-8;

void expect_balanced(const Crane& c, const Sample& m) {
  const Residuals r = newton_euler(c, m);
  EXPECT_LE(std::abs(r.moment_O), kRel * r.scale_moment) << "t " << m.t;
  EXPECT_LE(std::abs(r.moment_E), kRel * r.scale_moment) << "t " << m.t;
  EXPECT_LE(std::abs(r.along_telescope), kRel * r.scale_force) << "t " << m.t;
  EXPECT_LE(std::abs(r.across_rope), kRel * r.scale_force) << "t " << m.t;
}

TEST(Loads, AtRestTheReactionsBalanceTheWeightsAndTheCylinders) {
  Scenario s;
  for (Cylinder& cyl : s.crane.cylinders) cyl.spool.points = {{0.0, 0.0}};
  s.solver.t_end = 0.5;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const Crane& c = s.crane;
  const Sample& m = r.samples.back();
  expect_balanced(c, m);
  // vertical: the column carries every weight less what cylinder 1 carries
  const Vec4 q(m.alpha, m.beta, m.u3, m.nu), z = Vec4::Zero();
  const JointLoads L = joint_loads(c, q, z, z, m.f);
  const double weight = (c.m1 + c.m2 + c.m3 + c.m4) * c.g;
  EXPECT_NEAR(m.reaction_O_y + L.cylinder1_on_B.y(), weight, 1e-9 * weight);
  EXPECT_NEAR(m.reaction_O_x + L.cylinder1_on_B.x(), 0.0, 1e-9 * weight);
  // the rope carries the cargo's weight
  EXPECT_NEAR(m.rope_tension, c.m4 * c.g, 1e-9 * c.m4 * c.g);
}

TEST(Loads, InMotionNewtonEulerAgreesWithTheLagrangeSolution) {
  Scenario s;
  s.solver.t_end = 3.0;
  s.crane.cylinders[0].close_at = {TargetCoordinate::alpha, -0.2, 0.1};  // a stop as well
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  for (std::size_t k = 0; k < r.samples.size(); k += 7) expect_balanced(s.crane, r.samples[k]);
}

TEST(Loads, RopeTensionOfASwingingCargo) {
  // m4 (g cos(nu) + l3 nu_dot^2) plus the tip's acceleration along the rope, from an
  // independent difference of the tip velocity over time
  Scenario s;
  s.initial.nu = 0.3;
  s.solver.t_end = 2.0;
  s.solver.rtol = 1e-10;
  s.solver.atol = 1e-12;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const Crane& c = s.crane;
  const double dt = s.solver.output_dt;
  for (std::size_t k = 1; k + 1 < r.samples.size(); k += 50) {
    const Sample &m = r.samples[k], &prev = r.samples[k - 1], &next = r.samples[k + 1];
    if (std::abs(m.t - 0.1) < 2 * dt) continue;  // the spool ramp ends: accelerations jump
    // tip acceleration by central second differences of the tip position
    const Vec2 tip_acc = (Vec2(next.tip_x, next.tip_y) - 2 * Vec2(m.tip_x, m.tip_y) +
                          Vec2(prev.tip_x, prev.tip_y)) / (dt * dt);
    const Vec2 up(-std::sin(m.nu), std::cos(m.nu));
    const double expected = c.m4 * (c.g * std::cos(m.nu) + c.l3 * m.nu_dot * m.nu_dot + tip_acc.dot(up));
    // second differences over 1 ms: truncation ~dt^2 |a''| / 12, of order 1e-3 N here
    EXPECT_NEAR(m.rope_tension, expected, 1e-3 * c.m4 * c.g) << m.t;
  }
}

// the samples (and the measures' points, made the same way) take the joint loads with the
// linkage angles of the run's evaluation instead of solving the linkage again: the loads
// must be those of the sample's own state to the bit, in both hydraulics models
void expect_loads_of_own_state(const Scenario& s) {
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_GT(r.samples.size(), 100u);
  for (const Sample& m : r.samples) {
    const Vec4 q(m.alpha, m.beta, m.u3, m.nu), qd(m.alpha_dot, m.beta_dot, m.u3_dot, m.nu_dot),
        qdd(m.alpha_ddot, m.beta_ddot, m.u3_ddot, m.nu_ddot);
    const JointLoads L = joint_loads(s.crane, q, qd, qdd, m.f);
    ASSERT_EQ(m.reaction_O_x, L.reaction_O.x()) << "t " << m.t;
    ASSERT_EQ(m.reaction_O_y, L.reaction_O.y()) << "t " << m.t;
    ASSERT_EQ(m.reaction_E_x, L.reaction_E.x()) << "t " << m.t;
    ASSERT_EQ(m.reaction_E_y, L.reaction_E.y()) << "t " << m.t;
    ASSERT_EQ(m.rope_tension, L.rope_tension) << "t " << m.t;
  }
}

TEST(Loads, ASampleHoldsTheLoadsOfItsOwnStateToTheBit) {
  Scenario paper;
  paper.solver.t_end = 3.0;
  expect_loads_of_own_state(paper);
  Scenario compressible = paper;
  compressible.crane.hydraulics.model = HydraulicsModel::compressible;
  expect_loads_of_own_state(compressible);
}

TEST(Loads, PeaksLeaveOutTheClosingInstantWhenRoundingPutsASampleOnIt) {
  // the paper's motion closed at the targets it reaches at 5 s: all three closing ramps
  // end at 5.1 s, and the sample taken there lies 1e-11 s before the ends (openings of
  // 1e-11), in the paper's model's braking spike. It must not set the peak: the peak
  // p2 is that of the samples around it (the cargo swinging at the target, 5.56 MPa),
  // not the spike's 7.6 MPa
  const Scenario base;
  const Scenario at5 = simultaneous_opening(base, 0.1, 5.0);
  const SimulationResult r5 = simulate(at5);
  ASSERT_TRUE(r5.status.ok());
  const Sample& e = r5.samples.back();
  std::array<TargetMove, 3> moves;
  for (TargetMove& m : moves) m.start = 0.0;
  const Scenario s = target_move_scenario(base, {e.alpha, e.beta, e.u3}, moves, 1e-9, 8.0);
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  bool spike_sampled = false;
  for (const Sample& m : r.samples)
    spike_sampled |= m.flow[1] > 0.0 && m.opening[1] > 0.0 && m.opening[1] < 1e-9 && m.p[1] > 7e6;
  EXPECT_TRUE(spike_sampled) << "the case no longer samples the spike; the test needs another one";
  const Measures m = measure_run(s, r);
  EXPECT_LT(m.value("peak_pressure2"), 6e6);
  EXPECT_GT(m.value("peak_pressure2"), 5e6);
}

}  // namespace
}  // namespace jibsim
