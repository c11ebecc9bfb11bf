// control_laws.hpp - the built-in laws of the [control] table and the kinematics they
// share: the tip Jacobian, its weighted damped least-squares inverse, the feed-forward
// from joint rates to valve openings, and the sway-damping feedback.
//
// Equations and their derivation in docs/CONTROL.md (section numbers below); notation
// of docs/MODEL.md §1. q = (alpha, beta, u3) are the absolute joint coordinates of the
// tip, z = (alpha, gamma, u3) with gamma = beta - alpha the coordinates each cylinder
// drives (docs/MODEL.md §5).
#pragma once

#include <array>
#include <memory>

#include <Eigen/Dense>

#include "jibsim/sim/control.hpp"
#include "jibsim/model/control_settings.hpp"
#include "jibsim/model/scenario.hpp"

namespace jibsim {

using Mat23 = Eigen::Matrix<double, 2, 3>;
using Vec3 = Eigen::Vector3d;

/// d(tip_x, tip_y)/d(alpha, beta, u3) at (alpha, beta, u3), docs/CONTROL.md (C1)
/// [m/rad, m/rad, -].
Mat23 tip_jacobian(const Crane& c, double alpha, double beta, double u3);

/// The joint rates (alpha_dot, beta_dot, u3_dot) that give the tip velocity v [m/s]
/// with the least weighted cost: W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1 v,
/// docs/CONTROL.md (C2). weights > 0, damping >= 0 [m/rad].
Vec3 dls_joint_rates(const Mat23& J, const std::array<double, 3>& weights, double damping,
                     const Eigen::Vector2d& v);

/// The rates the cylinders drive, z_dot = (alpha_dot, gamma_dot, u3_dot), of the joint
/// rates q_dot = (alpha_dot, beta_dot, u3_dot).
Vec3 driven_rates(const Vec3& q_dot);

/// The openings that give the driven rates z_dot at pose (alpha, gamma) if each rod ran
/// at its free speed Q_i / A_i: o_i = d_i A_i U_i' z_dot_i / Qmax_i (A_i the working
/// area of the sense the rod must run in), docs/CONTROL.md (C3). Not saturated.
std::array<double, 3> feedforward_openings(const Crane& c, double alpha, double gamma, const Vec3& z_dot);

/// The drive's gain g, its steady rod speed relative to the free speed Qmax |o| / A of
/// (C3), for cylinder `cyl` holding the force `force` [N] (positive pushing its ends
/// apart) with its rod moving along +U (`extending`) or -U, docs/CONTROL.md (C3b): the
/// paper's drive 1 - r|r| with r the working pressure over Pn; the compressible model's
/// orifice valve A sqrt(z / (Pn - pT)) with the meter-in and meter-out edges in series.
/// Clamped to [kMinDriveGain, 1 / kMinDriveGain] [-].
double drive_gain(const Cylinder& cyl, const Hydraulics& hyd, double force, bool extending);
inline constexpr double kMinDriveGain = 0.1;

/// A law's openings at the pose (alpha, beta, u3), docs/CONTROL.md (C3b): the
/// openings (C3) of the feed-forward rates z_dot_ff (a path's or set-point's) divided
/// by each drive's gain at the pose's holding forces when `load_compensation` is set,
/// plus the openings (C3) of the feedback rates z_dot_fb, whose loop keeps the drive's
/// own gain. Not saturated.
std::array<double, 3> law_openings(const Scenario& s, double alpha, double beta, double u3,
                                   const Vec3& z_dot_ff, const Vec3& z_dot_fb);

/// The joint law's set-point (C11) at `t` [s] after its start: from z0 to z1 with a
/// trapezoidal rate, rising over `ramp`, held, falling over `ramp`, over `duration`
/// in all (>= 2 ramp), every coordinate on the same profile; z1 from `duration` on
/// (at once when duration is 0).
struct SetPoint {
  Vec3 z, z_dot;  ///< [rad, rad, m], [rad/s, rad/s, m/s]
};
SetPoint setpoint_at(const Vec3& z0, const Vec3& z1, double duration, double ramp, double t);

/// The profile of (C11) at `t`: the integral `area` [s] of the rate's shape h over
/// [0, t], h itself [-], and the integral over the whole set-point `hold` = duration -
/// ramp [s], so that a coordinate runs z0 + (z1 - z0) area / hold at the rate
/// (z1 - z0) h / hold; area = hold = 1 and h = 0 from `duration` on.
struct SetPointProfile {
  double area = 1.0, h = 0.0, hold = 1.0;
};
SetPointProfile setpoint_profile(double duration, double ramp, double t);

/// The ramp of the set-point's rate (C11): one period of the cargo's pendulum,
/// 2 pi sqrt(l3 / g), over which a constant acceleration leaves a rigidly driven
/// pendulum without sway [s].
double setpoint_ramp(const Crane& c);

/// The duration of the set-point from z0 to z1 (C11): the shortest for which no
/// coordinate's held rate exceeds `speed` times the rate the drive gives it fully open
/// at z0 under its holding load, and at least 2 `ramp`; 0 when speed is 0 or z1 = z0 [s].
double setpoint_duration(const Scenario& s, const Vec3& z0, const Vec3& z1, double speed, double ramp);

/// The tip velocity demand of the sway feedback [m/s], docs/CONTROL.md (C5):
/// (l3 (k_nu sin nu + k_nu_dot nu_dot), 0).
Eigen::Vector2d sway_tip_velocity(const Crane& c, const ControlSettings& k, double nu, double nu_dot);

/// The cargo's sway that the joint law's set-point causes by itself, docs/CONTROL.md
/// (C12): the pendulum (C4) linearised, l3 nu_r'' + c l3 nu_r' + g nu_r = -a_x, under
/// the set-point's tip acceleration a_x [m/s^2], undamped (c = 0) while the set-point
/// moves and damped by the sway feedback's k_nu (c = k_nu) from its end on.
struct ReferenceSway {
  double nu = 0.0;      ///< nu_r [rad]
  double nu_dot = 0.0;  ///< nu_r' [rad/s]
};
/// ReferenceSway `x` advanced by `dt` [s] under the constant tip acceleration `a_x`
/// [m/s^2] with the damping rate `c` [1/s]: the exact solution (C12a).
ReferenceSway advance_reference_sway(const Crane& c, ReferenceSway x, double a_x, double damping_rate, double dt);

/// The set-point's tip velocity along x [m/s]: (C1) at the set-point's pose z times its
/// rates z_dot (driven coordinates, docs/MODEL.md §5).
double setpoint_tip_velocity_x(const Crane& c, const Vec3& z, const Vec3& z_dot);

/// The slew loop's proportional gain K_phi [1/s] and integral gain K_i,phi [1/s^2],
/// docs/CONTROL.md (C17): the crossover below the cargo's lateral pendulum and the slew
/// drive's oil spring as the cylinders' kp, the PI zero at a quarter of it.
inline constexpr double kSlewKp = 1.0;
inline constexpr double kSlewKi = 0.25;

/// The slew valve's opening that gives the slew rate `phi_dot` [rad/s] at the drive's
/// free speed Qmax |o| / D, docs/CONTROL.md (C14): o = d D phi_dot / Qmax (d the
/// drive's direction). The load compensation (C3b) has nothing to divide: gravity has no
/// moment about the vertical slewing axis, the holding torque is 0 and the gain 1. Not
/// saturated.
double slew_feedforward_opening(const Scenario& s, double phi_dot);

/// The tip's radius from the slewing axis at the pose (alpha, beta, u3): r0 + tip_x [m],
/// docs/CONTROL.md (C15).
double slew_radius(const Scenario& s, double alpha, double beta, double u3);

/// The slew rate demand of the lateral sway feedback [rad/s], docs/CONTROL.md (C15):
/// the tip speed l3 (k_nu sin psi + k_nu_dot psi_dot) along e_t of (C5) over the tip's
/// radius `radius` from the slewing axis; 0 without sway damping.
double sway_slew_rate(const Crane& c, const ControlSettings& k, double radius, double psi, double psi_dot);

/// The valve the laws are designed for (docs/CONTROL.md §8): a spool with a first-order
/// lag of 50 ms, a bandwidth of 3.2 Hz [s].
inline constexpr double kDesignSpoolTimeConstant = 0.05;

/// The first-order filter a law puts on its commands to the compressible model's spools
/// that have no lag of their own (`spool_time_constant` 0), docs/CONTROL.md (C13): at
/// each call o_f <- o_f + (1 - exp(-dt / tau)) (o - o_f), tau = kDesignSpoolTimeConstant,
/// from the valve's opening at the first call. Other valves get their commands as they are.
class CommandFilter {
 public:
  explicit CommandFilter(const Scenario& scenario);
  ValveCommands apply(double t, const Sample& s, const std::array<double, 3>& o);
  void reset() { started_ = false; }

 private:
  std::array<double, 3> tau_{};    ///< each valve's filter time constant, 0: none [s]
  std::array<double, 3> state_{};  ///< the filtered openings [-]
  bool started_ = false;
  double t_prev_ = 0.0;  ///< the last call's time [s]
};

/// law = joint, docs/CONTROL.md §2 (and on the slewing crane (C14)-(C17)): PI per driven coordinate about a set-point that
/// runs from the pose of the first call to the target (C11), its rate fed forward, the
/// rate demand mapped to an opening by feed-forward, saturation at +-1, conditional
/// integration; the sway feedback (C5) on the sway beyond the set-point's own (C12);
/// the commands filtered (C13).
class JointController : public Controller {
 public:
  explicit JointController(const Scenario& scenario);
  ValveCommands command(double t, const Sample& s) override;
  void reset() override {
    integral_ = {0.0, 0.0, 0.0};
    started_ = false;
    sway_ = {};
    lateral_ = {};
    slew_integral_ = 0.0;
    filter_.reset();
  }

 private:
  Scenario scenario_;
  ControlSettings k_;
  std::array<double, 3> integral_{};  ///< integrals of the errors [rad s | m s]
  bool started_ = false;              ///< the set-point's start taken (the first call)
  double t0_ = 0.0, duration_ = 0.0, ramp_ = 0.0;  ///< the set-point's start, duration, ramp [s]
  Vec3 z0_ = Vec3::Zero();            ///< the driven coordinates at the first call
  ReferenceSway sway_;                ///< the set-point's own sway (C12) at t_prev_
  double t_prev_ = 0.0, vx_prev_ = 0.0;  ///< the last call's time [s], set-point tip speed [m/s]
  // the slew (slewing crane): its set-point from phi0_ to phi1_ on the profile of z's
  double phi0_ = 0.0, phi1_ = 0.0;    ///< [rad]
  double slew_integral_ = 0.0;        ///< the integral of the slew's error [rad s]
  ReferenceSway lateral_;             ///< the set-point's own lateral sway psi_r (C16)
  double vt_prev_ = 0.0;              ///< the last call's set-point tangential tip speed [m/s]
  CommandFilter filter_;
};

/// law = tip, docs/CONTROL.md §3: path velocity plus feedback on the tip error,
/// resolved by the damped inverse, feed-forward to openings, scaled into [-1, 1],
/// filtered (C13).
class TipController : public Controller {
 public:
  explicit TipController(const Scenario& scenario);
  ValveCommands command(double t, const Sample& s) override;
  void reset() override {
    filter_.reset();
    started_ = false;
  }

 private:
  Scenario scenario_;
  ControlSettings k_;
  bool started_ = false;  ///< the slew's start taken (the first call)
  double phi0_ = 0.0;     ///< the slew angle at the first call, held by a path without phi [rad]
  CommandFilter filter_;
};

/// The built-in controller of scenario.control (null when law is none).
std::unique_ptr<Controller> make_controller(const Scenario& scenario);

}  // namespace jibsim
