// dynamics.cpp - the mechanics terms in double precision (the closed forms live in
// mechanics_generic.hpp), the body points (1)-(3) and the energies (5)-(6).
#include "jibsim/model/dynamics.hpp"

#include <cmath>

#include "model/mechanics_generic.hpp"

namespace jibsim {

void mechanics_terms(const Crane& c, const Vec4& q, const Vec4& qd, MechanicsTerms& out) {
  double M[4][4], h[4], G[4];
  mechanics_terms_generic(c, q.data(), qd.data(), M, h, G);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) out.M(i, j) = M[i][j];
    out.h[i] = h[i];
    out.G[i] = G[i];
  }
}

BodyPoints body_points(const Crane& c, const Vec4& q) {
  const Vec2 a(std::cos(q[kAlpha]), std::sin(q[kAlpha]));
  const Vec2 b(std::cos(q[kBeta]), std::sin(q[kBeta]));
  const Vec2 rope(std::sin(q[kNu]), -std::cos(q[kNu]));
  BodyPoints p;
  p.c1 = 0.5 * c.l1 * a;                           // (1)
  p.knuckle = c.l1 * a;
  p.c2 = p.knuckle + 0.5 * c.l2 * b;               // (2)
  p.c3 = p.knuckle + (0.5 * c.l2 + q[kU3]) * b;    // (3), docs/MODEL.md §10, deviation 1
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
