// crane_pose.cpp - the pins of the crane at one pose, from the triangles of the
// linkage model (see crane_pose.hpp for the construction).
#include "jibsim/model/crane_pose.hpp"

#include <cmath>

#include "jibsim/model/linkage.hpp"

namespace jibsim {

namespace {

Point2 polar(const Point2& from, double length, double angle) {
  return {from.x + length * std::cos(angle), from.y + length * std::sin(angle)};
}

}  // namespace

double distance(const Point2& p, const Point2& q) { return std::hypot(p.x - q.x, p.y - q.y); }

CranePose crane_pose(const Crane& crane, double alpha, double beta, double u3, double nu) {
  return crane_pose(crane, alpha, beta, u3, nu, cylinder2_kinematics(crane.linkage, beta - alpha));
}

CranePose crane_pose(const Crane& crane, double alpha, double beta, double u3, double nu,
                     const Cylinder2Kinematics& k) {
  const LinkageGeometry& g = crane.linkage;
  CranePose p;

  // cylinder 1: A on the column below O, B under the first section, angle AOB of (11)
  p.O = {0.0, 0.0};
  p.A = polar(p.O, g.AO, -g.theta2);
  p.B = polar(p.O, g.OB, alpha - g.theta3);

  // the first section ends at the knuckle E; D lies DE before it
  p.E = polar(p.O, crane.l1, alpha);
  p.D = polar(p.E, g.DE, alpha + M_PI);

  // G on the second section's lever: angle DEG = pi - (theta5 + beta - alpha), (14)
  p.G = polar(p.E, g.EG, beta + g.theta5);

  // F from the linkage angles of (17)-(20): EDF measured from DE towards G
  p.linkage_closes = k.closing_margin > 0.0;
  p.F = polar(p.D, g.DF, alpha + k.angle_EDF);

  // C at CD from D, theta4 below the first section on the side of O, (21)-(22)
  p.C = polar(p.D, g.CD, alpha + M_PI + g.theta4);

  // second section, telescope and rope
  p.section2_end = polar(p.E, crane.l2, beta);
  p.telescope_base = polar(p.E, u3, beta);
  p.tip = polar(p.E, crane.l2 + u3, beta);
  p.cargo = {p.tip.x + crane.l3 * std::sin(nu), p.tip.y - crane.l3 * std::cos(nu)};
  return p;
}

}  // namespace jibsim
