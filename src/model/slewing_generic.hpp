// slewing_generic.hpp (internal) - the closed-form mass matrix, velocity-squared terms
// and gravity forces of the slewing crane's Lagrangian (docs/MODEL.md (S5)-(S9)), written
// once for any scalar type: double for the right-hand side, Dual<N> for an analytic
// Jacobian.
//
// q = (alpha, beta, u3, nu, phi, psi). Notation of mechanics_generic.hpp (r2, r3, r4, S,
// S34, m34, I), and: R1, R2, R3, Rc the radii from the slewing axis of the first
// section's centre, the second's, the telescope's and the cargo; Jc1 = J1 - m1 (l1/2)^2
// the first section's inertia about its centre; Jb = J2 + J3. No entry depends on phi.
//
// The entries over (alpha, beta, u3, nu) are mechanics_generic.hpp's expressions with the
// factors cos(psi) and the slewing terms appended, so that at psi = psi_dot = phi_dot = 0
// they are the planar model's to the bit.
#pragma once

#include <cmath>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/slewing.hpp"
#include "model/mechanics_generic.hpp"

namespace jibsim {

template <typename T>
void slewing_terms_generic(const Crane& c, const Slewing& sl, const T* q, const T* qd, T (&M)[6][6], T (&h)[6],
                           T (&G)[6]) {
  using std::cos;
  using std::sin;
  const T alpha = q[0], beta = q[1], nu = q[3], psi = q[5];
  const T ad = qd[0], bd = qd[1], ud = qd[2], nd = qd[3], fd = qd[4], pd = qd[5];

  // the planar model's quantities (mechanics_generic.hpp)
  const PlanarQuantities<T> p = planar_quantities(c, q);
  const double r2 = p.r2, m34 = p.m34, m_outer = p.m_outer;
  const T r3 = p.r3, r4 = p.r4, S = p.S, S34 = p.S34, I = p.I;
  const T sg = p.sg, cg = p.cg, s_na = p.s_na, c_na = p.c_na, s_nb = p.s_nb, c_nb = p.c_nb;
  const double l1 = c.l1, l3 = c.l3, m1 = c.m1, m2 = c.m2, m3 = c.m3, m4 = c.m4;

  // the slewing quantities: angles, radii from the axis (S2), their rates
  const T sa = sin(alpha), ca = cos(alpha), sb = sin(beta), cb = cos(beta);
  const T sn = sin(nu), cn = cos(nu), sp = sin(psi), cp = cos(psi);
  const double r0 = sl.offset;
  // (S3); Jc1 >= 0 is a precondition, which validate (src/model/scenario.cpp) must hold
  // to for a scenario with slewing
  const double Jc1 = c.J1 - m1 * (0.5 * l1) * (0.5 * l1);
  const double Jb = c.J2 + c.J3;
  const T R1 = r0 + 0.5 * l1 * ca;
  const T R2 = r0 + l1 * ca + r2 * cb;
  const T R3 = r0 + l1 * ca + r3 * cb;
  const T Rc = r0 + l1 * ca + r4 * cb + l3 * sn * cp;
  const T R1d = -0.5 * l1 * sa * ad;
  const T R2d = -l1 * sa * ad - r2 * sb * bd;
  const T R3d = -l1 * sa * ad - r3 * sb * bd + cb * ud;
  const T Rcd = -l1 * sa * ad - r4 * sb * bd + cb * ud + l3 * (cn * cp * nd - sn * sp * pd);

  // mass matrix (S6): the planar block with cos(psi), the cargo's couplings to phi and psi
  M[0][0] = c.J1 + m_outer * l1 * l1;
  M[0][1] = l1 * cg * S;
  M[0][2] = l1 * sg * m34;
  M[0][3] = m4 * l1 * l3 * s_na * cp;
  M[0][4] = m4 * l1 * l3 * sa * sp;
  M[0][5] = m4 * l1 * l3 * c_na * sp;
  M[1][1] = I;
  M[1][2] = T(0.0);
  M[1][3] = m4 * r4 * l3 * s_nb * cp;
  M[1][4] = m4 * r4 * l3 * sb * sp;
  M[1][5] = m4 * r4 * l3 * c_nb * sp;
  M[2][2] = T(m34);
  M[2][3] = m4 * l3 * c_nb * cp;
  M[2][4] = -m4 * l3 * cb * sp;
  M[2][5] = -m4 * l3 * s_nb * sp;
  M[3][3] = m4 * l3 * l3 * cp * cp;
  M[3][4] = -m4 * l3 * l3 * cn * cp * sp;
  M[3][5] = T(0.0);
  M[4][4] = sl.j0 + Jc1 * ca * ca + Jb * cb * cb + m1 * R1 * R1 + m2 * R2 * R2 + m3 * R3 * R3 +
            m4 * (Rc * Rc + l3 * l3 * sp * sp);
  M[4][5] = m4 * l3 * (Rc * cp + l3 * sn * sp * sp);
  M[5][5] = T(m4 * l3 * l3);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < i; ++j) M[i][j] = M[j][i];

  // velocity-squared terms (S7): the planar terms (the nu_dot^2 ones with cos(psi) and
  // nu_dot^2 + psi_dot^2), then those of psi_dot and of phi_dot
  const T ad2 = ad * ad, bd2 = bd * bd, nd2 = nd * nd, fd2 = fd * fd, pd2 = pd * pd;
  const T np2 = nd2 + pd2;
  h[0] = l1 * (-S * sg * bd2 + 2.0 * m34 * cg * ud * bd + m4 * l3 * c_na * cp * np2 +
               2.0 * m4 * l3 * (sa * cp * pd * fd - sp * s_na * nd * pd) +
               fd2 * sa * (0.5 * m1 * R1 + m2 * R2 + m3 * R3 + m4 * Rc)) +
         fd2 * Jc1 * sa * ca;
  h[1] = l1 * sg * S * ad2 + 2.0 * S34 * ud * bd + m4 * r4 * l3 * c_nb * cp * np2 +
         2.0 * m4 * r4 * l3 * (sb * cp * pd * fd - sp * s_nb * nd * pd) +
         fd2 * sb * (m2 * r2 * R2 + m3 * r3 * R3 + m4 * r4 * Rc + Jb * cb);
  h[2] = -m34 * l1 * cg * ad2 - S34 * bd2 - m4 * l3 * s_nb * cp * np2 -
         2.0 * m4 * l3 * (sp * c_nb * nd * pd + cb * cp * pd * fd) - fd2 * cb * (m3 * R3 + m4 * Rc);
  h[3] = m4 * l3 * (cp * (-l1 * c_na * ad2 - r4 * c_nb * bd2 + 2.0 * s_nb * ud * bd) -
                    2.0 * l3 * sp * cp * nd * pd - cn * cp * (Rc * fd2 + 2.0 * l3 * cp * pd * fd));
  // W: the cargo's in-plane radial acceleration from the boom and the rope, negated
  const T W = l1 * ca * ad2 + r4 * cb * bd2 + 2.0 * sb * ud * bd + l3 * (sn * cp * np2 + 2.0 * cn * sp * nd * pd);
  h[4] = 2.0 * fd * (m1 * R1 * R1d + m2 * R2 * R2d + m3 * R3 * R3d - Jc1 * sa * ca * ad - Jb * sb * cb * bd) +
         m4 * (l3 * sp * (W + 2.0 * l3 * cp * pd * fd - Rc * pd2) + 2.0 * Rc * fd * Rcd);
  h[5] = m4 * l3 *
         (sp * (l1 * s_na * ad2 + r4 * s_nb * bd2 + 2.0 * c_nb * ud * bd) + l3 * sp * cp * nd2 +
          fd2 * sp * (sn * Rc - l3 * cp) + 2.0 * fd * (l3 * sn * sp * cp * pd + cp * Rcd));

  // gravity forces (S8)
  G[0] = c.g * ca * l1 * (0.5 * c.m1 + m_outer);
  G[1] = c.g * cb * S;
  G[2] = c.g * sb * m34;
  G[3] = c.g * m4 * l3 * sn * cp;
  G[4] = T(0.0);
  G[5] = c.g * m4 * l3 * cn * sp;
}

}  // namespace jibsim
