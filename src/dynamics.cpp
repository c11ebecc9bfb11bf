// dynamics.cpp - closed-form mass matrix, velocity-squared terms and gravity
// forces of the Lagrangian (1)-(6), derived in docs/MODEL.md.
//
// Notation: gamma = beta - alpha; r2 = l2/2, r3 = l2/2 + u3, r4 = l2 + u3 are the
// distances from the knuckle of the second section's centre, the telescope's
// centre and the boom tip; S = m2 r2 + m3 r3 + m4 r4 is the first moment of
// the outer boom about the knuckle along the jib, m34 = m3 + m4.
#include "jibsim/dynamics.hpp"

#include <cmath>

namespace jibsim {

void mechanics_terms(const Crane& c, const Vec4& q, const Vec4& qd, MechanicsTerms& out) {
  const double alpha = q[kAlpha], beta = q[kBeta], u3 = q[kU3], nu = q[kNu];
  const double ad = qd[kAlpha], bd = qd[kBeta], ud = qd[kU3], nd = qd[kNu];

  const double r2 = 0.5 * c.l2, r3 = 0.5 * c.l2 + u3, r4 = c.l2 + u3;
  const double m34 = c.m3 + c.m4;
  const double m_outer = c.m2 + m34;  // everything beyond the knuckle
  const double S = c.m2 * r2 + c.m3 * r3 + c.m4 * r4;
  const double S34 = c.m3 * r3 + c.m4 * r4;
  const double I = c.J2 + c.J3 + c.m2 * r2 * r2 + c.m3 * r3 * r3 + c.m4 * r4 * r4;

  const double sg = std::sin(beta - alpha), cg = std::cos(beta - alpha);
  const double s_na = std::sin(nu - alpha), c_na = std::cos(nu - alpha);
  const double s_nb = std::sin(nu - beta), c_nb = std::cos(nu - beta);
  const double l1 = c.l1, l3 = c.l3, m4 = c.m4;

  // mass matrix: J1 + J2 + J3 terms plus sum of m_i J_i^T J_i of the point masses
  Mat4& M = out.M;
  M(0, 0) = c.J1 + m_outer * l1 * l1;
  M(0, 1) = l1 * cg * S;
  M(0, 2) = l1 * sg * m34;
  M(0, 3) = m4 * l1 * l3 * s_na;
  M(1, 1) = I;
  M(1, 2) = 0.0;
  M(1, 3) = m4 * r4 * l3 * s_nb;
  M(2, 2) = m34;
  M(2, 3) = m4 * l3 * c_nb;
  M(3, 3) = m4 * l3 * l3;
  M(1, 0) = M(0, 1);
  M(2, 0) = M(0, 2);
  M(3, 0) = M(0, 3);
  M(2, 1) = M(1, 2);
  M(3, 1) = M(1, 3);
  M(3, 2) = M(2, 3);

  // velocity-squared terms h = sum m_i J_i^T (J_i_dot q_dot): centripetal and Coriolis
  const double ad2 = ad * ad, bd2 = bd * bd, nd2 = nd * nd;
  out.h[kAlpha] = l1 * (-S * sg * bd2 + 2.0 * m34 * cg * ud * bd + m4 * l3 * c_na * nd2);
  out.h[kBeta] = l1 * sg * S * ad2 + 2.0 * S34 * ud * bd + m4 * r4 * l3 * c_nb * nd2;
  out.h[kU3] = -m34 * l1 * cg * ad2 - S34 * bd2 - m4 * l3 * s_nb * nd2;
  out.h[kNu] = m4 * l3 * (-l1 * c_na * ad2 - r4 * c_nb * bd2 + 2.0 * s_nb * ud * bd);

  // gravity forces G = dV/dq of (6)
  out.G[kAlpha] = c.g * std::cos(alpha) * l1 * (0.5 * c.m1 + m_outer);
  out.G[kBeta] = c.g * std::cos(beta) * S;
  out.G[kU3] = c.g * std::sin(beta) * m34;
  out.G[kNu] = c.g * m4 * l3 * std::sin(nu);
}

BodyPoints body_points(const Crane& c, const Vec4& q) {
  const Vec2 a(std::cos(q[kAlpha]), std::sin(q[kAlpha]));
  const Vec2 b(std::cos(q[kBeta]), std::sin(q[kBeta]));
  const Vec2 rope(std::sin(q[kNu]), -std::cos(q[kNu]));
  BodyPoints p;
  p.c1 = 0.5 * c.l1 * a;                           // (1)
  p.knuckle = c.l1 * a;
  p.c2 = p.knuckle + 0.5 * c.l2 * b;               // (2)
  p.c3 = p.knuckle + (0.5 * c.l2 + q[kU3]) * b;    // (3), MODEL-NOTES item 1
  p.tip = p.knuckle + (c.l2 + q[kU3]) * b;
  p.cargo = p.tip + c.l3 * rope;                   // (3)
  return p;
}

double kinetic_energy(const Crane& c, const Vec4& q, const Vec4& q_dot) {
  // (5) as the quadratic form of the mass matrix
  MechanicsTerms t;
  mechanics_terms(c, q, Vec4::Zero(), t);
  return 0.5 * q_dot.dot(t.M * q_dot);
}

double potential_energy(const Crane& c, const Vec4& q) {
  // (6)
  const BodyPoints p = body_points(c, q);
  return c.g * (c.m1 * p.c1.y() + c.m2 * p.c2.y() + c.m3 * p.c3.y() + c.m4 * p.cargo.y());
}

}  // namespace jibsim
