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

/// The tip velocity demand of the sway feedback [m/s], docs/CONTROL.md (C5):
/// (l3 (k_nu sin nu + k_nu_dot nu_dot), 0).
Eigen::Vector2d sway_tip_velocity(const Crane& c, const ControlSettings& k, double nu, double nu_dot);

/// law = joint, docs/CONTROL.md §2: PI per driven coordinate, the rate demand mapped
/// to an opening by feed-forward, saturation at +-1, conditional integration.
class JointController : public Controller {
 public:
  JointController(const Crane& crane, const ControlSettings& settings);
  ValveCommands command(double t, const Sample& s) override;
  void reset() override { integral_ = {0.0, 0.0, 0.0}; }

 private:
  Crane crane_;
  ControlSettings k_;
  std::array<double, 3> integral_{};  ///< integrals of the errors [rad s | m s]
};

/// law = tip, docs/CONTROL.md §3: path velocity plus feedback on the tip error,
/// resolved by the damped inverse, feed-forward to openings, scaled into [-1, 1].
class TipController : public Controller {
 public:
  TipController(const Crane& crane, const ControlSettings& settings);
  ValveCommands command(double t, const Sample& s) override;

 private:
  Crane crane_;
  ControlSettings k_;
};

/// The built-in controller of scenario.control (null when law is none).
std::unique_ptr<Controller> make_controller(const Scenario& scenario);

}  // namespace jibsim
