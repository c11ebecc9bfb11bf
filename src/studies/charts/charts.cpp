// charts.cpp - the working range, the capacity of a pose, the load chart and the
// lever-arm chart (charts.hpp; definitions in docs/STUDIES.md §4).
#include "jibsim/studies/charts.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "jibsim/model/crane_pose.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// step of the scan that brackets an end of the working range [rad or m]: finer than
// any feature of U1, U2 and their lever arms
constexpr double kScanStep = 1e-3;
// how far inside its last point an end of the range is put [rad or m]: so that a pose
// at the end, whose beta - alpha is rounded again, stays inside (a margin changes by
// far less than 1 per rad or m over it)
constexpr double kEdgeInset = 1e-9;
// the two cargo masses the affine holding pressures are taken from [kg]: far enough
// apart that the difference loses no digit of b_i worth having
constexpr double kMassA = 0.0, kMassB = 1000.0;

// a static load affine in the cargo mass, a + b m4, from its values at kMassA and kMassB
struct AffineInMass {
  double empty, per_kg;  ///< a (no cargo) and b (per kg)
};
AffineInMass affine_in_mass(double at_a, double at_b) {
  const double per_kg = (at_b - at_a) / (kMassB - kMassA);
  return {at_a - per_kg * kMassA, per_kg};
}

// the shortest and longest length of cylinder i's stroke, resolved as the compressible
// model's end stops resolve them (chamber_geometry) from the start length
std::array<CoordinateRange, 3> strokes(const Scenario& s) {
  const LinkageGeometry& g = s.crane.linkage;
  const InitialState& x = s.initial;
  const double u0[3] = {cylinder1_kinematics(g, x.alpha).U1, cylinder2_kinematics(g, x.beta - x.alpha).U2, x.u3};
  std::array<CoordinateRange, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const ChamberGeometry geo = chamber_geometry(s.crane.cylinders[i], u0[i]);
    out[i] = {geo.u_retracted, geo.u_retracted + geo.stroke};
  }
  return out;
}

// margins of each condition of the working range for one coordinate, >= 0 inside
double alpha_margin(const LinkageGeometry& g, const CoordinateRange& stroke, double alpha) {
  const Cylinder1Kinematics k = cylinder1_kinematics(g, alpha);
  return std::min({k.dU1_dalpha - kChartMinLeverArm, k.U1 - stroke.lo, stroke.hi - k.U1});
}
double gamma_margin(const LinkageGeometry& g, const CoordinateRange& stroke, double gamma) {
  const Cylinder2Kinematics k = cylinder2_kinematics(g, gamma);
  // before the toggle U2 shortens as gamma grows (dU2/dgamma < 0)
  return std::min({-k.dU2_dgamma - kChartMinLeverArm, k.closing_margin - kLinkageMarginStop, k.U2 - stroke.lo,
                   stroke.hi - k.U2});
}

// the interval around `start` (where margin >= 0) on which margin stays >= 0, each end
// bracketed by a scan of kScanStep within `reach` and refined by bisection to the
// last point inside
CoordinateRange interval_around(const std::function<double(double)>& margin, double start, double reach) {
  auto end = [&](double dir) {
    double inside = start;
    for (double step = kScanStep; step <= reach; step += kScanStep) {
      const double q = start + dir * step;
      if (!(margin(q) >= 0.0)) {
        // bisection between the last point inside and the first outside
        double outside = q;
        for (int k = 0; k < 60; ++k) {
          const double mid = 0.5 * (inside + outside);
          (margin(mid) >= 0.0 ? inside : outside) = mid;
        }
        return inside - dir * kEdgeInset;
      }
      inside = q;
    }
    return start + dir * reach;
  };
  return {end(-1.0), end(+1.0)};
}

std::string num(double v) { return fmt::format("{}", v); }

// the largest m4 >= 0 with |a + b m4| <= limit: 0 when the empty crane is already beyond
// it, +infinity when nothing bounds it
double largest_mass_within(double a, double b, double limit) {
  if (std::abs(a) > limit) return 0.0;
  if (b > 0.0) return (limit - a) / b;
  if (b < 0.0) return (-limit - a) / b;
  return std::numeric_limits<double>::infinity();
}

// a slewing crane's bearing loads with the cargo at rest below the tip, affine in m4:
// axial force [N, N/kg] and tilting moment [N m, N m/kg]; the slew angle does not enter
// (gravity along the slewing axis), phi = 0
struct BearingStatics {
  AffineInMass axial, moment;
};
BearingStatics bearing_statics(const Scenario& s, double alpha, double beta, double u3) {
  Vec6 q;
  q << alpha, beta, u3, 0.0, 0.0, 0.0;
  const Vec6 rest = Vec6::Zero();
  Crane crane = s.crane;
  crane.m4 = kMassA;
  const BearingLoads la = bearing_loads(crane, s.slewing, q, rest, rest);
  crane.m4 = kMassB;
  const BearingLoads lb = bearing_loads(crane, s.slewing, q, rest, rest);
  return {affine_in_mass(la.axial_force, lb.axial_force), affine_in_mass(la.tilting_moment, lb.tilting_moment)};
}

// what a row of a chart's CSV table takes at most: 14 numbers of up to 24 characters
// and their commas (load_grid.csv; lever_chart.csv has fewer) [bytes]
constexpr double kChartRowTextBytes = 14 * 25;
// what one row of a lever chart takes, with its row of lever_chart.csv [bytes]
constexpr double kLeverRowBytes = sizeof(LeverRow) + kChartRowTextBytes;

// the stop flag, polled at every pose or row of a chart
void poll_stop(const volatile bool* stop_flag, std::size_t done, double total, const char* what) {
  if (stop_flag && *stop_flag)
    throw Interrupted(fmt::format("the chart stopped after {} of {:.0f} {}", done, total, what));
}

}  // namespace

double chart_pose_bytes() {
  // the pose, its index in a curve and an envelope point, its tip and cargo points of
  // the range chart, and its row of text
  return sizeof(PoseCapacity) + sizeof(std::size_t) + sizeof(EnvelopePoint) + 2 * sizeof(std::array<double, 2>) +
         kChartRowTextBytes;
}

void check_chart_memory(double items, double item_bytes, const std::string& what, const std::string& source,
                        const std::string& key, const std::string& value) {
  const double bytes = items * item_bytes;
  if (bytes <= kChartMaxBytes) return;
  throw InputError(source, key, value,
                   fmt::format("{:.0f} {} would need about {:.3g} GB of memory ({:.0f} bytes each with its row of "
                               "text); a chart takes at most {:.3g} GB, {:.0f} {}",
                               items, what, bytes * 1e-9, item_bytes, kChartMaxBytes * 1e-9,
                               std::floor(kChartMaxBytes / item_bytes), what));
}

void check_chart_grid(const ChartGrid& grid, const std::string& source, const std::string& key) {
  const int counts[3] = {grid.alpha_points, grid.gamma_points, grid.u3_points};
  const char* keys[3] = {"alpha_points", "gamma_points", "u3_points"};
  const std::string all = fmt::format("{}:{}:{}", counts[0], counts[1], counts[2]);
  for (int k = 0; k < 3; ++k)
    if (counts[k] < 2) {
      if (!key.empty())
        throw InputError(source, key, all, "a chart's grid needs at least 2 points in each of alpha, gamma and u3");
      throw InputError(source, keys[k], std::to_string(counts[k]), "a grid needs at least 2 points");
    }
  // the memory, named by the axis of most points
  const int most = int(std::max_element(counts, counts + 3) - counts);
  const double poses = double(counts[0]) * counts[1] * counts[2];
  check_chart_memory(poses, chart_pose_bytes(), "poses", source, key.empty() ? keys[most] : key, key.empty() ? std::to_string(counts[most]) : all);
}

WorkingRange working_range(const Scenario& s, const std::string& source) {
  const LinkageGeometry& g = s.crane.linkage;
  const InitialState& x = s.initial;
  WorkingRange r{};
  r.stroke = strokes(s);
  // alpha: cylinder 1 works over half a turn of the triangle A-O-B at most
  const auto ma = [&](double a) { return alpha_margin(g, r.stroke[0], a); };
  if (!(ma(x.alpha) >= 0.0))
    throw InputError(source, "initial.alpha", num(x.alpha),
                     fmt::format("lies outside the charts' working range (cylinder 1's stroke [{}, {}] m and "
                                 "a lever arm of at least {} m/rad)",
                                 r.stroke[0].lo, r.stroke[0].hi, kChartMinLeverArm));
  r.alpha = interval_around(ma, x.alpha, M_PI);
  // gamma: the stretch before the toggle that holds the start
  const double gamma0 = x.beta - x.alpha;
  const auto mg = [&](double q) { return gamma_margin(g, r.stroke[1], q); };
  if (!(mg(gamma0) >= 0.0))
    throw InputError(source, "initial.beta", num(x.beta),
                     fmt::format("lies outside the charts' working range at beta - alpha = {} rad (cylinder 2's "
                                 "stroke [{}, {}] m, before the toggle with a lever arm of at least {} m/rad)",
                                 gamma0, r.stroke[1].lo, r.stroke[1].hi, kChartMinLeverArm));
  r.gamma = interval_around(mg, gamma0, 2.0 * M_PI);
  // u3: the telescope's stroke
  r.u3 = r.stroke[2];
  return r;
}

std::string outside_working_range(const Scenario& s, double alpha, double beta, double u3) {
  const LinkageGeometry& g = s.crane.linkage;
  const std::array<CoordinateRange, 3> st = strokes(s);
  if (!std::isfinite(alpha) || !std::isfinite(beta) || !std::isfinite(u3)) return "not a finite pose";
  const Cylinder1Kinematics k1 = cylinder1_kinematics(g, alpha);
  if (!(k1.dU1_dalpha >= kChartMinLeverArm))
    return fmt::format("cylinder 1 has a lever arm dU1/dalpha = {:.4g} m/rad below {} m/rad", k1.dU1_dalpha,
                       kChartMinLeverArm);
  if (k1.U1 < st[0].lo || k1.U1 > st[0].hi)
    return fmt::format("U1 = {:.6g} m lies outside cylinder 1's stroke [{:.6g}, {:.6g}] m", k1.U1, st[0].lo, st[0].hi);
  const Cylinder2Kinematics k2 = cylinder2_kinematics(g, beta - alpha);
  if (!(k2.closing_margin > kLinkageMarginStop)) return "the four-bar linkage E-D-F-G cannot close";
  if (!(-k2.dU2_dgamma >= kChartMinLeverArm))
    return fmt::format("cylinder 2 is at or past its toggle (dU2/dgamma = {:.4g} m/rad, needs <= -{} m/rad)",
                       k2.dU2_dgamma, kChartMinLeverArm);
  if (k2.U2 < st[1].lo || k2.U2 > st[1].hi)
    return fmt::format("U2 = {:.6g} m lies outside cylinder 2's stroke [{:.6g}, {:.6g}] m", k2.U2, st[1].lo, st[1].hi);
  if (u3 < st[2].lo || u3 > st[2].hi)
    return fmt::format("u3 = {:.6g} m lies outside cylinder 3's stroke [{:.6g}, {:.6g}] m", u3, st[2].lo, st[2].hi);
  return {};
}

HoldingPressures holding_pressures(const Scenario& s, double alpha, double beta, double u3) {
  // holding_forces at two cargo masses; p_i = d_i F_i / A_i of a closed valve
  Scenario at = s;
  at.crane.m4 = kMassA;
  const std::array<double, 3> fa = holding_forces(at, alpha, beta, u3);
  at.crane.m4 = kMassB;
  const std::array<double, 3> fb = holding_forces(at, alpha, beta, u3);
  HoldingPressures h{};
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = s.crane.cylinders[i];
    const AffineInMass p = affine_in_mass(working_pressure(cyl, fa[i], 0), working_pressure(cyl, fb[i], 0));
    h.empty[i] = p.empty;
    h.per_kg[i] = p.per_kg;
  }
  return h;
}

PoseCapacity pose_capacity(const Scenario& s, double alpha, double beta, double u3, double dynamic_factor) {
  assert(dynamic_factor >= 1.0);
  PoseCapacity c{};
  c.alpha = alpha, c.beta = beta, c.u3 = u3;
  const CranePose pose = crane_pose(s.crane, alpha, beta, u3, 0.0);
  c.outreach = pose.cargo.x - pose.O.x;
  c.height = pose.cargo.y - pose.O.y;
  c.tip_x = pose.tip.x - pose.O.x;
  c.tip_y = pose.tip.y - pose.O.y;

  // the largest m4 >= 0 with |a_i + b_i m4| <= limit_i for every cylinder
  const HoldingPressures h = holding_pressures(s, alpha, beta, u3);
  c.holding = h;
  double m = std::numeric_limits<double>::infinity();
  c.limiting = -1;
  c.limit = CapacityLimit::hydraulics;
  for (int i = 0; i < 3; ++i) {
    const double mi = largest_mass_within(h.empty[i], h.per_kg[i], s.crane.cylinders[i].pressure_limit);
    if (mi < m) m = mi, c.limiting = i;
  }
  // a slewing crane's bearing: its ratings (0 = not rated) bound m4 as the cylinders' limits do
  c.slewing = s.slewing.enabled;
  BearingStatics b{};
  if (c.slewing) {
    b = bearing_statics(s, alpha, beta, u3);
    const Slewing& w = s.slewing;
    for (const auto& [rating, load] :
         {std::pair{w.bearing_moment_rating, b.moment}, std::pair{w.bearing_axial_rating, b.axial}}) {
      const double mi = rating > 0.0 ? largest_mass_within(load.empty, load.per_kg, rating) : m;
      if (mi < m) m = mi, c.limiting = -1, c.limit = CapacityLimit::bearing;
    }
  }
  // the rated capacity, and the pressures and the moment at it
  c.dynamic_factor = dynamic_factor;
  c.capacity = m / dynamic_factor;
  for (int i = 0; i < 3; ++i) c.pressure[i] = h.empty[i] + h.per_kg[i] * c.capacity;
  c.lifting_moment = c.capacity * s.crane.g * c.outreach;
  c.bearing_axial_force = b.axial.empty + b.axial.per_kg * c.capacity;
  c.bearing_tilting_moment = b.moment.empty + b.moment.per_kg * c.capacity;
  return c;
}

double standard_move_coefficient(const Scenario& s, double mass, const std::string& source,
                                 const volatile bool* stop_flag) {
  Scenario move = s;
  move.crane.m4 = mass;
  SimulationOptions options;
  options.stop_flag = stop_flag;
  const SimulationResult r = simulate(move, options);
  if (r.status.reason == StopReason::interrupted)
    throw Interrupted(fmt::format("the standard move stopped at t = {:.4g} s", r.status.t));
  const std::string value = num(mass);
  if (!r.status.ok())
    throw InputError(source, "crane.m4", value,
                     fmt::format("the standard move for the dynamic factor failed at t = {} s: {}", r.status.t,
                                 r.status.message));
  const Measures m = measure_run(move, r);
  const double k = m.value("largest_dynamic_coefficient");
  if (!std::isfinite(k))
    throw InputError(source, "crane.m4", value,
                     "the standard move gives no dynamic coefficient: " +
                         m.absent_reason("largest_dynamic_coefficient"));
  return k;
}

std::vector<EnvelopePoint> capacity_envelope(const std::vector<PoseCapacity>& poses,
                                             const std::vector<std::size_t>& which) {
  // by decreasing outreach (larger capacity first on a tie), keep each pose that holds
  // more than every pose reaching at least as far
  std::vector<std::size_t> order = which;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (poses[a].outreach != poses[b].outreach) return poses[a].outreach > poses[b].outreach;
    return poses[a].capacity > poses[b].capacity;
  });
  std::vector<EnvelopePoint> out;
  double best = -1.0;
  for (std::size_t k : order)
    if (poses[k].capacity > best) {
      best = poses[k].capacity;
      out.push_back({poses[k].outreach, poses[k].capacity, k});
    }
  std::reverse(out.begin(), out.end());
  return out;
}

MoveFactor standard_move_factor(const Scenario& s, const std::string& source, const volatile bool* stop_flag) {
  // the fixed point of m <- static / k(m): k changes slowly with m (its slope times
  // static / k^2 is well below 1 on the paper's crane), so the iteration contracts
  const double m0 = pose_capacity(s, s.initial.alpha, s.initial.beta, s.initial.u3).capacity;
  double m = 0.5 * m0;
  for (int n = 1; n <= 40; ++n) {
    const double k = standard_move_coefficient(s, m, source, stop_flag);
    const double next = m0 / k;
    if (std::abs(next - m) <= kMoveFactorTol * m0) return {k, m0, m, n};
    m = next;
  }
  throw InputError(source, "crane.m4", num(m), "the dynamic factor of the standard move does not settle in 40 runs");
}

double capacity_at(const std::vector<EnvelopePoint>& curve, double r) {
  double best = kNaN;
  for (const EnvelopePoint& e : curve)
    if (e.outreach >= r && !(e.capacity <= best)) best = e.capacity;
  return best;
}

LoadChart load_chart(const Scenario& s, const ChartGrid& grid, const std::string& source, double dynamic_factor,
                     const volatile bool* stop_flag) {
  if (!(dynamic_factor >= 1.0) || !std::isfinite(dynamic_factor))
    throw InputError("chart", "dynamic_factor", num(dynamic_factor), "a dynamic factor is a number >= 1");
  check_chart_grid(grid, "chart");
  const int counts[3] = {grid.alpha_points, grid.gamma_points, grid.u3_points};
  const double total = double(counts[0]) * counts[1] * counts[2];
  LoadChart chart;
  chart.grid = grid;
  chart.dynamic_factor = dynamic_factor;
  chart.range = working_range(s, source);
  const WorkingRange& r = chart.range;
  // the ends exactly (lo + (hi - lo) can round past hi, out of the range)
  auto at = [](const CoordinateRange& c, int k, int n) { return k == n - 1 ? c.hi : c.lo + (c.hi - c.lo) * k / (n - 1); };

  // every pose of the box, u3 slowest
  chart.poses.reserve(std::size_t(counts[0]) * counts[1] * counts[2]);
  for (int k = 0; k < counts[2]; ++k) {
    const double u3 = at(r.u3, k, counts[2]);
    chart.u3_values.push_back(u3);
    std::vector<std::size_t> curve;
    for (int j = 0; j < counts[1]; ++j) {
      const double gamma = at(r.gamma, j, counts[1]);
      for (int i = 0; i < counts[0]; ++i) {
        const double alpha = at(r.alpha, i, counts[0]);
        poll_stop(stop_flag, chart.poses.size(), total, "poses");
        curve.push_back(chart.poses.size());
        chart.poses.push_back(pose_capacity(s, alpha, alpha + gamma, u3, dynamic_factor));
      }
    }
    chart.curves.push_back(capacity_envelope(chart.poses, curve));
  }
  return chart;
}

ReachOutline reach_outline(const std::vector<std::array<double, 2>>& points, int sectors) {
  assert(sectors >= 1);
  // the farthest and nearest point of each sector
  const double width = 2.0 * M_PI / sectors;
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> far(sectors, kNone), near(sectors, kNone);
  std::vector<double> r(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto [x, y] = points[k];
    r[k] = std::hypot(x, y);
    const int sector = std::clamp(int(std::floor((std::atan2(y, x) + M_PI) / width)), 0, sectors - 1);
    if (far[sector] == kNone || r[k] > r[far[sector]]) far[sector] = k;
    if (near[sector] == kNone || r[k] < r[near[sector]]) near[sector] = k;
  }
  // by increasing direction: sectors in order
  ReachOutline out;
  auto point = [&](std::size_t k) {
    return OutlinePoint{std::atan2(points[k][1], points[k][0]), r[k], points[k][0], points[k][1], k};
  };
  for (int sector = 0; sector < sectors; ++sector)
    if (far[sector] != kNone) {
      out.outer.push_back(point(far[sector]));
      out.inner.push_back(point(near[sector]));
    }
  return out;
}

RangeChart range_chart(const Scenario& s, const ChartGrid& grid, int sectors, const std::string& source,
                       double dynamic_factor, const volatile bool* stop_flag) {
  if (sectors < 4) throw InputError("chart", "sectors", std::to_string(sectors), "an outline needs at least 4 sectors");
  RangeChart chart{load_chart(s, grid, source, dynamic_factor, stop_flag), sectors, {}, {}};
  std::vector<std::array<double, 2>> tips, cargo;
  tips.reserve(chart.load.poses.size());
  cargo.reserve(chart.load.poses.size());
  for (const PoseCapacity& p : chart.load.poses) {
    tips.push_back({p.tip_x, p.tip_y});
    cargo.push_back({p.outreach, p.height});
  }
  chart.tip = reach_outline(tips, sectors);
  chart.cargo = reach_outline(cargo, sectors);
  return chart;
}

LeverChart lever_chart(const Scenario& s, int points, const std::string& source, const volatile bool* stop_flag) {
  if (points < 2) throw InputError("chart", "points", std::to_string(points), "a chart needs at least 2 points");
  const double total = 3.0 * points;
  check_chart_memory(total, kLeverRowBytes, "rows", "chart", "points", std::to_string(points));
  const LinkageGeometry& g = s.crane.linkage;
  const InitialState& x = s.initial;
  const WorkingRange r = working_range(s, source);
  LeverChart out{};
  out.rated_load = s.crane.m4;
  for (int i = 0; i < 3; ++i) out.pressure_limit[i] = s.crane.cylinders[i].pressure_limit;
  // cylinder 1 loses its lever arm where A, O and B fall on one line: phi1 = 0 and pi
  const double a0 = g.theta3 - g.theta2;
  out.lever_loss_alpha = {a0, a0 + M_PI};
  // cylinder 2: from where U2 is longest (U2' = 0 below the start) to the toggle
  const double gamma0 = x.beta - x.alpha;
  out.toggle_gamma = find_toggle_gamma(g, gamma0, gamma0 + 2.0 * M_PI);
  const auto before_toggle = [&](double q) {
    const Cylinder2Kinematics k = cylinder2_kinematics(g, q);
    return std::min(-k.dU2_dgamma, k.closing_margin - kLinkageMarginStop);
  };
  const CoordinateRange gamma_span = interval_around(before_toggle, gamma0, 2.0 * M_PI);
  const CoordinateRange spans[3] = {{a0, a0 + M_PI}, gamma_span, {r.stroke[2].lo, r.stroke[2].hi}};

  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < points; ++k) {
      poll_stop(stop_flag, i * std::size_t(points) + k, total, "rows");
      const double q = k == points - 1 ? spans[i].hi : spans[i].lo + (spans[i].hi - spans[i].lo) * k / (points - 1);
      double alpha = x.alpha, gamma = gamma0, u3 = x.u3;
      LeverRow row{};
      row.q = q;
      if (i == 0) {
        alpha = q;
        const Cylinder1Kinematics k1 = cylinder1_kinematics(g, q);
        row.length = k1.U1, row.lever_arm = k1.dU1_dalpha;
      } else if (i == 1) {
        gamma = q;
        const Cylinder2Kinematics k2 = cylinder2_kinematics(g, q);
        row.length = k2.U2, row.lever_arm = k2.dU2_dgamma;
      } else {
        u3 = q;
        row.length = q, row.lever_arm = 1.0;
      }
      // the holding force of this cylinder at the rated load; none where its lever arm is lost
      const bool lost = std::abs(row.lever_arm) < kChartMinLeverArm;
      const std::array<double, 3> f = holding_forces(s, alpha, alpha + gamma, u3);
      row.force = lost ? kNaN : f[i];
      row.pressure = lost ? kNaN : working_pressure(s.crane.cylinders[i], f[i], 0);
      row.in_range = outside_working_range(s, alpha, alpha + gamma, u3).empty();
      out.rows[i].push_back(row);
    }
  }
  return out;
}

// the design measures of the load chart (docs/STUDIES.md §4.4, §4.8)

double full_outreach_capacity(const LoadChart& chart) {
  // the farthest reach, then the largest capacity among the poses at it
  double reach = -std::numeric_limits<double>::infinity(), capacity = std::numeric_limits<double>::quiet_NaN();
  for (const PoseCapacity& p : chart.poses)
    if (p.outreach > reach || (p.outreach == reach && p.capacity > capacity)) reach = p.outreach, capacity = p.capacity;
  return capacity;
}

double working_range_peak_pressure(const LoadChart& chart, double mass) {
  double peak = std::numeric_limits<double>::quiet_NaN();
  for (const PoseCapacity& p : chart.poses)
    for (int i = 0; i < 3; ++i) {
      const double pi = std::abs(p.holding.empty[i] + p.holding.per_kg[i] * mass);
      if (!(pi <= peak)) peak = pi;
    }
  return peak;
}

}  // namespace jibsim
