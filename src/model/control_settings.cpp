// control_settings.cpp - the names of the built-in laws and the checks of a
// scenario's [control] table (control_settings.hpp).
#include "jibsim/model/control_settings.hpp"

#include <cmath>

#include <fmt/format.h>

#include "jibsim/util/error.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/model/scenario.hpp"

namespace jibsim {

const char* to_string(ControlLaw law) {
  switch (law) {
    case ControlLaw::none: return "none";
    case ControlLaw::joint: return "joint";
    case ControlLaw::tip: return "tip";
  }
  return "unknown";
}

namespace {

std::string num(double v) { return fmt::format("{}", v); }

// "[alpha, beta, u3]" or "[alpha, beta, u3, phi]", as given
std::string target_text(const JointTarget& q) {
  return q.has_phi() ? fmt::format("[{}, {}, {}, {}]", q.alpha, q.beta, q.u3, q.phi)
                     : fmt::format("[{}, {}, {}]", q.alpha, q.beta, q.u3);
}

// "[t, x, y]" or "[t, x, y, phi]", as given
std::string point_text(const PathPoint& p) {
  return p.has_phi() ? fmt::format("[{}, {}, {}, {}]", p.t, p.x, p.y, p.phi) : fmt::format("[{}, {}, {}]", p.t, p.x, p.y);
}

// a slew angle of the law (`key`, its entry `value`): a slewing crane's, within its end stops
void check_slew_angle(const std::string& source, const Scenario& s, const std::string& key, const std::string& value,
                      double phi) {
  if (!s.slewing.enabled)
    throw InputError(source, key, value,
                     "a slew angle (the 4th entry) needs a slewing crane (a [slewing] table); the planar crane "
                     "does not slew");
  if (!std::isfinite(phi)) throw InputError(source, key, value, "the slew angle must be finite");
  if (phi < s.slewing.phi_min || phi > s.slewing.phi_max)
    throw InputError(source, key, value,
                     fmt::format("the slew angle {} rad lies outside the end stops [slewing.phi_min, "
                                 "slewing.phi_max] = [{}, {}] rad",
                                 phi, s.slewing.phi_min, s.slewing.phi_max));
}

struct ControlChecker {
  const std::string& source;

  void non_negative(const std::string& key, double v) const {
    if (!std::isfinite(v)) throw InputError(source, "control." + key, num(v), "must be a finite number");
    if (v < 0.0) throw InputError(source, "control." + key, num(v), "must be >= 0");
  }
  void positive(const std::string& key, double v) const {
    non_negative(key, v);
    if (!(v > 0.0)) throw InputError(source, "control." + key, num(v), "must be > 0");
  }
  void non_negative3(const std::string& key, const std::array<double, 3>& v) const {
    for (int i = 0; i < 3; ++i) non_negative(fmt::format("{}[{}]", key, i), v[i]);
  }
};

// the joint target: the lever arm of cylinder 1 kept, the linkage closing, and no
// toggle of cylinder 2 between the start and the target (docs/MODEL.md §4)
void check_target(const ControlChecker& ck, const Scenario& s) {
  const LinkageGeometry& g = s.crane.linkage;
  const JointTarget& q = s.control.target;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(q[i]))
      throw InputError(ck.source, fmt::format("control.target[{}]", i), num(q[i]), "must be finite");
  const std::string value = target_text(q);
  if (q.has_phi()) check_slew_angle(ck.source, s, "control.target", value, q.phi);
  const double lever_lost = g.theta3 - g.theta2;  // angle A-O-B = 0
  if (!(q[0] > lever_lost && q[0] < lever_lost + M_PI))
    throw InputError(ck.source, "control.target", value,
                     fmt::format("alpha must lie in ({}, {}) rad, where cylinder 1 has a lever arm",
                                 lever_lost, lever_lost + M_PI));
  const double gamma0 = s.initial.beta - s.initial.alpha, gamma = q[1] - q[0];
  const Cylinder2Kinematics k = cylinder2_kinematics(g, gamma);
  if (!(k.closing_margin > kLinkageMarginStop))
    throw InputError(ck.source, "control.target", value,
                     fmt::format("the four-bar linkage does not close at beta - alpha = {} rad", gamma));
  const double lo = std::min(gamma0, gamma), hi = std::max(gamma0, gamma);
  const double k0 = cylinder2_kinematics(g, gamma0).dU2_dgamma;
  if (!std::isnan(find_toggle_gamma(g, lo, hi)) || k.dU2_dgamma * k0 <= 0.0)
    throw InputError(ck.source, "control.target", value,
                     fmt::format("beta - alpha = {} rad lies past the toggle position of cylinder 2 "
                                 "(seen from the start, {} rad)",
                                 gamma, gamma0));
  if (!(q[2] > -0.5 * s.crane.l2))
    throw InputError(ck.source, "control.target", value,
                     fmt::format("u3 must be > -l2/2 = {} m (the telescope inside the second section)",
                                 -0.5 * s.crane.l2));
}

void check_path(const ControlChecker& ck, const Scenario& s) {
  const std::vector<PathPoint>& path = s.control.path;
  if (path.empty())
    throw InputError(ck.source, "control.path", "[]", "law = \"tip\" needs at least one [t, x, y] point");
  for (std::size_t k = 0; k < path.size(); ++k) {
    const PathPoint& p = path[k];
    const std::string key = fmt::format("control.path[{}]", k);
    const std::string value = point_text(p);
    if (p.has_phi() != path.front().has_phi())
      throw InputError(ck.source, key, value,
                       fmt::format("every point gives the slew angle or none does: point 0 is {}", point_text(path.front())));
    if (p.has_phi()) check_slew_angle(ck.source, s, key, value, p.phi);
    if (!std::isfinite(p.t) || !std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError(ck.source, key, value, "must be finite numbers");
    if (p.t < 0.0) throw InputError(ck.source, key, value, "time must be >= 0");
    if (k > 0 && !(p.t > path[k - 1].t))
      throw InputError(ck.source, key, value, "times must be strictly increasing");
  }
}

}  // namespace

void validate_control(const Scenario& s, const std::string& source) {
  const ControlSettings& c = s.control;
  if (!c.enabled()) return;
  const ControlChecker ck{source};

  // the sampling
  ck.positive("period", c.period);
  if (c.period > s.solver.t_end)
    throw InputError(source, "control.period", num(c.period),
                     fmt::format("must be at most solver.t_end = {} s", s.solver.t_end));
  ck.non_negative("ramp", c.ramp);
  if (c.ramp > c.period)
    throw InputError(source, "control.ramp", num(c.ramp),
                     fmt::format("must be at most control.period = {} s", c.period));

  // gains, weights and the damping of the inverse
  ck.non_negative3("kp", c.kp);
  ck.non_negative3("ki", c.ki);
  ck.non_negative("tip_kp", c.tip_kp);
  for (int i = 0; i < 3; ++i) ck.positive(fmt::format("weights[{}]", i), c.weights[i]);
  ck.non_negative("damping", c.damping);
  ck.non_negative("sway_gain", c.sway_gain);
  ck.non_negative("sway_rate_gain", c.sway_rate_gain);
  ck.positive("settle_tolerance", c.settle_tolerance);
  if (!std::isfinite(c.setpoint_speed) || c.setpoint_speed < 0.0 || c.setpoint_speed > 1.0)
    throw InputError(source, "control.setpoint_speed", num(c.setpoint_speed), "must be in [0, 1]");

  // what the law moves to; what the other law moves to is not given
  if (c.law == ControlLaw::joint) {
    check_target(ck, s);
    if (!c.path.empty())
      throw InputError(source, "control.path", fmt::format("{} points", c.path.size()),
                       "a path is for law = \"tip\"; law = \"joint\" moves to control.target");
  }
  if (c.law == ControlLaw::tip) {
    check_path(ck, s);
    if (c.target != ControlSettings{}.target)
      throw InputError(source, "control.target", target_text(c.target),
                       "a target is for law = \"joint\"; law = \"tip\" follows control.path");
  }
}

PathState path_at(const std::vector<PathPoint>& path, double t) {
  PathState s{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  if (path.empty()) return s;
  if (t <= path.front().t) {
    s.position = {path.front().x, path.front().y};
    s.phi = path.front().phi;
    return s;
  }
  for (std::size_t k = 1; k < path.size(); ++k) {
    const PathPoint& a = path[k - 1];
    const PathPoint& b = path[k];
    if (t >= b.t) continue;
    // linear between a and b
    const double dt = b.t - a.t, f = (t - a.t) / dt;
    s.position = {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
    s.velocity = {(b.x - a.x) / dt, (b.y - a.y) / dt};
    if (a.has_phi() && b.has_phi()) {
      s.phi = a.phi + f * (b.phi - a.phi);
      s.phi_dot = (b.phi - a.phi) / dt;
    }
    return s;
  }
  s.position = {path.back().x, path.back().y};  // held after the last point
  s.phi = path.back().phi;
  return s;
}

}  // namespace jibsim
