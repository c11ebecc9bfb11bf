// stability.hpp - stability against overturning of a slewing crane on its vehicle
// (docs/MODEL.md Part IV, (T1)-(T13)).
//
// World frame of slewing.hpp: Z up, the origin P on the slewing axis at the height of
// the pivot O, x along the boom plane at phi = 0. The vehicle stands on supports (pads,
// wheels) on the ground plane z = ground < 0; the supports, given counterclockwise seen
// from above, are the vertices of the support polygon, edge k running from support k to
// support k + 1 (the last to the first).
//
// Static stability: the centre of gravity of the whole machine, the cargo hanging still
// below the tip with its weight times the stability factor, inside the polygon; the
// stability capacity is the largest cargo mass for which it is. Dynamic stability: the
// weights of the vehicle and the column and the loads on the slewing bearing
// (bearing_loads) give a moment about every edge; the margin is the smallest ratio of
// the stabilising moment to the overturning one. Support reactions: a rigid chassis on
// supports of equal vertical stiffness, a support that would pull lifted off.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/slewing.hpp"

namespace jibsim {

/// The most supports a vehicle may have: the length of Sample::support_reaction [1].
inline constexpr int kMaxSupports = 8;

/// The vehicle: everything that does not slew, and the ground it stands on.
struct Vehicle {
  double mass = 0.0;                      ///< truck, crane base and ballast [kg]
  Vec3 cg = Vec3::Zero();                 ///< their centre of gravity in the world frame [m]
  std::vector<Vec2> supports;             ///< the ground contacts (x, y), counterclockwise seen from above [m]
  double ground = 0.0;                    ///< height of the ground plane, negative below O [m]
  /// The factor on the cargo's weight in the stability capacity [1]. The default 1.25 is
  /// an example value only: the factor, and whatever else the standard adds to the test
  /// load, must be taken from the standard that applies (EN 12999 for loader cranes).
  double stability_factor = 1.25;
  bool enabled = false;  ///< a scenario's [vehicle] table was given: the stability is computed
};

/// Refuse a vehicle that no stability result is defined for (InputError naming
/// `source`, the key `vehicle.<name>` and the value): fewer than 3 or more than
/// kMaxSupports supports, supports
/// all on a line, supports that are not the vertices of a convex polygon in
/// counterclockwise order (clockwise, non-convex, three on a line, winding twice), a
/// non-finite value, mass <= 0, stability_factor < 1, ground >= 0,
/// the vehicle's centre of gravity or the slewing axis not strictly inside the polygon.
void check_vehicle(const Vehicle& vehicle, const std::string& source);

/// One edge of the support polygon, (T1): from support k to support k + 1 (the last to
/// the first); d the unit direction, n = Z x d the unit normal pointing inward.
struct SupportEdge {
  Vec2 from, to;
  Vec2 d, n;
};
std::vector<SupportEdge> support_polygon(const Vehicle& vehicle);

/// The distance of a point's (x, y) inside the edge's line, positive inside, (T2) [m].
double inside_distance(const SupportEdge& edge, const Vec2& p);

/// The static stability of a pose, (T3)-(T5).
struct StabilityCapacity {
  /// The largest cargo mass for which the machine's centre of gravity stays inside the
  /// polygon [kg]: 0 when it is outside without cargo, +infinity when no edge limits
  /// (the tip inside the polygon).
  double capacity;
  /// The edge crossed first as the cargo grows; without cargo outside, the edge with the
  /// smallest (most negative) moment; -1 when no edge limits.
  int tipping_edge;
};
/// The crane at q (alpha, beta, u3, phi; nu and psi do not enter: the cargo hangs still
/// below the tip), the sections at their centres (world_points), the column at P, the
/// vehicle at its cg and the cargo's weight times vehicle.stability_factor; crane.m4 is
/// not used (the cargo's mass is the unknown). Precondition: check_vehicle passed.
StabilityCapacity stability_capacity(const Crane& crane, const Slewing& slewing, const Vehicle& vehicle,
                                     const Vec6& q);

/// The ground projection (x, y) of the centre of gravity of the whole machine at rest,
/// (T13): the weights of (T3) (the vehicle at its cg, the column at P, the sections at
/// their centres `w` of world_points) and a cargo of `cargo_mass` hanging still below the
/// tip, its weight times vehicle.stability_factor [m]. The point the static check
/// compares with the polygon: inside it exactly when the machine is statically stable,
/// on the tipping edge's line at the stability capacity.
Vec2 machine_cg(const Crane& crane, const Slewing& slewing, const Vehicle& vehicle, const WorldPoints& w,
                double cargo_mass);

/// A force and a moment about the point G0 = (0, 0, ground) below P, in the world frame.
struct Wrench {
  Vec3 force;   ///< [N]
  Vec3 moment;  ///< about G0 [N m]
};

/// The force and moment the jib system exerts on the column (bearing_loads, resolved
/// along e_r, e_t, Z at slew angle phi) moved to G0, (T6)-(T7).
Wrench bearing_wrench(const Vehicle& vehicle, const BearingLoads& loads, double phi);
/// The weights of the vehicle and the column (slewing.column_mass) about G0, (T8) [N, N m].
Wrench weight_wrench(const Vehicle& vehicle, const Slewing& slewing, double g);
/// The stabilising moment of a wrench about edge k's line on the ground plane, positive
/// turning the machine inward (a weight inside the polygon), (T9) [N m].
double edge_moment(const SupportEdge& edge, const Wrench& w);

/// The dynamic stability of an instant, (T10).
struct StabilityMargin {
  /// min over the edges of the weights' stabilising moment over the bearing loads'
  /// overturning moment (> 1: stable); +infinity when the bearing loads turn the machine
  /// inward about every edge [1]
  double margin;
  int edge;  ///< the edge of the smallest ratio; -1 with an infinite margin
};
/// The margin over the edges of `polygon` (support_polygon) of the weights' wrench
/// `weights` (weight_wrench) against the bearing's `bearing` (bearing_wrench).
/// Precondition: check_vehicle passed (then the weights' moment is positive about every edge).
StabilityMargin stability_margin(const std::vector<SupportEdge>& polygon, const Wrench& weights,
                                 const Wrench& bearing);

/// The reactions of the supports, (T11)-(T12).
struct SupportReactions {
  std::vector<double> reaction;  ///< upward force of each support on the chassis [N]; 0 for a lifted one
  std::vector<bool> lifted;      ///< the support has lifted off
  std::vector<int> lift_order;   ///< the lifted supports in the order they were removed
  /// Fewer than 3 supports, or supports on a line, remain, or the load does not press on
  /// the ground: no equilibrium on the supports, the machine tips; every reaction is then 0.
  bool tipped;
};
/// The vertical force and the horizontal moments of `load` (everything acting on the
/// chassis: weight_wrench plus bearing_wrench) carried by a rigid chassis on supports of
/// equal vertical stiffness: reactions linear in the supports' (x, y), a support that
/// would pull removed and the distribution solved again over the rest. The horizontal
/// force is left to friction at the supports. Precondition: check_vehicle passed.
SupportReactions support_reactions(const Vehicle& vehicle, const Wrench& load);

}  // namespace jibsim
