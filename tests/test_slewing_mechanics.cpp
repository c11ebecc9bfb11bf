// test_slewing_mechanics.cpp - the slewing crane's M, h, G, world points and bearing
// loads (docs/MODEL.md (S1)-(S13)) against formulations of their own: the planar model
// of dynamics.hpp in its limit; the kinetic and potential energy built here from the
// frame definitions (the boom plane turned by phi, the rods' angular velocities from
// their unit directions), with velocities by complex step; the Lagrange identity by
// central differences; the bearing loads against the weight at rest, the generalized
// force on phi, and Newton-Euler with accelerations and angular-momentum rates by
// central differences along a trajectory. tests/sympy/slewing_lagrangian.py derives the
// same equations symbolically.
//
// The first section's inertia about its centre is J1 - m1 (l1/2)^2: a J1 below
// m1 (l1/2)^2 makes the mass matrix indefinite. The functions take J1 >= m1 (l1/2)^2 as
// a precondition; validate (src/model/scenario.cpp) is where a scenario with a [slewing]
// table must be refused for it (a bad-input test belongs with that check).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/slewing.hpp"
#include "model/slewing_generic.hpp"
#include "util/dual.hpp"

namespace jibsim {
namespace {

using C = std::complex<double>;
constexpr double kCs = 1e-30;   // complex-step size: exact to rounding for any small value
constexpr double kRel = 1e-12;  // relative agreement of two exact formulations
// central differences: in q with a step of 1e-5 (the Lagrange identity), truncation
// ~ 1e-10 and rounding ~ 1e-16 / 1e-5 of |M| |q_dot|^2, so 1e-9 of it; in t with a step
// of 1e-4 along a trajectory, the second difference of positions of ~10 m carries a
// rounding of 4e-16 * 10 m / 1e-8 s^2 = 4e-7 m/s^2 and the first difference of the
// angular momentum a truncation of 1e-8 / 6 of its third rate, both near 5e-8 of the
// weight (and its moment), so 1e-7 of it
constexpr double kStepQ = 1e-5;
constexpr double kStepT = 1e-4;
constexpr double kFdQ = 1e-9;
constexpr double kFdT = 1e-7;

// the paper's crane, and the 15 t m crane of scenarios/loader_crane_15tm.toml built in code
struct Case {
  std::string name;
  Crane crane;
  Slewing slewing;
  double u_max;
};
std::vector<Case> cases() {
  Case paper{"paper2020", Crane{}, Slewing{}, 2.0};
  paper.slewing.enabled = true;
  paper.slewing.j0 = 400.0;
  paper.slewing.offset = 0.35;
  Case large{"loader_crane_15tm", Crane{}, Slewing{}, 3.0};
  Crane& c = large.crane;
  c.l1 = 6.0;
  c.l2 = 3.0;
  c.l3 = 1.5;
  c.m1 = 900.0;
  c.m2 = 400.0;
  c.m3 = 170.0;
  c.m4 = 1500.0;
  const SlenderRodInertias J = slender_rod_inertias(c.l1, c.l2, c.m1, c.m2, c.m3);
  c.J1 = J.J1;
  c.J2 = J.J2;
  c.J3 = J.J3;
  large.slewing.enabled = true;
  large.slewing.j0 = 1500.0;
  large.slewing.offset = 0.6;
  return {paper, large};
}

struct State {
  Vec6 q, qd, qdd;
};
std::vector<State> states(const Case& k, unsigned seed) {
  // spread over the working range, with brisk rates so that h is not small
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> a(-0.9, 1.2), gm(-1.3, 1.0), u(0.0, k.u_max), sw(-1.2, 1.2),
      f(-3.1, 3.1), r(-1.0, 1.0);
  std::vector<State> out;
  for (int n = 0; n < 100; ++n) {
    State s;
    const double al = a(rng);
    s.q << al, al + gm(rng), u(rng), sw(rng), f(rng), sw(rng);
    s.qd << r(rng), r(rng), r(rng), 3 * r(rng), r(rng), 3 * r(rng);
    s.qdd << 2 * r(rng), 2 * r(rng), r(rng), 5 * r(rng), 2 * r(rng), 5 * r(rng);
    out.push_back(s);
  }
  return out;
}

// ---- the frame definitions, for any scalar ------------------------------------------

template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
struct Frame {
  V3<T> O, c1, knuckle, c2, c3, tip, cargo;
};

// the boom plane (x from O, y up) turned by phi about Z, O at `offset` on it; the cargo
// at l3 (sin nu cos psi, sin psi, -cos nu cos psi) from the tip in the turned frame
template <typename T>
Frame<T> frame(const Crane& c, const Slewing& s, const std::array<T, 6>& q) {
  using std::cos;
  using std::sin;
  Eigen::Matrix<T, 3, 3> Rz;
  Rz << cos(q[4]), -sin(q[4]), T(0), sin(q[4]), cos(q[4]), T(0), T(0), T(0), T(1);
  auto plane = [&](const T& x, const T& y) { return V3<T>(Rz * V3<T>(s.offset + x, T(0), y)); };
  const T ex = c.l1 * cos(q[0]), ey = c.l1 * sin(q[0]);
  Frame<T> p;
  p.O = plane(T(0), T(0));
  p.c1 = plane(0.5 * ex, 0.5 * ey);
  p.knuckle = plane(ex, ey);
  p.c2 = plane(ex + 0.5 * c.l2 * cos(q[1]), ey + 0.5 * c.l2 * sin(q[1]));
  p.c3 = plane(ex + (0.5 * c.l2 + q[2]) * cos(q[1]), ey + (0.5 * c.l2 + q[2]) * sin(q[1]));
  p.tip = plane(ex + (c.l2 + q[2]) * cos(q[1]), ey + (c.l2 + q[2]) * sin(q[1]));
  p.cargo = p.tip + Rz * V3<T>(c.l3 * sin(q[3]) * cos(q[5]), c.l3 * sin(q[5]), -c.l3 * cos(q[3]) * cos(q[5]));
  return p;
}

std::array<double, 6> arr(const Vec6& v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }

// the points and their exact velocities at (q, qd), by one complex step
struct Motion {
  Frame<double> p, v;
  Vec3 d1, d1_dot, d2, d2_dot;  // the sections' unit directions and their rates
};
Motion motion(const Case& k, const Vec6& q, const Vec6& qd) {
  std::array<C, 6> qc;
  for (int i = 0; i < 6; ++i) qc[i] = C(q[i], kCs * qd[i]);
  const Frame<C> f = frame(k.crane, k.slewing, qc);
  const V3<C> d1 = (f.knuckle - f.O) / C(k.crane.l1), d2 = (f.tip - f.knuckle) / (k.crane.l2 + qc[2]);
  Motion m;
  auto split = [](const V3<C>& x, Vec3& re, Vec3& im) {
    re = x.real();
    im = x.imag() / kCs;
  };
  split(f.O, m.p.O, m.v.O);
  split(f.c1, m.p.c1, m.v.c1);
  split(f.knuckle, m.p.knuckle, m.v.knuckle);
  split(f.c2, m.p.c2, m.v.c2);
  split(f.c3, m.p.c3, m.v.c3);
  split(f.tip, m.p.tip, m.v.tip);
  split(f.cargo, m.p.cargo, m.v.cargo);
  split(d1, m.d1, m.d1_dot);
  split(d2, m.d2, m.d2_dot);
  return m;
}

double inertia_about_centre(const Crane& c) { return c.J1 - c.m1 * 0.25 * c.l1 * c.l1; }

// T from the definition: point masses, slender rods 1/2 J_c |omega x d|^2 = 1/2 J_c |d_dot|^2
// for a unit direction d, the column 1/2 J0 phi_dot^2
double kinetic_here(const Case& k, const Vec6& q, const Vec6& qd) {
  const Crane& c = k.crane;
  const Motion m = motion(k, q, qd);
  return 0.5 * (c.m1 * m.v.c1.squaredNorm() + c.m2 * m.v.c2.squaredNorm() + c.m3 * m.v.c3.squaredNorm() +
                c.m4 * m.v.cargo.squaredNorm() + inertia_about_centre(c) * m.d1_dot.squaredNorm() +
                (c.J2 + c.J3) * m.d2_dot.squaredNorm() + k.slewing.j0 * qd[kPhi] * qd[kPhi]);
}

template <typename T>
T potential_here(const Case& k, const std::array<T, 6>& q) {
  const Crane& c = k.crane;
  const Frame<T> p = frame(c, k.slewing, q);
  return c.g * (c.m1 * p.c1.z() + c.m2 * p.c2.z() + c.m3 * p.c3.z() + c.m4 * p.cargo.z());
}

SlewingTerms terms(const Case& k, const Vec6& q, const Vec6& qd) {
  SlewingTerms t;
  slewing_terms(k.crane, k.slewing, q, qd, t);
  return t;
}

// ---- the planar limit -----------------------------------------------------------------

TEST(SlewingMechanics, PlanarLimitIsTheMechanicsOfDynamicsHpp) {
  // phi_dot = 0, psi = psi_dot = 0, any phi: the block over (alpha, beta, u3, nu) is the
  // planar model's, to the bit (slewing_generic.hpp appends terms that vanish exactly)
  for (const Case& k : cases())
    for (const State& s : states(k, 27)) {
      Vec6 q = s.q, qd = s.qd;
      q[kPsi] = 0.0;
      qd[kPhi] = qd[kPsi] = 0.0;
      const SlewingTerms t = terms(k, q, qd);
      MechanicsTerms p;
      mechanics_terms(k.crane, q.head<4>(), qd.head<4>(), p);
      const Mat4 M4 = t.M.topLeftCorner<4, 4>();
      const Vec4 h4 = t.h.head<4>(), G4 = t.G.head<4>();
      EXPECT_LE((M4 - p.M).norm(), kRel * p.M.norm()) << k.name << " " << q.transpose();
      EXPECT_LE((h4 - p.h).norm(), kRel * p.M.norm() * qd.squaredNorm()) << k.name << " " << q.transpose();
      EXPECT_LE((G4 - p.G).norm(), kRel * p.G.norm()) << k.name << " " << q.transpose();
      EXPECT_EQ(M4, p.M) << k.name;
      EXPECT_EQ(h4, p.h) << k.name;
      EXPECT_EQ(G4, p.G) << k.name;
      // psi stays 0: no coupling of the block to psi, no force on psi
      EXPECT_EQ(Vec4(t.M.col(kPsi).head<4>()), Vec4::Zero()) << k.name;
      EXPECT_EQ(t.h[kPsi], 0.0) << k.name;
      EXPECT_EQ(t.G[kPsi], 0.0) << k.name;
    }
}

TEST(SlewingMechanics, WorldPointsAreTheBodyPointsTurnedAndOffset) {
  for (const Case& k : cases())
    for (const State& s : states(k, 28)) {
      Vec6 q = s.q;
      q[kPsi] = 0.0;
      const BodyPoints b = body_points(k.crane, q.head<4>());
      const WorldPoints w = world_points(k.crane, k.slewing, q);
      const Eigen::AngleAxisd turn(q[kPhi], Vec3::UnitZ());
      auto placed = [&](const Vec2& p) { return Vec3(turn * Vec3(k.slewing.offset + p.x(), 0.0, p.y())); };
      const double scale = k.crane.l1 + k.crane.l2 + k.u_max + k.crane.l3;
      EXPECT_LE((w.c1 - placed(b.c1)).norm(), kRel * scale);
      EXPECT_LE((w.knuckle - placed(b.knuckle)).norm(), kRel * scale);
      EXPECT_LE((w.c2 - placed(b.c2)).norm(), kRel * scale);
      EXPECT_LE((w.c3 - placed(b.c3)).norm(), kRel * scale);
      EXPECT_LE((w.tip - placed(b.tip)).norm(), kRel * scale);
      EXPECT_LE((w.cargo - placed(b.cargo)).norm(), kRel * scale);
    }
}

TEST(SlewingMechanics, WorldPointsFollowTheFrameDefinitions) {
  // out of the plane too: the cargo at psi != 0, the telescope's centre not swinging
  for (const Case& k : cases())
    for (const State& s : states(k, 29)) {
      const Frame<double> f = frame(k.crane, k.slewing, arr(s.q));
      const WorldPoints w = world_points(k.crane, k.slewing, s.q);
      const double scale = k.crane.l1 + k.crane.l2 + k.u_max + k.crane.l3;
      EXPECT_LE((w.c1 - f.c1).norm(), kRel * scale);
      EXPECT_LE((w.knuckle - f.knuckle).norm(), kRel * scale);
      EXPECT_LE((w.c2 - f.c2).norm(), kRel * scale);
      EXPECT_LE((w.c3 - f.c3).norm(), kRel * scale);
      EXPECT_LE((w.tip - f.tip).norm(), kRel * scale);
      EXPECT_LE((w.cargo - f.cargo).norm(), kRel * scale);
      EXPECT_NEAR((w.cargo - w.tip).norm(), k.crane.l3, kRel * scale);
    }
}

// ---- the Lagrangian -------------------------------------------------------------------

TEST(SlewingMechanics, MassMatrixIsTheHessianOfTheKineticEnergy) {
  // T is quadratic in q_dot: 1/2 q_dot^T M q_dot is T at every q_dot, and T(a + b) -
  // T(a) - T(b) = a^T M b gives every entry
  for (const Case& k : cases())
    for (const State& s : states(k, 30)) {
      const SlewingTerms t = terms(k, s.q, s.qd);
      const double T = kinetic_here(k, s.q, s.qd);
      EXPECT_NEAR(0.5 * s.qd.dot(t.M * s.qd), T, kRel * T) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(slewing_kinetic_energy(k.crane, k.slewing, s.q, s.qd), T, kRel * T) << k.name;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          const Vec6 ei = Vec6::Unit(i), ej = Vec6::Unit(j);
          const double Mij = kinetic_here(k, s.q, ei + ej) - kinetic_here(k, s.q, ei) - kinetic_here(k, s.q, ej);
          EXPECT_NEAR(t.M(i, j), Mij, kRel * t.M.norm()) << k.name << " M(" << i << "," << j << ")";
        }
      EXPECT_EQ((t.M - t.M.transpose()).norm(), 0.0);
      const Eigen::SelfAdjointEigenSolver<Mat6> es(t.M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6 * es.eigenvalues().maxCoeff()) << k.name << " " << s.q.transpose();
    }
}

TEST(SlewingMechanics, GravityForcesAreTheGradientOfThePotentialEnergy) {
  for (const Case& k : cases())
    for (const State& s : states(k, 31)) {
      const SlewingTerms t = terms(k, s.q, s.qd);
      Vec6 G;
      for (int i = 0; i < 6; ++i) {
        std::array<C, 6> qc;
        for (int j = 0; j < 6; ++j) qc[j] = C(s.q[j]);
        qc[i] += C(0.0, kCs);
        G[i] = potential_here(k, qc).imag() / kCs;
      }
      EXPECT_LE((t.G - G).norm(), kRel * G.norm()) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(slewing_potential_energy(k.crane, k.slewing, s.q), potential_here(k, arr(s.q)),
                  kRel * k.crane.g * 3000.0 * (k.crane.l1 + k.crane.l2 + k.u_max + k.crane.l3));
    }
}

TEST(SlewingMechanics, VelocityTermsSatisfyTheLagrangeIdentity) {
  // h = (dM/dt) q_dot - dT/dq, dM/dt = dM/dq . q_dot, by central differences in q of
  // the library's M and of the kinetic energy built here
  for (const Case& k : cases())
    for (const State& s : states(k, 32)) {
      const SlewingTerms t = terms(k, s.q, s.qd);
      const Mat6 dM = (terms(k, s.q + kStepQ * s.qd, s.qd).M - terms(k, s.q - kStepQ * s.qd, s.qd).M) / (2 * kStepQ);
      Vec6 dT;
      for (int i = 0; i < 6; ++i) {
        const Vec6 e = kStepQ * Vec6::Unit(i);
        dT[i] = (kinetic_here(k, s.q + e, s.qd) - kinetic_here(k, s.q - e, s.qd)) / (2 * kStepQ);
      }
      const Vec6 h = dM * s.qd - dT;
      const double scale = t.M.norm() * s.qd.squaredNorm();
      EXPECT_LE((t.h - h).norm(), kFdQ * scale) << k.name << " " << s.q.transpose() << " | " << s.qd.transpose();
    }
}

TEST(SlewingMechanics, TermsDoNotDependOnTheSlewAngle) {
  for (const Case& k : cases())
    for (const State& s : states(k, 33)) {
      Vec6 q2 = s.q;
      q2[kPhi] += 1.0;
      const SlewingTerms a = terms(k, s.q, s.qd), b = terms(k, q2, s.qd);
      EXPECT_EQ(a.M, b.M);
      EXPECT_EQ(a.h, b.h);
      EXPECT_EQ(a.G, b.G);
    }
}

TEST(SlewingMechanics, DualNumbersGiveTheExactDerivativesOfTheTerms) {
  // the template on Dual<12>, seeded along the 12 mechanical states, against complex steps
  // of the same template: what an analytic Jacobian of the slewing right-hand side reads
  using D = Dual<12>;
  for (const Case& k : cases())
    for (const State& s : states(k, 39)) {
      D q[6], qd[6], M[6][6], h[6], G[6];
      for (int i = 0; i < 6; ++i) {
        q[i] = D::seed(s.q[i], i);
        qd[i] = D::seed(s.qd[i], 6 + i);
      }
      slewing_terms_generic(k.crane, k.slewing, q, qd, M, h, G);
      const SlewingTerms t = terms(k, s.q, s.qd);
      for (int j = 0; j < 12; ++j) {
        C qc[6], qdc[6], Mc[6][6], hc[6], Gc[6];
        for (int i = 0; i < 6; ++i) {
          qc[i] = C(s.q[i], j == i ? kCs : 0.0);
          qdc[i] = C(s.qd[i], j == 6 + i ? kCs : 0.0);
        }
        slewing_terms_generic(k.crane, k.slewing, qc, qdc, Mc, hc, Gc);
        for (int a = 0; a < 6; ++a) {
          for (int b = 0; b < 6; ++b)
            EXPECT_NEAR(M[a][b].d[j], Mc[a][b].imag() / kCs, kRel * t.M.norm()) << k.name << " dM/dx" << j;
          EXPECT_NEAR(h[a].d[j], hc[a].imag() / kCs, kRel * t.M.norm() * (1.0 + s.qd.squaredNorm()))
              << k.name << " dh/dx" << j;
          EXPECT_NEAR(G[a].d[j], Gc[a].imag() / kCs, kRel * t.G.norm()) << k.name << " dG/dx" << j;
        }
      }
      for (int a = 0; a < 6; ++a) {
        EXPECT_EQ(h[a].v, t.h[a]);
        EXPECT_EQ(G[a].v, t.G[a]);
      }
    }
}

// ---- the bearing loads ----------------------------------------------------------------

double total_mass(const Crane& c) { return c.m1 + c.m2 + c.m3 + c.m4; }

TEST(SlewingMechanics, BearingLoadsAtRestAreTheWeightAndItsMoments) {
  for (const Case& k : cases())
    for (const State& s : states(k, 34)) {
      const Crane& c = k.crane;
      const BearingLoads b = bearing_loads(c, k.slewing, s.q, Vec6::Zero(), Vec6::Zero());
      const Frame<double> f = frame(c, k.slewing, arr(s.q));
      const Vec3 er(std::cos(s.q[kPhi]), std::sin(s.q[kPhi]), 0.0), et(-er.y(), er.x(), 0.0);
      // the weight's moment about e_t tips the column outward, that of a cargo out of
      // the plane at +e_t tips it toward +e_t
      const double tilt = c.g * (c.m1 * f.c1.dot(er) + c.m2 * f.c2.dot(er) + c.m3 * f.c3.dot(er) + c.m4 * f.cargo.dot(er));
      const double lateral = c.g * c.m4 * f.cargo.dot(et);
      const double W = total_mass(c) * c.g;
      const double scale = W * (c.l1 + c.l2 + k.u_max + c.l3);
      EXPECT_NEAR(b.axial_force, W, kRel * W) << k.name;
      EXPECT_NEAR(b.radial_force, 0.0, kRel * W);
      EXPECT_NEAR(b.lateral_force, 0.0, kRel * W);
      EXPECT_NEAR(b.tilting_moment, tilt, kRel * scale) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(b.lateral_moment, lateral, kRel * scale) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(b.slewing_torque, 0.0, kRel * scale);
    }
}

TEST(SlewingMechanics, SlewingTorqueIsTheGeneralizedForceOnPhiBeyondTheColumn) {
  // (M q_ddot + h + G)[phi] - J0 phi_ddot: the torque about Z that turns the jib system
  for (const Case& k : cases())
    for (const State& s : states(k, 35)) {
      const SlewingTerms t = terms(k, s.q, s.qd);
      const double Q = (t.M * s.qdd + t.h + t.G)[kPhi] - k.slewing.j0 * s.qdd[kPhi];
      const BearingLoads b = bearing_loads(k.crane, k.slewing, s.q, s.qd, s.qdd);
      const double scale = t.M.norm() * (s.qdd.norm() + s.qd.squaredNorm());
      EXPECT_NEAR(b.slewing_torque, Q, kRel * scale) << k.name << " " << s.q.transpose();
    }
}

// q(t) = q0 + qd t + qdd t^2 / 2 and its rate
Vec6 q_at(const State& s, double t) { return s.q + s.qd * t + 0.5 * s.qdd * t * t; }
Vec6 qd_at(const State& s, double t) { return s.qd + s.qdd * t; }

TEST(SlewingMechanics, BearingForcesAreNewtonsLawOnThePointsOfTheModel) {
  // F = sum m_i (g - a_i), a_i by central differences of world_points along q(t)
  for (const Case& k : cases())
    for (const State& s : states(k, 36)) {
      const Crane& c = k.crane;
      const WorldPoints p0 = world_points(c, k.slewing, q_at(s, 0.0));
      const WorldPoints pp = world_points(c, k.slewing, q_at(s, kStepT));
      const WorldPoints pm = world_points(c, k.slewing, q_at(s, -kStepT));
      auto acc = [&](Vec3 WorldPoints::*m) { return Vec3((pp.*m - 2.0 * p0.*m + pm.*m) / (kStepT * kStepT)); };
      const Vec3 g(0.0, 0.0, -c.g);
      const Vec3 F = c.m1 * (g - acc(&WorldPoints::c1)) + c.m2 * (g - acc(&WorldPoints::c2)) +
                     c.m3 * (g - acc(&WorldPoints::c3)) + c.m4 * (g - acc(&WorldPoints::cargo));
      const Vec3 er(std::cos(s.q[kPhi]), std::sin(s.q[kPhi]), 0.0), et(-er.y(), er.x(), 0.0);
      const BearingLoads b = bearing_loads(c, k.slewing, s.q, s.qd, s.qdd);
      const double scale = total_mass(c) * c.g;
      EXPECT_NEAR(b.axial_force, -F.z(), kFdT * scale) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(b.radial_force, F.dot(er), kFdT * scale) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(b.lateral_force, F.dot(et), kFdT * scale) << k.name << " " << s.q.transpose();
    }
}

// the angular momentum about the axis point at O's height: the points' m r x v and the
// rods' J_c d x d_dot, exact velocities by complex step
Vec3 angular_momentum(const Case& k, const Vec6& q, const Vec6& qd) {
  const Crane& c = k.crane;
  const Motion m = motion(k, q, qd);
  return c.m1 * m.p.c1.cross(m.v.c1) + c.m2 * m.p.c2.cross(m.v.c2) + c.m3 * m.p.c3.cross(m.v.c3) +
         c.m4 * m.p.cargo.cross(m.v.cargo) + inertia_about_centre(c) * m.d1.cross(m.d1_dot) +
         (c.J2 + c.J3) * m.d2.cross(m.d2_dot);
}

TEST(SlewingMechanics, BearingMomentsAreTheRateOfAngularMomentum) {
  // moment on the column = sum r_i x m_i g - dL/dt, dL/dt by central differences along q(t)
  for (const Case& k : cases())
    for (const State& s : states(k, 37)) {
      const Crane& c = k.crane;
      const Vec3 dL = (angular_momentum(k, q_at(s, kStepT), qd_at(s, kStepT)) -
                       angular_momentum(k, q_at(s, -kStepT), qd_at(s, -kStepT))) /
                      (2 * kStepT);
      const Frame<double> f = frame(c, k.slewing, arr(s.q));
      const Vec3 g(0.0, 0.0, -c.g);
      const Vec3 Mo = f.c1.cross(c.m1 * g) + f.c2.cross(c.m2 * g) + f.c3.cross(c.m3 * g) + f.cargo.cross(c.m4 * g) - dL;
      const Vec3 er(std::cos(s.q[kPhi]), std::sin(s.q[kPhi]), 0.0), et(-er.y(), er.x(), 0.0);
      const BearingLoads b = bearing_loads(c, k.slewing, s.q, s.qd, s.qdd);
      const double scale = total_mass(c) * c.g * (c.l1 + c.l2 + k.u_max + c.l3);
      EXPECT_NEAR(b.tilting_moment, Mo.dot(et), kFdT * scale) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(b.lateral_moment, -Mo.dot(er), kFdT * scale) << k.name << " " << s.q.transpose();
      EXPECT_NEAR(b.slewing_torque, -Mo.z(), kFdT * scale) << k.name << " " << s.q.transpose();
    }
}

// ---- the rope angle -------------------------------------------------------------------

TEST(SlewingMechanics, RopeAngleIsTheAngleOfTheRopeFromTheVertical) {
  for (const Case& k : cases())
    for (const State& s : states(k, 38)) {
      const WorldPoints w = world_points(k.crane, k.slewing, s.q);
      const Vec3 rope = w.cargo - w.tip;
      const double geometric = std::atan2(rope.head<2>().norm(), -rope.z());
      EXPECT_NEAR(rope_angle(s.q[kNu], s.q[kPsi]), geometric, 1e-13);
      EXPECT_NEAR(rope_angle(s.q[kNu], s.q[kPsi]), std::acos(std::cos(s.q[kNu]) * std::cos(s.q[kPsi])), 1e-7);
    }
  // near 0, where acos loses half the digits: the small-angle limit hypot(nu, psi)
  for (const double a : {1e-3, 1e-6, 1e-9, 1e-12}) {
    EXPECT_NEAR(rope_angle(a, 0.0), a, 1e-12 * a);
    EXPECT_NEAR(rope_angle(0.0, -a), a, 1e-12 * a);
    EXPECT_NEAR(rope_angle(0.6 * a, 0.8 * a), a, 1e-6 * a);
  }
  EXPECT_EQ(rope_angle(0.0, 0.0), 0.0);
  EXPECT_NEAR(rope_angle(-0.4, 0.0), 0.4, 1e-15);
}

}  // namespace
}  // namespace jibsim
