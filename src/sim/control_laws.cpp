// control_laws.cpp - the built-in laws of the [control] table (docs/CONTROL.md):
// the tip Jacobian and its damped least-squares inverse, the feed-forward from rates
// to openings, the sway feedback, and the joint and tip controllers built on them.
#include "jibsim/sim/control_laws.hpp"

#include <algorithm>
#include <cmath>

#include "jibsim/model/linkage.hpp"

namespace jibsim {

Mat23 tip_jacobian(const Crane& c, double alpha, double beta, double u3) {
  // r_tip = l1 e(alpha) + (l2 + u3) e(beta), docs/MODEL.md §2; (C1)
  const double r = c.l2 + u3;
  Mat23 J;
  J << -c.l1 * std::sin(alpha), -r * std::sin(beta), std::cos(beta),
        c.l1 * std::cos(alpha),  r * std::cos(beta), std::sin(beta);
  return J;
}

Vec3 dls_joint_rates(const Mat23& J, const std::array<double, 3>& weights, double damping,
                     const Eigen::Vector2d& v) {
  // (C2): q_dot = W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1 v, the minimiser of
  // |J q_dot - v|^2 + lambda^2 q_dot^T W q_dot
  const Vec3 w_inv(1.0 / weights[0], 1.0 / weights[1], 1.0 / weights[2]);
  const Mat23 JW = J * w_inv.asDiagonal();
  const Eigen::Matrix2d S = JW * J.transpose() + damping * damping * Eigen::Matrix2d::Identity();
  return JW.transpose() * S.ldlt().solve(v);
}

Vec3 driven_rates(const Vec3& q_dot) { return {q_dot[0], q_dot[1] - q_dot[0], q_dot[2]}; }

std::array<double, 3> feedforward_openings(const Crane& c, double alpha, double gamma, const Vec3& z_dot) {
  // (C3): rod speed U_i_dot = U_i' z_dot_i; free speed Qmax |o_i| / A_i in the sense
  // d_i sgn(o_i), so o_i = d_i A_i U_i_dot / Qmax_i with the area of that sense
  const std::array<double, 3> lever{cylinder1_kinematics(c.linkage, alpha).dU1_dalpha,
                                    cylinder2_kinematics(c.linkage, gamma).dU2_dgamma, 1.0};
  std::array<double, 3> o{};
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = c.cylinders[i];
    const double u_dot = lever[i] * z_dot[i];
    const double d = sign_of(cyl.direction);
    const int sense = d * u_dot >= 0.0 ? 1 : -1;
    o[i] = d * cyl.working_area(sense) * u_dot / cyl.qmax;
  }
  return o;
}

Eigen::Vector2d sway_tip_velocity(const Crane& c, const ControlSettings& k, double nu, double nu_dot) {
  // (C5): moving the tip towards the side the cargo hangs out to (nu > 0: +x) makes
  // the tip's acceleration l3 k_nu cos(nu) nu_dot, a damping term of the pendulum (C4)
  if (!k.sway_damping) return Eigen::Vector2d::Zero();
  return {c.l3 * (k.sway_gain * std::sin(nu) + k.sway_rate_gain * nu_dot), 0.0};
}

namespace {

// the joint rates of the sway feedback through the damped inverse (C5)
Vec3 sway_rates(const Crane& c, const ControlSettings& k, const Sample& s) {
  if (!k.sway_damping) return Vec3::Zero();
  const Mat23 J = tip_jacobian(c, s.alpha, s.beta, s.u3);
  return driven_rates(dls_joint_rates(J, k.weights, k.damping, sway_tip_velocity(c, k, s.nu, s.nu_dot)));
}

}  // namespace

JointController::JointController(const Crane& crane, const ControlSettings& settings)
    : crane_(crane), k_(settings) {}

ValveCommands JointController::command(double, const Sample& s) {
  // errors of the driven coordinates z = (alpha, gamma, u3) (C6)
  const std::array<double, 3>& q_t = k_.target;
  const Vec3 e(q_t[0] - s.alpha, (q_t[1] - q_t[0]) - (s.beta - s.alpha), q_t[2] - s.u3);
  // PI rate demand plus the sway feedback, then the openings by feed-forward (C7)
  Vec3 z_dot = sway_rates(crane_, k_, s);
  for (int i = 0; i < 3; ++i) z_dot[i] += k_.kp[i] * e[i] + k_.ki[i] * integral_[i];
  const std::array<double, 3> o = feedforward_openings(crane_, s.alpha, s.beta - s.alpha, z_dot);
  ValveCommands out;
  for (int i = 0; i < 3; ++i) {
    const double sat = std::clamp(o[i], -1.0, 1.0);
    // conditional integration (C8): not while saturated with the error pushing further
    const bool winding = sat != o[i] && e[i] * z_dot[i] > 0.0;
    if (!k_.anti_windup || !winding) integral_[i] += e[i] * k_.period;
    out[i] = sat;
  }
  return out;
}

TipController::TipController(const Crane& crane, const ControlSettings& settings)
    : crane_(crane), k_(settings) {}

ValveCommands TipController::command(double t, const Sample& s) {
  // tip velocity demand: the path's, feedback on the tip error, the sway feedback (C9)
  const PathState p = path_at(k_.path, t);
  const Eigen::Vector2d tip(s.tip_x, s.tip_y);
  const Eigen::Vector2d v =
      p.velocity + k_.tip_kp * (p.position - tip) + sway_tip_velocity(crane_, k_, s.nu, s.nu_dot);
  // resolved by the damped inverse, to openings by feed-forward (C2), (C3)
  const Mat23 J = tip_jacobian(crane_, s.alpha, s.beta, s.u3);
  const Vec3 z_dot = driven_rates(dls_joint_rates(J, k_.weights, k_.damping, v));
  std::array<double, 3> o = feedforward_openings(crane_, s.alpha, s.beta - s.alpha, z_dot);
  // saturation: all three scaled by one factor, so that the tip keeps its direction (C10)
  const double largest = std::max({std::abs(o[0]), std::abs(o[1]), std::abs(o[2])});
  const double scale = largest > 1.0 ? 1.0 / largest : 1.0;
  ValveCommands out;
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(o[i] * scale, -1.0, 1.0);
  return out;
}

std::unique_ptr<Controller> make_controller(const Scenario& s) {
  switch (s.control.law) {
    case ControlLaw::none: return nullptr;
    case ControlLaw::joint: return std::make_unique<JointController>(s.crane, s.control);
    case ControlLaw::tip: return std::make_unique<TipController>(s.crane, s.control);
  }
  return nullptr;
}

}  // namespace jibsim
