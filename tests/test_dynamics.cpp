// test_dynamics.cpp - the closed-form M, h, G against two independent
// formulations: (B) sums of m J^T J and m J^T (J_dot q_dot) over body-point
// Jacobians, with J_dot q_dot by complex-step differentiation; (C) the Lagrange
// equations themselves, with the Christoffel symbols of dM/dq and G = dV/dq by
// complex step of the potential energy. Complex steps carry no subtraction
// error, so agreement is to rounding (1e-12 relative).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <random>

#include "jibsim/model/dynamics.hpp"

namespace jibsim {
namespace {

using C = std::complex<double>;
constexpr double kCs = 1e-30;   // complex-step size: exact to rounding for any small value
constexpr double kRel = 1e-12;  // relative agreement of two exact formulations

// positions of the four point masses, (1)-(3) with docs/MODEL.md §10, deviation 1, for any scalar
template <typename T>
std::array<std::array<T, 2>, 4> points(const Crane& c, const std::array<T, 4>& q) {
  using std::cos;
  using std::sin;
  const T ex = c.l1 * cos(q[0]), ey = c.l1 * sin(q[0]);
  const T bx = cos(q[1]), by = sin(q[1]);
  return {{{0.5 * c.l1 * cos(q[0]), 0.5 * c.l1 * sin(q[0])},
           {ex + 0.5 * c.l2 * bx, ey + 0.5 * c.l2 * by},
           {ex + (0.5 * c.l2 + q[2]) * bx, ey + (0.5 * c.l2 + q[2]) * by},
           {ex + (c.l2 + q[2]) * bx + c.l3 * sin(q[3]), ey + (c.l2 + q[2]) * by - c.l3 * cos(q[3])}}};
}

// body-point Jacobian of point i (2x4) at a complex state, by complex steps of
// the positions would nest; columns are written out from (1)-(3) instead
template <typename T>
Eigen::Matrix<T, 2, 4> point_jacobian(const Crane& c, const std::array<T, 4>& q, int i) {
  using std::cos;
  using std::sin;
  Eigen::Matrix<T, 2, 4> J = Eigen::Matrix<T, 2, 4>::Zero();
  const T r = i == 1 ? T(0.5 * c.l2) : (i == 2 ? 0.5 * c.l2 + q[2] : c.l2 + q[2]);
  if (i == 0) {
    J(0, 0) = -0.5 * c.l1 * sin(q[0]);
    J(1, 0) = 0.5 * c.l1 * cos(q[0]);
    return J;
  }
  J(0, 0) = -c.l1 * sin(q[0]);
  J(1, 0) = c.l1 * cos(q[0]);
  J(0, 1) = -r * sin(q[1]);
  J(1, 1) = r * cos(q[1]);
  if (i >= 2) {
    J(0, 2) = cos(q[1]);
    J(1, 2) = sin(q[1]);
  }
  if (i == 3) {
    J(0, 3) = c.l3 * cos(q[3]);
    J(1, 3) = c.l3 * sin(q[3]);
  }
  return J;
}

// (B): M = J1 e_a e_a^T + (J2 + J3) e_b e_b^T + sum over m2..m4 of m J^T J (m1 is in J1)
template <typename T>
Eigen::Matrix<T, 4, 4> mass_matrix_b(const Crane& c, const std::array<T, 4>& q) {
  Eigen::Matrix<T, 4, 4> M = Eigen::Matrix<T, 4, 4>::Zero();
  M(0, 0) += c.J1;
  M(1, 1) += c.J2 + c.J3;
  const double m[4] = {c.m1, c.m2, c.m3, c.m4};
  for (int i = 1; i < 4; ++i) {
    const auto J = point_jacobian(c, q, i);
    M += m[i] * J.transpose() * J;
  }
  return M;
}

Vec4 bias_b(const Crane& c, const Vec4& q, const Vec4& qd) {
  // J_dot q_dot = d/de [J(q + e q_dot)] q_dot at e = 0, by one complex step
  std::array<C, 4> qc;
  for (int k = 0; k < 4; ++k) qc[k] = C(q[k], kCs * qd[k]);
  std::array<double, 4> qr{q[0], q[1], q[2], q[3]};
  const double m[4] = {c.m1, c.m2, c.m3, c.m4};
  Vec4 h = Vec4::Zero();
  for (int i = 1; i < 4; ++i) {
    const auto Jc = point_jacobian(c, qc, i);
    const Eigen::Vector2d jdot_qd = (Jc.imag() / kCs) * qd;
    h += m[i] * point_jacobian(c, qr, i).transpose() * jdot_qd;
  }
  return h;
}

double potential(const Crane& c, const std::array<C, 4>& q, C& out) {
  const auto p = points(c, q);
  out = c.g * (c.m1 * p[0][1] + c.m2 * p[1][1] + c.m3 * p[2][1] + c.m4 * p[3][1]);
  return out.real();
}

// (C): the Lagrange equations, h_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k,
// G_i = dV/dq_i, with the derivatives by complex steps of (B)'s M and of V
void lagrange_c(const Crane& c, const Vec4& q, const Vec4& qd, Vec4& h, Vec4& G) {
  Eigen::Matrix4d dM[4];
  for (int k = 0; k < 4; ++k) {
    std::array<C, 4> qc{C(q[0]), C(q[1]), C(q[2]), C(q[3])};
    qc[k] += C(0, kCs);
    dM[k] = mass_matrix_b(c, qc).imag() / kCs;
    C v;
    potential(c, qc, v);
    G[k] = v.imag() / kCs;
  }
  for (int i = 0; i < 4; ++i) {
    double s = 0;
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) s += (dM[k](i, j) - 0.5 * dM[i](j, k)) * qd[j] * qd[k];
    h[i] = s;
  }
}

struct State {
  Vec4 q, qd;
};
std::vector<State> working_range_states() {
  // states spread over the working range, with brisk rates so that h is not small
  std::mt19937 rng(20201);
  std::uniform_real_distribution<double> a(-0.9, 1.2), gm(-1.3, 1.0), u(0.0, 2.0), nu(-1.2, 1.2),
      r(-1.0, 1.0);
  std::vector<State> out;
  for (int n = 0; n < 200; ++n) {
    const double al = a(rng);
    out.push_back({Vec4(al, al + gm(rng), u(rng), nu(rng)), Vec4(r(rng), r(rng), r(rng), 3 * r(rng))});
  }
  return out;
}

TEST(Dynamics, MassMatrixEqualsBodyPointJacobianSum) {
  const Crane c;
  for (const State& s : working_range_states()) {
    MechanicsTerms t;
    mechanics_terms(c, s.q, s.qd, t);
    const std::array<double, 4> q{s.q[0], s.q[1], s.q[2], s.q[3]};
    const Eigen::Matrix4d Mb = mass_matrix_b(c, q);
    EXPECT_LE((t.M - Mb).norm(), kRel * Mb.norm()) << s.q.transpose();
  }
}

TEST(Dynamics, BiasEqualsBodyPointFormulationAndLagrangeEquations) {
  const Crane c;
  for (const State& s : working_range_states()) {
    MechanicsTerms t;
    mechanics_terms(c, s.q, s.qd, t);
    const Vec4 hb = bias_b(c, s.q, s.qd);
    Vec4 hc, Gc;
    lagrange_c(c, s.q, s.qd, hc, Gc);
    const double scale = t.M.norm() * s.qd.squaredNorm();
    EXPECT_LE((t.h - hb).norm(), kRel * scale) << s.q.transpose();
    EXPECT_LE((t.h - hc).norm(), kRel * scale) << s.q.transpose();
    EXPECT_LE((t.G - Gc).norm(), kRel * Gc.norm()) << s.q.transpose();
  }
}

TEST(Dynamics, MassMatrixSymmetricPositiveDefiniteOverTheWorkingRange) {
  const Crane c;
  for (const State& s : working_range_states()) {
    MechanicsTerms t;
    mechanics_terms(c, s.q, s.qd, t);
    EXPECT_EQ((t.M - t.M.transpose()).norm(), 0.0);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(t.M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6 * es.eigenvalues().maxCoeff()) << s.q.transpose();
  }
}

TEST(Dynamics, KineticEnergyFromBodyVelocities) {
  // (5) with the velocities of the points: J1 about O for the first section
  const Crane c;
  for (const State& s : working_range_states()) {
    const std::array<double, 4> q{s.q[0], s.q[1], s.q[2], s.q[3]};
    double T = 0.5 * c.J1 * s.qd[0] * s.qd[0] + 0.5 * (c.J2 + c.J3) * s.qd[1] * s.qd[1];
    const double m[4] = {c.m1, c.m2, c.m3, c.m4};
    for (int i = 1; i < 4; ++i) T += 0.5 * m[i] * (point_jacobian(c, q, i) * s.qd).squaredNorm();
    EXPECT_NEAR(kinetic_energy(c, s.q, s.qd), T, kRel * T);
  }
}

TEST(Dynamics, TelescopeDoesNotSwingWithTheCargo) {
  // docs/MODEL.md §10, deviation 1: nu moves the cargo only
  const Crane c;
  const Vec4 q(-0.3, -1.2, 1.0, 0.0), q2(-0.3, -1.2, 1.0, 0.7);
  EXPECT_EQ(body_points(c, q).c3, body_points(c, q2).c3);
  EXPECT_NE(body_points(c, q).cargo, body_points(c, q2).cargo);
  EXPECT_NEAR((body_points(c, q2).cargo - body_points(c, q2).tip).norm(), c.l3, 1e-15);
}

}  // namespace
}  // namespace jibsim
