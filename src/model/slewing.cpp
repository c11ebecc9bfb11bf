// slewing.cpp - the slewing crane's mechanics in double precision (the closed forms of
// M, h, G live in slewing_generic.hpp), its points in the world frame (S2), the energies
// (S3)-(S4), the loads on the slewing bearing (S10)-(S12) and the rope angle (S13).
#include "jibsim/model/slewing.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "jibsim/model/dynamics.hpp"
#include "model/slewing_generic.hpp"

namespace jibsim {

void slewing_terms(const Crane& c, const Slewing& s, const Vec6& q, const Vec6& qd, SlewingTerms& out) {
  double M[6][6], h[6], G[6];
  slewing_terms_generic(c, s, q.data(), qd.data(), M, h, G);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) out.M(i, j) = M[i][j];
    out.h[i] = h[i];
    out.G[i] = G[i];
  }
}

namespace {

// a point of the boom plane at (offset + x) e_r + y Z, (S2)
Vec3 in_world(const Slewing& s, double phi, const Vec2& p) {
  return Vec3((s.offset + p.x()) * std::cos(phi), (s.offset + p.x()) * std::sin(phi), p.y());
}

// the cargo relative to the tip in (e_r, e_t, Z), (S2)
Vec3 rope_local(const Crane& c, double nu, double psi) {
  return c.l3 * Vec3(std::sin(nu) * std::cos(psi), std::sin(psi), -std::cos(nu) * std::cos(psi));
}

}  // namespace

WorldPoints world_points(const Crane& c, const Slewing& s, const Vec6& q) {
  const BodyPoints b = body_points(c, q.head<4>());
  const double phi = q[kPhi];
  WorldPoints w;
  w.c1 = in_world(s, phi, b.c1);
  w.knuckle = in_world(s, phi, b.knuckle);
  w.c2 = in_world(s, phi, b.c2);
  w.c3 = in_world(s, phi, b.c3);
  w.tip = in_world(s, phi, b.tip);
  const Vec3 rope = rope_local(c, q[kNu], q[kPsi]);
  const double cf = std::cos(phi), sf = std::sin(phi);
  w.cargo = w.tip + Vec3(rope.x() * cf - rope.y() * sf, rope.x() * sf + rope.y() * cf, rope.z());
  return w;
}

double slewing_kinetic_energy(const Crane& c, const Slewing& s, const Vec6& q, const Vec6& q_dot) {
  // (S3) as the quadratic form of the mass matrix (S6)
  SlewingTerms t;
  slewing_terms(c, s, q, Vec6::Zero(), t);
  return 0.5 * q_dot.dot(t.M * q_dot);
}

double slewing_potential_energy(const Crane& c, const Slewing& s, const Vec6& q) {
  // (S4)
  const WorldPoints p = world_points(c, s, q);
  return c.g * (c.m1 * p.c1.z() + c.m2 * p.c2.z() + c.m3 * p.c3.z() + c.m4 * p.cargo.z());
}

namespace {

// a point's coordinates (R, t, z) along (e_r, e_t, Z) of the turning boom plane and their
// first and second time derivatives
struct Track {
  Vec3 p, v, a;
};

// a point of the boom at k l1 along the first section and r0_beta + rho u3 along the
// second from the knuckle: (S2) and its derivatives in time
Track boom_track(const Crane& c, const Slewing& s, const Vec6& q, const Vec6& qd, const Vec6& qdd, double k,
                 double r_base, double rho) {
  const double sa = std::sin(q[kAlpha]), ca = std::cos(q[kAlpha]);
  const double sb = std::sin(q[kBeta]), cb = std::cos(q[kBeta]);
  const double ad = qd[kAlpha], bd = qd[kBeta], add = qdd[kAlpha], bdd = qdd[kBeta];
  const double kl = k * c.l1;
  const double r = r_base + rho * q[kU3], rd = rho * qd[kU3], rdd = rho * qdd[kU3];
  Track t;
  t.p = Vec3(s.offset + kl * ca + r * cb, 0.0, kl * sa + r * sb);
  t.v = Vec3(-kl * sa * ad + rd * cb - r * sb * bd, 0.0, kl * ca * ad + rd * sb + r * cb * bd);
  t.a = Vec3(-kl * (ca * ad * ad + sa * add) + rdd * cb - 2.0 * rd * sb * bd - r * (cb * bd * bd + sb * bdd), 0.0,
             kl * (ca * add - sa * ad * ad) + rdd * sb + 2.0 * rd * cb * bd + r * (cb * bdd - sb * bd * bd));
  return t;
}

// the cargo: the tip's track plus the rope's l3 (sin nu cos psi, sin psi, -cos nu cos psi)
Track cargo_track(const Crane& c, const Slewing& s, const Vec6& q, const Vec6& qd, const Vec6& qdd) {
  Track t = boom_track(c, s, q, qd, qdd, 1.0, c.l2, 1.0);
  const double sn = std::sin(q[kNu]), cn = std::cos(q[kNu]), sp = std::sin(q[kPsi]), cp = std::cos(q[kPsi]);
  const double nd = qd[kNu], pd = qd[kPsi], ndd = qdd[kNu], pdd = qdd[kPsi];
  const double np2 = nd * nd + pd * pd;
  t.p += c.l3 * Vec3(sn * cp, sp, -cn * cp);
  t.v += c.l3 * Vec3(cn * cp * nd - sn * sp * pd, cp * pd, sn * cp * nd + cn * sp * pd);
  t.a += c.l3 * Vec3(cn * cp * ndd - sn * sp * pdd - sn * cp * np2 - 2.0 * cn * sp * nd * pd,
                     cp * pdd - sp * pd * pd,
                     sn * cp * ndd + cn * sp * pdd + cn * cp * np2 - 2.0 * sn * sp * nd * pd);
  return t;
}

// the acceleration in the world, resolved along (e_r, e_t, Z), of a point at R e_r + t e_t
// + z Z while the plane turns at phi_dot, phi_ddot (S10)
Vec3 world_acceleration(const Track& t, double fd, double fdd) {
  const double R = t.p.x(), l = t.p.y();
  return Vec3(t.a.x() - 2.0 * fd * t.v.y() - l * fdd - R * fd * fd,
              t.a.y() + 2.0 * fd * t.v.x() + R * fdd - l * fd * fd, t.a.z());
}

// the rate of a slender rod's angular momentum about its centre, J_c times that of the
// component of omega = -theta_dot e_t + phi_dot Z normal to the rod, along (e_r, e_t, Z) (S11)
Vec3 rod_momentum_rate(double Jc, double theta, double thd, double thdd, double fd, double fdd) {
  const double s = std::sin(theta), co = std::cos(theta);
  return Jc * Vec3(2.0 * thd * fd * s * s - fdd * s * co, -thdd - fd * fd * s * co,
                   fdd * co * co - 2.0 * fd * thd * s * co);
}

}  // namespace

BearingLoads bearing_loads(const Crane& c, const Slewing& s, const Vec6& q, const Vec6& qd, const Vec6& qdd) {
  const double fd = qd[kPhi], fdd = qdd[kPhi];
  const Track tracks[4] = {boom_track(c, s, q, qd, qdd, 0.5, 0.0, 0.0),      // centre of section 1
                           boom_track(c, s, q, qd, qdd, 1.0, 0.5 * c.l2, 0.0),  // centre of section 2
                           boom_track(c, s, q, qd, qdd, 1.0, 0.5 * c.l2, 1.0),  // telescope's centre
                           cargo_track(c, s, q, qd, qdd)};
  const double m[4] = {c.m1, c.m2, c.m3, c.m4};
  const Vec3 g(0.0, 0.0, -c.g);

  // (S10): F = sum m_i (g - a_i), moment about the axis point at O's height
  Vec3 F = Vec3::Zero(), Mo = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    const Vec3 f = m[i] * (g - world_acceleration(tracks[i], fd, fdd));
    F += f;
    Mo += tracks[i].p.cross(f);
  }
  // (S11): minus the rods' own angular momentum rates
  const double Jc1 = c.J1 - c.m1 * (0.5 * c.l1) * (0.5 * c.l1);
  Mo -= rod_momentum_rate(Jc1, q[kAlpha], qd[kAlpha], qdd[kAlpha], fd, fdd);
  Mo -= rod_momentum_rate(c.J2 + c.J3, q[kBeta], qd[kBeta], qdd[kBeta], fd, fdd);

  // (S12): the components as signed in slewing.hpp
  BearingLoads b;
  b.axial_force = -F.z();
  b.radial_force = F.x();
  b.lateral_force = F.y();
  b.tilting_moment = Mo.y();
  b.lateral_moment = -Mo.x();
  b.slewing_torque = -Mo.z();
  return b;
}

double slewing_rope_tension(const Crane& c, const Slewing& s, const Vec6& q, const Vec6& qd, const Vec6& qdd) {
  // (S17): the cargo's equation m4 a_4 = m4 g - T n along the rope's direction n
  const Vec3 a = world_acceleration(cargo_track(c, s, q, qd, qdd), qd[kPhi], qdd[kPhi]);
  const Vec3 n = rope_local(c, q[kNu], q[kPsi]) / c.l3;
  return c.m4 * (Vec3(0.0, 0.0, -c.g) - a).dot(n);
}

double rope_angle(double nu, double psi) {
  // (S13): acos(cos nu cos psi) as the angle of the rope's horizontal part over its
  // vertical one, exact to rounding near 0 as well
  const double cp = std::cos(psi);
  return std::atan2(std::hypot(std::sin(nu) * cp, std::sin(psi)), std::cos(nu) * cp);
}

}  // namespace jibsim
