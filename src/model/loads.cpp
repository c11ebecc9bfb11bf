// loads.cpp - joint reactions and rope tension by Newton-Euler (see loads.hpp).
#include "jibsim/model/loads.hpp"

#include <cmath>

#include "jibsim/model/crane_pose.hpp"

namespace jibsim {

namespace {
Vec2 vec(const Point2& p) { return {p.x, p.y}; }
}  // namespace

PointAccelerations point_accelerations(const Crane& c, const Vec4& q, const Vec4& qd, const Vec4& qdd) {
  const Vec2 a(std::cos(q[kAlpha]), std::sin(q[kAlpha])), a_perp(-a.y(), a.x());
  const Vec2 b(std::cos(q[kBeta]), std::sin(q[kBeta])), b_perp(-b.y(), b.x());
  const Vec2 n(std::sin(q[kNu]), -std::cos(q[kNu])), n_perp(-n.y(), n.x());
  const double ad = qd[kAlpha], bd = qd[kBeta], ud = qd[kU3], nd = qd[kNu];
  // rotation of the first section about O: tangential and centripetal parts
  const Vec2 turn1 = a_perp * qdd[kAlpha] - a * ad * ad;
  // rotation of the second section about the knuckle, per metre along it
  const Vec2 turn2 = b_perp * qdd[kBeta] - b * bd * bd;
  // sliding of the telescope along the second section, with its Coriolis part
  const Vec2 slide = b * qdd[kU3] + 2.0 * ud * bd * b_perp;
  PointAccelerations p;
  p.c1 = 0.5 * c.l1 * turn1;
  p.knuckle = c.l1 * turn1;
  p.c2 = p.knuckle + 0.5 * c.l2 * turn2;
  p.c3 = p.knuckle + (0.5 * c.l2 + q[kU3]) * turn2 + slide;
  p.tip = p.knuckle + (c.l2 + q[kU3]) * turn2 + slide;
  p.cargo = p.tip + c.l3 * (n_perp * qdd[kNu] - n * nd * nd);
  return p;
}

JointLoads joint_loads(const Crane& c, const Vec4& q, const Vec4& qd, const Vec4& qdd,
                       const std::array<double, 3>& force) {
  return joint_loads(c, q, qd, qdd, force, cylinder2_kinematics(c.linkage, q[kBeta] - q[kAlpha]));
}

JointLoads joint_loads(const Crane& c, const Vec4& q, const Vec4& qd, const Vec4& qdd,
                       const std::array<double, 3>& force, const Cylinder2Kinematics& k2) {
  const PointAccelerations acc = point_accelerations(c, q, qd, qdd);
  const Vec2 g(0.0, -c.g);
  const CranePose pose = crane_pose(c, q[kAlpha], q[kBeta], q[kU3], q[kNu], k2);
  const Vec2 A = vec(pose.A), B = vec(pose.B), C = vec(pose.C), D = vec(pose.D), F = vec(pose.F),
             G = vec(pose.G);
  JointLoads out;

  // cylinder 1 pushes B away from A
  out.cylinder1_on_B = force[0] * (B - A).normalized();
  // the massless rocker D-F: no moment about D from the cylinder-2 and coupler forces at F
  const Vec2 u_cf = (F - C).normalized(), u_fg = (G - F).normalized();
  const double coupler = force[1] * cross2(F - D, u_cf) / cross2(F - D, u_fg);
  out.coupler_on_G = coupler * u_fg;

  // Newton's second law for the outer boom and for the whole boom
  const Vec2 inertial_outer = c.m2 * (acc.c2 - g) + c.m3 * (acc.c3 - g) + c.m4 * (acc.cargo - g);
  out.reaction_E = inertial_outer - out.coupler_on_G;
  out.reaction_O = inertial_outer + c.m1 * (acc.c1 - g) - out.cylinder1_on_B;

  // the cargo: only the rope and gravity act on it
  const Vec2 up_rope(-std::sin(q[kNu]), std::cos(q[kNu]));
  out.rope_tension = c.m4 * (acc.cargo - g).dot(up_rope);
  return out;
}

}  // namespace jibsim
