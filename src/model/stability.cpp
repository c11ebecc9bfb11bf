// stability.cpp - stability against overturning: the support polygon, the stability
// capacity of a pose, the margin of an instant and the support reactions
// (docs/MODEL.md Part IV, (T1)-(T13)).
#include "jibsim/model/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"

namespace jibsim {

namespace {

std::string point_text(const Vec2& p) { return fmt::format("[{}, {}]", number_text(p.x()), number_text(p.y())); }

std::string supports_text(const std::vector<Vec2>& s) {
  std::string t = "[";
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + point_text(s[i]);
  return t + "]";
}

// the polygon's vertices as a strictly convex counterclockwise loop winding once:
// every turn strictly to the left (relative to the polygon's size) and the exterior
// angles summing to 2 pi
bool convex_counterclockwise(const std::vector<Vec2>& s, double scale) {
  const std::size_t n = s.size();
  double turning = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = s[(k + 1) % n] - s[k], b = s[(k + 2) % n] - s[(k + 1) % n];
    const double c = cross2(a, b);
    if (!(c > 1e-12 * scale * scale)) return false;
    turning += std::atan2(c, a.dot(b));
  }
  return std::abs(turning - 2.0 * std::numbers::pi) < 1e-6;
}

}  // namespace

void check_vehicle(const Vehicle& v, const std::string& source) {
  const std::vector<Vec2>& s = v.supports;
  const std::string list = supports_text(s);
  const std::string cg = fmt::format("[{}, {}, {}]", number_text(v.cg.x()), number_text(v.cg.y()), number_text(v.cg.z()));
  // the supports: at least 3 and at most kMaxSupports, finite, not on a line, a convex counterclockwise loop
  if (s.size() < 3)
    throw InputError(source, "vehicle.supports", list, fmt::format("needs at least 3 supports, has {}", s.size()));
  if (s.size() > static_cast<std::size_t>(kMaxSupports))
    throw InputError(source, "vehicle.supports", list,
                     fmt::format("has {} supports, at most {} are allowed", s.size(), kMaxSupports));
  for (std::size_t k = 0; k < s.size(); ++k)
    if (!s[k].allFinite())
      throw InputError(source, fmt::format("vehicle.supports[{}]", k), point_text(s[k]), "must be finite");
  double scale = 0.0;
  for (const Vec2& p : s) scale = std::max(scale, (p - s[0]).norm());
  double area2 = 0.0;  // twice the largest triangle on the first support, to tell a line
  for (std::size_t i = 1; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      area2 = std::max(area2, std::abs(cross2(s[i] - s[0], s[j] - s[0])));
  if (!(area2 > 1e-12 * scale * scale))
    throw InputError(source, "vehicle.supports", list, "the supports lie on a line: no support polygon");
  if (!convex_counterclockwise(s, scale))
    throw InputError(source, "vehicle.supports", list,
                     "must be the corners of a convex polygon in counterclockwise order seen from above "
                     "(no three on a line, none inside)");
  // the scalars
  if (!std::isfinite(v.mass) || !(v.mass > 0.0))
    throw InputError(source, "vehicle.mass", number_text(v.mass), "must be > 0");
  if (!std::isfinite(v.stability_factor) || v.stability_factor < 1.0)
    throw InputError(source, "vehicle.stability_factor", number_text(v.stability_factor), "must be >= 1");
  if (!std::isfinite(v.ground) || v.ground >= 0.0)
    throw InputError(source, "vehicle.ground", number_text(v.ground),
                     "must be < 0: the ground plane lies below the pivot O");
  if (!v.cg.allFinite())
    throw InputError(source, "vehicle.cg", cg, "must be finite");
  // the vehicle's centre of gravity and the slewing axis strictly inside
  for (const SupportEdge& e : support_polygon(v)) {
    if (!(inside_distance(e, v.cg.head<2>()) > 0.0))
      throw InputError(source, "vehicle.cg", cg, "lies outside the support polygon " + list);
    if (!(inside_distance(e, Vec2::Zero()) > 0.0))
      throw InputError(source, "vehicle.supports", list,
                       "the slewing axis (x, y) = (0, 0) lies outside the support polygon");
  }
}

std::vector<SupportEdge> support_polygon(const Vehicle& v) {
  // (T1)
  const std::size_t n = v.supports.size();
  std::vector<SupportEdge> edges(n);
  for (std::size_t k = 0; k < n; ++k) {
    SupportEdge& e = edges[k];
    e.from = v.supports[k];
    e.to = v.supports[(k + 1) % n];
    e.d = (e.to - e.from).normalized();
    e.n = Vec2(-e.d.y(), e.d.x());
  }
  return edges;
}

double inside_distance(const SupportEdge& e, const Vec2& p) { return e.n.dot(p - e.from); }  // (T2)

namespace {

// a mass [kg] and the (x, y) of its centre of gravity [m]
struct PointMass {
  double mass;
  Vec2 at;
};

// the weights of (T3) but the cargo's: the vehicle at its cg, the column at P, the
// sections at their centres
std::array<PointMass, 5> unloaded_masses(const Crane& c, const Slewing& s, const Vehicle& v, const WorldPoints& w) {
  return {{{v.mass, v.cg.head<2>()},
           {s.column_mass, Vec2::Zero()},
           {c.m1, w.c1.head<2>()},
           {c.m2, w.c2.head<2>()},
           {c.m3, w.c3.head<2>()}}};
}

}  // namespace

StabilityCapacity stability_capacity(const Crane& c, const Slewing& s, const Vehicle& v, const Vec6& q) {
  const WorldPoints w = world_points(c, s, q);
  const std::array<PointMass, 5> masses = unloaded_masses(c, s, v, w);
  StabilityCapacity out{std::numeric_limits<double>::infinity(), -1};
  double worst_unloaded = 0.0;
  const std::vector<SupportEdge> edges = support_polygon(v);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const SupportEdge& e = edges[k];
    // (T3): the moment about the edge over g, a + m b, linear in the cargo mass m
    double a = 0.0;
    for (const PointMass& p : masses) a += p.mass * inside_distance(e, p.at);
    const double b = v.stability_factor * inside_distance(e, w.tip.head<2>());
    // (T5): outside without cargo
    if (a < worst_unloaded) {
      worst_unloaded = a;
      out = {0.0, static_cast<int>(k)};
    }
    // (T4): the mass that zeroes the moment, for an edge the cargo turns outward
    if (worst_unloaded == 0.0 && b < 0.0 && a / -b < out.capacity) out = {a / -b, static_cast<int>(k)};
  }
  return out;
}

Vec2 machine_cg(const Crane& c, const Slewing& s, const Vehicle& v, const WorldPoints& w, double cargo_mass) {
  // (T13): the weights of (T3) and the cargo's times f below the tip, over their sum
  Vec2 moment = Vec2::Zero();
  double total = 0.0;
  for (const PointMass& p : unloaded_masses(c, s, v, w)) {
    moment += p.mass * p.at;
    total += p.mass;
  }
  const double cargo = v.stability_factor * cargo_mass;
  return (moment + cargo * w.tip.head<2>()) / (total + cargo);
}

Wrench bearing_wrench(const Vehicle& v, const BearingLoads& L, double phi) {
  // (T6): the loads along e_r, e_t, Z in the world frame, (S12) read backwards
  const Vec3 er(std::cos(phi), std::sin(phi), 0.0), et(-std::sin(phi), std::cos(phi), 0.0), Z(0.0, 0.0, 1.0);
  const Vec3 F = L.radial_force * er + L.lateral_force * et - L.axial_force * Z;
  const Vec3 MP = -L.lateral_moment * er + L.tilting_moment * et - L.slewing_torque * Z;
  // (T7): moved from P down to G0, P - G0 = -ground Z
  return {F, MP + (-v.ground * Z).cross(F)};
}

Wrench weight_wrench(const Vehicle& v, const Slewing& s, double g) {
  // (T8): the vehicle at its cg, the column at P straight above G0 (no moment about G0)
  const Vec3 Wv(0.0, 0.0, -v.mass * g), Wc(0.0, 0.0, -s.column_mass * g);
  const Vec3 r = v.cg - Vec3(0.0, 0.0, v.ground);
  return {Wv + Wc, r.cross(Wv)};
}

double edge_moment(const SupportEdge& e, const Wrench& w) {
  // (T9): the moment about the point of the edge's line below support k, along -d
  const Vec3 G0_Q(-e.from.x(), -e.from.y(), 0.0);
  const Vec3 MQ = w.moment + G0_Q.cross(w.force);
  return -Vec3(e.d.x(), e.d.y(), 0.0).dot(MQ);
}

StabilityMargin stability_margin(const std::vector<SupportEdge>& edges, const Wrench& weights, const Wrench& bearing) {
  // (T10)
  StabilityMargin out{std::numeric_limits<double>::infinity(), -1};
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const double stabilising = edge_moment(edges[k], weights);
    const double overturning = -edge_moment(edges[k], bearing);
    if (overturning > 0.0 && stabilising / overturning < out.margin)
      out = {stabilising / overturning, static_cast<int>(k)};
  }
  return out;
}

SupportReactions support_reactions(const Vehicle& v, const Wrench& load) {
  const std::size_t n = v.supports.size();
  SupportReactions out{std::vector<double>(n, 0.0), std::vector<bool>(n, false), {}, false};
  // the vertical load W and its centre of pressure (x_c, y_c) on the ground: W x_c = M_y,
  // W y_c = -M_x about G0 (T11)
  const double W = -load.force.z();
  if (!(W > 0.0)) {
    out.tipped = true;
    for (std::size_t k = 0; k < n; ++k) out.lifted[k] = true;
    return out;
  }
  const Eigen::Vector3d rhs(W, load.moment.y(), -load.moment.x());
  std::vector<int> active(n);
  for (std::size_t k = 0; k < n; ++k) active[k] = static_cast<int>(k);
  for (;;) {
    // (T12): R_k = a + b x_k + c y_k with sum R = W, sum R x = W x_c, sum R y = W y_c
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    double scale = 0.0;
    for (const int k : active) {
      const Eigen::Vector3d phi_k(1.0, v.supports[k].x(), v.supports[k].y());
      A += phi_k * phi_k.transpose();
      scale = std::max(scale, (v.supports[k] - v.supports[active[0]]).norm());
    }
    // fewer than 3 supports, or the rest on a line: no equilibrium on the supports left
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
    double area2 = 0.0;
    for (std::size_t i = 1; i < active.size(); ++i)
      for (std::size_t j = i + 1; j < active.size(); ++j)
        area2 = std::max(area2, std::abs(cross2(v.supports[active[i]] - v.supports[active[0]],
                                                v.supports[active[j]] - v.supports[active[0]])));
    if (active.size() < 3 || !(area2 > 1e-12 * scale * scale)) {
      out.tipped = true;
      std::fill(out.reaction.begin(), out.reaction.end(), 0.0);
      return out;
    }
    const Eigen::Vector3d abc = lu.solve(rhs);
    int most_negative = -1;
    double lowest = 0.0;
    for (const int k : active) {
      out.reaction[k] = abc[0] + abc[1] * v.supports[k].x() + abc[2] * v.supports[k].y();
      if (out.reaction[k] < lowest) {
        lowest = out.reaction[k];
        most_negative = k;
      }
    }
    if (most_negative < 0) return out;
    // the support that pulls hardest lifts off; solve again over the rest
    out.reaction[most_negative] = 0.0;
    out.lifted[most_negative] = true;
    out.lift_order.push_back(most_negative);
    active.erase(std::find(active.begin(), active.end(), most_negative));
  }
}

}  // namespace jibsim
