// mechanics_generic.hpp (internal) - the closed-form mass matrix, velocity-squared
// terms and gravity forces of the Lagrangian (1)-(6), written once for any scalar
// type: double for the right-hand side, Dual<8> for the analytic Jacobian.
//
// Notation (docs/MODEL.md, "Equations of motion"): gamma = beta - alpha; r2 = l2/2,
// r3 = l2/2 + u3, r4 = l2 + u3 are the distances from the knuckle of the second
// section's centre, the telescope's centre and the boom tip; S = m2 r2 + m3 r3 +
// m4 r4 is the first moment of the outer boom about the knuckle along the jib,
// S34 = m3 r3 + m4 r4, m34 = m3 + m4, I the outer boom's inertia about the knuckle.
#pragma once

#include <cmath>

#include "jibsim/model/crane.hpp"

namespace jibsim {

/// The quantities of the outer boom beyond the knuckle and the sines and cosines of the
/// relative angles at q = (alpha, beta, u3, nu), the notation above.
template <typename T>
struct PlanarQuantities {
  double r2, m34, m_outer;  // m_outer: everything beyond the knuckle
  T r3, r4, S, S34, I;
  T sg, cg, s_na, c_na, s_nb, c_nb;  // of gamma = beta - alpha, nu - alpha, nu - beta
};
template <typename T>
PlanarQuantities<T> planar_quantities(const Crane& c, const T* q) {
  using std::cos;
  using std::sin;
  PlanarQuantities<T> b;
  b.r2 = 0.5 * c.l2;
  b.r3 = 0.5 * c.l2 + q[2];
  b.r4 = c.l2 + q[2];
  b.m34 = c.m3 + c.m4;
  b.m_outer = c.m2 + b.m34;
  b.S = c.m2 * b.r2 + c.m3 * b.r3 + c.m4 * b.r4;
  b.S34 = c.m3 * b.r3 + c.m4 * b.r4;
  b.I = c.J2 + c.J3 + c.m2 * b.r2 * b.r2 + c.m3 * b.r3 * b.r3 + c.m4 * b.r4 * b.r4;
  b.sg = sin(q[1] - q[0]);
  b.cg = cos(q[1] - q[0]);
  b.s_na = sin(q[3] - q[0]);
  b.c_na = cos(q[3] - q[0]);
  b.s_nb = sin(q[3] - q[1]);
  b.c_nb = cos(q[3] - q[1]);
  return b;
}

template <typename T>
void mechanics_terms_generic(const Crane& c, const T* q, const T* qd, T (&M)[4][4], T (&h)[4], T (&G)[4]) {
  using std::cos;
  using std::sin;
  const T alpha = q[0], beta = q[1], nu = q[3];
  const T ad = qd[0], bd = qd[1], ud = qd[2], nd = qd[3];

  const PlanarQuantities<T> p = planar_quantities(c, q);
  const double m34 = p.m34, m_outer = p.m_outer;
  const T r4 = p.r4, S = p.S, S34 = p.S34, I = p.I;
  const T sg = p.sg, cg = p.cg, s_na = p.s_na, c_na = p.c_na, s_nb = p.s_nb, c_nb = p.c_nb;
  const double l1 = c.l1, l3 = c.l3, m4 = c.m4;

  // mass matrix: J1 + J2 + J3 terms plus sum of m_i J_i^T J_i of the point masses
  M[0][0] = c.J1 + m_outer * l1 * l1;
  M[0][1] = l1 * cg * S;
  M[0][2] = l1 * sg * m34;
  M[0][3] = m4 * l1 * l3 * s_na;
  M[1][1] = I;
  M[1][2] = T(0.0);
  M[1][3] = m4 * r4 * l3 * s_nb;
  M[2][2] = m34;
  M[2][3] = m4 * l3 * c_nb;
  M[3][3] = m4 * l3 * l3;
  M[1][0] = M[0][1];
  M[2][0] = M[0][2];
  M[3][0] = M[0][3];
  M[2][1] = M[1][2];
  M[3][1] = M[1][3];
  M[3][2] = M[2][3];

  // velocity-squared terms h = sum m_i J_i^T (J_i_dot q_dot): centripetal and Coriolis
  const T ad2 = ad * ad, bd2 = bd * bd, nd2 = nd * nd;
  h[0] = l1 * (-S * sg * bd2 + 2.0 * m34 * cg * ud * bd + m4 * l3 * c_na * nd2);
  h[1] = l1 * sg * S * ad2 + 2.0 * S34 * ud * bd + m4 * r4 * l3 * c_nb * nd2;
  h[2] = -m34 * l1 * cg * ad2 - S34 * bd2 - m4 * l3 * s_nb * nd2;
  h[3] = m4 * l3 * (-l1 * c_na * ad2 - r4 * c_nb * bd2 + 2.0 * s_nb * ud * bd);

  // gravity forces G = dV/dq of (6)
  G[0] = c.g * cos(alpha) * l1 * (0.5 * c.m1 + m_outer);
  G[1] = c.g * cos(beta) * S;
  G[2] = c.g * sin(beta) * m34;
  G[3] = c.g * m4 * l3 * sin(nu);
}

}  // namespace jibsim
