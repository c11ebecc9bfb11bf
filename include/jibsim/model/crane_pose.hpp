// crane_pose.hpp - where every pin of the crane is at one instant: for the joint loads
// (loads.hpp), the load chart's outreach (charts.hpp) and the report's drawing of the
// crane to scale.
//
// The points follow the triangles of the linkage model (linkage.hpp) exactly, so
// that |AB| equals U1(alpha) of (11) and |CF| equals U2(beta - alpha) of (22):
// the drawing shows the cylinder lengths the simulation used. Origin at the
// pivot O, x horizontal towards the reach, y up, all lengths in metres.
#pragma once

#include <array>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/linkage.hpp"

namespace jibsim {

/// A point of the crane's plane [m].
struct Point2 {
  double x = 0.0, y = 0.0;
};

/// The pins and ends of the crane at one pose (letters of the paper's Fig. 1-2).
struct CranePose {
  Point2 O;              ///< pivot of the first section on the column
  Point2 A;              ///< column anchor of cylinder 1
  Point2 B;              ///< rod eye of cylinder 1 on the first section
  Point2 E;              ///< knuckle: tip of the first section, hinge of the second
  Point2 D;              ///< linkage pivot on the first section, DE before E
  Point2 C;              ///< anchor of cylinder 2 on the first section
  Point2 F;              ///< rocker end D-F, rod eye of cylinder 2
  Point2 G;              ///< coupler end F-G on the second section
  Point2 section2_end;   ///< outer end of the second section, E + l2 b
  Point2 telescope_base; ///< inner end of the telescope, E + u3 b
  Point2 tip;            ///< boom tip (rope point), E + (l2 + u3) b
  Point2 cargo;          ///< cargo, l3 below the tip along the rope
  bool linkage_closes = true;  ///< false when the triangle D-F-G cannot close
};

/// The pose for the coordinates (alpha, beta, u3, nu) [rad, rad, m, rad] of `crane`.
///
/// Cylinder 1: A lies at the angle -theta2 from the x axis, |OA| = AO (the column
/// leans by theta1 = pi/2 - theta2 from the vertical); B lies at the angle
/// alpha - theta3, |OB| = OB, so the angle AOB is theta2 + alpha - theta3 as in (11).
/// Cylinder 2: D = E - DE a; G = E + EG (cos, sin)(beta + theta5), which makes the
/// angle DEG = pi - (theta5 + beta - alpha) of (14); F closes the triangle D-F-G on
/// the far side of DG from E, at the angle EDF = EDG + FDG from DE (20); C lies at
/// CD from D, theta4 below the first section towards O, so that the angle CDF is
/// pi - (EDF - theta4) and |CF| is U2 of (22).
CranePose crane_pose(const Crane& crane, double alpha, double beta, double u3, double nu);

/// The same with the linkage angles of (17)-(20) already known: `k2` is
/// cylinder2_kinematics(crane.linkage, beta - alpha), as an evaluated state holds it. The
/// same points to the bit, without solving the linkage again.
CranePose crane_pose(const Crane& crane, double alpha, double beta, double u3, double nu,
                     const Cylinder2Kinematics& k2);

/// Euclidean distance between two points [m].
double distance(const Point2& p, const Point2& q);

}  // namespace jibsim
