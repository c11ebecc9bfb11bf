// control_laws.cpp - the built-in laws of the [control] table (docs/CONTROL.md):
// the tip Jacobian and its damped least-squares inverse, the feed-forward from rates
// to openings, the sway feedback, and the joint and tip controllers built on them.
#include "jibsim/sim/control_laws.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "jibsim/measures/measures.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/linkage.hpp"
#include "model/segments.hpp"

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

double drive_gain(const Cylinder& cyl, const Hydraulics& hyd, double force, bool extending) {
  // (C3b): the sense of (C3), +1 along the cylinder's direction
  const int sense = sign_of(cyl.direction) * (extending ? 1.0 : -1.0) > 0.0 ? 1 : -1;
  double g = 0.0;
  if (hyd.compressible() && hyd.valve_law == ValveLaw::orifice) {
    // meter-in and meter-out edges of one opening in series at steady speed w:
    // A_in w = |e| q(dp_in), A_out w = |e| q(dp_out), so the meter-in drop is A^2 z and
    // the meter-out drop r A^2 z with z = (w / (|e| Qmax))^2 (Pn - pT) and r the tank
    // edges' drop over Pn - pT (24b); the force balance gives z
    const ChamberGeometry geo = chamber_geometry(cyl, 1.0);
    const double aa = geo.area_a, ab = geo.area_b, pn = hyd.pn, pt = hyd.tank_pressure;
    const double r = cyl.tank_edge_drop > 0.0 ? cyl.tank_edge_drop / (pn - pt) : 1.0;
    const double z = extending ? (pn * aa - pt * ab - force) / (aa * aa * aa + r * ab * ab * ab)
                               : (force - pt * aa + pn * ab) / (r * aa * aa * aa + ab * ab * ab);
    g = cyl.working_area(sense) * std::sqrt(std::max(z, 0.0) / (pn - pt));
  } else {
    // (23) at steady speed: Pn phi(s) = p, w = Q (1 - s) / A, phi^-1(r) = r |r|
    const double r = working_pressure(cyl, force, sense) / hyd.pn;
    g = 1.0 - r * std::abs(r);
  }
  return std::clamp(g, kMinDriveGain, 1.0 / kMinDriveGain);
}

std::array<double, 3> law_openings(const Scenario& s, double alpha, double beta, double u3,
                                   const Vec3& z_dot_ff, const Vec3& z_dot_fb) {
  std::array<double, 3> ff = feedforward_openings(s.crane, alpha, beta - alpha, z_dot_ff);
  const std::array<double, 3> fb = feedforward_openings(s.crane, alpha, beta - alpha, z_dot_fb);
  if (s.control.load_compensation) {
    const std::array<double, 3> f = holding_forces(s, alpha, beta, u3);
    for (int i = 0; i < 3; ++i) {
      const Cylinder& cyl = s.crane.cylinders[i];
      // the rod extends where the opening is along the cylinder's direction
      ff[i] /= drive_gain(cyl, s.crane.hydraulics, f[i], sign_of(cyl.direction) * ff[i] >= 0.0);
    }
  }
  return {ff[0] + fb[0], ff[1] + fb[1], ff[2] + fb[2]};
}

SetPointProfile setpoint_profile(double duration, double ramp, double t) {
  // (C11): the rate's shape h = min(1, t / ramp, (duration - t) / ramp), its integral
  // H over [0, t], and H(duration) = duration - ramp
  if (!(duration > 0.0) || t >= duration) return {1.0, 0.0, 1.0};
  t = std::max(t, 0.0);
  const double hold = duration - ramp;
  double h = 1.0, area = 0.0;
  if (t < ramp) {
    h = t / ramp;
    area = 0.5 * t * t / ramp;
  } else if (t <= hold) {
    area = 0.5 * ramp + (t - ramp);
  } else {
    const double left = duration - t;
    h = left / ramp;
    area = hold - 0.5 * left * left / ramp;
  }
  return {area, h, hold};
}

SetPoint setpoint_at(const Vec3& z0, const Vec3& z1, double duration, double ramp, double t) {
  if (!(duration > 0.0) || t >= duration) return {z1, Vec3::Zero()};
  const SetPointProfile p = setpoint_profile(duration, ramp, t);
  const Vec3 rate = (z1 - z0) / p.hold;
  return {z0 + rate * p.area, rate * p.h};
}

double setpoint_ramp(const Crane& c) { return 2.0 * std::numbers::pi * std::sqrt(c.l3 / c.g); }

double setpoint_duration(const Scenario& s, const Vec3& z0, const Vec3& z1, double speed, double ramp) {
  if (!(speed > 0.0) || z1 == z0) return 0.0;
  // each coordinate's rate fully open at z0 under its holding load: (C3b) of a unit rate
  // in the sense of its move gives the opening per unit rate, the full-opening rate 1 / |o_i|
  const double alpha = z0[0], beta = z0[0] + z0[1], u3 = z0[2];
  double duration = 0.0;  // the longest time a coordinate needs at its held rate
  for (int i = 0; i < 3; ++i) {
    const double dz = z1[i] - z0[i];
    if (dz == 0.0) continue;
    Vec3 unit = Vec3::Zero();
    unit[i] = dz > 0.0 ? 1.0 : -1.0;
    const double per_rate = std::abs(law_openings(s, alpha, beta, u3, unit, Vec3::Zero())[i]);
    if (per_rate == 0.0) continue;  // no lever arm: the coordinate does not limit the time
    duration = std::max(duration, std::abs(dz) * per_rate / speed);
  }
  // the time at the held rate, then the two halves of the ramps
  return std::max(duration, ramp) + ramp;
}

Eigen::Vector2d sway_tip_velocity(const Crane& c, const ControlSettings& k, double nu, double nu_dot) {
  // (C5): moving the tip towards the side the cargo hangs out to (nu > 0: +x) makes
  // the tip's acceleration l3 k_nu cos(nu) nu_dot, a damping term of the pendulum (C4)
  if (!k.sway_damping) return Eigen::Vector2d::Zero();
  return {c.l3 * (k.sway_gain * std::sin(nu) + k.sway_rate_gain * nu_dot), 0.0};
}

ReferenceSway advance_reference_sway(const Crane& c, ReferenceSway x, double a_x, double damping_rate, double dt) {
  // (C12) solved exactly over dt (C12a): about the swing's centre -a_x / g, the damped
  // oscillator of omega^2 = g / l3 and zeta = c / 2 decays as exp(-zeta t) times C, S of
  // omega_d^2 = omega^2 - zeta^2 (cos, sin / omega_d; cosh, sinh / |omega_d| when
  // overdamped; their series near critical damping)
  if (!(dt > 0.0)) return x;
  const double centre = -a_x / c.g, zeta = 0.5 * damping_rate, w2 = c.g / c.l3;
  const double wd2 = w2 - zeta * zeta, z = wd2 * dt * dt;
  double C, S;
  if (std::abs(z) < 1e-3) {
    // the series to z^4: its remainder is below z^5 / 10! (3e-22)
    C = 1.0 - z / 2.0 * (1.0 - z / 12.0 * (1.0 - z / 30.0 * (1.0 - z / 56.0)));
    S = dt * (1.0 - z / 6.0 * (1.0 - z / 20.0 * (1.0 - z / 42.0 * (1.0 - z / 72.0))));
  } else if (wd2 > 0.0) {
    const double wd = std::sqrt(wd2);
    C = std::cos(wd * dt), S = std::sin(wd * dt) / wd;
  } else {
    const double wd = std::sqrt(-wd2);
    C = std::cosh(wd * dt), S = std::sinh(wd * dt) / wd;
  }
  const double e = std::exp(-zeta * dt), d0 = x.nu - centre, v0 = x.nu_dot;
  x.nu = centre + e * (d0 * C + (v0 + zeta * d0) * S);
  x.nu_dot = e * (v0 * C - (zeta * v0 + w2 * d0) * S);
  return x;
}

double slew_feedforward_opening(const Scenario& s, double phi_dot) {
  // (C14): the slew rate's free speed Qmax |o| / D in the sense d sgn(o), as (C3) with
  // the lever arm 1
  const Cylinder& drive = s.slewing.drive;
  const double d = sign_of(drive.direction);
  return d * drive.working_area(d * phi_dot >= 0.0 ? 1 : -1) * phi_dot / drive.qmax;
}

double slew_radius(const Scenario& s, double alpha, double beta, double u3) {
  // (C15): r0 + tip_x, tip_x = l1 cos(alpha) + (l2 + u3) cos(beta) (docs/MODEL.md §2)
  const Crane& c = s.crane;
  return s.slewing.offset + c.l1 * std::cos(alpha) + (c.l2 + u3) * std::cos(beta);
}

double sway_slew_rate(const Crane& c, const ControlSettings& k, double radius, double psi, double psi_dot) {
  // (C15): the tip towards the side the cargo hangs out to (psi > 0: +e_t, a positive
  // slew), the lateral pendulum's (C4); no radius, no lever on psi
  if (!k.sway_damping || !(radius > 0.0)) return 0.0;
  return c.l3 * (k.sway_gain * std::sin(psi) + k.sway_rate_gain * psi_dot) / radius;
}

double setpoint_tip_velocity_x(const Crane& c, const Vec3& z, const Vec3& z_dot) {
  // q = (alpha, alpha + gamma, u3), the inverse of driven_rates
  const Mat23 J = tip_jacobian(c, z[0], z[0] + z[1], z[2]);
  return J.row(0).dot(Vec3(z_dot[0], z_dot[0] + z_dot[1], z_dot[2]));
}

namespace {

// the set-point's duration (C11) for the slew from phi0 to phi1 alone: its held rate
// `speed` times the drive's full-opening rate Qmax / D (gain 1, (C14)) [s]
double slew_setpoint_duration(const Scenario& s, double phi0, double phi1, double speed, double ramp) {
  if (!(speed > 0.0) || phi1 == phi0) return 0.0;
  const double per_rate = std::abs(slew_feedforward_opening(s, phi1 > phi0 ? 1.0 : -1.0));
  return std::max(std::abs(phi1 - phi0) * per_rate / speed, ramp) + ramp;
}

// the joint rates of the sway feedback through the damped inverse (C5), on the sway
// (nu, nu_dot) it is to damp
Vec3 sway_rates(const Crane& c, const ControlSettings& k, const Sample& s, double nu, double nu_dot) {
  if (!k.sway_damping) return Vec3::Zero();
  const Mat23 J = tip_jacobian(c, s.alpha, s.beta, s.u3);
  return driven_rates(dls_joint_rates(J, k.weights, k.damping, sway_tip_velocity(c, k, nu, nu_dot)));
}

}  // namespace

CommandFilter::CommandFilter(const Scenario& scenario) {
  for (int i = 0; i < 3; ++i)
    if (scenario.crane.hydraulics.compressible() && !(scenario.crane.cylinders[i].spool_time_constant > 0.0))
      tau_[i] = kDesignSpoolTimeConstant;
}

ValveCommands CommandFilter::apply(double t, const Sample& s, const std::array<double, 3>& o) {
  // (C13): a first-order lag of the commands, exact for a command held over the interval
  if (!started_) {
    started_ = true;
    t_prev_ = t;
    state_ = s.opening;
  }
  const double dt = t - t_prev_;
  t_prev_ = t;
  ValveCommands out;
  for (int i = 0; i < 3; ++i) {
    if (tau_[i] > 0.0)
      state_[i] += -std::expm1(-dt / tau_[i]) * (o[i] - state_[i]);
    else
      state_[i] = o[i];
    out[i] = state_[i];
  }
  return out;
}

JointController::JointController(const Scenario& scenario)
    : scenario_(scenario), k_(scenario.control), filter_(scenario) {}

ValveCommands JointController::command(double t, const Sample& s) {
  // the driven coordinates z = (alpha, gamma, u3) and the set-point (C11), which starts
  // at the pose of the first call
  const Vec3 z(s.alpha, s.beta - s.alpha, s.u3);
  const JointTarget& q_t = k_.target;
  const Vec3 z1(q_t.alpha, q_t.beta - q_t.alpha, q_t.u3);
  const bool slewing = scenario_.slewing.enabled;
  if (!started_) {
    started_ = true;
    t0_ = t;
    z0_ = z;
    ramp_ = setpoint_ramp(scenario_.crane);
    duration_ = setpoint_duration(scenario_, z0_, z1, k_.setpoint_speed, ramp_);
    sway_ = {};
    t_prev_ = t;
    vx_prev_ = 0.0;
    // the slew to phi, or held where it starts; on the same profile as z (C14)
    phi0_ = slewing ? s.phi : 0.0;
    phi1_ = slewing && q_t.has_phi() ? q_t.phi : phi0_;
    if (slewing)
      duration_ = std::max(duration_, slew_setpoint_duration(scenario_, phi0_, phi1_, k_.setpoint_speed, ramp_));
    lateral_ = {};
    vt_prev_ = 0.0;
  }
  const SetPoint r = setpoint_at(z0_, z1, duration_, ramp_, t - t0_);
  // the set-point's own sway (C12), advanced from the last call under the set-point's
  // tip acceleration over the interval; none under a step target
  const Crane& c = scenario_.crane;
  const double vx = duration_ > 0.0 ? setpoint_tip_velocity_x(c, r.z, r.z_dot) : 0.0;
  const double dt = t - t_prev_;
  const bool moving = t - t0_ < duration_;
  if (dt > 0.0) sway_ = advance_reference_sway(c, sway_, (vx - vx_prev_) / dt, moving ? 0.0 : k_.sway_gain, dt);
  t_prev_ = t;
  vx_prev_ = vx;
  // errors about the set-point (C6); its rate, the PI rate demand and the sway feedback
  // on the sway beyond the set-point's own, then the openings by feed-forward (C7)
  const Vec3 e = r.z - z;
  Vec3 feedback = sway_rates(c, k_, s, s.nu - sway_.nu, s.nu_dot - sway_.nu_dot);
  for (int i = 0; i < 3; ++i) feedback[i] += k_.kp[i] * e[i] + k_.ki[i] * integral_[i];
  const Vec3 z_dot = r.z_dot + feedback;
  const std::array<double, 3> o = law_openings(scenario_, s.alpha, s.beta, s.u3, r.z_dot, feedback);
  std::array<double, 3> sat{};
  for (int i = 0; i < 3; ++i) {
    sat[i] = std::clamp(o[i], -1.0, 1.0);
    // conditional integration (C8): not while saturated with the error pushing further
    const bool winding = sat[i] != o[i] && e[i] * z_dot[i] > 0.0;
    if (!k_.anti_windup || !winding) integral_[i] += e[i] * k_.period;
  }
  // the linear metering's openings through the valves' flow curves (23f)
  for (int i = 0; i < 3; ++i) sat[i] = linear_metering_opening(sat[i], scenario_.crane.cylinders[i]);
  ValveCommands out = filter_.apply(t, s, sat);
  if (!slewing) return out;
  // the slew (C14)-(C17): its set-point on the profile of z, the set-point's own lateral
  // sway psi_r under its tangential tip acceleration (C16), PI on the slew's error and
  // the lateral sway feedback (C15) on psi beyond psi_r
  const SetPointProfile p = setpoint_profile(duration_, ramp_, t - t0_);
  const double rate = (phi1_ - phi0_) / p.hold;
  const double phi_r = phi0_ + rate * p.area, phi_dot_r = rate * p.h;
  const double vt = duration_ > 0.0 ? slew_radius(scenario_, r.z[0], r.z[0] + r.z[1], r.z[2]) * phi_dot_r : 0.0;
  if (dt > 0.0) lateral_ = advance_reference_sway(c, lateral_, (vt - vt_prev_) / dt, moving ? 0.0 : k_.sway_gain, dt);
  vt_prev_ = vt;
  const double e_phi = phi_r - s.phi;
  const double fb = kSlewKp * e_phi + kSlewKi * slew_integral_ +
                    sway_slew_rate(c, k_, slew_radius(scenario_, s.alpha, s.beta, s.u3), s.psi - lateral_.nu,
                                   s.psi_dot - lateral_.nu_dot);
  const double o_phi = slew_feedforward_opening(scenario_, phi_dot_r + fb);
  const double sat_phi = std::clamp(o_phi, -1.0, 1.0);
  const bool winding = sat_phi != o_phi && e_phi * (phi_dot_r + fb) > 0.0;
  if (!k_.anti_windup || !winding) slew_integral_ += e_phi * k_.period;
  out[kSlewValve] = linear_metering_opening(sat_phi, scenario_.slewing.drive);
  return out;
}

TipController::TipController(const Scenario& scenario)
    : scenario_(scenario), k_(scenario.control), filter_(scenario) {}

ValveCommands TipController::command(double t, const Sample& s) {
  // tip velocity demand: the path's, feedback on the tip error, the sway feedback (C9)
  const PathState p = path_at(k_.path, t);
  const Eigen::Vector2d tip(s.tip_x, s.tip_y);
  const Eigen::Vector2d feedback =
      k_.tip_kp * (p.position - tip) + sway_tip_velocity(scenario_.crane, k_, s.nu, s.nu_dot);
  // each resolved by the damped inverse (C2), a linear map, to openings (C3), (C3b)
  const Mat23 J = tip_jacobian(scenario_.crane, s.alpha, s.beta, s.u3);
  const Vec3 z_ff = driven_rates(dls_joint_rates(J, k_.weights, k_.damping, p.velocity));
  const Vec3 z_fb = driven_rates(dls_joint_rates(J, k_.weights, k_.damping, feedback));
  const std::array<double, 3> o3 = law_openings(scenario_, s.alpha, s.beta, s.u3, z_ff, z_fb);
  // the slewing crane's slew (C18): the path's slew rate, the same feedback K on its
  // error (the tip's tangential error over its radius) and the lateral sway feedback
  // (C15); the slew held at its start by a path without phi
  const bool slewing = scenario_.slewing.enabled;
  if (slewing && !started_) {
    started_ = true;
    phi0_ = s.phi;
  }
  std::array<double, 4> o{o3[0], o3[1], o3[2], 0.0};
  if (slewing) {
    const double phi_p = p.phi == p.phi ? p.phi : phi0_;
    const double radius = slew_radius(scenario_, s.alpha, s.beta, s.u3);
    o[kSlewValve] = slew_feedforward_opening(
        scenario_, p.phi_dot + k_.tip_kp * (phi_p - s.phi) + sway_slew_rate(scenario_.crane, k_, radius, s.psi, s.psi_dot));
  }
  // saturation: all scaled by one factor, so that the tip keeps its direction (C10)
  const double largest = std::max({std::abs(o[0]), std::abs(o[1]), std::abs(o[2]), std::abs(o[3])});
  const double scale = largest > 1.0 ? 1.0 / largest : 1.0;
  for (double& x : o) x = std::clamp(x * scale, -1.0, 1.0);
  // the linear metering's openings through the valves' flow curves (23f)
  for (int i = 0; i < 3; ++i) o[i] = linear_metering_opening(o[i], scenario_.crane.cylinders[i]);
  ValveCommands out = filter_.apply(t, s, {o[0], o[1], o[2]});
  if (slewing) out[kSlewValve] = linear_metering_opening(o[kSlewValve], scenario_.slewing.drive);
  return out;
}

std::unique_ptr<Controller> make_controller(const Scenario& s) {
  switch (s.control.law) {
    case ControlLaw::none: return nullptr;
    case ControlLaw::joint: return std::make_unique<JointController>(s);
    case ControlLaw::tip: return std::make_unique<TipController>(s);
  }
  return nullptr;
}

}  // namespace jibsim
